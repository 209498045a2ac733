"""The experiment scripts end to end on tiny runs: ship a policy chosen on a val set, then the main
result, an ablation and the robustness conditions into main.json and tables.md."""

from __future__ import annotations

import json
import math
import re
import runpy
import sys

import numpy as np
import pytest
import yaml
from conftest import ROOT
from test_ablate import preset
from test_train import TINY_MAP

from fireugv.agent.policy import DQNPolicy
from fireugv.cli import main as cli


def script(name: str, *args: str, monkeypatch) -> int:
    monkeypatch.setattr(sys, "argv", [name, *args])
    with pytest.raises(SystemExit) as e:
        runpy.run_path(str(ROOT / "experiments" / name), run_name="__main__")
    return e.value.code


def test_ship_then_main_result_with_an_ablation_and_robustness(tmp_path, monkeypatch):
    maps = tmp_path / "maps"
    maps.mkdir()
    (maps / "tiny.yaml").write_text(yaml.safe_dump(TINY_MAP))
    presets = tmp_path / "presets"
    presets.mkdir()
    main_preset = preset(presets, "main", maps, steps=60, eval_every=60, eval_episodes=1)
    no_per = preset(presets, "no_per", maps, replay="uniform")
    assert (
        cli(
            [
                "ablate",
                "--configs",
                main_preset,
                "--seeds",
                "0",
                "1",
                "--out",
                str(tmp_path / "grid"),
            ]
        )
        == 0
    )
    lidar_only = yaml.safe_load(open(preset(presets, "lidar_only", maps)))
    lidar_only["env"]["perception"] = {"mode": "none"}  # an ablation of the inputs
    (presets / "lidar_only.yaml").write_text(yaml.safe_dump(lidar_only))
    assert cli(["ablate", "--configs", no_per, str(presets / "lidar_only.yaml"), "--seeds", "0",
                "--out", str(tmp_path / "abl")]) == 0  # fmt: skip
    models = tmp_path / "models"
    # the shipped policy is never chosen on a test set
    assert (
        script(
            "ship_policy.py",
            "--grid",
            str(tmp_path / "grid"),
            "--maps",
            "maps/test",
            monkeypatch=monkeypatch,
        )
        == 2
    )
    assert script("ship_policy.py", "--grid", str(tmp_path / "grid"), "--maps", str(maps), "--episodes", "2",
                  "--workers", "1", "--out", str(models), "--work", str(tmp_path / "sel"), monkeypatch=monkeypatch) == 0  # fmt: skip
    shipped = models / "fireugv_dqn.pt"
    assert DQNPolicy(shipped).config.train.seed in (0, 1)
    assert yaml.safe_load((models / "fireugv_dqn.yaml").read_text())["train"]["steps"] == 60
    text = (models / "README.md").read_text()
    assert text.count("| `") == 4  # 2 seeds x (best.pt, final policy)
    # another preset's runs (a candidate config compared on the same maps/val episodes)
    other = tmp_path / "other"
    assert script("ship_policy.py", "--grid", str(tmp_path / "abl"), "--variant", "main", "--maps", str(maps),
                  monkeypatch=monkeypatch) == 1  # fmt: skip
    assert script("ship_policy.py", "--grid", str(tmp_path / "abl"), "--variant", "no_per", "--maps", str(maps),
                  "--episodes", "1", "--workers", "1", "--out", str(other), "--work", str(tmp_path / "sel2"),
                  monkeypatch=monkeypatch) == 0  # fmt: skip
    assert DQNPolicy(other / "fireugv_dqn.pt").config.replay.kind == "uniform"

    # the finished runs kept small for git (no checkpoints) read like the runs themselves
    kept = tmp_path / "kept"
    assert (
        script("keep_runs.py", str(tmp_path / "grid"), "--to", str(kept), monkeypatch=monkeypatch)
        == 0
    )
    for seed in (0, 1):
        run = kept / "grid" / f"main_s{seed}"
        assert (run / "best.pt").is_file() and (run / "eval.csv").is_file()
        assert not (run / "checkpoints").exists()
        assert json.loads((run / "record.json").read_text())["step"] == 60

    out = tmp_path / "results"
    out.mkdir()
    (out / "README.md").write_text("# report\n<!-- main_result.py: tables begin -->\nold\n"
                                   "<!-- main_result.py: tables end -->\nprose\n")  # fmt: skip
    args = ["--grid", str(kept / "grid"), "--ablations", str(tmp_path / "abl"), "--maps", str(maps),
            "--episodes", "2", "--workers", "1", "--out", str(out), "--shipped", str(shipped)]  # fmt: skip
    # the baseline alone first (before the runs end), in the env of the runs' preset: reused after
    assert (
        script(
            "main_result.py",
            *args,
            "--astar-only",
            "--config",
            main_preset,
            monkeypatch=monkeypatch,
        )
        == 0
    )
    early = {d: (out / "main" / d / "results.json").stat().st_mtime_ns
             for d in ("astar_map_default", "astar_lidar_only")}  # fmt: skip
    assert script("main_result.py", *args, monkeypatch=monkeypatch) == 0
    assert {d: (out / "main" / d / "results.json").stat().st_mtime_ns for d in early} == early
    res = json.loads((out / "main.json").read_text())
    assert {"dqn", "astar", "astar_paper", "astar_fallback", "no_per", "tests", "robustness", "meta"} <= set(res)
    assert res["dqn"]["episodes"] == 4 and res["dqn"]["seeds"] == [0, 1]  # both seeds pooled
    assert res["astar"]["episodes"] == 2 and res["no_per"]["episodes"] == 2
    for key in (
        "nav_success",
        "ext_success",
        "tte_mean",
        "collisions_per_episode",
        "nav_success_ci",
    ):
        assert key in res["dqn"] and key in res["astar"]  # evaluate's results.json form
    assert {"tte_t_test", "nav_success_chi2", "ext_success_chi2"} <= set(
        res["tests"]["dqn_vs_astar"]
    )
    assert set(res["robustness"]) == {"heavy_smoke", "random_doors", "more_carts"}
    assert "tte_with_failures_pct" in res["no_per"]["change_vs_dqn"]
    # A* runs on an ablation's inputs where they differ (lidar_only), not where they do not (no_per)
    assert "astar" not in res["no_per"] and res["lidar_only"]["astar"]["episodes"] == 2
    assert "nav_success_pts" in res["lidar_only"]["astar"]["change_vs_astar"]
    assert "nav_success_chi2" in res["lidar_only"]["astar"]["tests_vs_astar"]
    cfg = json.loads((out / "main" / "astar_lidar_only" / "inputs.json").read_text())["config"]
    assert cfg["perception"]["mode"] == "none"
    tables = (out / "main" / "tables.md").read_text()
    assert "DQN+PER, 2 seeds pooled" in tables and "A* baseline" in tables and "no_per" in tables
    assert "A* on lidar_only's inputs" in tables
    assert (
        "- A* on lidar_only's inputs vs A*: TTE Welch" in tables
        and "- no_per vs main DQN:" in tables
    )
    abl = tables.split("## Ablations")[1].split("##")[0]
    rows = [r for r in abl.splitlines() if r.startswith("|")]
    assert len(rows) >= 5 and len({r.count("|") for r in rows}) == 1  # every row has every column
    assert (out / "main" / "learning_curves.png").stat().st_size > 1000
    report = (out / "README.md").read_text()
    assert "old" not in report and "A* baseline" in report and report.endswith("prose\n")
    # the current code gives a stored evaluation's episodes; a changed outcome is named
    stored = out / "main" / "astar_map_default"
    assert (
        script(
            "diagnostics/same_episodes.py", str(stored), "--episodes", "2", monkeypatch=monkeypatch
        )
        == 0
    )
    eps = json.loads((stored / "episodes.json").read_text())
    eps[0]["steps"] += 1
    (stored / "episodes.json").write_text(json.dumps(eps))
    assert (
        script(
            "diagnostics/same_episodes.py", str(stored), "--episodes", "2", monkeypatch=monkeypatch
        )
        == 1
    )
    eps[0]["steps"] -= 1
    (stored / "episodes.json").write_text(json.dumps(eps))
    # a rerun reuses every evaluation whose inputs are unchanged
    stamp = {p: p.stat().st_mtime_ns for p in (out / "main").glob("*/results.json")}
    assert script("main_result.py", *args, monkeypatch=monkeypatch) == 0
    assert {p: p.stat().st_mtime_ns for p in (out / "main").glob("*/results.json")} == stamp


