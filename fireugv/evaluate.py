"""``fireugv evaluate``: run policies over a map set on the same fixed-seed episodes and report the
paper's metrics with 95 % intervals and its tests.

Episodes are spread evenly over the maps, as the paper's protocol does: episode ``i`` (seed
``seed + i``) runs on map ``i mod n`` of the set's sorted files, its fires and spawn drawn from its
seed, so 50 episodes on 5 maps are 10 per map, the same for every policy.

Metrics per policy: navigation success (the robot's edge within 0.5 m of a burning fire's edge at
some step), extinguishing success (every fire out before the step limit), time-to-extinguish [s]
over successes and with failures counted at the limit, collisions per episode, water used, a
per-map breakdown with its episode counts, and why each failed episode failed (``fireugv.failures``).
With two policies: a two-sample t-test on TTE (failures at the limit) and chi-square tests on both
success rates (scipy).

Policies: a DQN checkpoint (``.pt``), ``random``, a ``HeuristicConfig`` YAML, and the heuristic
presets (``HEURISTICS``): ``astar`` (the paper's baseline: frontier exploration), ``astar_fallback``
(``astar`` with doors planned through only where the LiDAR map has no way, the fire's plan too,
without the clear-heading steering, the path out of the inflation, the grown door leaves and the
front check on the latest scan and the frontiers at space no beam has reached), ``astar_viewpoint``
(the camera-viewpoint searcher), and labelled ground-truth variants for measuring the task's
parts: ``astar_fires`` (``astar`` with the true fires painted into its heat belief) and ``oracle``
(the true building, fires and pose: the task's ceiling; ``fireugv.oracle``).

The policies and every map are checked in the calling process first (``check_maps``); the episodes
then run in ``workers`` processes (``fireugv.executors.ProcessPool``), and the first that fails, or
whose worker dies, ends the evaluation with its error.
"""

from __future__ import annotations

import json
import logging
import math
import os
from contextlib import closing
from pathlib import Path

import numpy as np

from .config import EnvConfig
from .errors import FireUGVError
from .figures import save_figure

log = logging.getLogger(__name__)

HEURISTICS = {  # name -> (HeuristicConfig preset, belief source: fireugv.oracle.SOURCES)
    "astar": ("default", "sensors"),
    "astar_paper": ("paper", "sensors"),
    "astar_fallback": ("fallback", "sensors"),
    "astar_viewpoint": ("viewpoint", "sensors"),
    "astar_fires": ("default", "fires"),
    "oracle": ("oracle", "oracle"),
}
POLICIES = (*HEURISTICS, "random")
PROTOCOL = "balanced"
"""episode i on map i mod n (the paper's protocol); recorded in results.json's meta"""


def make_policy(name: str, seed: int):
    from .agent.heuristic import make_heuristic, preset
    from .agent.random_policy import RandomPolicy

    if name in HEURISTICS:
        return make_heuristic(preset(HEURISTICS[name][0]))
    if Path(name).suffix in (".yaml", ".yml"):
        return make_heuristic(heuristic_file(name))
    if name == "random":
        return RandomPolicy(seed)
    if Path(name).suffix == ".pt":
        from .agent.policy import DQNPolicy

        return DQNPolicy(name, seed=seed)
    if Path(name).is_dir():
        raise FireUGVError(
            f"--policy {name}: a folder; pass a checkpoint in it (a run's best.pt or "
            "checkpoints/last.pt)"
        )
    raise FireUGVError(
        f"--policy {name!r}: expected one of {', '.join(POLICIES)}, a checkpoint .pt, or a "
        "HeuristicConfig .yaml"
    )


def check_maps(maps, what: str = "--maps", robot_radius: float = 0.25) -> list[Path]:
    """The map files of ``maps`` (a folder of YAMLs, one YAML, or a list of either), each loaded and
    validated here, so that bad input is one clear error before any worker starts.

    Raises
    ------
    FireUGVError : naming ``what`` (the option or field the maps came from) and the path, for a path
        that does not exist or a folder without ``*.yaml``; ``MapError`` for a malformed map.
    """
    from .sim.mapfile import load_map

    files: list[Path] = []
    for m in map(Path, maps if isinstance(maps, (list, tuple)) else [maps]):
        if m.is_dir():
            found = sorted(m.glob("*.yaml"))
            if not found:
                raise FireUGVError(f"{what} {m}: a folder with no map files (*.yaml) in it")
            files.extend(found)
        elif m.is_file():
            files.append(m)
        else:
            where = "" if m.is_absolute() else f" (relative to the current folder {Path.cwd()})"
            raise FireUGVError(f"{what} {m}: no such map file or folder{where}")
    for f in files:
        load_map(f, robot_radius)
    return files


