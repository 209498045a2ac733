"""Keep every finished run of a ``fireugv ablate`` grid in git: ``results/runs/<grid>/<run>/``.

    python experiments/keep_runs.py runs/main [runs/ablations ...] [--to results/runs]

A run's checkpoints (the learner and its replay, over 400 MB) stay out of git, so on a machine that
starts from a fresh clone a run lasts only as long as that clone. This copies each finished run's
config, logs, learning curve and ``best.pt`` (about 5 MB; ``lab.keep``) to
``--to/<grid folder name>/<run>/``, which ``main_result.py --grid`` and ``ship_policy.py --grid``
read like the run folder, so seeds trained on different machines add up. Runs short of their budget
are listed and left alone (they resume from their checkpoints while those last).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fireugv.errors import FireUGVError

sys.path.insert(0, str(Path(__file__).resolve().parent))  # lab
from lab import keep  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("grids", nargs="+", help="fireugv ablate output folders")
    ap.add_argument("--to", default="results/runs")
    args = ap.parse_args()
    kept = 0
    for grid in map(Path, args.grids):
        for run in sorted(p for p in grid.iterdir() if p.is_dir()) if grid.is_dir() else []:
            if not (run / "checkpoints" / "last.pt").is_file():
                continue  # not a run folder (an evaluation, a kept run)
            try:  # keep() reads the run's steps once and names why it will not keep one
                dest = keep(run, Path(args.to) / grid.name / run.name)
            except FireUGVError as e:
                print(f"skip {e}")
                continue
            print(f"kept {run} -> {dest}")
            kept += 1
    if not kept:
        print(f"no finished runs in {', '.join(args.grids)}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
