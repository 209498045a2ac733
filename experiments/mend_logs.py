"""Mend the logs of runs resumed before ``fireugv train`` cut a killed stretch from them.

    python experiments/mend_logs.py RUN_FOLDER [RUN_FOLDER ...]

Until session 11 a run killed between checkpoints kept the rows it had logged after its last
checkpoint, and the resumed run logged those steps again: ``train.csv`` (and possibly
``eval.csv``) held two histories of the same steps, and the learning curve ran back on itself.
This drops the rows of the lost stretch (``fireugv.train.mend_log``) and redraws the run's
``learning_curve.png``. A folder whose logs are already in order is left as it is.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fireugv.report import learning_curve
from fireugv.train import mend_log


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "runs", nargs="+", type=Path, help="run folders, or kept runs (results/runs/...)"
    )
    args = ap.parse_args()
    for run in args.runs:
        if not (run / "train.csv").is_file():
            print(f"{run}: no train.csv: not a run folder", file=sys.stderr)
            return 2
        dropped = {log: mend_log(run / log) for log in ("train.csv", "eval.csv")}
        if any(dropped.values()):
            learning_curve(run)
        print(f"{run}: dropped " + ", ".join(f"{n} rows of {log}" for log, n in dropped.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
