"""Bad input on the command line: a clear message naming what is wrong and a non-zero exit code,
never a hang or a traceback. Each case runs the CLI entry (``fireugv.cli.main``) in this process, so
a traceback would fail the test as an exception; the pool cases run it as a subprocess with a
timeout, since a hang is what they guard against."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
import yaml
from conftest import DATA, ROOT, corridor

from fireugv.cli import main

MAP = str(DATA / "box_room.yaml")


def fails(argv: list[str], capsys, *needles: str, code: int = 2) -> str:
    """Run ``fireugv ARGV``; assert it exits ``code`` and that its output names every needle."""
    rc = main([str(a) for a in argv])
    out = capsys.readouterr()
    text = out.err + out.out
    assert rc == code, text
    for needle in needles:
        assert needle in text, text
    assert "Traceback" not in text, text
    return text


@pytest.fixture
def maps(tmp_path):
    """A folder with one small valid map."""
    d = tmp_path / "maps"
    d.mkdir()
    (d / "corridor.yaml").write_text(yaml.safe_dump(corridor()))
    return d


@pytest.fixture
def bad_maps(tmp_path):
    """Folders with a map that is not YAML, and with one whose field is wrong."""
    syntax, field = tmp_path / "syntax", tmp_path / "field"
    syntax.mkdir()
    field.mkdir()
    (syntax / "broken.yaml").write_text("walls: [[0, 0], [1\n")
    data = corridor(spawn_zones=[{"center": [1.5, 1.5], "size": [1.0, -1.0]}])
    (field / "negative.yaml").write_text(yaml.safe_dump(data))
    return syntax, field


def checkpoint(path, training: bool = False, net_hidden: int | None = None, **fields):
    """A fireugv checkpoint of ``RunConfig`` with ``fields`` (nested dicts) changed: a policy file
    (best.pt), or with ``training`` one with the training state too (checkpoints/last.pt); with
    ``net_hidden`` its weights are of another network than its config's."""
    import dataclasses

    import torch

    from fireugv.agent.policy import FORMAT, build_network
    from fireugv.config import RunConfig, override, to_dict

    cfg = override(RunConfig(), fields)
    dqn = cfg.dqn if net_hidden is None else dataclasses.replace(cfg.dqn, hidden=net_hidden)
    net = build_network(dqn, cfg.env.observation)
    ck = {"format": FORMAT, "net": net.state_dict(), "config": to_dict(cfg), "step": 0}
    if training:
        ck |= {"learner": {}, "episodes": 0, "restarts": 0, "recent": [], "rng": {},
               "replay_file": None}  # fmt: skip
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.save(ck, path)
    return path


def preset(tmp_path, name: str = "tiny", **train) -> str:
    """A run preset training on ``train['maps']`` without periodic evaluation."""
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump({"train": {"eval_every": 0} | train}))
    return str(path)


def cli(*argv: str, timeout: float = 120) -> subprocess.CompletedProcess:
    env = os.environ | {"PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "fireugv.cli", *argv], capture_output=True,
                          text=True, timeout=timeout, cwd=ROOT, env=env)  # fmt: skip


# ---------------------------------------------------------------------- the command line itself
def test_version_and_an_example_in_every_subcommands_help(capsys):
    from fireugv import __version__

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"fireugv {__version__}"
    for argv in (["maps"], ["maps", "check"], ["maps", "show"], ["maps", "generate"], ["demo"],
                 ["evaluate"], ["train"], ["ablate"], ["replay"], ["bench"]):  # fmt: skip
        assert main([*argv, "--help"]) == 0
        text = capsys.readouterr().out
        assert "example:\n  fireugv " + argv[0] in text, text
    main(["train", "--help"])
    assert "default: configs/main.yaml" in " ".join(capsys.readouterr().out.split())


def test_unknown_command_and_option(capsys):
    fails(["fly"], capsys, "invalid choice: 'fly'")
    fails(["evaluate", "--policy", "astar", "--episdoes", "3"], capsys, "unrecognized arguments")


