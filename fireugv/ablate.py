"""``fireugv ablate``: train a grid of variants (config preset x seed), resumably and in parallel, then
report every variant over its seeds.

    runs = grid(configs, seeds, out, steps)       one folder per run: out/<preset stem>_s<seed>/
    plan_run(run)                                 last.pt at its budget: skip; last.pt short of it:
                                                  resume; files but no checkpoint (killed before its
                                                  first one): clear and start over; nothing: start
    executor.map(train_run, jobs)                 ``fireugv.executors``: LocalExecutor(K) processes here,
                                                  or RayExecutor tasks; results as they finish, a
                                                  failure never stops the rest
    executor.map(evaluate_run, ...)               with --eval-maps: each finished run's best.pt (last.pt
                                                  without one) on the same episodes and seeds
    ablate_report.build / write                   out/report.md + out/report.json

A run's identity is its folder and its resolved config: the preset, the seed and ``--steps``. A larger
``--steps`` than a run was trained to resumes it to the new budget; a smaller one is refused.
"""

from __future__ import annotations

import logging
import shutil
import sys
import threading
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

from .config import RunConfig
from .errors import ConfigError, FireUGVError
from .executors import Failure, LocalExecutor

log = logging.getLogger(__name__)

# what a killed run can leave in its folder; anything else there is not ours to clear
RUN_FILES = {"config.yaml", "meta.json", "train.csv", "eval.csv", "best.pt", "learning_curve.png",
             "checkpoints", "eval", "tb", "ablate.json", "ablate.json.tmp"}  # fmt: skip


# ---------------------------------------------------------------------- the grid
@dataclass(frozen=True)
class Run:
    """One cell of the grid: a preset trained with one seed into its own folder."""

    variant: str
    """the preset's file stem (``no_per``)"""
    preset: str
    """path of the preset YAML"""
    seed: int
    cfg: RunConfig
    """the resolved config (preset, seed, ``--steps``)"""
    out: Path
    """the run folder, ``<grid out>/<variant>_s<seed>``"""

    @property
    def name(self) -> str:
        return f"{self.variant}_s{self.seed}"

    @property
    def steps(self) -> int:
        return self.cfg.train.steps


def grid(configs: Iterable[str | Path], seeds: Iterable[int], out: str | Path,
         steps: int | None = None) -> list[Run]:  # fmt: skip
    """Every preset x seed, with ``steps`` (when given) as every run's ``train.steps``."""
    from .train import load_run_config

    configs, seeds = [Path(c) for c in configs], list(seeds)
    if steps is not None and steps < 1:
        raise ConfigError(f"--steps: expected a positive integer, got {steps}")
    stems = [c.stem for c in configs]
    dup = sorted({s for s in stems if stems.count(s) > 1})
    if dup:
        raise ConfigError(
            f"--configs: two presets share the name {dup[0]!r} (run folders are named by it)"
        )
    if len(set(seeds)) < len(seeds):
        raise ConfigError(f"--seeds: expected distinct seeds, got {seeds}")
    if not seeds or min(seeds) < 0:
        raise ConfigError(f"--seeds: expected seeds >= 0, got {seeds}")
    runs = []
    for path in configs:
        for seed in seeds:
            train = {"seed": seed} | ({"steps": steps} if steps is not None else {})
            cfg = load_run_config(path, {"train": train})
            runs.append(Run(path.stem, str(path), seed, cfg, Path(out) / f"{path.stem}_s{seed}"))
    return runs


@dataclass(frozen=True)
class Plan:
    """What a run folder needs: ``skip`` (finished), ``resume``, ``clear`` (then start), ``start``,
    or ``refuse`` (``why`` says why)."""

    action: str
    step: int = 0
    """[env steps] trained so far (``checkpoints/last.pt``)"""
    why: str = ""