def test_a_record_keeps_only_a_finished_run_and_names_what_is_wrong(tmp_path):
    import shutil

    import torch
    from test_train import tiny_config

    from fireugv.errors import FireUGVError

    sys.path.insert(0, str(ROOT / "experiments"))
    from lab import keep, trained_steps

    from fireugv.train import Trainer

    maps = tmp_path / "maps"
    maps.mkdir()
    (maps / "tiny.yaml").write_text(yaml.safe_dump(TINY_MAP))
    run = tmp_path / "run"
    Trainer(
        tiny_config(str(maps), steps=80, eval_every=80, eval_episodes=1), run, progress=False
    ).run()
    assert trained_steps(run) == (80, 80)
    rec = keep(run, tmp_path / "kept")
    assert trained_steps(rec) == (80, 80)
    assert sorted(p.name for p in rec.iterdir()) == ["best.pt", "config.yaml", "eval.csv",
        "learning_curve.png", "meta.json", "record.json", "train.csv"]  # fmt: skip
    assert keep(run, rec) == rec  # a record is refreshed in place
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "notes.txt").write_text("mine")
    with pytest.raises(FireUGVError, match="notes.txt, which no record holds"):
        keep(run, tmp_path / "busy")
    short = tmp_path / "short"
    shutil.copytree(run, short)
    ck = torch.load(short / "checkpoints" / "last.pt", weights_only=True)
    torch.save({**ck, "step": 40}, short / "checkpoints" / "last.pt")
    with pytest.raises(FireUGVError, match="trained to 40 of its 80 steps"):
        keep(short, tmp_path / "k2")
    (rec / "record.json").write_text("{}")
    with pytest.raises(FireUGVError, match="record.json: not a run record"):
        trained_steps(rec)
    assert trained_steps(tmp_path / "maps") is None