def heuristic_file(path: str):
    """``HeuristicConfig`` from a YAML of its fields (the defaults for the rest; a top-level
    ``belief:`` names its belief source, ``belief_source``); a clear error names the file and field."""
    from .config import HeuristicConfig, load_config
    from .oracle import SOURCES

    try:
        source = belief_source(path)
        if source not in SOURCES:
            raise ValueError(f"belief: {source!r}, expected one of {', '.join(SOURCES)}")
        return load_config(path, HeuristicConfig(), skip=("belief",))
    except Exception as e:
        raise FireUGVError(f"--policy {path}: {e}") from e


def belief_source(name: str) -> str:
    """What policy ``name``'s belief is made from (``fireugv.oracle.SOURCES``): the preset's, a
    HeuristicConfig YAML's ``belief:`` key, else ``sensors``."""
    from .config import yaml_key

    if name in HEURISTICS:
        return HEURISTICS[name][1]
    if Path(name).suffix in (".yaml", ".yml") and Path(name).is_file():
        return str(yaml_key(name, "belief", "sensors"))
    return "sensors"


def policy_config(name: str) -> dict | None:
    """The resolved settings of a heuristic policy (for results.json), None for the others."""
    from .agent.heuristic import preset
    from .config import to_dict

    if Path(name).suffix in (".yaml", ".yml"):
        return to_dict(heuristic_file(name))
    return to_dict(preset(HEURISTICS[name][0])) if name in HEURISTICS else None


def _one_thread() -> None:
    """Pool workers: one thread each for OpenCV and torch (a worker per core, no oversubscription)."""
    import cv2

    cv2.setNumThreads(1)
    os.environ["OMP_NUM_THREADS"] = "1"  # OpenMP libraries loaded later
    import torch  # already imported by the time a checkpoint policy loads: the variable is too late

    torch.set_num_threads(1)


def run_episode(job: dict) -> dict:
    """One episode of ``job['policy']`` on ``job['maps']`` with ``job['seed']``; its metrics and path."""
    import gymnasium as gym

    import fireugv  # noqa: F401

    from .failures import EpisodeWitness
    from .geometry import Pose2
    from .oracle import belief_of, world_to_map
    from .record import make_recorder

    env = gym.make("FireUGV-v0", maps=job["maps"], config=job["config"])
    u = env.unwrapped
    policy = make_policy(job["policy"], job["seed"])
    source = belief_source(job["policy"])
    belief = belief_of(source)
    names = [s.name for s in u.specs]
    obs, info = env.reset(seed=job["seed"], options={"map": names[job["episode"] % len(names)]})
    policy.reset()
    witness = EpisodeWitness(job["config"].sim.robot.radius)
    rec = make_recorder(job.get("record"))
    rec.start(u)
    path, ret = [u.truth.robot_pose.as_array()[:2]], 0.0
    while True:
        b = belief(env)
        witness.update(u.truth, b, Pose2() if source == "oracle" else world_to_map(env))
        action = policy.act(obs, b)
        obs, r, terminated, truncated, info = env.step(action)
        ret += r
        rec.log(u, action, r, ret)
        path.append(u.truth.robot_pose.as_array()[:2])
        if terminated or truncated:
            break
    rec.close()
    failure, detail = witness.verdict(u.truth, job["config"].max_steps)
    dt = job["config"].sim.physics.control_dt
    out = {
        "policy": job["policy"], "seed": job["seed"], "map": info["map"], "fires": info["fires"],
        "nav_success": bool(info["reached_fire"]), "ext_success": bool(terminated),
        "tte_s": info["step"] * dt if terminated else None, "tte_at_limit_s": info["step"] * dt,
        "collisions": info["collisions"], "water_used": info["water_used"], "return": ret,
        "steps": info["step"], "path": np.array(path).tolist(), "map_source": u.world.spec.source,
        "failure": failure, "failure_detail": detail, "fire_steps": witness.first_steps(),
        "belief": source,
    }  # fmt: skip
    env.close()
    return out


def wilson(k: int, n: int, z: float = 1.96) -> list[float]:
    """95 % Wilson score interval of a proportion."""
    if n == 0:
        return [float("nan"), float("nan")]
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return [max(0.0, c - h), min(1.0, c + h)]


def mean_ci(x) -> tuple[float, list[float]]:
    """Mean and 95 % t interval."""
    from scipy import stats

    x = np.asarray([v for v in x if v is not None], dtype=float)
    if len(x) == 0:
        return float("nan"), [float("nan"), float("nan")]
    m = float(x.mean())
    if len(x) < 2 or x.std() == 0:
        return m, [m, m]
    h = float(stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / math.sqrt(len(x)))
    lo = m - h if x.min() < 0 else max(m - h, 0.0)  # counts and times are never negative
    return m, [lo, m + h]