# ---------------------------------------------------------------------- evaluate
@pytest.mark.parametrize("flag, value, expected", [
    ("--episodes", "0", "expected a positive integer, got 0"),
    ("--episodes", "-3", "expected a positive integer, got -3"),
    ("--workers", "0", "expected a positive integer, got 0"),
    ("--max-steps", "0", "expected a positive integer, got 0"),
    ("--seed", "-1", "expected an integer >= 0, got -1"),
    ("--record", "-2", "expected an integer >= 0, got -2"),
    ("--carts", "-1", "expected an integer >= 0, got -1"),
    ("--smoke", "-0.5", "expected a number >= 0, got -0.5"),
    ("--episodes", "ten", "invalid positive_int value: 'ten'"),
])  # fmt: skip
def test_evaluate_counts_out_of_range(flag, value, expected, tmp_path, capsys):
    argv = ["evaluate", "--policy", "astar", "--maps", MAP, "--out", tmp_path / "ev", flag, value]
    fails(argv, capsys, f"argument {flag}: {expected}")
    assert not (tmp_path / "ev").exists()


def test_evaluate_missing_and_empty_maps(tmp_path, capsys):
    ev = ["evaluate", "--policy", "astar", "--episodes", "1", "--out", tmp_path / "ev"]
    fails(
        [*ev, "--maps", tmp_path / "nope"], capsys, f"--maps {tmp_path / 'nope'}: no such map file"
    )
    (tmp_path / "empty").mkdir()
    fails([*ev, "--maps", tmp_path / "empty"], capsys, "a folder with no map files (*.yaml)")
    assert not (tmp_path / "ev").exists()


def test_evaluate_malformed_maps(bad_maps, tmp_path, capsys):
    syntax, field = bad_maps
    ev = ["evaluate", "--policy", "astar", "--episodes", "1", "--out", tmp_path / "ev"]
    fails([*ev, "--maps", syntax], capsys, "broken.yaml: not valid YAML")
    fails([*ev, "--maps", field], capsys, "negative.yaml: spawn_zones[0].size: expected sizes > 0")


def test_evaluate_policies_that_do_not_exist(maps, tmp_path, capsys):
    ev = ["evaluate", "--maps", maps, "--episodes", "1", "--out", tmp_path / "ev"]
    fails([*ev, "--policy", "greedy"], capsys, "--policy 'greedy': expected one of astar")
    fails([*ev, "--policy", tmp_path / "x.pt"], capsys, "x.pt: checkpoint not found")
    fails([*ev, "--policy", tmp_path], capsys, "a folder; pass a checkpoint in it")
    fails([*ev, "--policy", tmp_path / "h.yaml"], capsys, "h.yaml: file not found")
    (tmp_path / "h.yaml").write_text("nope: 1\n")
    fails([*ev, "--policy", tmp_path / "h.yaml"], capsys, "h.yaml", "nope: unknown field")
    fails([*ev, "--policy", "astar", "--vs", "astar"], capsys, "the same policy as --policy")


def test_evaluate_files_that_are_not_fireugv_checkpoints(maps, tmp_path, capsys):
    import numpy as np
    import torch

    ev = ["evaluate", "--maps", maps, "--episodes", "1", "--out", tmp_path / "ev"]
    (tmp_path / "random.pt").write_bytes(os.urandom(256))
    fails([*ev, "--policy", tmp_path / "random.pt"], capsys, "random.pt: not a torch checkpoint")
    np.savez(tmp_path / "replay.npz", a=np.zeros(3))
    os.replace(tmp_path / "replay.npz", tmp_path / "replay.pt")
    fails([*ev, "--policy", tmp_path / "replay.pt"], capsys, "replay.pt: not a readable torch")
    torch.save({"weights": 1}, tmp_path / "other.pt")
    fails(
        [*ev, "--policy", tmp_path / "other.pt"], capsys, "other.pt: not a fireugv DQN checkpoint"
    )


