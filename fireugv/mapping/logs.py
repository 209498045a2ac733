"""2D laser logs: CARMEN logs and a plain CSV read into a ``LaserLog`` and written back; TUM trajectories.

CARMEN (``.clf`` / ``.log``, the format of the published 2D SLAM data sets): one message per line,
``TYPE fields... ipc_timestamp ipc_hostname logger_timestamp``. Read: ``FLASER`` and ``ROBOTLASER1``
(one scan each, with the robot's raw wheel-odometry pose) and ``TRUEPOS`` (the true pose, paired with
the laser message of the same ``ipc_timestamp``); everything else (``ODOM``, ``PARAM``,
``RAWLASER1``, ``NMEA``, ..., ``#`` comments, blank lines) is skipped. The laser is taken to sit at
the robot's centre: ``ROBOTLASER1``'s laser pose and ``FLASER``'s x y theta are not used.

CSV: one scan per row under a header
``stamp,odom_x,odom_y,odom_yaw[,true_x,true_y,true_yaw],angle_min,angle_increment,range_max,r0,r1,...``.

TUM: ``timestamp tx ty tz qx qy qz qw`` per pose (Sturm et al., IROS 2012), written only.

Ranges follow ``LidarScan``: ``inf`` where there was no return within the maximum range (a reading at
or beyond it), NaN for an invalid reading (<= 0 or NaN).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import LogFormatError
from ..geometry import Pose2, relative_pose  # relative_pose: re-exported
from ..types import LidarScan, OdometryReading

__all__ = [
    "FLASER_MAX_RANGE",
    "LaserLog",
    "LogFormatError",
    "read_carmen",
    "read_csv",
    "read_log",
    "relative_pose",
    "write_carmen",
    "write_csv",
    "write_tum",
]

FLASER_MAX_RANGE = 81.0
"""[m] FLASER readings at or beyond this are no-returns: the SICK LMS reports ~81.9 m for nothing hit"""
SIMULATED_LASER = 3
"""CARMEN's ``carmen_laser_laser_type_t`` for a simulated laser: the type ``write_carmen`` writes"""

_FLASER_LAYOUT = "FLASER num r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp ipc_hostname logger_timestamp"
_ROBOTLASER_LAYOUT = (
    "ROBOTLASER1 laser_type start_angle field_of_view angular_resolution maximum_range accuracy "
    "remission_mode num_readings r1..rn num_remissions [remissions] laser_pose_x laser_pose_y "
    "laser_pose_theta robot_pose_x robot_pose_y robot_pose_theta laser_tv laser_rv "
    "forward_safety_dist side_safety_dist turn_axis ipc_timestamp ipc_hostname logger_timestamp"
)
_TRUEPOS_LAYOUT = (
    "TRUEPOS true_x true_y true_theta odom_x odom_y odom_theta ipc_timestamp ipc_hostname "
    "logger_timestamp"
)
_CARMEN_HEADER = (
    "# CARMEN Logfile",
    "# file format is one message per line",
    "# message_name [message contents] ipc_timestamp ipc_hostname logger_timestamp",
    "# message formats defined: ODOM TRUEPOS ROBOTLASER1",
    "# ODOM x y theta tv rv accel",
    f"# {_TRUEPOS_LAYOUT.removesuffix(' ipc_timestamp ipc_hostname logger_timestamp')}",
    f"# {_ROBOTLASER_LAYOUT.removesuffix(' ipc_timestamp ipc_hostname logger_timestamp')}",
    "# written by fireugv: the laser at the robot's centre (laser pose = robot pose = odometry);"
    " no-returns written as maximum_range, invalid readings as 0",
)
_CSV_ODOM = ("stamp", "odom_x", "odom_y", "odom_yaw")
_CSV_TRUTH = ("true_x", "true_y", "true_yaw")
_CSV_BEAMS = ("angle_min", "angle_increment", "range_max")


