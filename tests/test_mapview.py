"""Map pictures: the PNG's size, and walls, floor and trajectories where the map says they are."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np

from fireugv.mapview import DPI, TRAJ_COLOURS, draw_map, figure_size, render_map
from fireugv.sim.mapfile import load_map

DATA = Path(__file__).parent / "data"
ROOT = Path(__file__).resolve().parents[1]


def _read_png(path: Path) -> np.ndarray:
    import matplotlib.image

    return matplotlib.image.imread(str(path))[..., :3]  # (rows, cols, 3) float in [0, 1]


def _pixel(img: np.ndarray, ax, x: float, y: float) -> np.ndarray:
    """The RGB of world point (x, y) [m]; display y runs up from the bottom of the image."""
    px, py = ax.transData.transform((x, y))
    return img[int(round(img.shape[0] - py)), int(round(px))]


def test_render_map_writes_a_png_of_the_expected_size(tmp_path):
    spec = load_map(DATA / "box_room.yaml")
    out = render_map(spec, tmp_path / "deep" / "box.png", title="box room")
    assert out == tmp_path / "deep" / "box.png" and out.stat().st_size > 5_000
    w_in, h_in = figure_size(spec)
    assert _read_png(out).shape == (round(h_in * DPI), round(w_in * DPI), 3)


def test_walls_are_dark_floor_is_white_trajectories_are_drawn(tmp_path):
    spec = load_map(DATA / "box_room.yaml")
    path = np.array([[6.0, 5.3], [9.0, 5.3]])
    fig = draw_map(spec, trajectories={"true": path})
    out = tmp_path / "box.png"
    fig.savefig(out, dpi=fig.dpi)
    img, ax = _read_png(out), fig.axes[0]
    walls = [(5.0, 3.0), (5.0, 1.5), (0.0, 3.0), (10.0, 3.0), (4.0, 0.0)]  # partition, outer
    for x, y in walls:
        assert _pixel(img, ax, x, y).max() < 0.25, (x, y)
    for x, y in [(7.0, 1.0), (6.0, 4.5), (4.3, 3.0)]:  # open floor, no layer drawn there
        assert _pixel(img, ax, x, y).min() > 0.9, (x, y)
    blue = np.array([int(TRAJ_COLOURS[0][i : i + 2], 16) / 255 for i in (1, 3, 5)])
    assert np.abs(_pixel(img, ax, 7.5, 5.3) - blue).max() < 0.15


def test_every_shipped_map_has_a_small_png():
    pngs = sorted((ROOT / "maps" / "png").rglob("*.png"))
    assert len(pngs) >= 19
    assert all(p.stat().st_size < 150_000 for p in pngs)


def test_a_bare_ros_map_renders(tmp_path):
    spec = load_map(ROOT / "maps" / "examples" / "ros_office.yaml")
    img = _read_png(render_map(spec, tmp_path / "ros.png"))
    assert img.min() < 0.1 and img.max() > 0.9


def test_importing_the_generator_leaves_matplotlib_alone():
    code = (
        "import sys, fireugv.sim.mapgen, fireugv.sim.topology; print('matplotlib' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert out.stdout.strip() == "False", out.stderr


def test_figures_are_palette_pngs_that_look_like_the_plot(tmp_path):
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    from fireugv.figures import save_figure

    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot([0, 1, 2], [0, 1, 0], color="tab:orange", lw=3)
    ax.fill_between([0, 1, 2], 0, [0.5, 0.2, 0.4], color="tab:blue", alpha=0.3)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=80)
    save_figure(fig, tmp_path / "f.png", dpi=80)
    plt.close(fig)
    with Image.open(tmp_path / "f.png") as im:
        assert im.mode == "P"
        ours = np.asarray(im.convert("RGB"), dtype=float)
    with Image.open(io.BytesIO(buf.getvalue())) as im:
        plain = np.asarray(im.convert("RGB"), dtype=float)
    assert ours.shape == plain.shape
    assert np.abs(ours - plain).mean() < 2.0 and np.abs(ours - plain).max() < 40
