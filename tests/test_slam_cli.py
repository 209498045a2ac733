"""``fireugv slam`` end to end: a simulated drive logged in CARMEN format, mapped, scored, and the
written map checked and loaded as a world; and its bad input."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np
import pytest
import yaml
from conftest import ROOT

import fireugv  # noqa: F401  (registers FireUGV-v0)
from fireugv.cli import main
from fireugv.record import read_recording
from fireugv.sim.mapfile import load_map


@pytest.fixture(scope="module")
def drive(tmp_path_factory):
    """A 150-step scripted drive on maps/train/rooms_a.yaml logged by ``fireugv demo --carmen``."""
    d = tmp_path_factory.mktemp("drive")
    rc = main(["demo", "--map", str(ROOT / "maps" / "train" / "rooms_a.yaml"), "--steps", "150",
               "--out", str(d / "demo"), "--carmen", str(d / "drive.clf")])  # fmt: skip
    assert rc == 0
    return d


def test_slam_maps_a_log_and_the_map_loads_as_a_world(drive, capsys):
    out = drive / "slam"
    rc = main(["slam", str(drive / "drive.clf"), "--relations", str(drive / "drive.relations"),
               "--out", str(out), "--record-every", "20"])  # fmt: skip
    assert rc == 0
    text = capsys.readouterr().out
    assert "| loops_accepted |" in text and "| relations |" in text
    for name in ("trajectory.tum", "map.yaml", "map.pgm", "trajectory.png", "slam.rrd",
                 "summary.json", "summary.md"):  # fmt: skip
        assert (out / name).stat().st_size > 0, name
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scans"] == 150 and summary["estimator"] == "point-to-line ICP + pose graph"
    assert summary["relations"]["n"] > 0 and summary["relations"]["skipped"] == 0
    assert summary["relations"]["trans_mean_m"] < 0.05 and summary["ate_m"] < 0.1
    rrd = read_recording(out / "slam.rrd")
    assert {"map/occupancy", "map/trajectory", "map/robot", "map/scan"} <= set(rrd["entities"])
    assert rrd["rows"]["map/scan"] == len(range(0, 150, 20))
    tum = np.loadtxt(out / "trajectory.tum")
    assert tum.shape == (150, 8)
    stamps = [float(line.split()[-3]) for line in (drive / "drive.clf").read_text().splitlines()
              if line.startswith("ROBOTLASER1")]  # fmt: skip
    np.testing.assert_allclose(tum[:, 0], stamps)  # stamped with each scan's ipc_timestamp
    assert main(["maps", "check", str(out / "map.yaml")]) == 0
    spec = load_map(out / "map.yaml")
    assert spec.grid.resolution == pytest.approx(0.1)
    env = gym.make("FireUGV-v0", maps=str(out / "map.yaml"), pose="ground_truth")
    env.reset(seed=0)
    env.step(0)
    env.close()


def test_fit_noise_writes_a_robot_file_that_slam_reads(drive, capsys):
    robot = drive / "robot.yaml"
    assert main(["slam", str(drive / "drive.clf"), "--pose", "kiss_icp", "--fit-noise", str(robot),
                 "--out", str(drive / "fit")]) == 0  # fmt: skip
    fitted = yaml.safe_load(robot.read_text())["mapping"]
    assert set(fitted) == {"prior_trans_std", "prior_rot_std", "prior_rot_per_m",
                           "prior_min_trans", "prior_min_rot"}  # fmt: skip
    capsys.readouterr()
    assert main(["slam", str(drive / "drive.clf"), "--pose", "kiss_icp", "--robot", str(robot),
                 "--out", str(drive / "with_robot")]) == 0  # fmt: skip
    used = json.loads((drive / "with_robot" / "summary.json").read_text())["prior"]
    assert used == pytest.approx(fitted)


def test_slam_bad_input_names_what_is_wrong(drive, tmp_path, capsys):
    def fails(argv, *needles):
        rc = main([str(a) for a in argv])
        out = capsys.readouterr()
        text = out.err + out.out
        assert rc == 2, text
        for needle in needles:
            assert needle in text, text
        assert "Traceback" not in text

    fails(["slam", tmp_path / "nope.clf", "--out", tmp_path / "o"], "nope.clf")
    lines = (drive / "drive.clf").read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("ROBOTLASER1"))
    lines[k] = " ".join(lines[k].split()[:20])  # a truncated laser message
    bad = tmp_path / "bad.clf"
    bad.write_text("\n".join(lines) + "\n")
    fails(["slam", bad, "--out", tmp_path / "o"], f"bad.clf:{k + 1}:", "ROBOTLASER1")
    fails(["slam", drive / "drive.clf", "--robot", tmp_path / "none.yaml", "--out", tmp_path / "o"],
          "--robot", "none.yaml")  # fmt: skip
    wrong = tmp_path / "other.relations"
    wrong.write_text("1000.0 1001.0 0 0 0 0 0 0\n")
    fails(["slam", drive / "drive.clf", "--relations", wrong, "--out", tmp_path / "o"],
          "--relations", "other.relations")
    fails(["slam", drive / "drive.clf", "--set", "graph.min_fitness=high", "--out", tmp_path / "o"],
          "graph.min_fitness")