def _odometry_steps(stamps: np.ndarray, odometry: np.ndarray):
    """Per scan: (N, 3) motion since the previous scan in the previous pose's frame (first: zero),
    (N,) v [m/s] (signed by the motion along the robot's x) and w [rad/s], 0 where dt <= 0."""
    delta = relative_pose(np.concatenate([odometry[:1], odometry[:-1]]), odometry)
    dt = np.diff(stamps, prepend=stamps[:1])
    moving = dt > 0
    safe = np.where(moving, dt, 1.0)
    dist = np.copysign(np.hypot(delta[:, 0], delta[:, 1]), delta[:, 0])
    return delta, np.where(moving, dist / safe, 0.0), np.where(moving, delta[:, 2] / safe, 0.0)


def _pose(row: np.ndarray) -> Pose2:
    return Pose2(float(row[0]), float(row[1]), float(row[2]))


# ---------------------------------------------------------------------- the log
@dataclass(frozen=True, eq=False)
class LaserLog:
    """A 2D laser log: N scans with the robot's raw wheel-odometry pose at each.

    stamps : (N,) float64 [s] per scan (CARMEN: the message's ``ipc_timestamp``, the time the
        published relations files name).
    scans : N ``LidarScan``; ranges float32, ``inf`` for no return within range, NaN for invalid.
    odometry : (N, 3) float64 [m, m, rad] raw wheel-odometry pose x, y, theta at each scan, in the
        odometry's own frame (drifting; not start-anchored).
    truth : (N, 3) float64 [m, m, rad] true pose per scan, or None when the log lacks it for any.
    source : the file read.
    """

    stamps: np.ndarray
    scans: list[LidarScan]
    odometry: np.ndarray
    truth: np.ndarray | None
    source: str

    def __post_init__(self):
        n = len(self.stamps)
        if len(self.scans) != n or self.odometry.shape != (n, 3):
            raise ValueError(
                f"LaserLog: expected {n} scans and ({n}, 3) odometry, "
                f"got {len(self.scans)} and {self.odometry.shape}"
            )
        if self.truth is not None and self.truth.shape != (n, 3):
            raise ValueError(f"LaserLog: expected ({n}, 3) truth, got {self.truth.shape}")

    def __len__(self) -> int:
        return len(self.stamps)

    def readings(self) -> Iterator[tuple[float, LidarScan, OdometryReading]]:
        """``(stamp, scan, odometry reading)`` per scan, as a pose estimator's ``update`` takes them.

        The reading's ``delta`` is the motion since the previous scan in the previous pose's frame
        (identity for the first), ``pose`` the odometry seen from the first scan's (start-anchored),
        ``v`` [m/s] and ``w`` [rad/s] the step's distance (negative backing up) and turn over its dt
        (0 for the first scan or where dt <= 0).
        """
        if not len(self):
            return
        delta, v, w = _odometry_steps(self.stamps, self.odometry)
        pose = relative_pose(self.odometry[0], self.odometry)
        for i, scan in enumerate(self.scans):
            yield (
                float(self.stamps[i]),
                scan,
                OdometryReading(_pose(delta[i]), _pose(pose[i]), float(v[i]), float(w[i])),
            )


def _assemble(source: Path, stamps, scans, odometry, truth) -> LaserLog:
    n = len(stamps)
    return LaserLog(
        stamps=np.asarray(stamps, dtype=np.float64).reshape(n),
        scans=list(scans),
        odometry=np.asarray(odometry, dtype=np.float64).reshape(n, 3),
        truth=None if truth is None else np.asarray(truth, dtype=np.float64).reshape(n, 3),
        source=str(source),
    )


def _ranges(raw: np.ndarray, max_range: float) -> np.ndarray:
    """(n,) float32 ranges: ``inf`` at or beyond ``max_range``, NaN where <= 0 or not a number."""
    r = np.where(raw >= max_range, np.inf, raw)
    return np.where(raw > 0, r, np.nan).astype(np.float32)


def _existing(path: str | Path) -> Path:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such log file")
    return path


