"""Does the current code give a stored evaluation's episodes? Reruns its first N episodes and compares.

    python experiments/diagnostics/same_episodes.py results/main/astar_map_default [results/main/main_s2 ...] --episodes 4

Each folder is one ``main_result.py`` evaluation (``inputs.json``, ``results.json``,
``episodes.json``). Its policies (from ``results.json``), maps and env config (from ``inputs.json``;
options newer than it at their defaults) are evaluated again on episodes ``0 .. N-1``, and every
episode's outcome is compared with the stored one: map, successes, TTE, collisions, water, return,
steps. Prints SAME or DIFF per episode; exit status 1 on any DIFF. This is the check behind reusing a
stored evaluation after the code changed (``main_result.same_inputs``).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

from fireugv.config import EnvConfig, from_dict
from fireugv.evaluate import evaluate

KEYS = ("map", "nav_success", "ext_success", "tte_s", "collisions", "water_used", "return", "steps")


def check(folder: Path, episodes: int, workers: int) -> int:
    """Rerun ``folder``'s first ``episodes`` episodes; the number that differ from the stored ones."""
    inputs = json.loads((folder / "inputs.json").read_text())
    policies = json.loads((folder / "results.json").read_text())["meta"]["policies"]
    stored = json.loads((folder / "episodes.json").read_text())
    cfg = from_dict(EnvConfig, inputs["config"])
    with tempfile.TemporaryDirectory() as tmp:
        evaluate(
            policies, inputs["maps"], episodes, inputs["seed"], tmp, workers=workers, config=cfg
        )
        now = json.loads((Path(tmp) / "episodes.json").read_text())
    old = {(e["policy"], e["seed"]): e for e in stored}
    differ = 0
    for e in sorted(now, key=lambda e: (e["policy"], e["seed"])):
        key = (e["policy"], e["seed"])
        a, b = {k: e[k] for k in KEYS}, {k: old[key][k] for k in KEYS} if key in old else None
        same = a == b
        differ += not same
        print(
            f"{folder.name} {e['policy']} seed {e['seed']}: "
            + ("SAME" if same else f"DIFF now {a}, stored {b}")
        )
    return differ


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "folders", nargs="+", type=Path, help="stored evaluations (results/main/<name>/)"
    )
    ap.add_argument("--episodes", type=int, default=4)
    ap.add_argument("--workers", type=int, default=1)
    args = ap.parse_args()
    differ = sum(check(f, args.episodes, args.workers) for f in args.folders)
    print(f"{differ} episode(s) differ" if differ else "every episode as stored")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