def test_evaluate_checkpoints_of_another_config(maps, tmp_path, capsys):
    ev = ["evaluate", "--maps", maps, "--episodes", "1", "--workers", "1", "--out", tmp_path / "ev"]
    odd = checkpoint(tmp_path / "odd.pt", net_hidden=64)
    fails(
        [*ev, "--policy", odd], capsys, "odd.pt: the weights do not fit the network of its config"
    )
    a = checkpoint(tmp_path / "a" / "best.pt")
    b = checkpoint(tmp_path / "b" / "best.pt", env={"perception": {"mode": "thermal_only"}})
    fails([*ev, "--policy", a, "--vs", b], capsys, "trained in another env", "env.perception")


def test_evaluate_out_is_a_file(maps, tmp_path, capsys):
    (tmp_path / "taken").write_text("")
    argv = ["evaluate", "--policy", "astar", "--maps", maps, "--out", tmp_path / "taken"]
    fails(argv, capsys, "--out", "taken: exists and is not a folder")


def test_evaluate_missing_maps_with_two_workers_ends_instead_of_hanging(tmp_path):
    out = cli("evaluate", "--policy", "astar", "--maps", str(tmp_path / "nope"), "--episodes", "1",
              "--workers", "2", "--out", str(tmp_path / "ev"), timeout=60)  # fmt: skip
    assert out.returncode == 2, out.stderr
    assert "--maps" in out.stderr and "no such map file or folder" in out.stderr
    assert "Traceback" not in out.stderr


def test_a_worker_that_raises_ends_the_pool_with_its_message(maps, tmp_path):
    """A checkpoint whose env only a worker builds (its detector mode is unknown): the parent gets
    the worker's error and exits, the other worker stopped, within the timeout."""
    bad = checkpoint(tmp_path / "bad.pt", env={"perception": {"mode": "sonar"}})
    out = cli("evaluate", "--policy", str(bad), "--maps", str(maps), "--episodes", "2",
              "--workers", "2", "--max-steps", "2", "--out", str(tmp_path / "ev"), timeout=90)  # fmt: skip
    assert out.returncode == 2, out.stderr
    assert "bad.pt episode" in out.stderr and "perception.mode" in out.stderr, out.stderr
    assert "'sonar'" in out.stderr and "Traceback" not in out.stderr


def test_process_pool_turns_a_dead_or_raising_worker_into_a_failure():
    from fireugv.executors import Failure, ProcessPool
    from fireugv.sim.mapfile import load_map

    got = dict(ProcessPool(2).map(os._exit, [3, 4, 5]))  # every worker dies: replaced, no hang
    assert {j: v.error for j, v in got.items()} == {
        j: f"its worker process died (exit code {j})" for j in (3, 4, 5)
    }
    # MapError does not unpickle (multiprocessing.Pool hangs on it): here it is a Failure
    got = dict(ProcessPool(1).map(load_map, ["nope.yaml", MAP]))
    assert (
        isinstance(got["nope.yaml"], Failure)
        and got["nope.yaml"].error == "nope.yaml: file not found"
    )
    assert got[MAP].name == "box_room"  # the same worker goes on with the next job


# ---------------------------------------------------------------------- train
@pytest.mark.parametrize("flag, value, expected", [
    ("--steps", "0", "expected a positive integer, got 0"),
    ("--steps", "-5", "expected a positive integer, got -5"),
    ("--n-envs", "0", "expected a positive integer, got 0"),
    ("--actors", "0", "expected a positive integer, got 0"),
    ("--eval-every", "-1", "expected an integer >= 0, got -1"),
    ("--seed", "-1", "expected an integer >= 0, got -1"),
])  # fmt: skip
def test_train_counts_out_of_range(flag, value, expected, tmp_path, capsys):
    fails(["train", "--out", tmp_path / "run", flag, value], capsys, f"argument {flag}: {expected}")
    assert not (tmp_path / "run").exists()


def test_train_default_config_is_main_yaml_from_the_repository_root(tmp_path, monkeypatch, capsys):
    from fireugv.cli import default_config

    monkeypatch.chdir(ROOT)
    assert default_config().as_posix() == "configs/main.yaml"
    monkeypatch.chdir(tmp_path)
    fails(["train", "--steps", "10", "--out", tmp_path / "run"], capsys,
          "the default configs/main.yaml is not in the current folder", "repository root")  # fmt: skip
    assert not (tmp_path / "run").exists()