# ---------------------------------------------------------------------- CARMEN
class _Message:
    """One log line's fields, parsed with errors that name the file, the line and the message type.

    Fields are counted from 1, the message type being field 1.
    """

    def __init__(self, source: Path, number: int, fields: list[str]):
        self.source, self.number, self.fields = source, number, fields
        self.kind = fields[0]

    def error(self, message: str) -> LogFormatError:
        return LogFormatError(self.source, self.number, self.kind, message)

    def need(self, n: int, layout: str, at_least: bool = False) -> None:
        """Require exactly (or ``at_least``) ``n`` fields."""
        got = len(self.fields)
        if got < n or (got > n and not at_least):
            more = "at least " if at_least else ""
            raise self.error(f"expected {more}{n} fields ({layout}), got {got}")

    def count(self, i: int, what: str) -> int:
        """Field ``i`` (0-based) as a count >= 0."""
        token = self.fields[i]
        try:
            value = int(token)
        except ValueError:
            value = -1
        if value < 0:
            raise self.error(f"expected {what} (an integer >= 0) as field {i + 1}, got {token!r}")
        return value

    def numbers(self, start: int, stop: int) -> np.ndarray:
        """Fields ``start:stop`` (0-based) as float64."""
        try:
            return np.array(self.fields[start:stop], dtype=np.float64)
        except ValueError:
            for i in range(start, stop):
                try:
                    float(self.fields[i])
                except ValueError:
                    raise self.error(
                        f"expected a number as field {i + 1}, got {self.fields[i]!r}"
                    ) from None
            raise


def _flaser(m: _Message, fov: float, max_range: float):
    """(stamp, scan, odometry (3,)) of a FLASER message: beams over ``fov`` [rad] centred ahead,
    ``angle_i = -fov/2 + i fov/n``; the odometry is ``odom_x odom_y odom_theta``."""
    m.need(2, _FLASER_LAYOUT, at_least=True)
    n = m.count(1, "the number of readings")
    m.need(n + 11, _FLASER_LAYOUT.replace("num", f"num={n}"))
    values = m.numbers(2, n + 9)
    m.numbers(n + 10, n + 11)  # logger_timestamp
    angles = (-fov / 2 + np.arange(n) * (fov / max(n, 1))).astype(np.float32)
    scan = LidarScan(angles, _ranges(values[:n], max_range), max_range)
    return float(values[n + 6]), scan, values[n + 3 : n + 6]


def _robotlaser(m: _Message):
    """(stamp, scan, odometry (3,)) of a ROBOTLASER1 message: ``angle_i = start_angle + i
    angular_resolution``, no-returns at ``maximum_range``; the odometry is the robot pose."""
    m.need(10, _ROBOTLASER_LAYOUT, at_least=True)
    head = m.numbers(1, 8)
    n = m.count(8, "num_readings")
    m.need(n + 10, _ROBOTLASER_LAYOUT.replace("num_readings", f"num_readings={n}"), at_least=True)
    k = n + 10 + m.count(n + 9, "num_remissions")
    m.need(k + 14, _ROBOTLASER_LAYOUT.replace("num_readings", f"num_readings={n}")
           .replace("num_remissions", f"num_remissions={k - n - 10}"))  # fmt: skip
    raw = m.numbers(9, 9 + n)
    m.numbers(n + 10, k)  # remissions
    tail = m.numbers(k, k + 12)
    m.numbers(k + 13, k + 14)  # logger_timestamp
    start, res, max_range = head[1], head[3], float(head[4])
    angles = (start + np.arange(n) * res).astype(np.float32)
    scan = LidarScan(angles, _ranges(raw, max_range), max_range)
    return float(tail[11]), scan, tail[3:6]


def _truepos(m: _Message):
    """(stamp, true pose (3,)) of a TRUEPOS message."""
    m.need(10, _TRUEPOS_LAYOUT)
    values = m.numbers(1, 8)
    m.numbers(9, 10)  # logger_timestamp
    return float(values[6]), values[:3]


