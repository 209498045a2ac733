"""``fireugv ablate`` on tiny grids: end to end with a failing run, resume without redoing, Ray,
the pieces."""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from test_train import TINY_MAP, rows

from fireugv import ablate, ablate_report, executors
from fireugv.agent.policy import load_checkpoint
from fireugv.cli import main
from fireugv.errors import ConfigError, FireUGVError


def preset(folder, name: str, maps, replay: str = "per", **train) -> str:
    """A tiny run preset: 60 steps on the tiny corridor, episodes of 20 steps, no periodic eval."""
    t = {"steps": 60, "maps": str(maps), "eval_maps": str(maps), "n_envs": 1, "learning_starts": 16,
         "train_freq": 2, "log_every": 20, "eval_every": 0, "checkpoint_every": 1000, **train}  # fmt: skip
    data = {"env": {"max_steps": 20, "mapping": {"pose": "ground_truth"}},
            "dqn": {"hidden": 32, "eps_steps": 40, "target_update": 20, "batch_size": 8},
            "replay": {"kind": replay, "capacity": 200}, "train": t}  # fmt: skip
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


@pytest.fixture(scope="module")
def tiny_maps(tmp_path_factory):
    d = tmp_path_factory.mktemp("maps")
    (d / "tiny.yaml").write_text(yaml.safe_dump(TINY_MAP))
    return d


@pytest.fixture(scope="module")
def grid(tmp_path_factory, tiny_maps):
    """Three variants x one seed, trained and evaluated once for the tests that read it (or copy it):
    ``bad`` names maps that do not exist (it fails while ``per`` trains beside it), ``per`` keeps a
    best.pt (one periodic evaluation), ``uniform`` has only its last.pt."""
    d = tmp_path_factory.mktemp("grid")
    configs = [preset(d, "bad", d / "no_such_maps"),
               preset(d, "per", tiny_maps, eval_every=60, eval_episodes=1),
               preset(d, "uniform", tiny_maps, replay="uniform")]  # fmt: skip
    out = d / "out"
    argv = ["ablate", "--configs", *configs, "--seeds", "0", "--out", str(out), "--parallel", "2",
            "--eval-maps", str(tiny_maps), "--eval-episodes", "1"]  # fmt: skip
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        rc = main(argv)
    return {"rc": rc, "out": out, "configs": configs, "stdout": stdout.getvalue(),
            "stderr": stderr.getvalue()}  # fmt: skip


def test_grid_end_to_end_writes_a_report_of_every_variant(grid, tiny_maps):
    out = grid["out"]
    rep = json.loads((out / "report.json").read_text())
    assert list(rep["variants"]) == ["bad", "per", "uniform"]
    assert [(r["name"], r["status"], r["step"]) for r in rep["runs"]] == [
        ("bad_s0", "failed", 0), ("per_s0", "finished", 60), ("uniform_s0", "finished", 60)]  # fmt: skip
    per, uniform = rep["variants"]["per"], rep["variants"]["uniform"]
    assert per["finished"] == 1 and per["final_ext_success"]["per_seed"].keys() == {"0"}
    assert per["final_nav_success"]["mean"] is not None  # from per_s0/eval.csv
    assert uniform["final_nav_success"]["mean"] is None  # no periodic evaluation
    for v in (per, uniform):  # the test evaluation: best.pt of per, last.pt of uniform
        assert (
            0 <= v["test"]["nav_success"]["mean"] <= 1
            and v["test"]["collisions_per_episode"]["n"] == 1
        )
    evaluated = {r: json.loads((out / "eval" / r / "results.json").read_text()) for r in ("per_s0", "uniform_s0")}  # fmt: skip
    assert evaluated["per_s0"]["meta"]["policies"][0].endswith("best.pt")
    assert evaluated["uniform_s0"]["meta"]["policies"][0].endswith("last.pt")
    assert rep["meta"]["eval"] == {"maps": str(tiny_maps), "episodes": 1, "seed": 0}
    assert rep["meta"]["commit"] and rep["runs"][1]["wall_s"] > 0
    md = (out / "report.md").read_text()
    assert "| per | 1/1 | 60 |" in md and "| uniform | 1/1 | 60 |" in md and "| bad | 0/1 |" in md
    assert "## Test" in md and md.count("| per |") == 2 and md.count("| per_s0 | finished |") == 1
    assert "per_s0: started, training to 60 steps" in grid["stdout"]
    assert "per_s0: finished, 60 steps" in grid["stdout"]


