"""Training end to end on a tiny corridor: the run folder, checkpoints, resume, refusal, learning."""

from __future__ import annotations

import csv
import dataclasses
import json
import os

import numpy as np
import pytest
import torch
import yaml

from fireugv.agent.policy import DQNPolicy, load_checkpoint
from fireugv.checkpoint import config_diff
from fireugv.config import RunConfig, override
from fireugv.errors import ConfigError, FireUGVError
from fireugv.train import Trainer, load_run_config

TINY_MAP = {
    "name": "tiny_corridor",
    "walls": [{"from": [0, 0], "to": [5, 0]}, {"from": [5, 0], "to": [5, 2]},
              {"from": [5, 2], "to": [0, 2]}, {"from": [0, 2], "to": [0, 0]}],
    "spawn_zones": [{"center": [0.8, 1.0], "size": [0.2, 0.2], "yaw": 0.0}],
    "fire_zones": [{"center": [3.9, 1.0], "size": [0.2, 0.2]}],
    "fire_count": [1, 1], "smoke": {"emission": 0.0},
}  # fmt: skip


@pytest.fixture
def tiny(tmp_path):
    d = tmp_path / "maps"
    d.mkdir()
    (d / "tiny.yaml").write_text(yaml.safe_dump(TINY_MAP))
    return str(d)


def tiny_config(maps: str, **train) -> RunConfig:
    t = {"steps": 240, "maps": maps, "eval_maps": maps, "n_envs": 1, "learning_starts": 64,
         "train_freq": 2, "log_every": 40, "eval_every": 0, "checkpoint_every": 80, **train}  # fmt: skip
    return override(RunConfig(), {
        "env": {"max_steps": 30, "mapping": {"pose": "ground_truth"}},
        "dqn": {"eps_steps": 200, "target_update": 50, "batch_size": 16},
        "replay": {"capacity": 1000}, "train": t,
    })  # fmt: skip