def summarize(episodes: list[dict]) -> dict:
    from .failures import counts

    n = len(episodes)
    nav = sum(e["nav_success"] for e in episodes)
    ext = sum(e["ext_success"] for e in episodes)
    tte, tte_ci = mean_ci([e["tte_s"] for e in episodes])
    tte_all, tte_all_ci = mean_ci([e["tte_at_limit_s"] for e in episodes])
    col, col_ci = mean_ci([e["collisions"] for e in episodes])
    water, _ = mean_ci([e["water_used"] for e in episodes])
    ret, _ = mean_ci([e["return"] for e in episodes])
    return {
        "episodes": n, "nav_success": nav / n, "nav_success_ci": wilson(nav, n),
        "ext_success": ext / n, "ext_success_ci": wilson(ext, n),
        "tte_mean": tte, "tte_mean_ci": tte_ci, "tte_with_failures_mean": tte_all, "tte_with_failures_ci": tte_all_ci,
        "collisions_per_episode": col, "collisions_per_episode_ci": col_ci, "water_used_mean": water,
        "return_mean": ret, "failures": counts(episodes),
    }  # fmt: skip


def summarize_per_map(episodes: list[dict]) -> dict:
    """``summarize`` of all the episodes, with ``per_map``: the same for each map's episodes."""
    maps = sorted({e["map"] for e in episodes})
    return summarize(episodes) | {
        "per_map": {m: summarize([e for e in episodes if e["map"] == m]) for m in maps}
    }


def compare(a: list[dict], b: list[dict]) -> dict:
    """The paper's tests: Welch t-test on TTE (failures at the limit), chi-square on both successes."""
    from scipy import stats

    out = {}
    ta, tb = [e["tte_at_limit_s"] for e in a], [e["tte_at_limit_s"] for e in b]
    if np.std(ta) + np.std(tb) > 0:
        t = stats.ttest_ind(ta, tb, equal_var=False)
        out["tte_t_test"] = {"t": float(t.statistic), "p": float(t.pvalue)}
    else:
        out["tte_t_test"] = {"t": 0.0, "p": 1.0}
    for key in ("nav_success", "ext_success"):
        table = np.array([[sum(e[key] for e in a), len(a) - sum(e[key] for e in a)],
                          [sum(e[key] for e in b), len(b) - sum(e[key] for e in b)]])  # fmt: skip
        if (table.sum(axis=0) == 0).any():
            out[f"{key}_chi2"] = {"chi2": 0.0, "p": 1.0}  # both policies all-or-nothing alike
        else:
            chi2, p, _, _ = stats.chi2_contingency(table)
            out[f"{key}_chi2"] = {"chi2": float(chi2), "p": float(p)}
    return out


def evaluate(policies: list[str], maps, episodes: int, seed: int, out: str | Path, workers: int = 2,
             record: bool | int = False, config: EnvConfig | None = None, progress: bool = True) -> dict:  # fmt: skip
    """Run every policy on episodes ``seed .. seed + episodes - 1``; write results into ``out``.

    ``record``: True writes a Rerun recording of every episode, an int K of each policy's first K."""
    from tqdm import tqdm

    from .executors import Failure, InlinePool, ProcessPool

    for name, v in (("episodes", episodes), ("workers", workers)):
        if v < 1:
            raise FireUGVError(f"--{name}: expected a positive integer, got {v}")
    cfg = config or EnvConfig()
    for p in policies:
        make_policy(p, 0)  # fail fast on a bad name
    check_maps(maps, robot_radius=cfg.sim.robot.radius)  # here, not in a worker
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    jobs = [{"policy": p, "maps": str(maps), "seed": seed + i, "episode": i, "config": cfg,
             "record": str(out / f"{Path(p).stem}_ep{i:03d}.rrd") if record is True or i < int(record) else None}
            for p in policies for i in range(episodes)]  # fmt: skip
    bar = tqdm(total=len(jobs), desc="episodes", unit="ep", disable=not progress)
    pool = ProcessPool(workers, initializer=_one_thread) if workers > 1 else InlinePool()
    done = []
    with closing(pool.map(run_episode, jobs)) as results, bar:
        for job, r in results:  # the first failure ends the pool: its workers stop
            if isinstance(r, Failure):
                log.debug("%s", r.traceback)
                raise FireUGVError(f"{job['policy']} episode {job['episode']} (seed {job['seed']}) "
                                   f"failed: {r.error}")  # fmt: skip
            done.append(r)
            bar.update(1)
    by_policy = {
        p: sorted((e for e in done if e["policy"] == p), key=lambda e: e["seed"]) for p in policies
    }
    results = {p: summarize_per_map(eps) for p, eps in by_policy.items()}
    if len(policies) == 2:
        results["tests"] = compare(by_policy[policies[0]], by_policy[policies[1]])
    results["meta"] = {"maps": str(maps), "episodes": episodes, "seed": seed, "policies": policies,
                       "pose": cfg.mapping.pose, "fusion": cfg.perception.mode, "protocol": PROTOCOL,
                       "beliefs": {p: belief_source(p) for p in policies},
                       "heuristic": {p: policy_config(p) for p in policies if policy_config(p)}}  # fmt: skip
    (out / "results.json").write_text(json.dumps(results, indent=2))
    (out / "episodes.json").write_text(
        json.dumps([{k: v for k, v in e.items() if k != "path"} for e in done], indent=2)
    )
    (out / "results.md").write_text(table(results, policies))
    plots(by_policy, results, policies, out)
    return results