def plan_run(run: Run) -> Plan:
    """Read the run folder (its ``last.pt`` step) and say what to do with it."""
    from .agent.policy import load_checkpoint
    from .checkpoint import missing_training_state

    last = run.out / "checkpoints" / "last.pt"
    if last.is_file():
        try:
            ck = load_checkpoint(last)
        except FireUGVError as e:
            return Plan("refuse", 0, str(e))
        if missing_training_state(ck):  # a best.pt copied over it: nothing to resume from
            return Plan("refuse", 0, f"{last}: a policy file (like best.pt), not a training "
                        "checkpoint: it holds no training state to resume from")  # fmt: skip
        step = int(ck["step"])
        # a vector step adds n_envs steps, so a finished run can end up to n_envs - 1 past its budget
        if run.steps <= step < run.steps + run.cfg.train.n_envs:
            return Plan("skip", step)
        if step < run.steps:
            return Plan("resume", step)
        return Plan("refuse", step, f"{last}: trained to {step} steps, more than its budget "
                    f"{run.steps}: pass --steps {step} or choose another --out")  # fmt: skip
    entries = sorted(p.name for p in run.out.iterdir()) if run.out.is_dir() else []
    foreign = [e for e in entries if e not in RUN_FILES]
    if foreign:
        return Plan("refuse", 0, f"{run.out}: holds {', '.join(foreign)}, which no run writes: "
                    "not clearing it; move it away or choose another --out")  # fmt: skip
    return Plan("clear" if entries else "start")


def clear_folder(path: Path) -> None:
    """Empty a run folder that holds no checkpoint (``plan_run`` said ``clear``)."""
    shutil.rmtree(path)
    path.mkdir(parents=True)


# ---------------------------------------------------------------------- jobs
@dataclass(frozen=True)
class TrainJob:
    run: Run
    resume: bool
    command: str = field(default_factory=lambda: " ".join(sys.argv))
    """written to the run's meta.json"""

    @property
    def cpus(self) -> int:
        """[cores] the run's env workers and its learner"""
        return self.run.cfg.train.n_envs + 1


def train_run(job: TrainJob) -> dict:
    """Train (or resume) one run to its budget; its final step and its wall time over every process that trained it [s]."""
    from .train import Trainer

    with WallClock(job.run.out) as clock:
        res = Trainer(job.run.cfg, job.run.out, resume=job.resume, progress=False,
                      command=job.command).run()  # fmt: skip
    return {"step": int(res["step"]), "wall_s": clock.total}


def wall_time(run_dir: Path) -> float | None:
    """[s] the training time ``fireugv ablate`` has spent on a run, over every process that trained it (None: none)."""
    import json

    f = run_dir / "ablate.json"
    return float(json.loads(f.read_text())["wall_s"]) if f.is_file() else None


class WallClock:
    """Adds one training process's time to the run's ``ablate.json``, every ``every_s`` while it
    runs and once at the end, so a process killed mid-run loses at most ``every_s`` of its count
    rather than all of it."""

    def __init__(self, run_dir: Path, every_s: float = 60.0):
        self.run_dir, self.every_s = run_dir, every_s
        self.base = wall_time(run_dir) or 0.0
        self.total = self.base
        self._stop = threading.Event()

    def __enter__(self) -> WallClock:
        self._t0 = time.perf_counter()
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()
        self._write()

    def _loop(self) -> None:
        while not self._stop.wait(self.every_s):
            self._write()

    def _write(self) -> None:
        import json

        from .runmeta import atomic_write_text

        self.total = self.base + time.perf_counter() - self._t0
        self.run_dir.mkdir(parents=True, exist_ok=True)
        # a kill mid-write leaves the last count
        atomic_write_text(self.run_dir / "ablate.json", json.dumps({"wall_s": self.total}))


@dataclass(frozen=True)
class EvalJob:
    name: str
    policy: str
    """the checkpoint: ``best.pt``, or ``checkpoints/last.pt`` when the run has none"""
    maps: str
    episodes: int
    seed: int
    out: str
    cpus: int = 1


def policy_file(run_dir: Path) -> Path:
    best = run_dir / "best.pt"
    return best if best.is_file() else run_dir / "checkpoints" / "last.pt"


def evaluate_run(job: EvalJob) -> dict:
    """``evaluate()`` one checkpoint in the env it was trained in; its summary (``results.json``)."""
    from .agent.policy import load_checkpoint
    from .evaluate import evaluate

    env = load_checkpoint(job.policy)["run_config"].env
    res = evaluate([job.policy], job.maps, job.episodes, job.seed, job.out, workers=1, config=env,
                   progress=False)  # fmt: skip
    return res[job.policy]