def test_demo_agreement_compares_with_astar_on_replay_and_fresh_states(tmp_path, monkeypatch):
    import numpy as np
    from test_train import tiny_config

    from fireugv.train import Trainer

    mod = runpy.run_path(str(ROOT / "experiments" / "diagnostics" / "demo_agreement.py"))
    # the sums themselves, on a made-up set: A* FORWARD x3 (2 matched), SPRAY x1 (missed)
    r = mod["agreement"](np.array([0, 0, 0, 4]), np.array([0, 0, 1, 1]))
    assert r["agreement"] == 0.5 and r["states"] == 4
    assert r["per_expert_action"] == {"FORWARD": (0.667, 3), "SPRAY": (0.0, 1)}
    assert r["confusion"][0][:2] == [2, 1] and r["confusion"][4][1] == 1
    maps = tmp_path / "maps"
    maps.mkdir()
    (maps / "tiny.yaml").write_text(yaml.safe_dump(TINY_MAP))
    run = tmp_path / "run"
    Trainer(tiny_config(str(maps), steps=80, demo_fraction=1.0), run, progress=False).run()
    replay = next((run / "checkpoints").glob("replay_*.npz"))
    with pytest.raises(SystemExit, match="maps/train or maps/val"):
        mod["main"]([str(run / "checkpoints" / "last.pt"), "--maps", "maps/test"])
    with pytest.raises(SystemExit, match="'nope=1' is not FIELD=VALUE of HeuristicConfig"):
        mod["main"](
            [str(run / "checkpoints" / "last.pt"), "--maps", str(maps), "--astar", "nope=1"]
        )
    out = mod["main"]([str(run / "checkpoints" / "last.pt"), "--replay", str(replay), "--maps", str(maps),
                       "--episodes", "1", "--replay-sample", "20", "--astar", "spray_patience=0,sight=0",
                       "--json", str(tmp_path / "a.json")])  # fmt: skip
    fresh, rep = out["fresh"], out["replay"]
    assert 0 < fresh["states"] <= 30  # one A* episode: the tiny env's 30 steps, or fewer if put out
    assert rep["states"] == 20  # every transition of an all-demonstration run is one
    for r in (fresh, rep):
        assert sum(map(sum, r["confusion"])) == r["states"] and 0.0 <= r["agreement"] <= 1.0
    saved = json.loads((tmp_path / "a.json").read_text())
    assert saved["fresh"]["states"] == fresh["states"]
    assert saved["astar"]["spray_patience"] == 0 and saved["astar"]["sight"] == 0.0

    # behaviour cloning: A* states collected with the wide view, cloned from them and from the replay
    bc = runpy.run_path(str(ROOT / "experiments" / "diagnostics" / "bc_probe.py"))["main"]
    env_preset = tmp_path / "env.yaml"
    env_preset.write_text(
        yaml.safe_dump({"env": {"max_steps": 30, "mapping": {"pose": "ground_truth"}}})
    )
    states = tmp_path / "s.npz"
    with pytest.raises(SystemExit, match="maps/train or maps/val"):
        bc(["collect", "--maps", "maps/test", "--out", str(states)])
    m = bc(["collect", "--maps", str(maps), "--episodes", "2", "--seed", "0", "--config", str(env_preset),
            "--out", str(states)])["states"]  # fmt: skip
    assert 30 < m <= 60  # two episodes of at most 30 steps (one may end with the fire out)
    d = np.load(states)
    assert d["local"].shape == (m, 2, 64, 64) and d["wide"].shape == (m, 2, 64, 64)
    assert len(d["action"]) == len(d["vector"]) == m
    assert d["wide"][0, 0].mean() > d["local"][0, 0].mean(), "the wide view holds more unknown"
    res = bc(["fit", str(states), "--test", str(states), "--steps", "5", "--inputs", "local", "local+wide",
              "--shift", "0", "2"])  # fmt: skip
    assert (
        res["held_out_states"] == round(0.2 * m)
        and res["train_states"] + res["held_out_states"] == m
    )
    assert res["test_states"] == m
    assert [(r["inputs"], r["shift"]) for r in res["rows"]] == [
        ("local", 0), ("local", 2), ("local+wide", 0), ("local+wide", 2)]  # fmt: skip
    assert all(0.0 <= r[k] <= 1.0 for r in res["rows"] for k in ("train", "held_out", "test"))
    rep = bc(["fit", str(replay), "--test", str(states), "--steps", "5"])
    z = np.load(replay)
    n = int((z["ready"] & z["demo"]).sum())
    assert n >= 70  # every stored transition of an all-demonstration run is one
    assert rep["train_states"] + rep["held_out_states"] == n and rep["held_out_states"] == round(
        0.2 * n
    )
    with pytest.raises(SystemExit, match="no wide view"):
        bc(["fit", str(replay), "--test", str(states), "--steps", "5", "--inputs", "wide"])