def test_a_failing_run_is_reported_and_the_others_finish(grid):
    assert grid["rc"] == 1
    assert "bad_s0: FAILED" in grid["stdout"] and "no_such_maps" in grid["stdout"]
    assert "failed: bad_s0" in grid["stderr"]
    rep = json.loads((grid["out"] / "report.json").read_text())
    bad = rep["runs"][0]
    assert "no_such_maps" in bad["error"] and rep["variants"]["bad"]["failed"] == ["bad_s0"]
    assert rep["variants"]["bad"]["test"] is None and not (grid["out"] / "eval" / "bad_s0").exists()
    assert "| bad_s0 | failed | 0 of 60 |" in (grid["out"] / "report.md").read_text()


def test_a_rerun_skips_finished_runs_and_resumes_unfinished_ones(grid, tiny_maps, tmp_path, capsys):
    """``per`` is finished: untouched. ``uniform`` now has a budget of 80 (its last.pt is at 60, as
    a killed run's would be): it resumes to 80."""
    out = tmp_path / "out"
    shutil.copytree(grid["out"], out)  # copies the files' mtimes
    mtimes = lambda run: {p: p.stat().st_mtime_ns for p in (out / run).rglob("*") if p.is_file()}  # noqa: E731
    per_files = mtimes("per_s0")
    configs = [
        grid["configs"][1],
        preset(tmp_path, "uniform", tiny_maps, replay="uniform", steps=80),
    ]
    assert main(["ablate", "--configs", *configs, "--seeds", "0", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "per_s0: finished already (60 of 60 steps), skipped" in text
    assert "uniform_s0: resumed at step 60, training to 80 steps" in text
    assert mtimes("per_s0") == per_files
    assert load_checkpoint(out / "uniform_s0" / "checkpoints" / "last.pt")["step"] == 80
    assert [int(r["step"]) for r in rows(out / "uniform_s0" / "train.csv")] == [20, 40, 60, 80]
    rep = json.loads((out / "report.json").read_text())
    assert [(r["step"], r["action"]) for r in rep["runs"]] == [(60, "skip"), (80, "resume")]


def test_wall_clock_counts_while_a_run_trains_so_a_killed_process_keeps_its_time(tmp_path):
    """The count reached ablate.json while the process trained, not only at its end (a process
    killed mid-run never reaches the end), and a resumed process adds to the earlier count."""
    run = tmp_path / "run"
    run.mkdir()
    (run / "ablate.json").write_text(json.dumps({"wall_s": 1000.0}))
    with ablate.WallClock(run, every_s=0.01) as clock:
        deadline = time.monotonic() + 30
        while ablate.wall_time(run) == 1000.0 and time.monotonic() < deadline:
            time.sleep(0.01)
        mid = ablate.wall_time(run)  # what a SIGKILL here would leave
        assert mid > 1000.0
    assert clock.total == ablate.wall_time(run) >= mid
    assert sorted(p.name for p in run.iterdir()) == ["ablate.json"]  # no temporary file left
    with ablate.WallClock(tmp_path / "fresh", every_s=60) as fresh:
        pass
    assert (
        fresh.base == 0.0
        and fresh.total > 0
        and ablate.wall_time(tmp_path / "fresh") == fresh.total
    )


def test_a_run_that_ended_a_vector_step_past_its_budget_is_finished(tiny_maps, tmp_path, capsys):
    """Two env workers step 2 at a time: a budget of 31 ends at 32, which a rerun must skip (it
    refused such runs as "more than its budget"); a run 2 or more past it is still refused."""
    out = tmp_path / "out"
    two = preset(tmp_path, "two", tiny_maps, steps=31, n_envs=2, learning_starts=8)
    assert main(["ablate", "--configs", two, "--seeds", "0", "--out", str(out)]) == 0
    assert load_checkpoint(out / "two_s0" / "checkpoints" / "last.pt")["step"] == 32
    capsys.readouterr()
    assert main(["ablate", "--configs", two, "--seeds", "0", "--out", str(out)]) == 0
    assert "two_s0: finished already (32 of 31 steps), skipped" in capsys.readouterr().out
    assert (
        main(["ablate", "--configs", two, "--seeds", "0", "--out", str(out), "--steps", "30"]) == 1
    )
    assert "trained to 32 steps, more than its budget 30" in capsys.readouterr().out


def test_an_evaluation_is_reused_until_its_policy_file_changes(grid, tiny_maps):
    run = grid["out"] / "per_s0"
    job = ablate.EvalJob("per_s0", str(run / "best.pt"), str(tiny_maps), 1, 0,
                         str(grid["out"] / "eval" / "per_s0"))  # fmt: skip
    assert ablate.cached_eval(job)["episodes"] == 1
    assert ablate.cached_eval(dataclasses.replace(job, seed=5)) is None  # other episodes
    before = os.stat(job.policy)
    later = Path(job.out, "results.json").stat().st_mtime_ns + 10**9
    os.utime(job.policy, ns=(later, later))  # best.pt written after its evaluation
    try:
        assert ablate.cached_eval(job) is None
    finally:
        os.utime(job.policy, ns=(before.st_atime_ns, before.st_mtime_ns))


def test_ray_executor_runs_the_grid(tiny_maps, tmp_path):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        out = tmp_path / "out"
        rep = ablate.run([preset(tmp_path, "tiny", tiny_maps, steps=40)], [0], out,
                         executor=executors.RayExecutor(), progress=False)  # fmt: skip
    finally:
        ray.shutdown()
    assert rep["runs"][0]["status"] == "finished" and rep["runs"][0]["step"] == 40
    assert rep["meta"]["executor"] == "RayExecutor"
    assert load_checkpoint(out / "tiny_s0" / "checkpoints" / "last.pt")["step"] == 40


# ---------------------------------------------------------------------- the pieces
def test_plan_reads_the_run_folder(grid, tmp_path):
    [run] = ablate.grid([grid["configs"][2]], [0], grid["out"])
    assert ablate.plan_run(run) == ablate.Plan("skip", 60)
    longer = dataclasses.replace(run, cfg=dataclasses.replace(
        run.cfg, train=dataclasses.replace(run.cfg.train, steps=90)))  # fmt: skip
    assert ablate.plan_run(longer) == ablate.Plan("resume", 60)
    shorter = dataclasses.replace(run, cfg=dataclasses.replace(
        run.cfg, train=dataclasses.replace(run.cfg.train, steps=30)))  # fmt: skip
    plan = ablate.plan_run(shorter)
    assert plan.action == "refuse" and "--steps 60" in plan.why
    killed = dataclasses.replace(run, out=tmp_path / "killed")
    assert ablate.plan_run(killed).action == "start"  # no folder
    (killed.out / "checkpoints").mkdir(parents=True)
    (killed.out / "config.yaml").write_text("{}")
    assert ablate.plan_run(killed).action == "clear"
    ablate.clear_folder(killed.out)
    assert killed.out.is_dir() and not any(killed.out.iterdir())
    (killed.out / "my_notes.txt").write_text("mine")
    plan = ablate.plan_run(killed)
    assert plan.action == "refuse" and "my_notes.txt" in plan.why  # never cleared


def test_grid_names_folders_by_preset_and_seed_and_applies_steps(grid, tmp_path):
    runs = ablate.grid(grid["configs"][1:], [3, 4], tmp_path, steps=500)
    assert [r.out.name for r in runs] == ["per_s3", "per_s4", "uniform_s3", "uniform_s4"]
    assert {r.cfg.train.steps for r in runs} == {500} and [r.cfg.train.seed for r in runs] == [
        3,
        4,
        3,
        4,
    ]
    other = tmp_path / "other"
    other.mkdir()
    with pytest.raises(ConfigError, match="share the name 'per'"):
        ablate.grid([grid["configs"][1], shutil.copy(grid["configs"][1], other)], [0], tmp_path)
    with pytest.raises(ConfigError, match="distinct"):
        ablate.grid(grid["configs"], [1, 1], tmp_path)


def test_local_executor_reports_errors_and_dead_workers_and_goes_on():
    res = dict(executors.LocalExecutor(2).map(math.sqrt, [4.0, -1.0, 9.0]))
    assert res[4.0] == 2.0 and res[9.0] == 3.0
    assert (
        isinstance(res[-1.0], executors.Failure)
        and "ValueError: math domain error" in res[-1.0].error
    )
    [(job, value)] = executors.LocalExecutor(1).map(os._exit, [3])
    assert isinstance(value, executors.Failure) and "exit code 3" in value.error


def test_a_killed_grid_leaves_no_job_running_behind_it():
    """SIGKILL of the ``fireugv ablate`` process: its job process notices and exits (else it trains on,
    writing into a run folder the next grid resumes from)."""
    import time

    import psutil

    code = "import time\nfrom fireugv.executors import LocalExecutor\nlist(LocalExecutor(1).map(time.sleep, [120]))"
    parent = subprocess.Popen([sys.executable, "-c", code])
    try:
        for _ in range(600):  # the spawned job starts within seconds
            jobs = [c for c in psutil.Process(parent.pid).children()
                    if "spawn_main" in " ".join(c.cmdline())]  # fmt: skip
            if jobs:
                break
            time.sleep(0.1)
        assert jobs, "the job process never started"
        parent.kill()
        parent.wait()
        gone, alive = psutil.wait_procs(jobs, timeout=30)
        assert not alive, "the job outlived its grid"
    finally:
        if parent.poll() is None:
            parent.kill()


def test_ray_missing_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    with pytest.raises(FireUGVError, match=r"fireugv\[ray\]"):
        executors.make_executor("ray")
    with pytest.raises(ConfigError, match="--address"):
        executors.make_executor("local", address="auto")


def test_last_logged_step_ignores_a_row_being_written(tmp_path):
    f = tmp_path / "train.csv"
    assert ablate.last_logged_step(f) is None
    f.write_text("step,episodes\n20,1\n40,2\n6")
    assert ablate.last_logged_step(f) == 40


def test_report_cells_show_mean_sd_and_seeds():
    s = ablate_report.spread({0: 0.5, 1: 0.7, 2: float("nan")})
    assert (
        s["n"] == 2
        and s["mean"] == pytest.approx(0.6)
        and s["sd"] == pytest.approx(0.1414, abs=1e-3)
    )
    assert ablate_report.cell(s, "ext_success") == "60 % ± 14 (50 %, 70 %, —)"
    assert ablate_report.cell(ablate_report.spread({0: 2.5}), "tte_mean") == "2.50"
    assert ablate_report.cell(ablate_report.spread({}), "tte_mean") == "—"
    assert ablate_report.duration(90) == "90 s" and ablate_report.duration(7300) == "2.0 h"


def test_help():
    out = subprocess.run([sys.executable, "-m", "fireugv.cli", "ablate", "--help"],
                         capture_output=True, text=True)  # fmt: skip
    assert out.returncode == 0 and "K x (n_envs + 1) processes" in " ".join(out.stdout.split())
