"""The wheel-odometry prior's noise, per robot: a conservative default and a fit from a log.

``KissIcpOdometry`` weighs each ICP correction against the wheels' predicted motion by the prior's
covariance (``MappingConfig.prior_*``). ``MappingConfig``'s defaults describe the simulator's robot;
a real robot's wheels slip more, and too confident a prior lets their drift into the map.

``GENERIC_WHEELS`` is the profile ``fireugv slam`` starts from when it is given no robot file: a
wheeled indoor robot with 10 % distance and 10 % turn noise and 3 degrees of heading drift per
metre, several times the simulator's (2 %, 2 %, 0.6 degrees per metre). It errs on the loose side:
a loose prior costs a little accuracy where the scan already fixes the pose, a tight one bends the
map where it does not.

``fit_wheel_noise(log)`` measures the profile from a robot's own log: it registers the log with a
loose prior (ICP in charge), keeps the steps whose scans fix the motion well (the smallest
eigenvalue of their point-to-line information above a bound: not along featureless corridors), and
reads the wheels' error off those steps, the wheel scale removed. The ICP's own error is in it too,
so the fit errs on the loose side as well. ``fireugv slam LOG --fit-noise robot.yaml`` writes it.
"""

from __future__ import annotations

import math

import numpy as np

from ..config import MappingConfig, override
from ..geometry import Pose2
from .odometry import KissIcpOdometry, point_to_line_information

GENERIC_WHEELS = {
    "prior_trans_std": 0.10,
    "prior_rot_std": 0.10,
    "prior_rot_per_m": 0.05,
    "prior_min_trans": 0.005,
    "prior_min_rot": 0.005,
}
"""``MappingConfig`` fields of a generic wheeled indoor robot (not the simulator's)"""

PRIOR_FIELDS = tuple(GENERIC_WHEELS)


def fit_wheel_noise(readings, cfg: MappingConfig, min_information: float = 1e4) -> dict:
    """``prior_*`` fields fitted from ``readings``, an iterable of ``(scan, OdometryReading)``.

    Each field is the root mean square of the wheels' per-step error against the registered
    motion, over the well-fixed steps of its kind: ``prior_trans_std`` per metre of straight
    travel, ``prior_rot_std`` per radian turned on the spot, ``prior_rot_per_m`` heading error
    per metre of straight travel, ``prior_min_*`` at rest. Returns the fields and ``steps`` (the
    well-fixed steps of each kind), for the robot file's comments.
    """
    loose = override(cfg, {k: 10.0 * v for k, v in GENERIC_WHEELS.items()}, "mapping")
    icp = KissIcpOdometry(loose)
    rows = []  # measured distance, measured turn, error along, across, in heading
    prev = icp.pose
    for scan, odom in readings:
        pose = icp.update(scan, odom)
        info = point_to_line_information(scan, cfg.densify_max_gap, cfg.point_std)
        moved = prev.between(pose)
        prev = pose
        if np.linalg.eigvalsh(info)[0] < min_information:
            continue
        k = icp.wheel_scale
        wheels = Pose2(odom.delta.x * k, odom.delta.y * k, odom.delta.yaw)
        e = wheels.between(moved)
        rows.append((math.hypot(wheels.x, wheels.y), abs(wheels.yaw), e.x, e.y, e.yaw))
    a = np.array(rows).reshape(-1, 5)
    dist, turn, et, ey = a[:, 0], a[:, 1], np.hypot(a[:, 2], a[:, 3]), np.abs(a[:, 4])
    straight = (dist > 0.02) & (turn < 0.02)
    spot = (turn > 0.05) & (dist < 0.01)
    rest = (dist < 0.002) & (turn < 0.002)

    def rms(x, sel, per=None):
        if sel.sum() < 5:
            return None
        v = x[sel] / (per[sel] if per is not None else 1.0)
        return float(np.sqrt(np.mean(v**2)))

    fitted = {
        "prior_trans_std": rms(et / math.sqrt(2), straight, dist),
        "prior_rot_std": rms(ey, spot, turn),
        "prior_rot_per_m": rms(ey, straight, dist),
        "prior_min_trans": rms(et / math.sqrt(2), rest),
        "prior_min_rot": rms(ey, rest),
    }
    out = {k: (round(v, 5) if v is not None else GENERIC_WHEELS[k]) for k, v in fitted.items()}
    out["prior_min_trans"] = max(out["prior_min_trans"], 1e-3)
    out["prior_min_rot"] = max(out["prior_min_rot"], 1e-3)
    steps = {"straight": int(straight.sum()), "turning": int(spot.sum()), "rest": int(rest.sum())}
    return {"mapping": out, "steps": steps, "unfitted": [k for k, v in fitted.items() if v is None]}


def robot_profile(cfg: MappingConfig, robot: dict | None) -> MappingConfig:
    """``cfg`` with a robot file's ``mapping`` fields, or ``GENERIC_WHEELS`` when there is none."""
    values = GENERIC_WHEELS if robot is None else robot.get("mapping", {})
    return override(cfg, dict(values), "robot.mapping")


def prior_of(cfg: MappingConfig) -> dict:
    """The ``prior_*`` fields of ``cfg``."""
    return {k: getattr(cfg, k) for k in PRIOR_FIELDS}
