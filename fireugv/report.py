"""Training reports: the learning curve of a run folder (``train.csv``, ``eval.csv``) as a PNG."""

from __future__ import annotations

import csv
from pathlib import Path

from .figures import save_figure


def read_csv(path: Path) -> list[dict]:
    if not path.is_file():
        return []
    with path.open() as fh:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(fh)]


def learning_curve(run: str | Path, out: str | Path | None = None) -> Path:
    """Episode return and success rates (training, last 20 episodes) and periodic evaluation success
    against env steps; written to ``run/learning_curve.png`` unless ``out`` says otherwise."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    run = Path(run)
    train, ev = read_csv(run / "train.csv"), read_csv(run / "eval.csv")
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6))
    if train:
        s = [r["step"] for r in train]
        a.plot(s, [r["ep_return"] for r in train], label="episode return (last 20)")
        a.set_xlabel("env steps")
        a.set_ylabel("return")
        b.plot(
            s, [r["ext_rate"] for r in train], color="C1", alpha=0.6, label="train: all fires out"
        )
        b.plot(
            s, [r["nav_rate"] for r in train], color="C2", alpha=0.6, label="train: reached a fire"
        )
    if ev:
        s = [r["step"] for r in ev]
        b.plot(
            s,
            [r["ext_success"] for r in ev],
            "o-",
            color="C3",
            label="eval (maps/val): extinguished",
        )
        b.plot(
            s,
            [r["nav_success"] for r in ev],
            "s--",
            color="C4",
            label="eval (maps/val): navigation",
        )
    b.set_ylim(-0.02, 1.02)
    b.set_xlabel("env steps")
    b.set_ylabel("success rate")
    for ax in (a, b):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"learning curve: {run.name}")
    fig.tight_layout()
    path = Path(out) if out else run / "learning_curve.png"
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path


def seed_curves(runs: dict[str, list[str | Path]], out: str | Path, title: str = "") -> Path:
    """Learning curves over seeds: per variant (name -> its run folders), the mean and the min-max band
    of the training episode return (last 20 episodes) and of the periodic evaluation's extinguishing
    and navigation success, against env steps, on the steps every seed logged. One PNG at ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(1, 3, figsize=(14, 3.8))
    panels = (("train.csv", "ep_return", "training episode return (last 20)"),
              ("eval.csv", "ext_success", "maps/val: extinguishing success"),
              ("eval.csv", "nav_success", "maps/val: navigation success"))  # fmt: skip
    for color, (name, folders) in enumerate(runs.items()):
        for ax, (file, key, label) in zip(axes, panels):
            series = [read_csv(Path(f) / file) for f in folders]
            series = [s for s in series if s]
            if not series:
                continue
            n = min(len(s) for s in series)  # the steps every seed has reached
            steps = np.array([r["step"] for r in series[0][:n]])
            y = np.array([[r[key] for r in s[:n]] for s in series])
            ax.plot(steps, y.mean(0), "o-" if file == "eval.csv" else "-", ms=3, color=f"C{color}",
                    label=f"{name} (mean of {len(series)} seed{'s' * (len(series) > 1)})")  # fmt: skip
            if len(series) > 1:
                ax.fill_between(steps, y.min(0), y.max(0), color=f"C{color}", alpha=0.2)
            ax.set_title(label, fontsize=9)
    for ax in axes:
        ax.set_xlabel("env steps")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes[1:]:
        ax.set_ylim(-0.02, 1.02)
    fig.suptitle(title or "learning curves: mean and min-max over seeds", fontsize=10)
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    save_figure(fig, out, dpi=110)
    plt.close(fig)
    return out