def test_bc_probe_shift_moves_each_grid_by_at_most_its_pad():
    import numpy as np

    shift = runpy.run_path(str(ROOT / "experiments" / "diagnostics" / "bc_probe.py"))["shift"]
    g = np.arange(2 * 2 * 8 * 8, dtype=np.uint8).reshape(2, 2, 8, 8)
    rng = np.random.default_rng(0)
    assert shift(g, 0, rng) is g
    out = shift(g, 1, rng)
    assert out.shape == g.shape
    padded = np.pad(g, ((0, 0), (0, 0), (1, 1), (1, 1)), mode="edge")
    for i in range(2):
        crops = [padded[i, :, y : y + 8, x : x + 8] for y in range(3) for x in range(3)]
        assert any(np.array_equal(out[i], c) for c in crops)


def test_policy_trace_finds_when_a_fire_was_first_held_and_how_close_the_robot_got(tmp_path):
    mod = runpy.run_path(str(ROOT / "experiments" / "diagnostics" / "policy_trace.py"))
    sight = mod["fire_sighting"]
    after: list = []
    # no fire burning: nothing read from the env, nothing recorded
    assert sight(None, {"burning": 0, "step": 1}, None, after, None) is None and after == []
    assert sight(None, {"burning": 0, "step": 9}, (3, 2.0, 99, 0), after, None) == (3, 2.0, 99, 0)
    assert after == []
    maps = tmp_path / "maps"
    maps.mkdir()
    (maps / "tiny.yaml").write_text(yaml.safe_dump(TINY_MAP))
    preset = tmp_path / "env.yaml"
    preset.write_text(
        yaml.safe_dump({"env": {"max_steps": 80, "mapping": {"pose": "ground_truth"}}})
    )
    rows = mod["main"](["astar", "--config", str(preset), "--maps", str(maps), "--episodes", "1"])
    (row,) = rows
    step, d0, top, pixels = row["seen"]  # the fire 3 m ahead is in the camera's view from the start
    assert step <= 4 and 2.0 < d0 < 3.5 and 0 < top <= 255 and 0 <= pixels < 64 * 64
    assert row["info"]["reached_fire"] and min(row["after"]) < 1.0
    assert len(row["after"]) <= row["info"]["step"] - step + 1
    assert sum(row["actions"].values()) == row["info"]["step"]
    assert "heat grid held fire-level heat from step" in mod["line"](row)


