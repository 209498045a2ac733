"""The training loop's speed under variants of its options, interleaved rounds on one machine.

    python experiments/diagnostics/loop_options.py --rounds 2 --steps 6000 \
        --variant learner.threads=2 --variant switch_interval=0.0005

Each round trains ``configs/main.yaml`` for ``--steps`` env steps (``bench_agent.profile_run``:
the default layout, evaluation and replay checkpoints off) as shipped and then under each
``--variant``: ``section.field=value`` config overrides (comma-separated for several), or
``switch_interval=S``, the trainer process's GIL switch interval [s] (``sys.setswitchinterval``;
the learner thread and the loop share it). Prints steps/s, the learner's ms per update, the env's
ms per step and the loop's acting and storing per run, and each variant's median over the rounds
against the shipped one's.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))


def parse(variant: str) -> tuple[dict, float | None]:
    """``"a.b=1,switch_interval=0.001"`` -> ({"a": {"b": 1}}, 0.001)."""
    from fireugv.config import dotted_overrides

    items, interval = [], None
    for item in filter(None, variant.split(",")):
        key, _, value = item.partition("=")
        if key == "switch_interval":
            interval = float(value)
        else:
            items.append(item)
    return dotted_overrides(items, "--variant"), interval


def run_one(steps: int, overrides: dict, interval: float | None, out: Path) -> dict:
    import bench_agent

    before = sys.getswitchinterval()
    if interval is not None:
        sys.setswitchinterval(interval)
    try:
        return bench_agent.profile_run(steps, min(1000, steps // 3), {}, 0, out, overrides)
    finally:
        sys.setswitchinterval(before)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--steps", type=int, default=6000)
    ap.add_argument("--variant", action="append", default=[])
    args = ap.parse_args()
    variants = {"shipped": ({}, None)} | {v: parse(v) for v in args.variant}
    tmp = Path(tempfile.mkdtemp())
    rates: dict[str, list[float]] = {name: [] for name in variants}
    for r in range(args.rounds):
        for k, (name, (overrides, interval)) in enumerate(variants.items()):
            res = run_one(args.steps, overrides, interval, tmp / f"r{r}_{k}")
            rates[name].append(res["steps_per_s"])
            print(f"round {r} {name}: {res['steps_per_s']:.1f} steps/s, learner "
                  f"{res['learn_ms_per_update']:.1f} ms/update, env {res['env_ms']:.2f} ms, "
                  f"act + add {res['act_add_ms']:.2f} ms", flush=True)  # fmt: skip
    base = float(np.median(rates["shipped"]))
    for name, r in rates.items():
        print(f"{name}: median {np.median(r):.1f} steps/s, {np.median(r) / base:.2f}x the shipped")


if __name__ == "__main__":
    main()
