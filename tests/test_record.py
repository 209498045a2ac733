"""Recording contract: a short episode written to ``.rrd`` reads back with the expected tree."""

from __future__ import annotations

from pathlib import Path

import cv2
import gymnasium as gym
import numpy as np
import pytest

import fireugv  # noqa: F401  registers FireUGV-v0
from fireugv.errors import FireUGVError
from fireugv.record import NullRecorder, make_recorder, read_recording, replay

ROOT = Path(__file__).resolve().parents[1]
N_STEPS = 10
EXPECTED = {
    "maps/true", "maps/occupancy", "maps/heat",
    "world/walls", "world/fires", "world/doors", "world/carts", "world/lidar",
    "robot/pose_true", "robot/pose_est", "robot/trajectory_true", "robot/trajectory_est",
    "sensors/rgb", "sensors/thermal", "sensors/fused",
    "agent/action", "agent/action_name",
    "metrics/reward", "metrics/cum_reward", "metrics/burning",
}  # fmt: skip


def record_episode(recorder) -> None:
    env = gym.make("FireUGV-v0", maps=ROOT / "maps/train/corridor_a.yaml", pose="ground_truth")
    try:
        env.reset(seed=0)
        recorder.start(env.unwrapped)
        cum = 0.0
        for t in range(N_STEPS):
            action = (0, 1, 0, 2, 4)[t % 5]
            _, reward, terminated, truncated, _ = env.step(action)
            cum += reward
            recorder.log(env.unwrapped, action, reward, cum)
            if terminated or truncated:
                break
        recorder.close()
    finally:
        env.close()


@pytest.fixture(scope="module")
def rrd(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("rec") / "episode.rrd"
    record_episode(make_recorder(path))
    return path


def test_recording_reads_back_with_the_entity_tree(rrd):
    summary = read_recording(rrd)
    assert EXPECTED <= set(summary["entities"]), EXPECTED - set(summary["entities"])
    assert all(e.split("/")[0] in {"world", "robot", "sensors", "maps", "agent", "metrics"}
               for e in summary["entities"])  # fmt: skip
    assert summary["steps"] == list(range(N_STEPS + 1))  # reset is step 0
    assert summary["n_steps"] == N_STEPS + 1
    assert summary["application_id"] == "fireugv"
    assert summary["entity_steps"]["world/lidar"] == list(range(N_STEPS + 1))  # a scan every step


def test_lidar_returns_land_on_the_walls(rrd):
    """Each step's ``world/lidar`` points, in the world view's pixels, lie on the true map's walls."""
    from rerun.chunk import RrdReader

    from fireugv.sim.mapfile import load_map

    walls = (
        load_map(ROOT / "maps/train/corridor_a.yaml").occupancy[::-1].astype(np.uint8)
    )  # north up
    near = cv2.dilate(walls, np.ones((5, 5), np.uint8)).astype(bool)  # within 2 px (0.1 m)
    reader = RrdReader(rrd)
    scans = {}
    for chunk in reader.stream(store=reader.recordings()[0]):
        if chunk.entity_path.lstrip("/") == "world/lidar":
            batch = chunk.to_record_batch()
            steps = batch.column("step").cast("int64").to_pylist()
            scans.update(zip(steps, batch.column("Points2D:positions").to_pylist()))
    assert sorted(scans) == list(range(N_STEPS + 1))
    for step, points in scans.items():
        col, row = np.floor(np.array(points)).astype(int).T
        assert len(col) > 100, step  # 180 beams, few lost
        assert near[row.clip(0, near.shape[0] - 1), col.clip(0, near.shape[1] - 1)].mean() > 0.9


def test_null_recorder_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    recorder = make_recorder(None)
    assert isinstance(recorder, NullRecorder)
    record_episode(recorder)
    assert list(tmp_path.iterdir()) == []


def test_replay_missing_file_names_it(tmp_path):
    missing = tmp_path / "nope.rrd"
    with pytest.raises(FireUGVError, match="nope.rrd"):
        replay(missing)
    not_rrd = tmp_path / "episode.txt"
    not_rrd.write_text("x")
    with pytest.raises(FireUGVError, match="episode.txt"):
        replay(not_rrd)


def test_replay_headless_prints_the_viewer_command(rrd, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert replay(rrd) == 0
    out = capsys.readouterr().out
    assert f"rerun {rrd}" in out
    assert "maps/true" in out