def cached_eval(job: EvalJob) -> dict | None:
    """The summary of an earlier evaluation in ``job.out`` (the run's own folder) of the same policy
    file, written after it, on the same episodes; None without one. The grid folder may have moved."""
    import json

    f, policy = Path(job.out) / "results.json", Path(job.policy)
    if not f.is_file() or f.stat().st_mtime < policy.stat().st_mtime:
        return None
    res = json.loads(f.read_text())
    meta = res.get("meta", {})
    was = meta.get("policies") or []
    same = (meta.get("maps"), meta.get("episodes"), meta.get("seed"), [Path(p).name for p in was])
    return res[was[0]] if same == (job.maps, job.episodes, job.seed, [policy.name]) else None


# ---------------------------------------------------------------------- progress
def last_logged_step(csv_path: Path) -> int | None:
    """The step of the last complete row of a ``train.csv`` (its tail only), None before the first."""
    try:
        with csv_path.open("rb") as fh:
            fh.seek(max(0, fh.seek(0, 2) - 4096))
            text = fh.read().decode(errors="replace")
    except OSError:
        return None
    for line in reversed(text.split("\n")[:-1]):  # a row still being written has no newline yet
        head = line.split(",", 1)[0]
        if head.isdigit():
            return int(head)
    return None


class Progress:
    """A bar over jobs, a line per job as it starts, finishes or fails, and the running runs' steps
    (their train.csv's last row, polled every ``poll_s``) beside the bar."""

    def __init__(self, desc: str, total: int, enabled: bool, poll_s: float = 2.0):
        from tqdm import tqdm

        self.enabled, self.t0 = enabled, time.time()
        self.bar = tqdm(total=total, desc=desc, unit="run", disable=not enabled, dynamic_ncols=True)
        self.watched: dict[str, tuple[Run, int]] = {}  # name -> (run, its step when queued)
        self.started: set[str] = set()
        self.lock, self.stop = threading.Lock(), threading.Event()
        self.thread = threading.Thread(target=self._poll_loop, args=(poll_s,), daemon=True)
        self.thread.start()

    def line(self, text: str) -> None:
        if self.enabled:
            self.bar.write(text)
        else:
            log.info(text)

    def done(self, text: str) -> None:
        self.line(text)
        self.bar.update(1)

    def watch(self, run: Run, step: int) -> None:
        with self.lock:
            self.watched[run.name] = (run, step)

    def unwatch(self, name: str) -> None:
        self.poll()  # its start line first, if the poll has not seen it
        with self.lock:
            self.watched.pop(name, None)

    def poll(self) -> None:
        with self.lock:
            post = []
            for name, (run, step0) in self.watched.items():
                meta = run.out / "meta.json"
                if name not in self.started and meta.is_file() and meta.stat().st_mtime >= self.t0:
                    self.started.add(name)
                    verb = f"resumed at step {step0}" if step0 else "started"
                    self.line(f"{name}: {verb}, training to {run.steps} steps")
                if name in self.started:
                    post.append(
                        f"{name} {last_logged_step(run.out / 'train.csv') or step0}/{run.steps}"
                    )
            self.bar.set_postfix_str(" | ".join(post), refresh=False)

    def _poll_loop(self, poll_s: float) -> None:
        while not self.stop.wait(poll_s):
            self.poll()

    def close(self) -> None:
        self.stop.set()
        self.thread.join()
        self.bar.close()


# ---------------------------------------------------------------------- the stages
def train_grid(runs: list[Run], executor, progress: bool = True) -> dict[str, dict]:
    """Train every run not finished yet; per run name its record (status, step, wall time, error)."""
    records, jobs = {}, []
    show = Progress("runs", len(runs), progress)
    for run in runs:
        plan = plan_run(run)
        rec = {"status": "finished", "action": plan.action, "step": plan.step,
               "wall_s": wall_time(run.out), "error": None}  # fmt: skip
        if plan.action == "skip":
            show.done(f"{run.name}: finished already ({plan.step} of {run.steps} steps), skipped")
        elif plan.action == "refuse":
            rec.update(status="failed", error=plan.why)
            show.done(f"{run.name}: FAILED: {plan.why}")
        else:
            if plan.action == "clear":
                show.line(f"{run.name}: files but no checkpoint (killed before its first one): "
                          "cleared, starting over")  # fmt: skip
                clear_folder(run.out)
            jobs.append(TrainJob(run, resume=plan.action == "resume"))
            show.watch(run, plan.step)
            rec["status"] = "queued"
        records[run.name] = rec
    try:
        for job, value in executor.map(train_run, jobs):
            run, rec = job.run, records[job.run.name]
            show.unwatch(run.name)
            if isinstance(value, Failure):
                step = last_logged_step(run.out / "train.csv") or rec["step"]
                rec.update(status="failed", error=value.error, step=step, wall_s=wall_time(run.out))
                show.done(f"{run.name}: FAILED at step {step} of {run.steps}: {value.error}")
                log.debug("%s: %s", run.name, value.traceback)
            else:
                rec.update(status="finished", **value)
                show.done(f"{run.name}: finished, {value['step']} steps in {value['wall_s']:.0f} s "
                          "of training over every process that trained it")  # fmt: skip
    finally:
        show.close()
    return records


