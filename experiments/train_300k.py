"""A 300k-step run of the main config on the default training loop beside the three seeds of the
report's main result (trained on the lockstep loop, a camera frame every step): time, learning
curves and maps/val success.

    fireugv train --config configs/main.yaml --out runs/main_fast_s0 --seed 0     # the run (timed)
    python experiments/train_300k.py --run runs/main_fast_s0 [--val-episodes 30] \
        [--baseline results/runs/main] [--out results/train_300k]

Writes ``--out/curves.png`` (episode return, extinguishing and navigation rate of the last 20
training episodes, and the periodic maps/val evaluation, against env steps: the run in colour, the
baseline seeds in grey), ``--out/README.md`` (wall time, steps/s, the final rates, and each
policy's ``best.pt`` on ``--val-episodes`` maps/val episodes with 95 % intervals, the same
episodes for all) and copies the run's small files (config, meta, train.csv, eval.csv).
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from lab import learning_curves, log_rows  # noqa: E402


def plot(run: Path, baseline: list[Path], out: Path) -> None:
    runs = [(b, "baseline seeds (lockstep, camera every step)" if i == 0 else None, "0.6", 1.0)
            for i, b in enumerate(baseline)]  # fmt: skip
    runs.append((run, "this run (learner thread, training camera period 2)", "C3", 1.5))
    learning_curves(runs, out / "curves.png")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", required=True, help="the run folder (fireugv train --out)")
    ap.add_argument("--baseline", default=str(ROOT / "results" / "runs" / "main"))
    ap.add_argument("--val-episodes", type=int, default=30)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default=str(ROOT / "results" / "train_300k"))
    args = ap.parse_args()
    run, out = Path(args.run), Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for f in ("config.yaml", "meta.json", "train.csv", "eval.csv", "learning_curve.png"):
        if (run / f).resolve() != (out / f).resolve():
            shutil.copy(run / f, out / f)
    baseline = sorted(p for p in Path(args.baseline).iterdir() if (p / "train.csv").is_file())
    plot(out, baseline, out)

    from fireugv.evaluate import evaluate

    policies = [str(run / "best.pt")] + [str(b / "best.pt") for b in baseline]
    res = evaluate(policies, str(ROOT / "maps" / "val"), args.val_episodes, 0, out / "val",
                   workers=args.workers, progress=False)  # fmt: skip
    tr = log_rows(out / "train.csv")
    learning = [float(r["steps_per_s"]) for r in tr if int(r["step"]) > 5_000]
    lines = ["# A 300k-step run of the main config on the default training loop", "",
             f"Written by `python experiments/train_300k.py --run {args.run}`; the run's command is in "
             "`meta.json`, its wall time (GNU `time`) in `time.txt`.", ""]  # fmt: skip
    t = out / "time.txt"
    if t.is_file():
        lines += ["```", t.read_text().strip(), "```", ""]
    lines += [f"Learning-phase steps/s over train.csv's windows: median {np.median(learning):.0f}, "
              f"10th-90th percentile {np.percentile(learning, 10):.0f}-{np.percentile(learning, 90):.0f} "
              "(periodic evaluations and checkpoints between windows not counted).", "",
              "![curves](curves.png)", "",
              f"Each `best.pt` on {args.val_episodes} maps/val episodes (balanced protocol, the same episodes):", "",
              "| policy | navigation | extinguishing | collisions / episode |", "|---|---:|---:|---:|"]  # fmt: skip
    for p in policies:
        r = res[p]
        lo, hi = r["nav_success_ci"]
        elo, ehi = r["ext_success_ci"]
        name = "this run" if p == policies[0] else f"baseline {Path(p).parent.name}"
        lines.append(f"| {name} | {100 * r['nav_success']:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}] | "
                     f"{100 * r['ext_success']:.0f} % [{100 * elo:.0f}, {100 * ehi:.0f}] | "
                     f"{r['collisions_per_episode']:.2f} |")  # fmt: skip
    (out / "README.md").write_text("\n".join(lines) + "\n")
    (out / "val.json").write_text(json.dumps({p: {k: res[p][k] for k in (
        "nav_success", "ext_success", "nav_success_ci", "ext_success_ci", "collisions_per_episode")}
        for p in policies}, indent=1))  # fmt: skip
    print("\n".join(lines))


if __name__ == "__main__":
    main()
