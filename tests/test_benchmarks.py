"""Benchmarks run end to end on tiny budgets (numbers are not asserted: these machines are noisy)."""

from __future__ import annotations

import json
import os
import sys

import numpy as np
import pytest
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


def test_bench_env_runs_small(tmp_path):
    import bench_env

    res = bench_env.run(maps=ROOT / "maps" / "train" / "corridor_a.yaml", steps=4, repeats=1,
                        pin=False, baseline="HEAD", thermal_views=2)  # fmt: skip
    for impl in ("current", "baseline"):
        for name in ("full", "ground_truth_pose", "fusion_none", "vector_2_workers"):
            assert res["rows"][impl][name]["steps_per_s"] > 0
    assert res["rows"]["current"]["full_thermal_rgb"]["steps_per_s"] > 0
    stages = dict(res["profiles"]["current"]["rows"])
    for stage in ("world.step", "lidar read", "pose update (kiss-icp)", "camera read (RGB-D)",
                  "thermal read", "registration", "detector", "heat-grid update"):  # fmt: skip
        assert stages[stage] > 0, stage
    assert 0 <= res["thermal_rgb"]["other_body"] < 0.1
    assert "| (a) full perception" in bench_env.table(res)
    out, md = tmp_path / "b.json", tmp_path / "b.md"
    bench_env.main(["--maps", str(DATA / "box_room.yaml"), "--steps", "3", "--repeats", "1",
                    "--no-vector", "--thermal-views", "0", "--all-cores", "--json", str(out),
                    "--out", str(md)])  # fmt: skip
    assert json.loads(out.read_text())["steps"] == 3
    assert "| (b) ground-truth pose (oracle) |" in md.read_text()


def test_bench_agent_runs_quick(tmp_path):
    import bench_agent

    quick = {k: v for k, v in bench_agent.QUICK.items() if not k.startswith(("sb3", "eval"))}
    res = bench_agent.run(parts=("learner", "train"), **quick)
    rows = res["learner"]["variants"]
    assert rows["compile"] == {"skipped": "--no-compile"}
    for name in ("fp32", "bf16 (default)", "channels_last", "threads 2", "unfused Adam*"):
        assert rows[name]["updates_per_s"] > 0
        assert abs(rows[name]["loss_first"] - rows["fp32"]["loss_first"]) < 0.05
    # ONEDNN_VERBOSE lists the kernels of an update; a bf16 one runs oneDNN only on a CPU with bf16
    # instructions (AVX-512 BF16, AMX: the project's usual machine; an AVX2 EPYC lists none)
    assert res["learner"]["onednn_fp32"] or res["learner"]["onednn_bf16"]
    if {"avx512_bf16", "amx_bf16"} & set(res["cpu"]["flags"]):
        assert res["learner"]["onednn_bf16"], "ONEDNN_VERBOSE listed the kernels of a bf16 update"
    (run,) = res["train"]
    assert run["steps"] >= quick["train_steps"] and run["updates"] > 0
    assert run["learning_steps_per_s"] > 0 and run["protocol_minutes"] > 0
    text = bench_agent.table(res)
    assert "| bf16 (default) |" in text and "| fireugv per, 1 worker(s) |" in text
    out = tmp_path / "b.json"
    bench_agent.main(
        ["--quick", "--parts", "replay", "--json", str(out), "--out", str(tmp_path / "b.md")]
    )
    replay = json.loads(out.read_text())["replay"]
    assert replay["per"]["ready"] > 0 and replay["uniform"]["update_priorities_us"] >= 0
    assert replay["per"]["nbytes"] > replay["per"]["capacity"] * 2 * 64 * 64
    assert "| per |" in (tmp_path / "b.md").read_text()


def test_bench_agent_sb3_side(tmp_path):
    pytest.importorskip("stable_baselines3")
    import bench_agent
    import gymnasium as gym

    from fireugv.agent.networks import QNetwork

    env = bench_agent.make_sb3_env(str(ROOT / "maps" / "val"), max_steps=5)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    assert env.observation_space["grid"] == gym.spaces.Box(0, 255, (2, 64, 64), np.uint8)
    env.close()
    run = bench_agent.sb3_speed(48, 24, 1, 0, tmp_path)
    assert run["steps"] == 48 and run["updates"] > 0
    assert run["replay_nbytes"] > 2 * run["buffer_size"] * 2 * 64 * 64, "obs and next_obs stored"
    policy = bench_agent.SB3Policy(run["path"])
    ours = sum(p.numel() for p in QNetwork().parameters())
    assert sum(p.numel() for p in policy.model.q_net.parameters()) == ours, "the same network"
    ep = bench_agent.eval_episode({"name": "sb3", "kind": "sb3", "path": run["path"],
                                   "maps": str(ROOT / "maps" / "val"), "map": "cross_a", "seed": 1,
                                   "max_steps": 3})  # fmt: skip
    assert ep["steps"] == 3 and not ep["ext_success"]


def test_bench_channels_runs_small(tmp_path):
    import bench_channels

    assert bench_channels.main(["--maps", str(ROOT / "maps" / "val" / "z_corridor_a.yaml"),
                                "--steps", "4", "--capacity", "64", "--json", str(tmp_path / "c.json")]) == 0  # fmt: skip
    res = json.loads((tmp_path / "c.json").read_text())
    rows = {r["set"]: r for r in res["rows"]}
    assert rows["paper"]["channels"] == 2 and rows["coarse+search"]["channels"] == 6
    assert rows["coarse+search"]["vector"] == 8 and all(r["observe_ms"] > 0 for r in rows.values())
    assert rows["coarse+search"]["replay_gb"] > rows["paper"]["replay_gb"] > 0


def test_bench_searcher_runs_small(tmp_path):
    import bench_searcher

    res = bench_searcher.run(
        maps=str(ROOT / "maps" / "val" / "z_corridor_a.yaml"), episodes=1, steps=6
    )
    for p in bench_searcher.POLICIES:
        r = res["policies"][p]
        assert r["steps"] == 6 and r["act_ms_p99"] >= r["act_ms_median"] >= 0.0
    assert res["policies"]["astar_paper"]["speed_vs_astar_paper"] == 1.0
    assert res["policies"]["astar"]["speed_vs_astar_paper"] > 0.0
    assert "| astar_viewpoint | 6 |" in bench_searcher.table(res)


def test_bench_agent_profiles_each_layout_and_device_check_reports_the_cpu(tmp_path):
    import subprocess

    import bench_agent

    res = bench_agent.run(
        parts=("profile",), profile_steps=160, profile_learning_starts=60, profile_rounds=1
    )
    assert set(res["profile"]) == set(bench_agent.LAYOUTS)
    for r in res["profile"].values():
        assert r["steps_per_s"] > 0 and r["env_ms"] > 0 and r["learn_ms_per_update"] > 0
        assert r["bound_steps_per_s"] > 0 and r["vs_bound"] > 0
        assert not os.path.exists("/proc/stat") or 0.0 < r["cpu_busy"] <= 1.0
    text = bench_agent.table(res)
    assert "| learner thread, a worker per env |" in text and "bound / steps/s" in text
    out = subprocess.run(["bash", str(ROOT / "benchmarks" / "device_check.sh"), "1000", str(tmp_path / "dc")],
                         cwd=ROOT, capture_output=True, text=True, timeout=600,
                         env={**__import__("os").environ, "N_ENVS": "1"})  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "| cpu |" in out.stdout, out.stdout