def test_a_stored_evaluation_matches_only_inputs_that_behave_the_same():
    same = runpy.run_path(str(ROOT / "experiments" / "main_result.py"))["same_inputs"]
    default = {"config": {"obs": {"cue": False, "crop": "linear"}}}
    stored = {"policies": ["a"], "config": {"obs": {"crop": "linear"}}}  # before "cue" existed
    now = {"policies": ["a"], "config": {"obs": {"cue": False, "crop": "linear"}}}
    assert same(stored, now, default)  # the new option at its default: the old behaviour
    assert not same(stored, {**now, "config": {"obs": {"cue": True, "crop": "linear"}}}, default)
    assert not same(stored, {**now, "config": {"obs": {"cue": False, "crop": "max"}}}, default)
    assert not same(stored, {**now, "policies": ["b"]}, default)
    assert not same({**stored, "config": {"obs": {"crop": "linear", "gone": 1}}}, now, default)
    assert not same(stored, {**now, "config": {"obs": {"crop": "linear", "new": 0}}}, default)


def test_task_ceiling_and_searcher_experiments_run_small(tmp_path):
    sys.path.insert(0, str(ROOT / "experiments"))
    import searcher
    import task_ceiling

    maps = str(ROOT / "maps" / "val")
    rep = task_ceiling.run(sets=(maps,), episodes=(3,), out=tmp_path / "ceiling", workers=1,
                           max_steps=40, progress=False)  # fmt: skip
    val = rep["val"]
    assert val["episodes"] == 3 and set(val["per_map"]) == {
        "cross_a",
        "twin_halls_a",
        "z_corridor_a",
    }
    assert val["path_m_median"] > 2.0, "spawns are at least min_spawn_distance from every fire"
    assert val["misses"] == 3 - round(3 * val["ext_success"])
    assert "| val / cross_a | 1 |" in (tmp_path / "ceiling" / "README.md").read_text()
    # a miss whose least steps exceed a short limit is no fault of the oracle's
    assert val["unavoidable_misses"] >= 1
    rep = searcher.run(val_episodes=1, test_episodes=1, out=tmp_path / "s", workers=1, max_steps=5,
                       progress=False)  # fmt: skip
    assert set(rep) == {"val", "fires_val", "test", "fires_test"} and "oracle" in rep["test"]
    again = searcher.run(
        val_episodes=1,
        test_episodes=1,
        out=tmp_path / "s",
        workers=1,
        max_steps=5,
        progress=False,
        runs=("val",),
    )  # the others read back
    same = json.dumps(again["test"], sort_keys=True) == json.dumps(rep["test"], sort_keys=True)
    assert same, "a run not redone is read back as it was written (NaN TTEs included)"
    assert "## val: maps/val, 1 episodes" in (tmp_path / "s" / "README.md").read_text()