def read_carmen(
    path: str | Path, fov_deg: float = 180.0, max_range: float | None = None
) -> LaserLog:
    """The scans of a CARMEN log, in the file's order.

    ``FLASER`` beams span ``fov_deg`` [deg] centred ahead, ``angle_i = -fov/2 + i fov/n`` (GMapping's
    ``RangeSensor`` layout: -90 deg + i deg for the usual 180 beams), and readings at or beyond
    ``max_range`` [m] (default ``FLASER_MAX_RANGE``) are no-returns; ``ROBOTLASER1`` carries its own
    angles and maximum range. The odometry is the message's raw wheel-odometry pose (``FLASER``'s
    ``odom_*``, ``ROBOTLASER1``'s ``robot_pose_*``); the laser is taken to sit at the robot's centre.
    ``truth`` holds the ``TRUEPOS`` of the same ``ipc_timestamp`` when every scan has one.

    Raises ``FileNotFoundError`` for a missing file, ``LogFormatError`` (file, line, message type,
    what was expected) for a malformed laser or TRUEPOS line or a log with no laser message.
    """
    path = _existing(path)
    fov = math.radians(fov_deg)
    flaser_max = FLASER_MAX_RANGE if max_range is None else float(max_range)
    stamps, scans, odometry, truepos = [], [], [], {}
    with path.open() as f:
        for number, line in enumerate(f, 1):
            fields = line.split()
            if not fields or fields[0].startswith("#"):
                continue
            m = _Message(path, number, fields)
            if m.kind == "TRUEPOS":
                stamp, pose = _truepos(m)
                truepos[stamp] = pose
                continue
            if m.kind == "FLASER":
                stamp, scan, odo = _flaser(m, fov, flaser_max)
            elif m.kind == "ROBOTLASER1":
                stamp, scan, odo = _robotlaser(m)
            else:
                continue
            stamps.append(stamp)
            scans.append(scan)
            odometry.append(odo)
    if not scans:
        raise LogFormatError(path, None, "", "expected FLASER or ROBOTLASER1 messages, got none")
    truth = [truepos.get(s) for s in stamps]
    if any(t is None for t in truth):
        truth = None
    return _assemble(path, stamps, scans, odometry, truth)


# ---------------------------------------------------------------------- CSV
def _csv_columns(source: Path, header: str) -> tuple[list[str], bool]:
    """The header's columns and whether it has the truth columns; ``LogFormatError`` otherwise."""
    cols = [c.strip() for c in header.split(",")]
    truth = tuple(cols[4:7]) == _CSV_TRUTH
    head = [*_CSV_ODOM, *(_CSV_TRUTH if truth else ()), *_CSV_BEAMS]
    n = len(cols) - len(head)
    if n < 1 or cols != head + [f"r{i}" for i in range(n)]:
        want = ",".join((*_CSV_ODOM, *_CSV_BEAMS, "r0", "r1", "..."))
        raise LogFormatError(source, 1, "CSV header", f"expected {want} (true_x,true_y,true_yaw "
                             f"optional after odom_yaw), got {header.strip()!r}")  # fmt: skip
    return cols, truth


def _csv_row(source: Path, number: int, line: str, cols: list[str]) -> np.ndarray:
    """(len(cols),) float64 of one row; an empty cell is ``inf``."""
    cells = [c.strip() or "inf" for c in line.split(",")]
    if len(cells) != len(cols):
        want = f"expected {len(cols)} columns (as the header), got {len(cells)}"
        raise LogFormatError(source, number, "CSV row", want)
    try:
        return np.array(cells, dtype=np.float64)
    except ValueError:
        for name, cell in zip(cols, cells, strict=True):
            try:
                float(cell)
            except ValueError:
                raise LogFormatError(
                    source, number, "CSV row", f"expected a number in column {name}, got {cell!r}"
                ) from None
        raise


def _csv_scan(row: np.ndarray) -> LidarScan:
    """The scan of a row's ``angle_min, angle_increment, range_max, r0, r1, ...``."""
    start, increment, max_range = row[:3]
    angles = (start + np.arange(len(row) - 3) * increment).astype(np.float32)
    return LidarScan(angles, _ranges(row[3:], float(max_range)), float(max_range))


