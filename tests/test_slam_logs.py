"""2D laser logs (CARMEN, CSV, TUM) and the relation-based SLAM error of Kümmerle et al. 2009."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from conftest import ROOT

from fireugv.errors import LogFormatError
from fireugv.geometry import Pose2
from fireugv.mapping.logs import (
    LaserLog,
    read_carmen,
    read_csv,
    read_log,
    relative_pose,
    write_carmen,
    write_csv,
    write_tum,
)
from fireugv.mapping.metrics import (
    read_relations,
    relation_error,
    relation_pairs,
    write_relations,
)
from fireugv.types import LidarScan

FLASER = "FLASER 4 1.0 81.5 0.0 2.5 9.0 9.0 9.0 1.0 2.0 0.5 100.25 host 0.1"
ROBOTLASER1 = (
    "ROBOTLASER1 0 -1.0 3.0 1.0 5.0 0.01 0 3 1.0 5.0 -1.0 2 7 8 "
    "9.0 9.0 9.0 3.0 4.0 -0.5 0.1 0.0 0.5 0.5 100000 101.5 host 1.4"
)
HAND_LOG = f"""# CARMEN Logfile
PARAM robot_frontlaser_offset 0.0 host 0.0

ODOM 1.0 2.0 0.5 0.0 0.0 0.0 100.20 host 0.05
RAWLASER1 not numbers at all
NMEA $GPGGA,whatever
{FLASER}
TRUEPOS 1.1 2.1 0.6 1.0 2.0 0.5 100.25 host 0.1
TRUEPOS 3.1 4.1 -0.4 3.0 4.0 -0.5 101.5 host 1.4
{ROBOTLASER1}
"""


def write(tmp_path, text, name="log.clf"):
    path = tmp_path / name
    path.write_text(text)
    return path


def drive(n=12, beams=36, seed=0):
    """A made-up drive: stamps [s], scans with no-returns and dropouts, odometry and truth."""
    rng = np.random.default_rng(seed)
    stamps = 10.0 + 0.25 * np.arange(n)
    angles = np.linspace(-math.pi, math.pi, beams, endpoint=False).astype(np.float32)
    scans = []
    for _ in range(n):
        r = rng.uniform(0.1, 7.5, beams).astype(np.float32)
        r[rng.random(beams) < 0.2] = np.inf
        r[rng.random(beams) < 0.1] = np.nan
        scans.append(LidarScan(angles, r, 8.0))
    steps = np.c_[rng.uniform(0, 0.2, n), rng.normal(0, 0.01, n), rng.normal(0, 0.1, n)]
    pose, odometry = Pose2(1.0, -2.0, 0.3), []
    for s in steps:
        pose = pose.compose(Pose2(*s))
        odometry.append(pose.as_array())
    truth = np.array(odometry) + rng.normal(0, 0.05, (n, 3))
    return stamps, scans, np.array(odometry), truth


def same_ranges(a, b, atol=5.1e-5):
    assert np.array_equal(np.isnan(a), np.isnan(b))
    assert np.array_equal(np.isinf(a), np.isinf(b))
    ok = np.isfinite(a)
    np.testing.assert_allclose(a[ok], b[ok], atol=atol)


# ---------------------------------------------------------------------- CARMEN reader
def test_read_carmen_takes_flaser_and_robotlaser1_and_pairs_truepos(tmp_path):
    log = read_carmen(write(tmp_path, HAND_LOG))
    assert len(log) == 2 and log.source.endswith("log.clf")
    np.testing.assert_array_equal(log.stamps, [100.25, 101.5])  # ipc_timestamp
    # FLASER: odom_x odom_y odom_theta, not the laser's x y theta (9 9 9)
    np.testing.assert_array_equal(log.odometry, [[1.0, 2.0, 0.5], [3.0, 4.0, -0.5]])
    np.testing.assert_array_equal(log.truth, [[1.1, 2.1, 0.6], [3.1, 4.1, -0.4]])
    flaser, robotlaser = log.scans
    np.testing.assert_allclose(flaser.angles_rad, np.radians([-90, -45, 0, 45]), atol=1e-6)
    np.testing.assert_array_equal(flaser.ranges_m, [1.0, np.inf, np.nan, 2.5])  # >= 81 m, <= 0
    assert flaser.max_range == 81.0 and flaser.ranges_m.dtype == np.float32
    np.testing.assert_allclose(robotlaser.angles_rad, [-1.0, 0.0, 1.0])
    np.testing.assert_array_equal(robotlaser.ranges_m, [1.0, np.inf, np.nan])  # >= 5 m, <= 0
    assert robotlaser.max_range == 5.0


def test_read_carmen_fov_and_max_range_options_and_read_log(tmp_path):
    path = write(tmp_path, FLASER + "\n")
    log = read_log(path, fov_deg=360.0, max_range=2.0)
    np.testing.assert_allclose(log.scans[0].angles_rad, np.radians([-180, -90, 0, 90]), atol=1e-6)
    np.testing.assert_array_equal(log.scans[0].ranges_m, [1.0, np.inf, np.nan, np.inf])
    assert log.truth is None


def test_truth_is_none_unless_every_scan_has_a_truepos(tmp_path):
    text = HAND_LOG.replace("TRUEPOS 3.1 4.1 -0.4 3.0 4.0 -0.5 101.5", "TRUEPOS 3 4 0 3 4 0 101.6")
    log = read_carmen(write(tmp_path, text))
    assert len(log) == 2 and log.truth is None


@pytest.mark.parametrize(
    "bad, expected",
    [
        ("FLASER 4 1.0 2.0 3.0 9 9 9 1 2 0.5 100.25 host 0.1", "FLASER: expected 15 fields"),
        (FLASER.replace("2.5", "abc"), "FLASER: expected a number as field 6, got 'abc'"),
        ("FLASER", "FLASER: expected at least 2 fields"),
        ("FLASER many 1.0", "FLASER: expected the number of readings (an integer >= 0)"),
        ("TRUEPOS 1 2 3 100.25 host 0.1", "TRUEPOS: expected 10 fields"),
        ("TRUEPOS 1 2 x 1 2 3 100.25 host 0.1", "TRUEPOS: expected a number as field 4"),
        (ROBOTLASER1.replace(" 3 1.0 5.0 -1.0 2 ", " 4 1.0 5.0 -1.0 2 "), "ROBOTLASER1: expected"),
        ("ROBOTLASER1 0 -1.0 3.0", "ROBOTLASER1: expected at least 10 fields"),
    ],
)
def test_malformed_lines_name_file_line_and_message_type(tmp_path, bad, expected):
    path = write(tmp_path, f"# header\n{FLASER}\n\n{bad}\n{FLASER}\n", name="broken.clf")
    with pytest.raises(LogFormatError) as e:
        read_carmen(path)
    text = str(e.value)
    assert text.startswith(f"{path}:4: ") and expected in text and "got" in text
    assert e.value.line == 4 and isinstance(e.value, ValueError)


def test_log_without_laser_messages_and_missing_file(tmp_path):
    path = write(tmp_path, "# CARMEN Logfile\nODOM 1 2 3 0 0 0 1.0 host 1.0\n", name="empty.clf")
    with pytest.raises(LogFormatError, match=r"empty\.clf: expected FLASER or ROBOTLASER1"):
        read_carmen(path)
    with pytest.raises(FileNotFoundError, match="nope.clf"):
        read_carmen(tmp_path / "nope.clf")


# ---------------------------------------------------------------------- writers, round trips
def test_carmen_round_trip_keeps_ranges_stamps_poses_and_truth(tmp_path):
    stamps, scans, odometry, truth = drive()
    path = write_carmen(tmp_path / "drive.clf", stamps, scans, odometry, truth)
    text = path.read_text()
    assert text.startswith("# CARMEN Logfile") and text.count("\nODOM ") == len(scans)
    log = read_carmen(path)
    assert len(log) == len(scans)
    np.testing.assert_allclose(log.stamps, stamps, atol=1e-6)
    np.testing.assert_allclose(log.odometry, odometry, atol=1e-6)
    np.testing.assert_allclose(log.truth, truth, atol=1e-6)
    for a, b in zip(log.scans, scans, strict=True):
        same_ranges(a.ranges_m, b.ranges_m)
        np.testing.assert_allclose(a.angles_rad, b.angles_rad, atol=1e-6)
        assert a.max_range == b.max_range
    assert (
        read_carmen(write_carmen(tmp_path / "no_truth.clf", stamps, scans, odometry)).truth is None
    )


def test_csv_round_trip_with_and_without_truth(tmp_path):
    stamps, scans, odometry, truth = drive(beams=20)
    for t in (truth, None):
        log = read_log(write_csv(tmp_path / "drive.csv", stamps, scans, odometry, t))
        np.testing.assert_allclose(log.stamps, stamps, atol=1e-6)
        np.testing.assert_allclose(log.odometry, odometry, atol=1e-6)
        assert (log.truth is None) == (t is None)
        if t is not None:
            np.testing.assert_allclose(log.truth, t, atol=1e-6)
        for a, b in zip(log.scans, scans, strict=True):
            same_ranges(a.ranges_m, b.ranges_m)
            np.testing.assert_allclose(a.angles_rad, b.angles_rad, atol=1e-6)


def test_csv_cells_and_bad_rows(tmp_path):
    head = "stamp,odom_x,odom_y,odom_yaw,angle_min,angle_increment,range_max,r0,r1,r2\n"
    log = read_csv(write(tmp_path, head + "1.5,1,2,0.5,-1,1,8,inf,,nan\n", "ok.csv"))
    np.testing.assert_array_equal(log.scans[0].ranges_m, [np.inf, np.inf, np.nan])
    np.testing.assert_allclose(log.scans[0].angles_rad, [-1, 0, 1])
    np.testing.assert_array_equal(log.odometry, [[1, 2, 0.5]])
    row = "1.5,1,2,0.5,-1,1,8,1,2,3\n"
    cases = [
        (head + row + "2,1,2,0.5,-1,1,8,1,2\n", 3, "expected 10 columns (as the header), got 9"),
        (head + row + "\n" + "2,1,2,0.5,-1,1,8,1,x,3\n", 4, "column r1, got 'x'"),
        (head.replace("odom_yaw", "yaw") + row, 1, "CSV header: expected stamp,odom_x"),
    ]
    for text, line, expected in cases:
        path = write(tmp_path, text, "bad.csv")
        with pytest.raises(LogFormatError, match=rf"bad\.csv:{line}: .*{re.escape(expected)}"):
            read_csv(path)


def test_readings_deltas_compose_back_to_the_odometry(tmp_path):
    stamps, scans, odometry, _ = drive()
    log = LaserLog(stamps, scans, odometry, None, "made up")
    readings = list(log.readings())
    assert len(readings) == len(log)
    first = readings[0][2]
    assert first.delta == Pose2() and first.pose == Pose2() and first.v == first.w == 0.0
    start, pose = Pose2(*odometry[0]), Pose2()
    for i, (stamp, scan, reading) in enumerate(readings):
        assert stamp == stamps[i] and scan is scans[i]
        pose = pose.compose(reading.delta)
        np.testing.assert_allclose(pose.as_array(), reading.pose.as_array(), atol=1e-9)
        np.testing.assert_allclose(
            reading.pose.as_array(), start.between(Pose2(*odometry[i])).as_array(), atol=1e-9
        )
        if i:
            d = reading.delta
            assert reading.v == pytest.approx(math.copysign(math.hypot(d.x, d.y), d.x) / 0.25)
            assert reading.w == pytest.approx(d.yaw / 0.25)


def test_tum_lines_and_quaternions(tmp_path):
    path = write_tum(tmp_path / "est.tum", [1.0, 2.5], [[1.0, 2.0, 0.0], [3.0, -1.0, math.pi / 2]])
    lines = path.read_text().splitlines()
    assert lines[0] == "# timestamp tx ty tz qx qy qz qw"
    assert lines[1] == "1.000000 1.000000 2.000000 0.000000 0.000000 0.000000 0.000000 1.000000"
    q = np.array(lines[2].split(), dtype=float)
    np.testing.assert_allclose(q, [2.5, 3, -1, 0, 0, 0, math.sqrt(0.5), math.sqrt(0.5)], atol=1e-6)


# ---------------------------------------------------------------------- relations
def trajectory(n=10, seed=1):
    rng = np.random.default_rng(seed)
    stamps = 0.5 * np.arange(n)
    pose, out = Pose2(), []
    for _ in range(n):
        pose = pose.compose(Pose2(rng.uniform(0, 0.5), rng.normal(0, 0.05), rng.normal(0, 0.3)))
        out.append(pose.as_array())
    return stamps, np.array(out)


def test_relation_error_measures_an_injected_error_and_ignores_the_frame():
    stamps, true = trajectory()
    pairs = np.array([(i, i + 1) for i in range(0, 9, 2)])  # end poses odd, start poses even
    rel_stamps, rel = stamps[pairs], relative_pose(true[pairs[:, 0]], true[pairs[:, 1]])
    offset = {k: Pose2(0.1 if k % 4 == 1 else 0.3, 0.0, 0.02) for k in range(1, 10, 2)}
    est = np.array(
        [Pose2(*p).compose(offset.get(k, Pose2())).as_array() for k, p in enumerate(true)]
    )
    frame = Pose2(5.0, -3.0, 2.0)  # any frame: relations see only relative motion
    est = np.array([frame.compose(Pose2(*p)).as_array() for p in est])
    e = relation_error(stamps + 4e-4, est, rel_stamps, rel)  # stamps within tol
    assert e["n"] == 5 and e["skipped"] == 0
    # ends at k = 1, 5, 9 are 0.1 m off, at 3, 7 0.3 m: mean 0.18, std sqrt(0.0096)
    assert e["trans_mean_m"] == pytest.approx(0.18)
    assert e["trans_std_m"] == pytest.approx(math.sqrt(0.0096))
    assert e["rot_mean_deg"] == pytest.approx(math.degrees(0.02)) and e["rot_std_deg"] < 1e-9
    exact = relation_error(stamps, true, rel_stamps, rel)
    assert exact["trans_mean_m"] < 1e-12 and exact["rot_mean_deg"] < 1e-12


def test_relation_error_counts_relations_the_estimate_lacks():
    stamps, true = trajectory()
    rel_stamps = np.array([[0.0, 1.0], [1.0, 2.0], [1.0, 99.0], [0.2, 1.0]])
    rel = np.zeros((4, 3))
    e = relation_error(stamps, true, rel_stamps, rel)
    assert e["n"] == 2 and e["skipped"] == 2
    with pytest.raises(ValueError, match="none of the 1 relations"):
        relation_error(stamps, true, [[50.0, 51.0]], [[0.0, 0.0, 0.0]])


def test_relations_file_round_trip_and_bad_lines(tmp_path):
    stamps, true = trajectory()
    pairs = relation_pairs(stamps, 1.0)
    path = write_relations(tmp_path / "drive.relations", stamps, true, pairs)
    assert len(path.read_text().splitlines()[0].split()) == 8
    rel_stamps, rel = read_relations(path)
    np.testing.assert_allclose(rel_stamps, stamps[pairs])
    np.testing.assert_allclose(rel, relative_pose(true[pairs[:, 0]], true[pairs[:, 1]]), atol=1e-6)
    e = relation_error(stamps, true, rel_stamps, rel)
    assert e["n"] == len(pairs) and e["trans_mean_m"] < 1e-5
    good = "0.0 1.0 0.5 0.0 0 0 0 0.1"
    for bad, expected in [("1.0 2.0 0.5 0 0 0 0.1", "expected 8 fields"),
                          ("1.0 2.0 0.5 0 0 0 zero 0.1", "expected a number as field 7, got 'zero'")]:  # fmt: skip
        path = write(tmp_path, f"# relations\n{good}\n\n{bad}\n", "bad.relations")
        with pytest.raises(ValueError, match=rf"bad\.relations:4: relation: {expected}"):
            read_relations(path)


def test_relation_pairs_spans():
    stamps = 0.25 * np.arange(12)
    pairs = relation_pairs(stamps, 1.0, every=3)
    np.testing.assert_array_equal(pairs, [[0, 4], [3, 7], [6, 10]])  # 9: nothing 1 s later
    np.testing.assert_array_equal(relation_pairs(0.1 * np.arange(5), 0.2), [[0, 2], [1, 3], [2, 4]])
    gaps = np.array([0.0, 1.0, 5.0, 6.0, 6.5])
    np.testing.assert_array_equal(relation_pairs(gaps, 1.0, max_dt=2.0), [[0, 1], [2, 3]])
    with pytest.raises(ValueError):
        relation_pairs(stamps, 0.0)


# ---------------------------------------------------------------------- the demo's log
def test_demo_writes_a_carmen_log_and_relations(tmp_path, capsys):
    from fireugv.cli import main

    path = tmp_path / "logs" / "drive.clf"
    argv = ["demo", "--map", str(ROOT / "maps/test/ring_a.yaml"), "--steps", "20", "--out",
            str(tmp_path / "demo"), "--carmen", str(path)]  # fmt: skip
    assert main(argv) == 0
    assert f"wrote {path}" in capsys.readouterr().out
    log = read_carmen(path)
    assert len(log) == 20 and log.truth is not None
    np.testing.assert_allclose(log.stamps, 0.25 * np.arange(20), atol=1e-9)
    np.testing.assert_allclose(log.odometry[0], 0.0, atol=1e-9)
    np.testing.assert_allclose(log.truth[0], 0.0, atol=1e-9)
    assert np.abs(log.odometry[-1] - log.truth[-1]).max() < 0.5  # drifted, not lost
    rel_stamps, rel = read_relations(path.with_suffix(".relations"))
    assert len(rel) == 3  # from scans 0, 5, 10 over 2 s; 15 has nothing 2 s later
    assert relation_error(log.stamps, log.truth, rel_stamps, rel)["trans_mean_m"] < 1e-5