def test_camera_period_experiment_replays_one_trajectory_at_each_period(tmp_path):
    sys.path.insert(0, str(ROOT / "experiments"))
    import camera_period

    summary = camera_period.run(sets=("val",), episodes=(1,), periods=(1, 2), out=tmp_path / "cp",
                                workers=1, max_steps=60)  # fmt: skip
    first, second = summary["val"]["1"], summary["val"]["2"]
    assert first["fires"] == second["fires"] >= 1  # the same episode, the same fires
    assert first["obs_diff"] == 0.0
    assert first["delay_steps"] == 0.0 or math.isnan(first["delay_steps"])  # nan: none detected
    assert second["obs_diff"] >= 0.0
    data = json.loads((tmp_path / "cp" / "camera_period.json").read_text())
    assert data["episodes"][0]["steps"] <= 60
    assert "| 2 |" in (tmp_path / "cp" / "README.md").read_text()
    with pytest.raises(SystemExit, match="maps/train and maps/val only"):
        camera_period.run(sets=("test",), episodes=(1,), out=tmp_path / "x", workers=1)


def test_saved_demonstrations_are_each_streams_demo_rows_oldest_first_after_the_ring_wraps(
    tmp_path,
):
    sys.path.insert(0, str(ROOT / "experiments" / "diagnostics"))
    from demos import saved_demonstrations
    from test_replay import S

    from fireugv.agent.replay import make_replay

    buf = make_replay("uniform", 16, 2, grid_size=S, seed=1)  # 8 rows per sub-env: wraps at 8
    obs = (np.zeros((2, 2, S, S), np.uint8), np.zeros((2, 2), np.float32))
    for i in range(13):
        nxt = (obs[0].copy(), np.full((2, 2), float(i + 1), np.float32))
        buf.add(obs, np.array([i % 5, 4 - i % 5]), np.zeros(2), nxt, np.zeros(2, bool),
                np.zeros(2, bool), demo=np.array([True, i % 2 == 0]))  # fmt: skip
        obs = nxt
    buf.save(tmp_path / "r.npz")
    s0, s1 = saved_demonstrations(tmp_path / "r.npz")
    # sub-env 0: every step a demonstration; the ring holds steps 5..12, of which the newest is
    # not sampleable yet (ready once the stream goes on)
    assert s0["vector"][:, 0].tolist() == [float(i) for i in range(5, 12)]
    assert s0["action"].tolist() == [i % 5 for i in range(5, 12)]
    assert s0["grid"].shape == (7, 2, S, S)
    # sub-env 1: only its even steps
    assert s1["vector"][:, 0].tolist() == [6.0, 8.0, 10.0]
    assert s1["action"].tolist() == [4 - i % 5 for i in (6, 8, 10)]


def test_held_out_names_the_test_and_holdout_sets_only():
    sys.path.insert(0, str(ROOT / "experiments"))
    from lab import held_out

    for p in (
        "maps/test",
        "maps/test/",
        "maps/test/ring_a.yaml",
        "../shared/holdout",
        "/x/holdout/m.yaml",
    ):
        assert held_out(p), p
    for p in ("maps/val", "maps/train", "/tmp/pytest-of-root/test_x0/maps", "maps/tests_of_mine"):
        assert not held_out(p), p