def evaluate_grid(runs: list[Run], records: dict[str, dict], executor, maps: str, episodes: int,
                  seed: int, out: Path, progress: bool = True) -> dict[str, dict]:  # fmt: skip
    """Evaluate each finished run's policy file on ``maps`` (episodes ``seed ..``, the same for every
    run) into ``out/eval/<run>/``; per run name the summary. Failures go into ``records``."""
    results, jobs = {}, []
    finished = [r for r in runs if records[r.name]["status"] == "finished"]
    show = Progress("evaluations", len(finished), progress)
    for run in finished:
        job = EvalJob(run.name, str(policy_file(run.out)), str(maps), episodes, seed,
                      str(out / "eval" / run.name))  # fmt: skip
        cached = cached_eval(job)
        if cached is not None:
            results[run.name] = cached
            show.done(
                f"{run.name}: {Path(job.policy).name} was evaluated on these episodes already"
            )
        else:
            jobs.append(job)
    try:
        for job, value in executor.map(evaluate_run, jobs):
            if isinstance(value, Failure):
                records[job.name]["eval_error"] = value.error
                show.done(f"{job.name}: evaluation FAILED: {value.error}")
            else:
                results[job.name] = value
                show.done(f"{job.name}: evaluated {Path(job.policy).name} on {job.maps}: navigation "
                          f"{value['nav_success']:.0%}, extinguished {value['ext_success']:.0%}")  # fmt: skip
    finally:
        show.close()
    return results


def run(configs: Iterable[str | Path], seeds: Iterable[int], out: str | Path,
        steps: int | None = None, executor=None, eval_maps: str | None = None,
        eval_episodes: int = 10, eval_seed: int = 0, progress: bool = True) -> dict:  # fmt: skip
    """Train the grid (finished runs skipped), evaluate it when ``eval_maps`` is given, and write
    ``out/report.md`` and ``out/report.json``; the report."""
    from . import ablate_report

    out, configs, seeds = Path(out), [str(c) for c in configs], list(seeds)
    if eval_maps and eval_episodes < 1:
        raise ConfigError(f"--eval-episodes: expected a positive integer, got {eval_episodes}")
    if eval_maps and eval_seed < 0:
        raise ConfigError(f"--eval-seed: expected a seed >= 0, got {eval_seed}")
    runs = grid(configs, seeds, out, steps)
    if eval_maps:  # before any training, not after it in every evaluation job
        from .evaluate import check_maps

        check_maps(eval_maps, "--eval-maps")
    executor = executor or LocalExecutor(1)
    out.mkdir(parents=True, exist_ok=True)
    records = train_grid(runs, executor, progress)
    tests = {}
    if eval_maps:
        tests = evaluate_grid(runs, records, executor, eval_maps, eval_episodes, eval_seed, out,
                              progress)  # fmt: skip
    rows = [{"name": r.name, "variant": r.variant, "preset": r.preset, "seed": r.seed,
             "folder": str(r.out), "steps": r.steps, **records[r.name],
             "test": tests.get(r.name)} for r in runs]  # fmt: skip
    meta = {"configs": configs, "seeds": seeds, "steps": steps,
            "executor": type(executor).__name__,
            "eval": {"maps": str(eval_maps), "episodes": eval_episodes, "seed": eval_seed}
            if eval_maps else None}  # fmt: skip
    report = ablate_report.build(rows, meta)
    ablate_report.write(report, out)
    return report


def failed(report: dict) -> list[str]:
    """Names of the runs that failed to train or to evaluate."""
    return [r["name"] for r in report["runs"] if r["status"] != "finished" or r.get("eval_error")]
