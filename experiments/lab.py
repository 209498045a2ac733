"""What the experiment scripts share: the map sets nothing may be tuned on, a finished run kept
small enough for git, and the trained steps of a run folder or a kept one.

A ``fireugv train`` run folder holds ``checkpoints/`` (the learner, its optimizer and the replay:
over 400 MB at the paper's 50k capacity), which stays out of git; on a machine that starts from a
fresh clone the run is gone with the clone. ``keep(run, dest)`` copies what the experiment
scripts read from a finished run (its config, logs, learning curve and ``best.pt``, the policy its
periodic evaluation on maps/val chose, its weights in half precision) and writes ``record.json`` with the steps it was trained to
and its budget, so that ``experiments/main_result.py`` and ``ship_policy.py`` read it like the run.

``learning_curves`` draws runs' train.csv / eval.csv side by side.
"""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

from fireugv.errors import FireUGVError

KEPT = ("config.yaml", "meta.json", "ablate.json", "train.csv", "eval.csv", "learning_curve.png",
        "best.pt")  # fmt: skip
RECORD = "record.json"


def held_out(maps: str | Path) -> bool:
    """True for map sets nothing may be tuned or chosen on: ``maps/test`` (any folder or file under
    a ``test`` folder) and anything under a ``holdout`` folder."""
    parts = Path(maps).parts
    return "test" in parts or "holdout" in parts


CURVES = (("train.csv", "ep_return", "episode return (last 20)"),
          ("train.csv", "ext_rate", "all fires out (last 20)"),
          ("train.csv", "nav_rate", "fire reached (last 20)"),
          ("eval.csv", "ext_success", "maps/val extinguishing (periodic)"))  # fmt: skip
"""(log, column, title) of each panel of ``learning_curves``"""


def log_rows(path: str | Path) -> list[dict]:
    """The rows of a run's CSV log (train.csv, eval.csv)."""
    with open(path) as fh:
        return list(csv.DictReader(fh))


def learning_curves(runs: list[tuple[Path, str | None, str, float]], path: Path) -> None:
    """One PNG at ``path``: each ``(run folder, legend label or None, colour, line width)``'s
    ``CURVES`` against env steps (a run without eval.csv leaves that panel out)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from fireugv.figures import save_figure

    fig, axes = plt.subplots(1, len(CURVES), figsize=(16, 3.6))
    for ax, (log, col, title) in zip(axes, CURVES):
        for folder, label, colour, lw in runs:
            if (folder / log).is_file():
                r = log_rows(folder / log)
                ax.plot([int(x["step"]) for x in r], [float(x[col]) for x in r], color=colour, lw=lw,
                        label=label)  # fmt: skip
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("env steps")
    axes[0].legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)


def trained_steps(folder: str | Path) -> tuple[int, int] | None:
    """(steps trained, budget) of a run folder (its ``checkpoints/last.pt``) or of a kept run (its
    ``record.json``); ``None`` for a folder that is neither."""
    from fireugv.agent.policy import load_checkpoint

    folder = Path(folder)
    last, record = folder / "checkpoints" / "last.pt", folder / RECORD
    if last.is_file():
        ck = load_checkpoint(last)
        return int(ck["step"]), int(ck["run_config"].train.steps)
    if record.is_file():
        try:
            r = json.loads(record.read_text())
            return int(r["step"]), int(r["budget"])
        except (ValueError, KeyError, TypeError) as e:
            raise FireUGVError(f"{record}: not a run record ({type(e).__name__}: {e})") from e
    return None


def half_precision(src: str | Path, dest: str | Path) -> None:
    """The policy file ``src`` with its network's floating-point weights in float16, at ``dest``
    (half the bytes; loading casts them back to the network's float32)."""
    import torch

    from fireugv.runmeta import atomic_save

    ck = torch.load(src, map_location="cpu", weights_only=True)
    ck["net"] = {k: v.half() if v.is_floating_point() else v for k, v in ck["net"].items()}
    atomic_save(ck, Path(dest))


def keep(run: str | Path, dest: str | Path) -> Path:
    """Copy the finished run folder ``run`` to ``dest`` without its checkpoints; returns ``dest``.

    Refuses a run short of its budget (it can still be resumed from its checkpoints, which a record
    cannot) and a ``dest`` that holds anything but an earlier record of a run.
    """
    run, dest = Path(run), Path(dest)
    if not (run / "checkpoints" / "last.pt").is_file():
        raise FireUGVError(f"{run}: no checkpoints/last.pt: not a run folder of fireugv train")
    step, budget = trained_steps(run)
    if step < budget:
        raise FireUGVError(f"{run}: trained to {step} of its {budget} steps: finish it first")
    if not (run / "best.pt").is_file():
        raise FireUGVError(
            f"{run}: no best.pt (a run without periodic evaluation): nothing to keep"
        )
    if dest.exists():
        foreign = sorted(p.name for p in dest.iterdir() if p.name not in (*KEPT, RECORD))
        if foreign:
            raise FireUGVError(f"{dest}: holds {', '.join(foreign)}, which no record holds: not "
                               "overwriting it")  # fmt: skip
    dest.mkdir(parents=True, exist_ok=True)
    for name in KEPT:
        if name == "best.pt":
            half_precision(run / name, dest / name)
        elif (run / name).is_file():
            shutil.copy2(run / name, dest / name)
    (dest / RECORD).write_text(
        json.dumps({"step": step, "budget": budget, "from": str(run), "kept": list(KEPT)}, indent=1)
    )
    return dest