def read_csv(path: str | Path) -> LaserLog:
    """The scans of a CSV log (one per row, header required; see the module's docstring).

    A cell ``inf`` or empty is a no-return, ``nan`` an invalid reading. Raises
    ``FileNotFoundError`` for a missing file, ``LogFormatError`` (file, line) for a bad header, a
    row with the wrong number of columns, a non-number, or no rows.
    """
    path = _existing(path)
    rows = []
    with path.open() as f:
        header = f.readline()
        if not header.strip():
            raise LogFormatError(path, 1, "CSV header", "expected a header line, got none")
        cols, has_truth = _csv_columns(path, header)
        for number, line in enumerate(f, 2):
            if line.strip():
                rows.append(_csv_row(path, number, line, cols))
    if not rows:
        raise LogFormatError(path, None, "", "expected one scan per row under the header, got none")
    table = np.stack(rows)
    beams = table[:, 7:] if has_truth else table[:, 4:]
    scans = [_csv_scan(row) for row in beams]
    truth = table[:, 4:7] if has_truth else None
    return _assemble(path, table[:, 0], scans, table[:, 1:4], truth)


def read_log(path: str | Path, format: str = "auto", **kw) -> LaserLog:
    """A laser log by ``format``: ``"carmen"`` (``read_carmen``, ``kw`` its options), ``"csv"``,
    or ``"auto"``: CSV for a ``.csv`` file, else CARMEN."""
    if format == "auto":
        format = "csv" if Path(path).suffix.lower() == ".csv" else "carmen"
    if format == "carmen":
        return read_carmen(path, **kw)
    if format == "csv":
        return read_csv(path, **kw)
    raise ValueError(f"read_log: format: expected auto, carmen or csv, got {format!r}")


# ---------------------------------------------------------------------- writers
def _checked(stamps, scans: Sequence[LidarScan], odometry, truth):
    """``stamps`` (N,), ``odometry`` and ``truth`` (N, 3) as float64 arrays, sizes checked."""
    stamps = np.asarray(stamps, dtype=np.float64)
    odometry = np.asarray(odometry, dtype=np.float64)
    n = len(scans)
    if stamps.shape != (n,) or odometry.shape != (n, 3):
        raise ValueError(
            f"expected {n} stamps and ({n}, 3) odometry for {n} scans, "
            f"got {stamps.shape} and {odometry.shape}"
        )
    if truth is not None:
        truth = np.asarray(truth, dtype=np.float64)
        if truth.shape != (n, 3):
            raise ValueError(f"expected ({n}, 3) truth for {n} scans, got {truth.shape}")
    return stamps, odometry, truth


def _fmt(values, spec: str = "%.6f") -> str:
    return " ".join(np.char.mod(spec, np.asarray(values, dtype=np.float64)))


def _resolution(angles: np.ndarray) -> float:
    """[rad] spacing of evenly spaced beams: the first two's, taken over the whole span so that
    float32 rounding of the angles is not multiplied by the beam count (0 for one beam)."""
    n = len(angles)
    return float(angles[-1] - angles[0]) / (n - 1) if n > 1 else 0.0


def _robotlaser_line(scan: LidarScan, pose: np.ndarray, tv: float, rv: float, tail: str) -> str:
    """A ROBOTLASER1 message of ``scan`` taken at robot pose ``pose`` (the laser at its centre)."""
    a = scan.angles_rad.astype(np.float64)
    n = len(a)
    res = _resolution(a)
    max_range = f"{scan.max_range:.4f}"
    r = scan.ranges_m.astype(np.float64)
    r = np.where(np.isnan(r), 0.0, np.where(np.isinf(r), float(max_range), r))
    p = _fmt(pose)
    return (
        f"ROBOTLASER1 {SIMULATED_LASER} {a[0] if n else 0.0:.9g} {res * n:.9g} {res:.9g} {max_range}"
        f" 0.0 0 {n} {_fmt(r, '%.4f')} 0 {p} {p} {tv:.6f} {rv:.6f} 0.0 0.0 0.0 {tail}"
    )


