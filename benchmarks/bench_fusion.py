"""Fire detection precision and recall per fusion mode, in clear air and heavy smoke, with hot
non-fire objects (radiators, machinery) in view: per frame and in the heat grid.

    python benchmarks/bench_fusion.py [--maps maps/test] [--views 24] [--json PATH] [--png DIR]

Views are sampled around every fire and heat source of each map (1-5 m away, with line of sight,
facing it) plus random poses. Per frame, detections are connected regions of probability > 0.5: a
region touching a burning fire's pixels is a true positive, any other a false positive; recall is
the share of frames showing a fire (>= 8 pixels) with a true positive. Heat-grid numbers fold every
view of a map into one grid (ground-truth pose, to isolate perception from SLAM): a hot cluster
within 0.5 m of a fire's edge is a true positive; recall is over fires seen in some view.
``--png DIR`` writes, per mode, RGB, thermal, fire probability and the two ego grids for one
smoky frame with a fire and a heat source in view.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np

from fireugv.config import MappingConfig, ObservationConfig, PerceptionConfig, SimConfig
from fireugv.figures import save_figure
from fireugv.geometry import Pose2
from fireugv.mapping.occupancy import OccupancyGrid
from fireugv.observation import ObservationBuilder
from fireugv.perception.detector import MODES, make_detector
from fireugv.perception.heat_grid import HeatGrid
from fireugv.perception.registration import ThermalRegistration
from fireugv.sim.mapfile import load_map
from fireugv.sim.sensors import Lidar2D, RgbdCamera, ThermalCamera
from fireugv.sim.world import World
from fireugv.types import NAV_REACH

ROOT = Path(__file__).resolve().parents[1]
SMOKE = {"clear": 0.0, "heavy smoke": 0.8}  # uniform density: RGB keeps ~5 % over 3 m, LWIR ~80 %
FIRES = {
    "fires as drawn": None,
    "weak fires (I=0.12)": 0.12,
}  # weak: what a fire is while sprayed out
CONDITIONS = [(f, s) for f in FIRES for s in SMOKE]
MIN_FIRE_PX = 8


def sample_views(world: World, rng: np.random.Generator, n: int) -> list[tuple[Pose2, str]]:
    """Robot poses facing fires and heat sources with line of sight, and some random ones."""
    spec = world.spec
    targets = [(xy, "fire") for xy in world.fires.position] + [
        ((h.cx, h.cy), "heat") for h in spec.heat_sources
    ]
    views = []
    free = np.argwhere(spec.free)
    for _ in range(n * 20):
        if len(views) >= n:
            break
        if targets and rng.random() < 0.85:
            (tx, ty), kind = targets[int(rng.integers(len(targets)))]
            d, phi = rng.uniform(1.0, 5.0), rng.uniform(-math.pi, math.pi)
            x, y = tx + d * math.cos(phi), ty + d * math.sin(phi)
            (r, c), inside = spec.grid.world_to_cell(np.array([x, y]))
            if not inside or not spec.free[r, c]:
                continue
            hit = world.client.rayTest((x, y, 0.45), (tx, ty, 0.3))[0]
            if (
                hit[0] in world.wall_bodies
                or hit[0] in world.kind_of
                and world.kind_of[hit[0]] in ("door", "cart")
            ):
                continue
            yaw = math.atan2(ty - y, tx - x) + rng.normal(0.0, math.radians(10))
        else:
            x, y = spec.grid.cell_to_world(free[int(rng.integers(len(free)))])
            yaw, kind = rng.uniform(-math.pi, math.pi), "random"
        gap = (
            np.hypot(world.fires.position[:, 0] - x, world.fires.position[:, 1] - y)
            - world.fires.radius
        )
        if (gap < world.cfg.robot.radius + 0.3).any():
            continue  # the robot cannot stand in or against a fire
        views.append((Pose2(float(x), float(y), float(yaw)), kind))
    return views


def frame_scores(
    prob: np.ndarray, fire_mask: np.ndarray, heat_mask: np.ndarray, thr: float
) -> dict:
    n, lab = cv2.connectedComponents((prob > thr).astype(np.uint8), connectivity=8)
    near_fire = cv2.dilate(fire_mask.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    tp = fp = fp_heat = 0
    for k in range(1, n):
        comp = lab == k
        if comp.sum() < 3:
            continue
        if (comp & near_fire).any():
            tp += 1
        else:
            fp += 1
            fp_heat += int((comp & heat_mask).sum() >= 0.5 * comp.sum())
    positive = fire_mask.sum() >= MIN_FIRE_PX
    return {
        "tp": tp,
        "fp": fp,
        "fp_heat": fp_heat,
        "positive": int(positive),
        "found": int(positive and tp > 0),
    }


def grid_scores(
    grid: HeatGrid, fires_xy: np.ndarray, radii: np.ndarray, seen: np.ndarray, thr: float
) -> dict:
    n, lab = cv2.connectedComponents((grid.probability() > thr).astype(np.uint8), connectivity=8)
    tp = fp = 0
    found = np.zeros(len(radii), dtype=bool)
    for k in range(1, n):
        cells = np.argwhere(lab == k)
        xy = grid.spec.cell_to_world(cells)
        d = (
            np.hypot(xy[:, None, 0] - fires_xy[None, :, 0], xy[:, None, 1] - fires_xy[None, :, 1])
            - radii
        )
        near = (d.min(axis=0) <= NAV_REACH) if len(radii) else np.zeros(0, bool)
        if near.any():
            tp += 1
            found |= near
        else:
            fp += 1
    return {
        "tp": tp,
        "fp": fp,
        "fires_seen": int(seen.sum()),
        "fires_found": int((found & seen).sum()),
    }


def _ratio(a, b):
    return float(a) / b if b else float("nan")


def run(maps: str | Path = ROOT / "maps" / "test", views: int = 24, seed: int = 0, png: str | Path | None = None,
        perception: PerceptionConfig | None = None, thermal_source: str = "render") -> dict:  # fmt: skip
    """Score every mode on every map in ``maps`` (folder or one YAML). Returns the table as a dict.

    ``thermal_source`` is ``ThermalConfig.source`` (``rgb``: the thermal view reprojected from the
    RGB frame instead of rendered)."""
    base = perception or PerceptionConfig()
    paths = sorted(Path(maps).glob("*.yaml")) if Path(maps).is_dir() else [Path(maps)]
    cfg = SimConfig()
    cfg = replace(cfg, thermal=replace(cfg.thermal, source=thermal_source))
    detectors = {m: make_detector(replace(base, mode=m)) for m in MODES}
    # the honest control: a thermal-only detector as insensitive as fused is without flame colour
    hot = replace(base, mode="thermal_only", hot_c=base.fused_hot_c)
    detectors[f"thermal_only, hot_c={base.fused_hot_c:g}"] = make_detector(hot)
    totals = {(m, cond): {} for m in detectors for cond in CONDITIONS}
    example = None
    for path in paths:
        world = World(load_map(path, cfg.robot.radius), cfg)
        world.reset(seed=seed)
        cam, th, lidar = RgbdCamera(cfg.camera), ThermalCamera(cfg.thermal), Lidar2D(cfg.lidar)
        for s in (cam, th, lidar):
            s.reset(world)
        poses = sample_views(world, np.random.default_rng(seed), views)
        drawn = world.fires.truth()
        for cond in CONDITIONS:
            weak, density = FIRES[cond[0]], SMOKE[cond[1]]
            inten = drawn.intensity if weak is None else np.full_like(drawn.intensity, weak)
            world.set_fires(drawn.position, drawn.radius, inten)
            fire_bodies, f = set(world.fire_bodies), world.fires
            world.smoke.density[:] = density * world.smoke.open
            grids = {m: HeatGrid(base, world.spec.grid) for m in detectors}
            seen = np.zeros(len(f.radius), dtype=bool)
            for pose, _ in poses:
                world.place_robot(pose)
                rgb = cam.read(world)
                t = th.read(world, rgb)
                temp, _ = ThermalRegistration.from_frames(rgb, t).register(
                    t.temperature_c, rgb.depth_m
                )
                fire_mask = np.isin(rgb.segmentation, list(fire_bodies))
                heat_mask = np.isin(rgb.segmentation, world.heat_bodies)
                for i, body in enumerate(world.fire_bodies):
                    seen[i] |= (rgb.segmentation == body).sum() >= MIN_FIRE_PX
                for m, det in detectors.items():
                    prob = det.detect(rgb.rgb, temp)
                    grids[m].update(prob, rgb.depth_m, rgb.intrinsics, rgb.extrinsics, pose)
                    acc = totals[(m, cond)]
                    for k, v in frame_scores(prob, fire_mask, heat_mask, base.threshold).items():
                        acc[k] = acc.get(k, 0) + v
                if (
                    png is not None
                    and example is None
                    and cond == CONDITIONS[1]
                    and fire_mask.sum() >= 20
                    and heat_mask.sum() >= 20
                ):
                    example = (path, pose)
            for m in detectors:
                for k, v in grid_scores(
                    grids[m], f.position, f.radius, seen, base.threshold
                ).items():
                    totals[(m, cond)]["grid_" + k] = totals[(m, cond)].get("grid_" + k, 0) + v
        if png is not None and example is not None and example[0] == path:
            world.set_fires(
                drawn.position, drawn.radius, drawn.intensity
            )  # the PNG: fires as drawn
            world.smoke.density[:] = SMOKE["heavy smoke"] * world.smoke.open
            write_pngs(world, example[1], poses, {m: detectors[m] for m in MODES}, base, Path(png))
        world.close()
    rows = []
    for (m, cond), a in totals.items():
        rows.append({
            "mode": m, "fires": cond[0], "air": cond[1],
            "frame_precision": _ratio(a["tp"], a["tp"] + a["fp"]), "frame_recall": _ratio(a["found"], a["positive"]),
            "false_alarms_on_heat_sources": a["fp_heat"], "frames_with_fire": a["positive"],
            "grid_precision": _ratio(a["grid_tp"], a["grid_tp"] + a["grid_fp"]),
            "grid_recall": _ratio(a["grid_fires_found"], a["grid_fires_seen"]),
        })  # fmt: skip
    return {"maps": str(maps), "views_per_map": views, "seed": seed, "pose": "ground truth (isolates perception)",
            "thermal_source": thermal_source,
            "rows": rows, "png": None if example is None else str(png)}  # fmt: skip


def write_pngs(world, pose, poses, detectors, base, out: Path) -> None:
    """Per mode: RGB, registered thermal, fire probability, ego occupancy and ego heat."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cfg = world.cfg
    cam, th, lidar = RgbdCamera(cfg.camera), ThermalCamera(cfg.thermal), Lidar2D(cfg.lidar)
    for s in (cam, th, lidar):
        s.reset(world)
    mcfg = MappingConfig()
    builder = ObservationBuilder(ObservationConfig())
    out.mkdir(parents=True, exist_ok=True)
    for m, det in detectors.items():
        occ = OccupancyGrid(mcfg)  # centred on the world origin here: ground-truth poses
        heat = HeatGrid(replace(base, mode=m), occ.spec)
        for p, _ in poses + [(pose, "")]:
            world.place_robot(p)
            occ.update(lidar.read(world), p)
            rgb = cam.read(world)
            t = th.read(world, rgb)
            temp, _ = ThermalRegistration.from_frames(rgb, t).register(t.temperature_c, rgb.depth_m)
            prob = det.detect(rgb.rgb, temp)
            heat.update(prob, rgb.depth_m, rgb.intrinsics, rgb.extrinsics, p)
        obs = builder.build(occ.as_uint8(), heat.as_uint8(), occ.spec, pose, (0.0, 0.0))
        fig, axes = plt.subplots(1, 5, figsize=(15, 3.2), dpi=80)
        panels = [(rgb.rgb, None, "RGB (heavy smoke)"), (temp, "inferno", "thermal on RGB grid [degC]"),
                  (prob, "magma", f"fire probability ({m})"), (obs.occupancy, "gray_r", "ego occupancy (up = ahead)"),
                  (obs.heat, "hot", "ego heat")]  # fmt: skip
        for ax, (img, cmap, title) in zip(axes, panels):
            im = ax.imshow(
                img,
                cmap=cmap,
                vmin=0 if cmap in ("magma",) else None,
                vmax=1 if cmap == "magma" else None,
            )
            ax.set_title(title, fontsize=9)
            ax.set_xticks([])
            ax.set_yticks([])
            if cmap in ("inferno", "magma"):
                fig.colorbar(im, ax=ax, fraction=0.04)
        fig.suptitle(
            f"{world.spec.name}: mode {m}, fire and heat source in view, ground-truth pose"
        )
        fig.tight_layout()
        save_figure(fig, out / f"fusion_{m}.png")
        plt.close(fig)