def rows(path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def test_run_folder_holds_config_meta_logs_checkpoint_and_curve(tiny, tmp_path):
    out = tmp_path / "run"
    cfg = tiny_config(tiny, eval_every=120, eval_episodes=1)
    res = Trainer(cfg, out, progress=False).run()
    assert res["step"] == 240
    saved = yaml.safe_load((out / "config.yaml").read_text())
    assert saved["train"]["steps"] == 240 and saved["replay"]["kind"] == "per"
    meta = json.loads((out / "meta.json").read_text())
    assert meta["version"] and len(meta["commit"]) > 0
    log = rows(out / "train.csv")
    assert [int(r["step"]) for r in log] == [40, 80, 120, 160, 200, 240]
    assert float(log[-1]["epsilon"]) < float(log[0]["epsilon"])
    assert int(log[-1]["updates"]) > 0
    ev = rows(out / "eval.csv")
    assert [int(r["step"]) for r in ev] == [120, 240]
    assert (out / "best.pt").is_file() and (out / "learning_curve.png").stat().st_size > 5000
    ck = load_checkpoint(out / "checkpoints" / "last.pt")
    assert ck["step"] == 240 and (out / "checkpoints" / ck["replay_file"]).is_file()
    assert len(list((out / "checkpoints").glob("replay_*.npz"))) == 1  # old replays removed
    policy = DQNPolicy(out / "best.pt")
    obs = {"occupancy": np.zeros((64, 64), np.uint8), "heat": np.zeros((64, 64), np.uint8),
           "velocity": np.zeros(2, np.float32)}  # fmt: skip
    assert policy.act(obs) in range(5)


def test_resume_continues_step_schedules_and_updates(tiny, tmp_path):
    out = tmp_path / "run"
    Trainer(tiny_config(tiny, steps=120), out, progress=False).run()
    first = load_checkpoint(out / "checkpoints" / "last.pt")
    res = Trainer(tiny_config(tiny, steps=240), out, resume=True, progress=False).run()
    assert res["step"] == 240
    last = load_checkpoint(out / "checkpoints" / "last.pt")
    assert last["learner"]["updates"] > first["learner"]["updates"]  # counters continue
    assert last["restarts"] == 1
    log = rows(out / "train.csv")
    assert [int(r["step"]) for r in log] == [40, 80, 120, 160, 200, 240]  # appended, not restarted
    from fireugv.agent.schedules import ExponentialSchedule

    eps = ExponentialSchedule(1.0, 0.1, 200)
    for r in log:  # epsilon continues its schedule from the resumed step, not from 1.0
        assert float(r["epsilon"]) == pytest.approx(eps(int(r["step"])), rel=0.2)
    assert json.loads((out / "meta.json").read_text())["resumed_from"].endswith("last.pt")


def test_resume_from_a_killed_run_keeps_its_checkpoint(tiny, tmp_path, monkeypatch):
    """Killed between checkpoints: the last checkpoint survives and the run resumes from it."""
    out = tmp_path / "run"
    cfg = tiny_config(tiny, steps=240, eval_every=120, eval_episodes=1)
    import fireugv.train as train_mod

    real = train_mod.Trainer.save_checkpoint
    calls = {"n": 0}

    def dying(self):
        calls["n"] += 1
        if calls["n"] == 2:
            raise KeyboardInterrupt  # killed while about to write the second checkpoint
        return real(self)

    monkeypatch.setattr(train_mod.Trainer, "save_checkpoint", dying)
    with pytest.raises(KeyboardInterrupt):
        Trainer(cfg, out, progress=False).run()
    monkeypatch.undo()
    assert load_checkpoint(out / "checkpoints" / "last.pt")["step"] == 80
    # the killed run logged (and evaluated) past its last checkpoint before it died
    assert [int(r["step"]) for r in rows(out / "train.csv")] == [40, 80, 120, 160]
    assert [int(r["step"]) for r in rows(out / "eval.csv")] == [120]
    # say that evaluation, lost with its history, scored better than this run will again
    best = torch.load(out / "best.pt", weights_only=True)
    best["eval"] |= {"ext_success": 1.0, "nav_success": 1.0}
    torch.save(best, out / "best.pt")
    assert Trainer(cfg, out, resume=True, progress=False).run()["step"] == 240
    assert load_checkpoint(out / "best.pt")["eval"]["ext_success"] == 1.0  # it was not replaced
    # resumed from 80, it logs 120 and 160 again: each step once, from the history that went on
    assert [int(r["step"]) for r in rows(out / "train.csv")] == [40, 80, 120, 160, 200, 240]
    assert [int(r["step"]) for r in rows(out / "eval.csv")] == [120, 240]


def test_an_existing_run_is_not_overwritten(tiny, tmp_path):
    out = tmp_path / "run"
    Trainer(tiny_config(tiny, steps=80), out, progress=False).run()
    with pytest.raises(FireUGVError, match="--resume"):
        Trainer(tiny_config(tiny, steps=80), out)


def test_checkpoint_from_another_config_is_refused(tiny, tmp_path):
    out = tmp_path / "run"
    Trainer(tiny_config(tiny, steps=80), out, progress=False).run()
    other = override(tiny_config(tiny, steps=160), {"dqn": {"dueling": True}})
    with pytest.raises(FireUGVError, match="dqn.dueling"):
        Trainer(other, out, resume=True)


def test_foreign_or_missing_checkpoints_get_clear_errors(tmp_path):
    with pytest.raises(FireUGVError, match="not found"):
        DQNPolicy(tmp_path / "nope.pt")
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not a checkpoint")
    with pytest.raises(FireUGVError, match="not a readable"):
        DQNPolicy(bad)


def test_presets_override_only_what_they_name():
    paper = load_run_config("configs/paper.yaml")
    assert paper == RunConfig()  # the defaults are the paper's
    main = load_run_config("configs/main.yaml")  # base: paper.yaml and the documented deviations
    assert config_diff(_d(paper), _d(main)) == ["dqn.demo_weight", "dqn.eval_epsilon", "dqn.n_step", "dqn.shield", "dqn.shield_start", "env.perception.l_prior",
                                                "env.reward.explore", "env.reward.explore_source", "env.reward.gamma",
                                                "env.reward.shaping", "train.demo_fraction", "train.spawn_near_distance",
                                                "train.spawn_near_fire"]  # fmt: skip
    # the ablations are the main config less one part (base: main.yaml)
    assert config_diff(_d(main), _d(load_run_config("configs/no_per.yaml"))) == ["replay.kind"]
    for name in ("no_fusion", "lidar_only"):
        assert config_diff(_d(main), _d(load_run_config(f"configs/{name}.yaml"))) == [
            "env.perception.mode"
        ]


def test_preset_bases_chain_and_bad_ones_are_named(tmp_path):
    (tmp_path / "a.yaml").write_text("dqn: {lr: 0.5}\ntrain: {steps: 7}\n")
    (tmp_path / "b.yaml").write_text("base: a.yaml\ntrain: {steps: 9}\n")
    cfg = load_run_config(tmp_path / "b.yaml")
    assert (cfg.dqn.lr, cfg.train.steps) == (0.5, 9)  # the base's field, then this one's on top
    (tmp_path / "loop.yaml").write_text("base: loop.yaml\n")
    with pytest.raises(ConfigError, match="includes itself"):
        load_run_config(tmp_path / "loop.yaml")
    (tmp_path / "gone.yaml").write_text("base: nowhere.yaml\n")
    with pytest.raises(ConfigError, match="gone.yaml.base: .*nowhere.yaml: file not found"):
        load_run_config(tmp_path / "gone.yaml")
    (tmp_path / "bad.yaml").write_text("dqn: [unclosed\n")
    with pytest.raises(ConfigError, match="bad.yaml: not valid YAML"):
        load_run_config(tmp_path / "bad.yaml")


def test_the_spawn_curriculum_is_for_training_envs_only(tiny, tmp_path):
    from fireugv.train import training_env_config

    cfg = override(tiny_config(tiny, steps=300, checkpoint_every=300), {"train": {"spawn_near_fire": 0.5,
                   "spawn_near_distance": 3.0}})  # fmt: skip
    assert training_env_config(cfg).sim.fire.spawn_near_fire == 0.5
    assert training_env_config(cfg).sim.fire.spawn_near_distance == 3.0
    assert cfg.env.sim.fire.spawn_near_fire == 0.0  # what evaluation and checkpoints use
    plain = tiny_config(tiny, steps=300)  # the training camera period only
    assert training_env_config(plain) == dataclasses.replace(plain.env, camera_period=2)
    Trainer(cfg, tmp_path / "run").run()
    env = load_checkpoint(tmp_path / "run" / "checkpoints" / "last.pt")["run_config"].env
    assert (
        env.sim.fire.spawn_near_fire == 0.0
    )  # evaluating the checkpoint starts in the map's zones


def _d(cfg):
    from fireugv.config import to_dict

    return to_dict(cfg)


def test_dqn_learns_the_tiny_task_better_than_random(tiny, tmp_path):
    """Facing a fire 3 m down a corridor: 3,000 steps teach it to drive there (random does not)
    with a return well over random's (16.8 against 7.7; 1,500 steps reach the fire with less
    return than random, so the return bar needs this budget); spraying long enough to put the fire
    out takes longer than a test's budget."""
    from fireugv.evaluate import evaluate

    # lockstep (``train.overlap: false``): the same run every time, so the bar below is no coin toss;
    # the learner thread runs the same updates (tests/test_learner_thread.py)
    cfg = override(tiny_config(tiny, steps=3000, learning_starts=200, train_freq=2, checkpoint_every=3000,
                               overlap=False),
                   {"dqn": {"eps_steps": 1000, "lr": 5e-4, "target_update": 200, "batch_size": 32}})  # fmt: skip
    out = tmp_path / "run"
    Trainer(cfg, out, progress=False).run()
    res = evaluate([str(out / "checkpoints" / "last.pt"), "random"], tiny, 6, seed=0,
                   out=tmp_path / "eval", workers=1, config=cfg.env, progress=False)  # fmt: skip
    dqn, rnd = res[str(out / "checkpoints" / "last.pt")], res["random"]
    assert dqn["return_mean"] > rnd["return_mean"] + 3.0, (dqn["return_mean"], rnd["return_mean"])
    assert dqn["nav_success"] >= 0.8 and rnd["nav_success"] <= 0.2  # it drives to the fire


def test_an_error_while_workers_step_ends_the_run_instead_of_hanging(tiny, tmp_path, monkeypatch):
    """An exception between step_async and step_wait (in the learner) must not leave close()
    waiting for the pending step forever: the workers are terminated and the error surfaces."""
    import signal

    import fireugv.agent.dqn as dqn

    def broken(self, batch):
        raise RuntimeError("learner broke")

    monkeypatch.setattr(dqn.DQNLearner, "update", broken)
    old = signal.signal(signal.SIGALRM, lambda *a: (_ for _ in ()).throw(TimeoutError("hung")))
    signal.alarm(90)
    try:
        with pytest.raises(RuntimeError, match="learner broke"):
            Trainer(
                tiny_config(tiny, n_envs=2, learning_starts=16), tmp_path / "run", progress=False
            ).run()
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def test_demonstrations_are_the_a_star_baselines_actions(tiny):
    """ExpertDemos: the A* action for the observation just returned, in a demonstration episode only."""
    import gymnasium as gym

    from fireugv.agent.demo import ExpertDemos
    from fireugv.agent.heuristic import make_heuristic

    cfg = tiny_config(tiny).env
    demo = ExpertDemos(gym.make("FireUGV-v0", maps=tiny, config=cfg), fraction=1.0)
    plain = gym.make("FireUGV-v0", maps=tiny, config=cfg)
    expert = make_heuristic()  # the default heuristic is the demonstrator
    obs, info = demo.reset(seed=3)
    obs2, _ = plain.reset(seed=3)
    expert.reset()
    for _ in range(12):
        a = info["expert_action"]
        assert info["demo"] and a == expert.act(obs2, plain.unwrapped.belief())
        obs, _, term, trunc, info = demo.step(a)
        obs2, *_ = plain.step(a)
        assert np.array_equal(
            obs["occupancy"], obs2["occupancy"]
        )  # the wrapper changes nothing else
        if term or trunc:
            break
    none = ExpertDemos(gym.make("FireUGV-v0", maps=tiny, config=cfg), fraction=0.0)
    _, info = none.reset(seed=3)
    assert info["expert_action"] == -1 and not info["demo"]
    for env in (demo, plain, none):
        env.close()


def test_a_run_with_demonstrations_stores_the_experts_driving(tiny, tmp_path):
    cfg = override(
        tiny_config(tiny, steps=150, checkpoint_every=150), {"train": {"demo_fraction": 1.0}}
    )
    tr = Trainer(cfg, tmp_path / "run")
    tr.run()
    ck = load_checkpoint(tmp_path / "run" / "checkpoints" / "last.pt")
    assert ck["demo_episodes"] == ck["episodes"] >= 4  # every 30-step episode was a demonstration
    assert int(rows(tmp_path / "run" / "train.csv")[-1]["demo_episodes"]) >= 4
    acts = tr.replay.stored_actions()
    # the first episode (seed 0) as the A* baseline drives it on its own
    import gymnasium as gym

    from fireugv.agent.heuristic import make_heuristic
    from fireugv.train import training_env_config

    env = gym.make("FireUGV-v0", maps=tiny, config=training_env_config(cfg))  # the training env's
    expert, own = make_heuristic(), []
    obs, _ = env.reset(seed=0)
    expert.reset()
    for _ in range(cfg.env.max_steps):
        own.append(expert.act(obs, env.unwrapped.belief()))
        obs, _, term, trunc, _ = env.step(own[-1])
        if term or trunc:
            break
    env.close()
    assert acts[: len(own)].tolist() == own
    assert np.mean(acts == 0) > 0.3 and np.mean(acts == 4) > 0.05  # it drives and sprays
    assert tr.replay.stored_demo().all(), "every stored transition is flagged a demonstration"


def test_training_envs_render_every_train_camera_period_steps_evaluation_every_env_one(tiny):
    from fireugv.train import training_env_config

    cfg = tiny_config(tiny)
    assert cfg.train.camera_period == 2 and cfg.env.camera_period == 1
    assert training_env_config(cfg).camera_period == 2
    own = override(cfg, {"train": {"camera_period": 0}, "env": {"camera_period": 3}})
    assert training_env_config(own).camera_period == 3  # 0: the env's own


def test_lockstep_runs_are_reproducible_and_every_layout_logs_its_profile(tiny, tmp_path):
    """``train.overlap: false`` gives the same run twice; the learner thread and the env workers
    train the same budget; train.csv holds where each window's time went."""
    cols = ("loss", "q_mean", "ep_return", "updates")
    lock = [rows(Trainer(tiny_config(tiny, steps=160, overlap=False), tmp_path / f"l{i}",
                         progress=False).run()["out"] + "/train.csv") for i in range(2)]  # fmt: skip
    assert [[r[c] for c in cols] for r in lock[0]] == [[r[c] for c in cols] for r in lock[1]]
    locked = load_checkpoint(tmp_path / "l0" / "checkpoints" / "last.pt")
    for name, train in (("thread", {"overlap": True}),
                        ("workers", {"overlap": True, "n_envs": 2, "collectors": 2})):  # fmt: skip
        res = Trainer(tiny_config(tiny, steps=160, **train), tmp_path / name, progress=False).run()
        assert res["step"] >= 160
        log = rows(tmp_path / name / "train.csv")
        assert int(log[-1]["updates"]) > 0
        for c in (
            "env_ms",
            "act_ms",
            "learn_ms",
            "wait_ms",
            "add_ms",
            "lag_ms",
            "learn_ms_per_update",
        ):
            assert float(log[-1][c]) >= 0.0, c
        assert float(log[-1]["env_ms"]) > 0 and float(log[-1]["learn_ms_per_update"]) > 0
        if os.path.exists("/proc/stat"):
            assert 0.0 < float(log[-1]["cpu_busy"]) <= 1.0, (
                "the machine's CPU in use over the window"
            )
        ck = load_checkpoint(tmp_path / name / "checkpoints" / "last.pt")
        assert ck["learner"]["updates"] >= int(log[-1]["updates"])  # drained before saving
        if name == "thread":  # the same replay ratio: every update due was run
            assert ck["learner"]["updates"] == locked["learner"]["updates"]


def test_the_ray_trainer_trains_checkpoints_and_resumes(tiny, tmp_path):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        out = tmp_path / "run"
        cfg = tiny_config(tiny, steps=120, n_envs=2, executor="ray", actors=2)
        assert Trainer(cfg, out, progress=False).run()["step"] >= 120
        first = load_checkpoint(out / "checkpoints" / "last.pt")
        more = tiny_config(tiny, steps=200, n_envs=2, executor="ray", actors=2)
        assert Trainer(more, out, resume=True, progress=False).run()["step"] >= 200
        last = load_checkpoint(out / "checkpoints" / "last.pt")
        assert last["learner"]["updates"] > first["learner"]["updates"] and last["restarts"] == 1
        assert [int(r["step"]) for r in rows(out / "train.csv")][-1] >= 200
    finally:
        ray.shutdown()


def test_executor_settings_are_checked(tiny, tmp_path):
    with pytest.raises(ConfigError, match="expected local or ray"):
        Trainer(tiny_config(tiny, executor="spark"), tmp_path / "a")
    with pytest.raises(ConfigError, match="only with train.executor ray"):
        Trainer(tiny_config(tiny, actors=2), tmp_path / "b")


def test_cpu_busy_is_the_share_of_busy_ticks_between_two_readings(tmp_path):
    from fireugv.loop_clock import busy_fraction, cpu_times

    stat = tmp_path / "stat"
    stat.write_text("cpu  100 0 50 800 50 0 0 0 0 0\ncpu0 1 2 3 4 5\n")
    start = cpu_times(str(stat))
    assert start == (150.0, 1000.0), "busy: all but idle and iowait"
    stat.write_text("cpu  160 0 70 900 70 0 0 0 0 0\n")
    assert busy_fraction(start, cpu_times(str(stat))) == pytest.approx(80 / 200)
    assert cpu_times(str(tmp_path / "missing")) is None
    assert np.isnan(busy_fraction(None, start)) and np.isnan(busy_fraction(start, start))
