"""How true the pose graph's edges are: each accepted loop edge and the odometry edges' heading
error, against the keyframes' true poses, on a recorded lap drive of ``benchmarks/bench_slam.py``.

    python experiments/diagnostics/loop_edges.py [--map maps/examples/ros_loop_50x30.yaml]
                                                 [--laps 2] [--noise 4] [--laser 180|360]

Prints the accepted loop edges' error (translation, heading) quantiles, the sum of the odometry
edges' heading errors over the keyframes that turn (more than 0.1 rad) and over the straight ones,
and the keyframes' final position and heading error. A bias the same every lap shows as a large
sum that the loops between laps leave in place.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from fireugv.config import MappingConfig
from fireugv.geometry import Pose2
from fireugv.mapping.posegraph import PoseGraphSlam

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
import bench_slam  # noqa: E402


def edge_errors(est: PoseGraphSlam, truth: np.ndarray, edges) -> np.ndarray:
    """(n, 3) per edge: true |dyaw| of the edge, its translation error [m], its heading error [rad]."""
    kf_truth = [Pose2(*truth[kf.scan]) for kf in est.keyframes]
    out = []
    for e in edges:
        t = kf_truth[e.i].between(kf_truth[e.j])
        err = t.between(e.z)
        out.append((abs(t.yaw), math.hypot(err.x, err.y), err.yaw))
    return np.array(out).reshape(-1, 3)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", type=Path, default=bench_slam.LOOP_MAPS[1])
    ap.add_argument("--laps", type=float, default=2.0)
    ap.add_argument("--noise", type=float, default=4.0)
    ap.add_argument("--laser", type=int, choices=[180, 360], default=180)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    lidar = bench_slam.PRIOR_LIDAR if args.laser == 180 else None
    rec = bench_slam.record_laps(args.map, args.laps, args.noise, args.seed, lidar)
    cfg = MappingConfig(size=128.0, max_range=(lidar or {}).get("max_range", 8.0))
    est = PoseGraphSlam(cfg)
    row = bench_slam.score(rec, est)
    loops = edge_errors(est, rec.truth, [e for e in est.graph.edges if e.robust])
    odom = edge_errors(est, rec.truth, est.graph.odometry)
    print(f"{rec.name}, {args.laps:g} laps, {args.laser}-degree laser, wheels {args.noise:g}x: "
          f"{len(est.keyframes)} keyframes, {est.loops_accepted} loops accepted; ATE "
          f"{row['ate_m']:.3f} m, long relations {row['long_trans_mean_m']:.3f} m")  # fmt: skip
    if len(loops):
        q = np.quantile(loops[:, 1], [0.5, 0.9, 1.0])
        r = np.degrees(np.quantile(np.abs(loops[:, 2]), [0.5, 0.9, 1.0]))
        print(f"loop edges: translation error median / 90 % / max {q[0]:.3f} / {q[1]:.3f} / "
              f"{q[2]:.3f} m, heading {r[0]:.2f} / {r[1]:.2f} / {r[2]:.2f} deg")  # fmt: skip
    turning = odom[:, 0] > 0.1
    print(f"odometry edges: heading error summed over {turning.sum()} turning "
          f"{math.degrees(odom[turning, 2].sum()):.1f} deg, over {(~turning).sum()} straight "
          f"{math.degrees(odom[~turning, 2].sum()):.1f} deg")  # fmt: skip
    kt = np.array([rec.truth[kf.scan] for kf in est.keyframes])
    kp = np.array([p.as_array() for p in est.graph.poses])
    dyaw = np.degrees(np.abs(np.angle(np.exp(1j * (kp[:, 2] - kt[:, 2])))))
    dpos = np.hypot(*(kp[:, :2] - kt[:, :2]).T)
    print(f"keyframes after optimisation: position error median / max {np.median(dpos):.3f} / "
          f"{dpos.max():.3f} m, heading {np.median(dyaw):.2f} / {dyaw.max():.2f} deg")  # fmt: skip


if __name__ == "__main__":
    main()
