"""Map pictures: a ``MapSpec`` drawn to PNG with every semantic layer, optionally with trajectories.

Walls and heat-source bodies are black on white floor; floor the robot cannot reach (outside the
building, voids) is grey. Door leaves are coloured by mode (a hinge door also shows its swing),
cart loops are dashed with arrows in their driving direction, fire zones orange, heat sources
red-purple with their temperature, spawn zones green. Axes are metres, equal aspect.

matplotlib is imported here only, with its Agg canvas (no GUI, no global backend switch).
"""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np

from .figures import save_figure
from .sim.mapfile import MapSpec

WIDTH_IN = 8.0  # [in] figure width
DPI = 80
DOOR_COLOURS = {"schedule": "#1f77b4", "random": "#9467bd", "open": "#2ca02c", "closed": "#d62728"}
FIRE, HEAT, SPAWN, CART = "#ff8c00", "#b0306e", "#2ca02c", "#17becf"
TRAJ_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2")


def figure_size(spec: MapSpec) -> tuple[float, float]:
    """[in] (width, height) of the figure for ``spec``: the map's aspect, title and legend."""
    x0, x1, y0, y1 = spec.grid.extent
    height = WIDTH_IN * 0.78 * (y1 - y0) / (x1 - x0) + 1.9
    return WIDTH_IN, round(min(max(height, 4.0), 12.0), 2)