def test_train_configs_missing_malformed_or_of_another_kind(tmp_path, capsys):
    run = ["train", "--steps", "10", "--out", tmp_path / "run", "--config"]
    fails([*run, tmp_path / "nope.yaml"], capsys, "nope.yaml: file not found")
    (tmp_path / "broken.yaml").write_text("train: {steps: [1\n")
    fails([*run, tmp_path / "broken.yaml"], capsys, "broken.yaml: not valid YAML")
    fails([*run, MAP], capsys, "box_room.yaml.name: unknown field")  # a map is no run preset
    neg = preset(tmp_path, "neg", maps=MAP, n_envs=-2)
    fails([*run, neg], capsys, "train.n_envs: expected a positive integer, got -2")


def test_train_maps_missing_or_empty(tmp_path, capsys):
    run = ["train", "--steps", "10", "--out", tmp_path / "run", "--config"]
    fails([*run, preset(tmp_path, maps=str(tmp_path / "nope"))], capsys, "tiny.yaml: train.maps",
          "no such map file or folder")  # fmt: skip
    (tmp_path / "empty").mkdir()
    fails([*run, preset(tmp_path, maps=str(tmp_path / "empty"))], capsys,
          "train.maps", "a folder with no map files")  # fmt: skip
    cfg = preset(tmp_path, maps=MAP, eval_every=10, eval_maps=str(tmp_path / "empty"))
    fails([*run, cfg], capsys, "train.eval_maps", "a folder with no map files")
    assert not (tmp_path / "run").exists()


def test_train_resume_from_a_checkpoint_of_another_kind(maps, tmp_path, capsys):
    cfg = preset(tmp_path, maps=str(maps))
    run = tmp_path / "run"
    argv = ["train", "--config", cfg, "--steps", "10", "--out", run, "--resume"]
    checkpoint(run / "checkpoints" / "last.pt")  # a best.pt copied over last.pt
    fails(
        argv, capsys, "--resume", "last.pt: a policy file (like best.pt), not a training checkpoint"
    )
    (run / "checkpoints" / "last.pt").write_bytes(os.urandom(64))
    fails(argv, capsys, "last.pt: not a torch checkpoint")
    checkpoint(run / "checkpoints" / "last.pt", training=True)  # of RunConfig()'s defaults
    fails(argv, capsys, "was trained with another config", "train.maps")
    fails(argv[:-1], capsys, "holds a run already", "pass --resume")


def test_train_out_is_a_file(maps, tmp_path, capsys):
    (tmp_path / "taken").write_text("")
    argv = ["train", "--config", preset(tmp_path, maps=str(maps)), "--out", tmp_path / "taken"]
    fails(argv, capsys, "--out", "taken: exists and is not a folder")


# ---------------------------------------------------------------------- ablate
@pytest.mark.parametrize("flag, value, expected", [
    ("--seeds", "-1", "expected an integer >= 0, got -1"),
    ("--parallel", "0", "expected a positive integer, got 0"),
    ("--steps", "0", "expected a positive integer, got 0"),
    ("--eval-episodes", "0", "expected a positive integer, got 0"),
    ("--eval-seed", "-2", "expected an integer >= 0, got -2"),
])  # fmt: skip
def test_ablate_counts_out_of_range(flag, value, expected, tmp_path, capsys):
    argv = ["ablate", "--configs", "configs/paper.yaml", "--out", tmp_path / "grid", flag, value]
    fails(argv, capsys, f"argument {flag}: {expected}")
    assert not (tmp_path / "grid").exists()


def test_ablate_bad_presets_and_eval_maps_fail_before_any_training(maps, tmp_path, capsys):
    grid = tmp_path / "grid"
    argv = ["ablate", "--seeds", "0", "--out", grid, "--configs"]
    fails([*argv, tmp_path / "nope.yaml"], capsys, "nope.yaml: file not found")
    cfg = preset(tmp_path, maps=str(maps))
    fails([*argv, cfg, "--eval-maps", tmp_path / "nope"], capsys, "--eval-maps", "no such map file")
    fails([*argv, cfg, cfg], capsys, "two presets share the name 'tiny'")
    fails([*argv, cfg, "--seeds", "1", "1"], capsys, "expected distinct seeds")
    assert not grid.exists()
    (tmp_path / "taken").write_text("")
    fails(["ablate", "--configs", cfg, "--out", tmp_path / "taken"], capsys, "not a folder")


