"""Benchmarks run end to end on tiny budgets (numbers are not asserted: these machines are noisy)."""

from __future__ import annotations

import json
import sys

from conftest import DATA, ROOT

sys.path.insert(0, str(ROOT / "benchmarks"))


def test_bench_world_runs_small(tmp_path):
    import bench_world

    res = bench_world.run(maps=DATA / "box_room.yaml", steps=12, pin=False, ros_maps=((200, 0.05),))
    row = res["per_map"]["box_room"]
    for part in (
        "world_step",
        "lidar",
        "rgbd_camera",
        "thermal_camera",
        "odometry",
        "step_all_sensors",
    ):
        assert row[part]["ms"] > 0
    assert row["lidar"]["pybullet_calls"] == 1.0, "one rayTestBatch per scan"
    assert row["rgbd_camera"]["pybullet_calls"] == 1.0, "one render per frame"
    assert row["step_all_sensors"]["overhead"] >= 1.0
    assert res["ros_maps"][0]["wall_boxes"] > 0
    assert "| world_step |" in bench_world.table(res)
    out = tmp_path / "b.json"
    bench_world.main(
        [
            "--maps",
            str(DATA / "box_room.yaml"),
            "--steps",
            "6",
            "--json",
            str(out),
            "--all-cores",
            "--no-ros",
        ]
    )
    assert json.loads(out.read_text())["steps"] == 6


def test_bench_fusion_runs_small(tmp_path):
    import bench_fusion

    res = bench_fusion.run(maps=ROOT / "maps" / "train" / "corridor_a.yaml", views=6, png=tmp_path)
    rows = {(r["mode"], r["fires"], r["air"]): r for r in res["rows"]}
    assert ("fused", "fires as drawn", "heavy smoke") in rows
    assert rows[("none", "fires as drawn", "clear")]["frame_recall"] == 0.0
    assert "| fused |" in bench_fusion.table(res)
    assert res["png"] == str(tmp_path), (
        "a smoky frame with a fire and a heat source in view was found"
    )
    assert sorted(p.name for p in tmp_path.glob("*.png")) == [
        f"fusion_{m}.png" for m in sorted(bench_fusion.MODES)
    ]
