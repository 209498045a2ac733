"""CLI smoke tests with tiny budgets."""

from __future__ import annotations

import subprocess
import sys

import pytest
import torch
import yaml
from conftest import DATA, corridor

from fireugv.cli import main


def test_help_explains_every_command():
    for argv in (
        ["--help"],
        ["maps", "--help"],
        ["maps", "check", "--help"],
        ["demo", "--help"],
        ["bench", "--help"],
        ["replay", "--help"],
        ["train", "--help"],
        ["evaluate", "--help"],
    ):
        out = subprocess.run(
            [sys.executable, "-m", "fireugv.cli", *argv], capture_output=True, text=True
        )
        assert out.returncode == 0, out.stderr
        assert "usage: fireugv" in out.stdout


def test_maps_check_good_and_bad(tmp_path, capsys):
    good = DATA / "box_room.yaml"
    bad = tmp_path / "bad.yaml"
    data = corridor(spawn_zones=[{"center": [1.5, 1.5], "size": [1.0, -1.0]}])
    bad.write_text(yaml.safe_dump(data))
    assert main(["maps", "check", str(good)]) == 0
    assert "ok" in capsys.readouterr().out
    assert main(["maps", "check", str(good), str(bad)]) == 1
    out = capsys.readouterr().out
    assert f"FAIL {bad}: spawn_zones[0].size: expected sizes > 0" in out


def test_maps_check_missing_file_names_it(tmp_path, capsys):
    assert main(["maps", "check", str(tmp_path / "missing.yaml")]) == 1
    assert "missing.yaml: file not found" in capsys.readouterr().out


def test_demo_runs_and_writes_pngs(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "demo"
    assert (
        main(["demo", "--map", str(DATA / "box_room.yaml"), "--steps", "30", "--out", str(out)])
        == 0
    )
    text = capsys.readouterr().out
    assert "| map | seed | steps |" in text
    for name in ("trajectory.png", "frames.png"):
        png = out / name
        assert png.stat().st_size > 5000 and png.read_bytes()[:4] == b"\x89PNG"


def test_scripted_driver_puts_out_a_fire_in_view():
    import numpy as np
    from conftest import make_map

    from fireugv.config import SimConfig
    from fireugv.demo import ScriptedDriver
    from fireugv.geometry import Pose2
    from fireugv.sim.sensors import Lidar2D, ThermalCamera
    from fireugv.sim.world import World

    cfg = SimConfig()
    w = World(make_map(corridor()), cfg)
    w.reset(seed=0)
    w.set_fires(np.array([[8.0, 1.5]]), np.array([0.3]), np.array([0.6]))
    w.place_robot(Pose2(2.0, 1.2, 0.3))
    lidar, thermal = Lidar2D(cfg.lidar), ThermalCamera(cfg.thermal)
    lidar.reset(w)
    thermal.reset(w)
    driver = ScriptedDriver(np.random.default_rng(0))
    for _ in range(120):
        t = w.step(driver.act(lidar.read(w), thermal.read(w)))
        if t.fires.n_burning == 0:
            break
    assert t.fires.n_burning == 0 and t.step < 120
    w.close()


def test_train_then_evaluate_the_checkpoint_against_astar(tmp_path, capsys):
    from test_train import TINY_MAP

    maps = tmp_path / "maps"
    maps.mkdir()
    (maps / "tiny.yaml").write_text(yaml.safe_dump(TINY_MAP))
    cfg = tmp_path / "tiny.yaml"
    cfg.write_text(yaml.safe_dump({
        "env": {"max_steps": 20, "mapping": {"pose": "ground_truth"}},
        "replay": {"capacity": 500}, "dqn": {"batch_size": 8},
        "train": {"maps": str(maps), "learning_starts": 20, "log_every": 20, "checkpoint_every": 40},
    }))  # fmt: skip
    run = tmp_path / "run"
    argv = ["train", "--config", str(cfg), "--steps", "40", "--out", str(run), "--n-envs", "1",
            "--eval-every", "0"]  # fmt: skip
    assert main(argv) == 0
    assert main(argv) == 2  # the run exists: refused without --resume, nothing overwritten
    assert "pass --resume" in capsys.readouterr().err
    assert main([*argv[:4], "60", *argv[5:], "--resume"]) == 0
    if not torch.cuda.is_available():  # a GPU this machine lacks: refused before any work
        assert main([*argv[:6], str(tmp_path / "gpu_run"), *argv[7:], "--device", "cuda"]) == 2
        assert "sees no CUDA GPU" in capsys.readouterr().err
        assert not (tmp_path / "gpu_run").exists()
    ev = tmp_path / "ev"
    assert main(["evaluate", "--policy", str(run / "checkpoints" / "last.pt"), "--vs", "astar",
                 "--maps", str(maps), "--episodes", "1", "--workers", "1", "--out", str(ev),
                 "--max-steps", "20"]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "env config from" in out and "| astar |" in out and "last.pt |" in out, out
    assert (ev / "results.json").is_file()