def test_the_bc_gate_runs_end_to_end_on_a_tiny_budget(tmp_path):
    """Teacher episodes on maps/train and maps/val, one cloned network per channel set, its
    agreement and closed-loop success in the table."""
    gate = runpy.run_path(str(ROOT / "experiments" / "bc_gate.py"))
    rc = gate["main"](["--sets", "paper", "coarse+search", "--train-episodes", "1", "--val-episodes", "1",
                       "--steps", "3", "--max-steps", "25", "--workers", "1", "--dagger", "1",
                       "--out", str(tmp_path)])  # fmt: skip
    assert rc == 0
    res = json.loads((tmp_path / "gate.json").read_text())
    assert [(r["set"], r["dagger"]) for r in res["rows"]] == [
        ("paper", 0), ("paper", 1), ("coarse+search", 0), ("coarse+search", 1)]
    assert [r["train_states"] for r in res["rows"]] == [25, 50, 25, 50]  # a round adds its episodes
    assert res["settings"]["train_states"] == 25 and res["settings"]["val_states"] == 25
    for r in res["rows"]:
        assert 0.0 <= r["agreement"] <= 1.0 and 0.0 <= r["agreement_fitted"] <= 1.0
        assert r["nav"] in (0.0, 1.0) and isinstance(r["passed"], bool)
    assert res["rows"][3]["channels"][-1] == "trail" and "prev_action" in res["rows"][3]["vector"]
    text = (tmp_path / "README.md").read_text()
    assert "| coarse+search |" in text and "--dagger 1" in text and "--sets paper coarse+search" in text


def test_the_bc_gate_generates_train_kind_layouts_and_refuses_held_out_maps(tmp_path, capsys):
    gate = runpy.run_path(str(ROOT / "experiments" / "bc_gate.py"))
    folder = gate["generate_train_maps"](6, tmp_path)
    from fireugv.sim.mapfile import load_map
    from fireugv.sim.mapgen import TRAIN_KINDS

    specs = [load_map(p) for p in sorted(tmp_path.glob("*.yaml"))]
    assert folder == str(tmp_path)
    assert [s.name for s in specs] == [f"gen_{TRAIN_KINDS[i % 5]}_{i}" for i in range(6)]
    with pytest.raises(SystemExit):
        gate["main"](["--train-maps", str(ROOT / "maps" / "test"), "--out", str(tmp_path)])
    assert "--train-maps" in capsys.readouterr().err


def pair_script(*args: str, monkeypatch) -> None:
    monkeypatch.setattr(sys, "argv", ["learner_pair.py", *args])
    runpy.run_path(str(ROOT / "experiments" / "learner_pair.py"), run_name="__main__")


def test_learner_pair_trains_both_runs_and_compares_them(tmp_path, monkeypatch):
    maps = tmp_path / "maps"
    maps.mkdir()
    (maps / "tiny.yaml").write_text(yaml.safe_dump(TINY_MAP))
    config = preset(tmp_path, "tiny", maps, eval_every=30, eval_episodes=1)
    out, runs = tmp_path / "pair", tmp_path / "runs"
    args = ["--config", config, "--a-set", "learner.bf16=false", "--set", "learner.bf16=true", "--steps", "60", "--val-maps", str(maps),
            "--val-episodes", "2", "--workers", "1", "--runs", str(runs), "--out", str(out)]  # fmt: skip
    pair_script(*args, monkeypatch=monkeypatch)
    pair = json.loads((out / "pair.json").read_text())
    assert pair["set"] == ["learner.bf16=true"] and pair["a_set"] == ["learner.bf16=false"]
    assert math.isfinite(pair["ratio"]) and pair["ratio"] > 0
    assert set(pair["val"]) == set(pair["steps_per_s"]) and len(pair["val"]) == 2
    a, b = (yaml.safe_load((out / k / "config.yaml").read_text()) for k in "ab")
    assert a["learner"]["bf16"] is False and b["learner"]["bf16"] is True, "only B has the change"
    assert {k: v for k, v in a.items() if k != "learner"} == {k: v for k, v in b.items() if k != "learner"}
    assert (out / "curves.png").is_file() and "Fisher" in (out / "README.md").read_text()
    # given again, both finished runs are kept as they are (resumed at their last step)
    before = (runs / "a" / "train.csv").read_text()
    pair_script(*args, monkeypatch=monkeypatch)
    assert (runs / "a" / "train.csv").read_text() == before
    with pytest.raises(SystemExit, match="held-out"):
        pair_script(*args[:-6], "--val-maps", "maps/test", "--out", str(out), monkeypatch=monkeypatch)