def draw_map(
    spec: MapSpec,
    title: str | None = None,
    trajectories: dict[str, np.ndarray] | None = None,
    dpi: int = DPI,
):
    """The map as a matplotlib ``Figure`` (Agg canvas) with one ``Axes`` in world metres.

    Parameters
    ----------
    spec : a loaded map.
    title : first title line (default: the map's name); the size follows on the second.
    trajectories : name -> (N, 2) [m] world-frame positions, drawn as lines from a round marker.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    fig = Figure(figsize=figure_size(spec), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    x0, x1, y0, y1 = spec.grid.extent
    ax.imshow(_background(spec), origin="lower", extent=(x0, x1, y0, y1), interpolation="nearest")
    handles = [
        Patch(facecolor="black", label="wall"),
        Patch(facecolor="#c8c8c8", label="no access"),
    ]

    for mode in sorted({d.mode for d in spec.doors}):
        handles.append(Line2D([], [], color=DOOR_COLOURS[mode], lw=3, label=f"door ({mode})"))
    for d in spec.doors:
        _door(ax, d)
    for c in spec.carts:
        _cart(ax, c)
    if spec.carts:
        handles.append(Line2D([], [], color=CART, lw=1.5, ls="--", label="cart loop"))
    if _default_fire_zone(spec):
        handles.append(Patch(facecolor="none", edgecolor=FIRE, label="fires: anywhere reachable"))
    else:
        for i, z in enumerate(spec.fire_zones):
            _rect(ax, z, FIRE, alpha=0.35, label=f"F{i + 1}")
        handles.append(Patch(facecolor=FIRE, alpha=0.5, label="fire zone"))
    for h in spec.heat_sources:
        _rect(ax, h, HEAT, alpha=0.9)
        label = {"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8}
        ax.annotate(f"{h.temperature:.0f}°C", (h.cx, h.cy), xytext=(0, 8), textcoords="offset points",
                    ha="center", fontsize=7, color=HEAT, fontweight="bold", zorder=6, bbox=label)  # fmt: skip
    if spec.heat_sources:
        handles.append(Patch(facecolor=HEAT, label="heat source"))
    for z in spec.spawn_zones:
        _rect(ax, z, SPAWN, alpha=0.35)
        if z.yaw is not None:
            dx, dy = 0.6 * math.cos(z.yaw), 0.6 * math.sin(z.yaw)
            ax.arrow(z.cx, z.cy, dx, dy, color=SPAWN, width=0.05)
    if spec.spawn_zones:
        handles.append(Patch(facecolor=SPAWN, alpha=0.5, label="spawn zone"))
    else:
        handles.append(Patch(facecolor="none", edgecolor=SPAWN, label="spawn: largest free region"))
    for k, (name, xy) in enumerate((trajectories or {}).items()):
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        colour = TRAJ_COLOURS[k % len(TRAJ_COLOURS)]
        ax.plot(xy[:, 0], xy[:, 1], color=colour, lw=1.5, label=name)
        if len(xy):
            ax.plot(*xy[0], "o", color=colour, ms=5)
        handles.append(Line2D([], [], color=colour, lw=1.5, label=name))

    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.tick_params(labelsize=8)
    head = title or spec.name
    counts = ", ".join(_count(len(v), what) for v, what in (
        (spec.doors, "door"), (spec.carts, "cart"), (spec.fire_zones, "fire zone"),
        (spec.heat_sources, "heat source")))  # fmt: skip
    ax.set_title(f"{head}\n{x1 - x0:.1f} x {y1 - y0:.1f} m: {counts}", fontsize=10)
    fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 5), fontsize=8,
               frameon=False)  # fmt: skip
    return fig


def render_map(
    spec: MapSpec,
    out: str | Path,
    title: str | None = None,
    trajectories: dict[str, np.ndarray] | None = None,
    dpi: int = DPI,
) -> Path:
    """Draw ``spec`` (see ``draw_map``) to the PNG ``out``; returns its path.

    The image is ``figure_size(spec)`` inches at ``dpi``.
    """
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig = draw_map(spec, title=title, trajectories=trajectories, dpi=dpi)
    save_figure(fig, out, dpi=dpi)
    return out


def _default_fire_zone(spec: MapSpec) -> bool:
    """True where the map names no fire zone and ``load_map`` made the whole map one."""
    x0, x1, y0, y1 = spec.grid.extent
    z = spec.fire_zones[0]
    return len(spec.fire_zones) == 1 and abs(z.w - (x1 - x0)) < 1e-6 and abs(z.h - (y1 - y0)) < 1e-6


def _count(n: int, what: str) -> str:
    return f"{n} {what}" + ("" if n == 1 else "s")


def _background(spec: MapSpec) -> np.ndarray:
    """(H, W, 3) float RGB: walls black, floor the robot reaches white, the rest grey."""
    n, labels = cv2.connectedComponents(spec.free.astype(np.uint8), connectivity=8)
    reach = np.isin(labels, np.unique(labels[spec.spawn_mask & spec.free]))
    # the floor round it the robot's body covers: grow through open cells only (never past a wall)
    open_ = (~spec.occupancy).astype(np.uint8)
    floor = reach.astype(np.uint8)
    for _ in range(int(math.ceil(1.5 * spec.robot_radius / spec.grid.resolution))):
        floor = cv2.dilate(floor, np.ones((3, 3), np.uint8)) & open_
    floor = floor.astype(bool)
    img = np.full(spec.grid.shape + (3,), 0.78, dtype=np.float32)
    img[floor] = 1.0
    img[spec.occupancy] = 0.0
    return img


def _rect(ax, z, colour: str, alpha: float, label: str | None = None) -> None:
    from matplotlib.patches import Rectangle

    corner = (z.cx - z.w / 2, z.cy - z.h / 2)
    ax.add_patch(Rectangle(corner, z.w, z.h, facecolor=colour, edgecolor=colour, alpha=alpha, lw=1.2,
                           zorder=3))  # fmt: skip
    if label:
        ax.text(z.cx, z.cy, label, ha="center", va="center", fontsize=7, color="#7a3b00", zorder=4)


def _door(ax, d) -> None:
    """The closed leaf along ``yaw``; a hinge door adds its 90 degree swing, dashed."""
    from matplotlib.patches import Arc

    colour = DOOR_COLOURS[d.mode]
    c, s = math.cos(d.yaw), math.sin(d.yaw)
    ax.plot([d.cx - c * d.width / 2, d.cx + c * d.width / 2],
            [d.cy - s * d.width / 2, d.cy + s * d.width / 2],
            color=colour, lw=3, solid_capstyle="butt", zorder=5)  # fmt: skip
    if d.kind == "hinge":
        hx, hy = d.cx - c * d.width / 2, d.cy - s * d.width / 2
        deg = math.degrees(d.yaw)
        ax.add_patch(Arc((hx, hy), 2 * d.width, 2 * d.width, theta1=deg, theta2=deg + 90,
                         color=colour, lw=0.8, ls="--", zorder=5))  # fmt: skip


def _cart(ax, cart) -> None:
    """The loop dashed, an arrow half way along each leg, the cart drawn at its first waypoint."""
    from matplotlib.patches import Rectangle

    pts = np.array(cart.path + cart.path[:1], dtype=np.float64)
    ax.plot(pts[:, 0], pts[:, 1], color=CART, lw=1.5, ls="--", zorder=4)
    for p, q in zip(pts[:-1], pts[1:]):
        mid, step = (p + q) / 2, (q - p) / max(np.linalg.norm(q - p), 1e-9) * 0.35
        ax.annotate("", xy=mid + step, xytext=mid - step, zorder=4,
                    arrowprops={"arrowstyle": "-|>", "color": CART, "lw": 1.5})  # fmt: skip
    (x, y), (nx, ny) = pts[0], pts[1]
    yaw = math.degrees(math.atan2(ny - y, nx - x))
    c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
    hl, hw = cart.length / 2, cart.width / 2
    corner = (x - c * hl + s * hw, y - s * hl - c * hw)  # the rectangle's own lower-left
    ax.add_patch(Rectangle(corner, cart.length, cart.width, angle=yaw, facecolor=CART, alpha=0.8,
                           edgecolor="#0b6470", zorder=4))  # fmt: skip


def top_down(spec, truth, world, pose_estimate=None, scale: int = 4) -> np.ndarray:
    """(H, W, 3) uint8 top-down picture of an episode's state (for ``render_mode="rgb_array"``).

    Walls grey, fires orange (dark once out), carts green, door leaves brown, the robot blue with its
    heading; drawn with OpenCV so it is cheap enough for every step.
    """
    import cv2

    occ = np.flipud(spec.occupancy)
    img = np.where(occ[..., None], np.uint8(60), np.uint8(235)).repeat(3, axis=2)
    img = cv2.resize(
        img, (occ.shape[1] * scale // 2, occ.shape[0] * scale // 2), interpolation=cv2.INTER_NEAREST
    )
    px = scale / 2 / spec.grid.resolution  # pixels per metre
    x0, _, _, y1 = spec.grid.extent

    def to_px(x, y):
        return int(round((x - x0) * px)), int(round((y1 - y) * px))

    for pose in truth.cart_poses:
        cv2.circle(img, to_px(pose[0], pose[1]), max(2, int(0.3 * px)), (60, 160, 60), -1)
    for d in world.doors:
        x, y, yaw = d.leaf_pose(d.open_frac)
        h = d.spec.width / 2
        cv2.line(img, to_px(x - h * np.cos(yaw), y - h * np.sin(yaw)), to_px(x + h * np.cos(yaw), y + h * np.sin(yaw)),
                 (140, 90, 50), max(1, int(0.08 * px)))  # fmt: skip
    f = truth.fires
    for (x, y), r, i, burning in zip(f.position, f.radius, f.intensity, f.burning):
        colour = (255, int(200 - 120 * i), 30) if burning else (40, 40, 40)
        cv2.circle(img, to_px(x, y), max(2, int(r * px)), colour, -1)
    p = truth.robot_pose
    c = to_px(p.x, p.y)
    cv2.circle(img, c, max(2, int(0.25 * px)), (40, 80, 220), -1)
    cv2.line(
        img, c, to_px(p.x + 0.45 * np.cos(p.yaw), p.y + 0.45 * np.sin(p.yaw)), (255, 255, 255), 1
    )
    return img