def table(results: dict, policies: list[str]) -> str:
    def ci(v, c, pct=False):
        f = (lambda x: f"{100 * x:.0f} %") if pct else (lambda x: f"{x:.2f}")
        return f"{f(v)} [{f(c[0])}, {f(c[1])}]" if not math.isnan(v) else "—"

    lines = ["| policy | episodes | navigation success | extinguishing success | TTE s (successes) | "
             "TTE s (failures at limit) | collisions / episode |", "|---|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for p in policies:
        r = results[p]
        lines.append(f"| {p} | {r['episodes']} | {ci(r['nav_success'], r['nav_success_ci'], True)} | "
                     f"{ci(r['ext_success'], r['ext_success_ci'], True)} | {ci(r['tte_mean'], r['tte_mean_ci'])} | "
                     f"{ci(r['tte_with_failures_mean'], r['tte_with_failures_ci'])} | "
                     f"{ci(r['collisions_per_episode'], r['collisions_per_episode_ci'])} |")  # fmt: skip
    from .failures import CATEGORIES

    lines += ["", "Failed episodes by stage (`fireugv.failures`):", "",
              "| policy | " + " | ".join(CATEGORIES) + " |", "|---|" + "---:|" * len(CATEGORIES)]  # fmt: skip
    for p in policies:
        f = results[p]["failures"]
        lines.append(f"| {p} | " + " | ".join(str(f[c]) for c in CATEGORIES) + " |")
    lines += ["", "Per map (episodes, navigation, extinguishing):", "",
              "| map | " + " | ".join(policies) + " |", "|---|" + "---:|" * len(policies)]  # fmt: skip
    for m in results[policies[0]]["per_map"]:
        cells = []
        for p in policies:
            r = results[p]["per_map"].get(m)
            cells.append(f"{r['episodes']}: {100 * r['nav_success']:.0f} % / {100 * r['ext_success']:.0f} %"
                         if r else "—")  # fmt: skip
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    if "tests" in results:
        t = results["tests"]
        lines += ["", f"TTE t-test: t = {t['tte_t_test']['t']:.2f}, p = {t['tte_t_test']['p']:.3g}; "
                  f"navigation chi-square p = {t['nav_success_chi2']['p']:.3g}; "
                  f"extinguishing chi-square p = {t['ext_success_chi2']['p']:.3g}"]  # fmt: skip
    return "\n".join(lines) + "\n"


def plots(by_policy: dict, results: dict, policies: list[str], out: Path) -> None:
    """metrics.png (bars with 95 % intervals) and one trajectories PNG per map."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .mapview import render_map
    from .sim.mapfile import load_map

    fig, axes = plt.subplots(1, 3, figsize=(10, 3), dpi=80)
    for ax, (key, label) in zip(axes, [("nav_success", "navigation success"), ("ext_success", "extinguishing success"),
                                       ("collisions_per_episode", "collisions / episode")]):  # fmt: skip
        vals = [results[p][key] for p in policies]
        cis = [results[p][key + "_ci"] for p in policies]
        err = np.abs(np.array([[v - c[0], c[1] - v] for v, c in zip(vals, cis)]).T)
        ax.bar(
            policies, vals, yerr=err, capsize=4, color=["tab:blue", "tab:orange"][: len(policies)]
        )
        ax.set_title(label)
    fig.tight_layout()
    save_figure(fig, out / "metrics.png")
    plt.close(fig)
    maps = {}
    for p, eps in by_policy.items():
        for e in eps:
            maps.setdefault(e["map_source"], {}).setdefault(
                f"{p} seed {e['seed']}", np.array(e["path"])
            )
    for source, paths in maps.items():
        spec = load_map(source)
        render_map(spec, out / f"trajectories_{spec.name}.png", title=f"{spec.name}: trajectories",
                   trajectories=dict(list(paths.items())[:8]))  # fmt: skip
