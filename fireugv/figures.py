"""Figures written as 256-colour palette PNGs: plots and map renders have few colours, so the
palette keeps them as they look at about a third of matplotlib's RGBA size (the figures under
``results/`` are committed)."""

from __future__ import annotations

import io
from pathlib import Path


def save_figure(fig, path: str | Path, **savefig) -> None:
    """``fig.savefig(path, **savefig)``, stored as an adaptive 256-colour palette PNG."""
    from PIL import Image

    buf = io.BytesIO()
    fig.savefig(buf, format="png", **savefig)
    buf.seek(0)
    with Image.open(buf) as im:
        rgb = im.convert("RGB")
    rgb.quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(path, optimize=True)
