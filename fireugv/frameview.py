"""PNG of one camera frame: RGB, depth and thermal side by side (matplotlib, Agg)."""

from __future__ import annotations

from pathlib import Path

from .figures import save_figure


def render_frames(frame, thermal, out: str | Path, title: str | None = None) -> Path:
    """Write RGB (``CameraFrame``), its depth and a ``ThermalFrame`` into one PNG at ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(10, 2.8), dpi=90)
    axes[0].imshow(frame.rgb)
    axes[0].set_title("RGB")
    im = axes[1].imshow(frame.depth_m, cmap="viridis")
    axes[1].set_title("depth [m]")
    fig.colorbar(im, ax=axes[1], fraction=0.04)
    im = axes[2].imshow(thermal.temperature_c, cmap="inferno")
    axes[2].set_title("thermal [degC]")
    fig.colorbar(im, ax=axes[2], fraction=0.04)
    for ax in axes:
        ax.set_xticks([])
        ax.set_yticks([])
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    save_figure(fig, out)
    plt.close(fig)
    return out