def write_carmen(
    path: str | Path,
    stamps,
    scans: Sequence[LidarScan],
    odometry,
    truth=None,
    hostname: str = "fireugv",
) -> Path:
    """Write a CARMEN log: per scan an ``ODOM``, with ``truth`` a ``TRUEPOS`` and a ``ROBOTLASER1``
    message, all with the scan's stamp [s] as ipc and logger timestamp; a ``#`` header names the
    formats.

    ``odometry`` / ``truth``: (N, 3) [m, m, rad] wheel-odometry and true pose per scan. The scan's
    own angles give start angle and resolution (``_resolution``; field of view = resolution * n),
    ``scan.max_range`` the maximum range; no-returns are written as the maximum range, invalid
    readings as 0; ranges with 4 decimals, poses and stamps with 6. Returns ``path``.
    """
    stamps, odometry, truth = _checked(stamps, scans, odometry, truth)
    if not hostname or any(c.isspace() for c in hostname):
        raise ValueError(f"write_carmen: hostname: expected one word, got {hostname!r}")
    _, tv, rv = _odometry_steps(stamps, odometry)
    lines = list(_CARMEN_HEADER)
    for i, scan in enumerate(scans):
        tail = f"{stamps[i]:.6f} {hostname} {stamps[i]:.6f}"
        odo = _fmt(odometry[i])
        lines.append(f"ODOM {odo} {tv[i]:.6f} {rv[i]:.6f} 0.000000 {tail}")
        if truth is not None:
            lines.append(f"TRUEPOS {_fmt(truth[i])} {odo} {tail}")
        lines.append(_robotlaser_line(scan, odometry[i], tv[i], rv[i], tail))
    path = Path(path)
    path.write_text("\n".join(lines) + "\n")
    return path


def write_csv(path: str | Path, stamps, scans: Sequence[LidarScan], odometry, truth=None) -> Path:
    """Write a CSV log (``read_csv``'s format), the truth columns with ``truth``; every scan must
    have the same number of beams. Ranges with 4 decimals (``inf``, ``nan`` as such), stamps and
    poses with 6. Returns ``path``."""
    stamps, odometry, truth = _checked(stamps, scans, odometry, truth)
    beams = {len(s.ranges_m) for s in scans}
    if len(beams) != 1 or 0 in beams:
        raise ValueError(f"write_csv: expected scans of one beam count > 0, got {sorted(beams)}")
    (n,) = beams
    start = np.array([[float(s.angles_rad[0])] for s in scans])
    increment = np.array([[_resolution(s.angles_rad.astype(np.float64))] for s in scans])
    columns = [stamps[:, None], odometry, *([] if truth is None else [truth]),
               start, increment, np.array([[s.max_range] for s in scans]),
               np.array([s.ranges_m for s in scans], dtype=np.float64)]  # fmt: skip
    names = [*_CSV_ODOM, *(() if truth is None else _CSV_TRUTH), *_CSV_BEAMS,
             *(f"r{i}" for i in range(n))]  # fmt: skip
    k = len(names) - n - 3
    fmt = ["%.6f"] * k + ["%.9g", "%.9g", "%.4f"] + ["%.4f"] * n
    path = Path(path)
    np.savetxt(
        path, np.hstack(columns), fmt=fmt, delimiter=",", header=",".join(names), comments=""
    )
    return path


def write_tum(path: str | Path, stamps, xyyaw) -> Path:
    """Write a TUM trajectory: per pose ``timestamp tx ty tz qx qy qz qw`` (z = 0, the quaternion
    of the rotation by yaw about z) under a ``#`` header; ``stamps`` (N,) [s], ``xyyaw`` (N, 3)
    [m, m, rad]. Returns ``path``."""
    stamps = np.asarray(stamps, dtype=np.float64)
    p = np.asarray(xyyaw, dtype=np.float64)
    if p.shape != (len(stamps), 3):
        raise ValueError(f"write_tum: expected ({len(stamps)}, 3) poses, got {p.shape}")
    zero = np.zeros(len(p))
    half = p[:, 2] / 2
    table = np.stack([stamps, p[:, 0], p[:, 1], zero, zero, zero, np.sin(half), np.cos(half)], 1)
    path = Path(path)
    np.savetxt(path, table, fmt="%.6f", header="timestamp tx ty tz qx qy qz qw", comments="# ")
    return path