def table(res: dict) -> str:
    lines = [f"maps: {res['maps']}, {res['views_per_map']} views per map, pose: {res['pose']}, thermal view: "
             f"{res.get('thermal_source', 'render')}", "",
             "| mode | fires | air | frame precision | frame recall | false alarms on heat sources | grid precision | grid recall |",
             "|---|---|---|---:|---:|---:|---:|---:|"]  # fmt: skip
    for r in res["rows"]:
        lines.append(f"| {r['mode']} | {r['fires']} | {r['air']} | {r['frame_precision']:.2f} | {r['frame_recall']:.2f} | "
                     f"{r['false_alarms_on_heat_sources']} | {r['grid_precision']:.2f} | {r['grid_recall']:.2f} |")  # fmt: skip
    return "\n".join(lines)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", default=str(ROOT / "maps" / "test"))
    ap.add_argument("--views", type=int, default=24, help="views per map")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path)
    ap.add_argument("--png", type=Path, help="folder for one PNG per mode")
    ap.add_argument("--thermal-source", choices=["render", "rgb"], default="render",
                    help="ThermalConfig.source: its own render, or reprojected from the RGB frame")  # fmt: skip
    args = ap.parse_args(argv)
    res = run(args.maps, args.views, args.seed, args.png, thermal_source=args.thermal_source)
    print(table(res))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