def test_loop_options_reads_overrides_and_the_switch_interval():
    parse = runpy.run_path(str(ROOT / "experiments" / "diagnostics" / "loop_options.py"))["parse"]
    assert parse("learner.threads=2,train.collectors=1") == ({"learner": {"threads": 2}, "train": {"collectors": 1}}, None)
    assert parse("switch_interval=0.0005") == ({}, 0.0005)
    assert parse("learner.bf16=false,switch_interval=0.001") == ({"learner": {"bf16": False}}, 0.001)


def test_demo_cost_times_both_kinds_of_training_step(monkeypatch, capsys):
    main = runpy.run_path(str(ROOT / "experiments" / "diagnostics" / "demo_cost.py"))["main"]
    monkeypatch.chdir(ROOT)
    monkeypatch.setattr(sys, "argv", ["demo_cost.py", "--steps", "40"])
    main()
    out = capsys.readouterr().out
    m = re.search(r"demonstration steps: (\d+), ([\d.]+) ms each; the agent's: (\d+), ([\d.]+) ms each; "
                  r"demonstrations' share of the env time ([\d.]+)", out)  # fmt: skip
    assert m, out
    assert int(m[1]) + int(m[3]) == 40 and 0.0 <= float(m[5]) <= 1.0


def test_frontier_wake_tells_a_carts_wake_from_space_never_seen(monkeypatch):
    """maps/train storage_b seed 9: a cart runs along the south wall. With ``frontier_seen`` off the
    searcher's goals include its wake; with it on, none do."""
    kinds = runpy.run_path(str(ROOT / "experiments" / "diagnostics" / "frontier_wake.py"))["goal_kinds"]
    monkeypatch.chdir(ROOT)
    off = kinds("maps/train", "storage_b", 9, False, steps=260)
    on = kinds("maps/train", "storage_b", 9, True, steps=260)
    assert off["wake"] > off["never_seen"] > 0, off
    assert on["wake"] == 0 and on["never_seen"] > 0, on


def test_time_budget_finds_the_detour_round_a_door_that_shut_in_front(monkeypatch):
    """maps/train l_corridor_b seed 35: the first room's door shuts as the robot reaches it (step
    168), the plan to the same goal grows from 3-5 m to 35 m round the outside, and the robot drives
    off. In its first 240 steps the budget counts that detour and its steps, and the kinds add up
    to the steps run."""
    mod = runpy.run_path(str(ROOT / "experiments" / "diagnostics" / "time_budget.py"))
    monkeypatch.chdir(ROOT)
    out = mod["episode"](("maps/train", 5, 30, {}, 240))
    assert out["map"] == "l_corridor_b" and out["seed"] == 35
    assert out["detours"] >= 1 and out["detour"] > 20, out
    assert sum(out[k] for k in mod["KINDS"]) == 240
    assert 0.0 < out["searched"] < 1.0 and 0 <= out["stalled"] <= 240, out
    assert sum(out["stalled_kinds"].values()) == out["stalled"]
    rows = [out, {**out, "map": "x", "put_out": True}]
    md = mod["table"](rows)
    assert "| l_corridor_b | 1 | not |" in md and "| all | 1 | put out |" in md
    assert f"| {100 * out['searched']:.0f} % | {out['stalled']} |" in md
    assert f"| not | 1 | {out['stalled']} |" in mod["stall_table"](rows)


def test_time_budget_stalled_steps_are_the_stretches_that_search_nothing_new():
    stalled = runpy.run_path(str(ROOT / "experiments" / "diagnostics" / "time_budget.py"))["stalled_steps"]
    growing = np.arange(101, dtype=float)  # 1 m^2 a step: never stalled
    assert not stalled(growing, window=10, least=1.0).any()
    flat = np.concatenate([np.arange(30.0), np.full(40, 29.0), 29.0 + np.arange(1, 32)])  # 100 steps
    out = stalled(flat, window=10, least=1.0)
    assert out.shape == (100,) and out[30:69].all() and not out[:20].any() and not out[80:].any()
    assert not stalled(flat, window=50, least=1.0).any()  # a 40-step stall is no 50-step one