def test_ablate_run_whose_last_pt_is_a_policy_file_is_refused(maps, tmp_path, capsys):
    grid = tmp_path / "grid"
    checkpoint(grid / "tiny_s0" / "checkpoints" / "last.pt")
    argv = ["ablate", "--configs", preset(tmp_path, maps=str(maps)), "--seeds", "0", "--out", grid]
    fails(argv, capsys, "not a training checkpoint", "failed: tiny_s0", code=1)


# ---------------------------------------------------------------------- replay, maps, demo, bench
def test_replay_missing_wrong_suffix_or_not_a_recording(tmp_path, capsys):
    fails(["replay", tmp_path / "nope.rrd"], capsys, "nope.rrd: no such recording")
    fails(["replay", MAP], capsys, "expected a Rerun .rrd file, got suffix '.yaml'")
    (tmp_path / "junk.rrd").write_bytes(os.urandom(64))
    fails(["replay", tmp_path / "junk.rrd"], capsys, "junk.rrd: not a readable Rerun recording")


def test_maps_check_empty_folder_and_radius(bad_maps, tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    fails(["maps", "check", tmp_path / "empty"], capsys, "a folder with no map files", code=1)
    fails(["maps", "check", bad_maps[0]], capsys, "FAIL", "broken.yaml: not valid YAML", code=1)
    fails(["maps", "check", MAP, "--robot-radius", "0"], capsys, "expected a number > 0, got 0")


def test_maps_show_and_generate(bad_maps, tmp_path, capsys):
    png = tmp_path / "m.png"
    fails(
        ["maps", "show", tmp_path / "nope.yaml", "--out", png], capsys, "nope.yaml: file not found"
    )
    fails(["maps", "show", bad_maps[1] / "negative.yaml", "--out", png], capsys,
          "spawn_zones[0].size")  # fmt: skip
    gen = ["maps", "generate", "--out", tmp_path / "g.yaml", "--kind"]
    fails([*gen, "volcano"], capsys, "unknown map kind 'volcano'")
    fails([*gen, "rooms", "--seed", "-1"], capsys, "argument --seed: expected an integer >= 0")
    assert not png.exists()


def test_demo_bad_steps_seed_map_and_out(bad_maps, tmp_path, capsys):
    demo = ["demo", "--out", tmp_path / "demo"]
    fails([*demo, "--steps", "0"], capsys, "argument --steps: expected a positive integer, got 0")
    fails([*demo, "--seed", "-4"], capsys, "argument --seed: expected an integer >= 0, got -4")
    fails([*demo, "--map", tmp_path / "nope.yaml"], capsys, "nope.yaml: file not found")
    fails([*demo, "--map", bad_maps[0] / "broken.yaml"], capsys, "not valid YAML")
    (tmp_path / "taken").write_text("")
    fails(["demo", "--out", tmp_path / "taken"], capsys, "taken: exists and is not a folder")


def test_bench_unknown_benchmark_or_argument(capsys):
    fails(["bench", "teleport"], capsys, "invalid choice: 'teleport'")
    fails(["bench", "world", "--frobnicate"], capsys, "unrecognized arguments: --frobnicate")


def test_cli_sweep_writes_its_table(tmp_path):
    import runpy

    sweep = runpy.run_path(str(ROOT / "experiments" / "diagnostics" / "cli_sweep.py"))
    rows = sweep["run"](out=tmp_path / "sweep.md", timeout=60, only="replay")
    assert len(rows) == 3 and all(r["ok"] for r in rows), rows
    text = (tmp_path / "sweep.md").read_text()
    assert (
        "| `fireugv replay junk.rrd` | random bytes named .rrd | error: junk.rrd: not a readable"
        in text
    )
