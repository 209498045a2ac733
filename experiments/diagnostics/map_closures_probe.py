"""``map_closures`` (the kiss-icp authors' loop detector on density images) on fireugv's 2D local
maps: how many true and false closures it proposes, and its time per query.

    python experiments/diagnostics/map_closures_probe.py export --out /tmp/mc.npz
    python -m venv --system-site-packages /tmp/mcvenv && /tmp/mcvenv/bin/pip install map_closures==2.2.0
    /tmp/mcvenv/bin/python experiments/diagnostics/map_closures_probe.py query /tmp/mc.npz

``map_closures`` pins numpy < 2.3, so it runs in its own virtual environment and reads the local
maps from a file. ``export`` drives three laps of ``maps/examples/ros_loop_50x30.yaml`` (wheels 4x
the simulator's, 360-degree laser) through ``PoseGraphSlam`` and writes a local map every 4
keyframes: the clouds of the last 20 keyframes (10 m of travel) in the newest one's frame, from
the front-end's poses, lifted to z = 0. ``query`` feeds them to ``MapClosures.get_best_closure``
at three density-map resolutions and counts a proposed closure (maps at least 8 m of travel apart)
as true when its translation is within 0.3 m of the true relative pose either way round.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def export(out: Path) -> None:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import bench_slam

    from fireugv.config import MappingConfig
    from fireugv.mapping.loops import voxel_down
    from fireugv.mapping.posegraph import PoseGraphSlam

    rec = bench_slam.record_laps(bench_slam.LOOP_MAPS[1], 3, 4.0, 0)
    est = PoseGraphSlam(MappingConfig(size=128.0))
    for scan, reading in zip(rec.scans, rec.readings):
        est.update(scan, reading)
    kfs, maps, anchors = est.keyframes, {}, []
    for k in range(20, len(kfs), 4):
        base = kfs[k].front
        pts = np.concatenate([base.between(kfs[i].front).transform(kfs[i].cloud)
                              for i in range(k - 20, k + 1)])  # fmt: skip
        pts = voxel_down(pts, 0.05)
        maps[f"m{len(anchors)}"] = np.c_[pts, np.zeros(len(pts))]
        anchors.append(k)
    np.savez(out, truth=np.array([rec.truth[kfs[k].scan] for k in anchors]),
             travel=np.array([kfs[k].travel for k in anchors]), n=len(anchors), **maps)  # fmt: skip
    print(f"wrote {out}: {len(anchors)} local maps")


def _relative(a, b) -> np.ndarray:
    dx, dy = b[:2] - a[:2]
    c, s = math.cos(a[2]), math.sin(a[2])
    return np.array([c * dx + s * dy, -s * dx + c * dy])


def query(path: Path) -> None:
    from map_closures.config import MapClosuresConfig
    from map_closures.map_closures import MapClosures

    d = np.load(path)
    n, truth, travel = int(d["n"]), d["truth"], d["travel"]
    for res in (0.5, 0.1, 0.05):
        mc = MapClosures(MapClosuresConfig(density_map_resolution=res))
        secs, true, false = 0.0, 0, 0
        for i in range(n):
            t0 = time.perf_counter()
            c = mc.get_best_closure(i, d[f"m{i}"])
            secs += time.perf_counter() - t0
            j, q = c.source_id, c.target_id
            if c.number_of_inliers <= 0 or j == q or abs(travel[q] - travel[j]) < 8:
                continue
            est = np.asarray(c.pose)[:2, 3]
            err = min(np.hypot(*(est - _relative(truth[j], truth[q]))),
                      np.hypot(*(est - _relative(truth[q], truth[j]))))  # fmt: skip
            true, false = true + (err < 0.3), false + (err >= 0.3)
        print(f"density_map_resolution {res}: {1e3 * secs / n:.2f} ms per local map, "
              f"closures proposed true {true} / false {false} of {n} local maps")  # fmt: skip


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("export").add_argument("--out", type=Path, default=Path("/tmp/mc.npz"))
    sub.add_parser("query").add_argument("maps", type=Path)
    args = ap.parse_args(argv)
    export(args.out) if args.cmd == "export" else query(args.maps)


if __name__ == "__main__":
    main()
