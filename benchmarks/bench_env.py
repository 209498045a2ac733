"""Env steps per second on one core, per perception variant, and where a step's time goes.

    python benchmarks/bench_env.py [--maps maps/train] [--steps 1500] [--repeats 3] [--seed 0]
                                   [--baseline REV] [--json results/bench_env.json]
                                   [--out results/bench_env.md]

Variants of ``FireUGV-v0``: full perception (kiss-icp pose, fused detection: the default config),
the ground-truth pose (the oracle), fusion off (``fusion="none"``), full perception with the cameras
every second step (``EnvConfig.camera_period = 2``), and two full envs in a
``gymnasium.vector.AsyncVectorEnv`` (steps/s summed over both workers, on two cores). Actions are
uniform random from a fixed seed and episodes reset as they end (resets are in the time); every map's
world is built before timing. The single-env variants run pinned to one core with OpenCV and OpenMP
on one thread, interleaved over ``--repeats`` rounds; each reports its median round.

``--baseline REV`` also runs the ``fireugv`` package as it was at git revision ``REV`` (imported
under another name, so both run in the same process, interleaved) and reports the speed-up as a
ratio measured on the same machine at the same time: the only fair comparison on a shared machine.

The profile splits the full variant's step into its parts by wrapping each part's method on the
env's instances (the env itself is not changed): ms per env step, averaged over the run.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy loads

import argparse  # noqa: E402
import atexit  # noqa: E402
import dataclasses  # noqa: E402
import functools  # noqa: E402
import importlib  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tarfile  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from collections import defaultdict  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402

import fireugv  # noqa: E402
from fireugv.config import EnvConfig  # noqa: E402
from fireugv.runmeta import git_commit  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CURRENT = "fireugv.env"
BASELINE = "fireugv_baseline.env"  # the package at --baseline REV, imported under this name
# name -> (FireUGVEnv keywords, EnvConfig.camera_period, ThermalConfig.source)
VARIANTS = {
    "full": ({}, 1, "render"),
    "ground_truth_pose": ({"pose": "ground_truth"}, 1, "render"),
    "fusion_none": ({"fusion": "none"}, 1, "render"),
    "full_camera_period_2": ({}, 2, "render"),
    "full_thermal_rgb": ({}, 1, "rgb"),
    "full_camera_period_2_thermal_rgb": ({}, 2, "rgb"),
}
LABELS = {
    "full": "(a) full perception (kiss-icp pose, fused detection)",
    "ground_truth_pose": "(b) ground-truth pose (oracle)",
    "fusion_none": "(c) fusion off (`fusion=none`)",
    "vector_2_workers": "(d) AsyncVectorEnv, 2 full workers (total)",
    "full_camera_period_2": "(a) with `camera_period=2` (cameras every 2nd step)",
    "full_thermal_rgb": "(a) with `thermal.source=rgb` (one render per step)",
    "full_camera_period_2_thermal_rgb": "(a) with both",
}


def import_baseline(rev: str) -> str:
    """Import ``fireugv`` as it was at git revision ``rev`` as ``fireugv_baseline``; its commit."""
    commit = subprocess.run(["git", "rev-parse", "--short", rev], cwd=ROOT, capture_output=True,
                            text=True, check=True).stdout.strip()  # fmt: skip
    archive = subprocess.run(["git", "archive", commit, "fireugv"], cwd=ROOT, capture_output=True,
                             check=True).stdout  # fmt: skip
    tmp = Path(tempfile.mkdtemp(prefix="bench_env_"))
    atexit.register(shutil.rmtree, tmp, ignore_errors=True)
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(tmp, filter="data")
    (tmp / "fireugv").rename(tmp / "fireugv_baseline")  # its imports are relative: it runs as is
    sys.path.insert(0, str(tmp))
    importlib.import_module(BASELINE)
    return commit


def make_env(
    maps, camera_period: int = 1, thermal: str = "render", module: str = CURRENT, **options
):
    """A ``FireUGVEnv`` (from ``module``) on one thread with every map's world already built."""
    cv2.setNumThreads(1)
    mod = importlib.import_module(module)
    cfg = mod.EnvConfig(camera_period=camera_period)
    if thermal != "render":
        sim = cfg.sim
        cfg = dataclasses.replace(cfg, sim=dataclasses.replace(sim, thermal=dataclasses.replace(sim.thermal, source=thermal)))  # fmt: skip
    env = mod.FireUGVEnv(maps, config=cfg, **options)
    for spec in env.specs:  # build the worlds now, not inside the timed loop
        env.reset(seed=0, options={"map": spec.name})
    return env


def steps_per_second(env, steps: int, seed: int) -> float:
    """Random actions for ``steps`` steps from ``reset(seed)``, resetting as episodes end."""
    actions = np.random.default_rng(seed).integers(env.action_space.n, size=steps)
    env.reset(seed=seed)
    t0 = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(int(a))
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - t0)


def vector_steps_per_second(maps, steps: int, seed: int, module: str = CURRENT, workers: int = 2):
    """Total steps/s of ``workers`` full envs in an ``AsyncVectorEnv`` (autoreset), ``steps`` each."""
    import gymnasium as gym

    fns = [functools.partial(make_env, maps, module=module) for _ in range(workers)]
    envs = gym.vector.AsyncVectorEnv(fns, context="fork")  # workers inherit the imported baseline
    try:
        actions = np.random.default_rng(seed).integers(5, size=(steps, workers))
        envs.reset(seed=[seed + i for i in range(workers)])
        t0 = time.perf_counter()
        for a in actions:
            envs.step(a)
        return workers * steps / (time.perf_counter() - t0)
    finally:
        envs.close()


# ---------------------------------------------------------------------------------------- profile
class StageTimer:
    """Wraps instance methods so each call adds its time to a named stage."""

    def __init__(self):
        self.seconds: dict[str, float] = defaultdict(float)
        self.calls: dict[str, int] = defaultdict(int)

    def wrap(self, obj, method: str, stage: str) -> None:
        fn = getattr(obj, method)

        @functools.wraps(fn)
        def timed(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.seconds[stage] += time.perf_counter() - t0
                self.calls[stage] += 1

        setattr(obj, method, timed)


# (object path on the env, method, stage); the renders are also inside their camera's read
STAGES = [
    ("world", "step", "world.step"),
    ("lidar", "read", "lidar read"),
    ("wheel", "read", "wheel odometry"),
    ("pose_est", "update", "pose update (kiss-icp)"),
    ("occupancy", "update", "occupancy update"),
    ("camera", "read", "camera read (RGB-D)"),
    ("camera.cam", "render", "- of which its getCameraImage"),
    ("thermal", "read", "thermal read"),
    ("thermal.cam", "render", "- of which its getCameraImage"),
    ("_registration", "register", "registration"),
    ("detector", "detect", "detector"),
    ("heat", "update", "heat-grid update"),
    ("builder", "build", "observation build"),
]


def _resolve(env, path: str):
    obj = env
    for part in path.split("."):
        obj = getattr(obj, part, None)
    return obj


def profile(maps, steps: int, seed: int, module: str = CURRENT) -> dict:
    """ms per env step of each part of the full variant's step (``STAGES``), and the rest."""
    env = make_env(maps, module=module)
    timer = StageTimer()
    keys = []
    for i, (path, method, stage) in enumerate(STAGES):
        key = f"{i:02d} {stage}"  # the two render rows share a label
        objs = env._worlds.values() if path == "world" else [_resolve(env, path)]
        for obj in objs:
            if obj is not None and hasattr(obj, method):
                timer.wrap(obj, method, key)
        keys.append(key)
    timer.wrap(env, "step", "env.step")
    timer.wrap(env, "reset", "env.reset")
    sps = steps_per_second(env, steps, seed)
    env.close()
    n = timer.calls["env.step"]
    rows = [(k[3:], 1e3 * timer.seconds[k] / n) for k in keys]
    parts = sum(v for stage, v in rows if not stage.startswith("- "))
    rows.append(("env glue (reward, episode end, info, rest of _sense)",
                 1e3 * timer.seconds["env.step"] / n - parts))  # fmt: skip
    rows.append(("reset (amortised per step)", 1e3 * timer.seconds["env.reset"] / n))
    total = 1e3 * (timer.seconds["env.step"] + timer.seconds["env.reset"]) / n
    return {"steps_per_s": sps, "rows": rows, "total_ms": total, "steps": n,
            "camera_frames": timer.calls[keys[5]]}  # fmt: skip


# ------------------------------------------------------------------------- thermal.source = rgb
def thermal_agreement(maps, views: int = 40, seed: int = 0) -> dict:
    """How the thermal view reprojected from the RGB frame (``thermal.source = rgb``) differs from
    the thermal camera's own render, on views facing fires and heat sources (``bench_fusion``'s):
    the shares of pixels on another body and at another temperature, |dT| of noise-free frames."""
    if str(ROOT / "benchmarks") not in sys.path:  # run through ``fireugv bench``
        sys.path.insert(0, str(ROOT / "benchmarks"))
    from bench_fusion import sample_views

    from fireugv.config import SimConfig
    from fireugv.env import map_paths
    from fireugv.sim.mapfile import load_map
    from fireugv.sim.sensors import RgbdCamera, ThermalCamera
    from fireugv.sim.world import World

    cfg = SimConfig()
    quiet = dataclasses.replace(cfg.thermal, noise_std=0.0)
    pixels = other_body = other_temp = 0
    errors, secs = [], np.zeros(2)
    for path in map_paths(maps):
        world = World(load_map(path, cfg.robot.radius), cfg)
        world.reset(seed=seed)
        cam = RgbdCamera(cfg.camera)
        own, rgb_view = (
            ThermalCamera(quiet),
            ThermalCamera(dataclasses.replace(quiet, source="rgb")),
        )
        for s in (cam, own, rgb_view):
            s.reset(world)
        for pose, _ in sample_views(world, np.random.default_rng(seed), views):
            world.place_robot(pose)
            rgb = cam.read(world)
            t0 = time.perf_counter()
            a = own.read(world)
            t1 = time.perf_counter()
            b = rgb_view.read(world, rgb)
            secs += (t1 - t0, time.perf_counter() - t1)
            _, seg_a, _ = own.view.see(world)
            _, seg_b, _ = rgb_view.view.see(world, rgb)
            lut = world.temperature
            pixels += seg_a.size
            other_body += int((seg_a != seg_b).sum())
            other_temp += int((lut[seg_a + 1] != lut[seg_b + 1]).sum())
            errors.append(np.abs(a.temperature_c - b.temperature_c).ravel())
        world.close()
    err = np.concatenate(errors)
    return {"views": len(errors), "other_body": other_body / pixels, "other_temperature": other_temp / pixels,
            "abs_dt_mean": float(err.mean()), "abs_dt_p99": float(np.percentile(err, 99)),
            "abs_dt_max": float(err.max()), "read_ms_render": 1e3 * secs[0] / len(errors),
            "read_ms_rgb": 1e3 * secs[1] / len(errors)}  # fmt: skip


# ---------------------------------------------------------------------------------------- run
def run(
    maps: str | Path = ROOT / "maps" / "train",
    steps: int = 1500,
    seed: int = 0,
    repeats: int = 3,
    pin: bool = True,
    vector: bool = True,
    variants: tuple = tuple(VARIANTS),
    baseline: str | None = None,
    thermal_views: int = 40,
) -> dict:
    """Steps/s per variant (median over ``repeats`` interleaved rounds), the vector env's and the
    profile of the full variant; with ``baseline`` (a git revision), the same for that revision."""
    modules = {"current": CURRENT}
    base_commit = None
    if baseline:
        base_commit = import_baseline(baseline)
        modules["baseline"] = BASELINE
    cores = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
    if pin and cores:
        os.sched_setaffinity(0, {cores[0]})
    try:
        envs = {}  # each variant's implementations back to back: a round's pair shares the load
        for name in variants:
            for impl, module in modules.items():
                options, period, thermal = VARIANTS[name]
                if impl == "baseline" and thermal != "render":
                    continue  # not an option before this change
                envs[name, impl] = make_env(maps, period, thermal, module, **options)
        rounds = defaultdict(list)
        for k in range(repeats):
            for name in variants:  # the pair's order alternates from round to round
                for impl in list(modules)[:: -1 if k % 2 else 1]:
                    if (name, impl) in envs:
                        rounds[impl, name].append(steps_per_second(envs[name, impl], steps, seed))
        for env in envs.values():
            env.close()
        profiles = {impl: profile(maps, steps, seed, module) for impl, module in modules.items()}
    finally:
        if pin and cores:
            os.sched_setaffinity(0, set(cores))
    if vector:  # after the pinned runs: the workers get all cores
        for k in range(repeats):
            for impl, module in list(modules.items())[:: -1 if k % 2 else 1]:
                rounds[impl, "vector_2_workers"].append(
                    vector_steps_per_second(maps, steps, seed, module)
                )
    thermal = thermal_agreement(maps, thermal_views, seed) if thermal_views else None
    rows = {impl: {} for impl in modules}
    for name in LABELS:  # in the order of the labels: (a) to (d), then the options
        for impl in modules:
            if (impl, name) in rounds:
                r = rounds[impl, name]
                rows[impl][name] = {"steps_per_s": float(np.median(r)), "rounds": r}
        if ("baseline", name) in rounds:  # the median of each round's ratio: robust to load drift
            pairs = zip(rounds["current", name], rounds["baseline", name])
            rows["current"][name]["speedup"] = float(np.median([a / b for a, b in pairs]))
    cfg = EnvConfig()
    return {
        "maps": _relative(maps), "steps": steps, "seed": seed, "repeats": repeats,
        "cores": 1 if pin else len(cores), "vector_cores": len(cores),
        "fireugv": fireugv.__version__, "commit": git_commit(), "baseline": base_commit,
        "cpu": platform.processor() or platform.machine(), "rows": rows, "profiles": profiles,
        "thermal_rgb": thermal,
        "camera": f"{cfg.sim.camera.width}x{cfg.sim.camera.height}",
        "thermal": f"{cfg.sim.thermal.width}x{cfg.sim.thermal.height}",
        "lidar_beams": cfg.sim.lidar.beams, "config": dataclasses.asdict(cfg),
    }  # fmt: skip


def _relative(path) -> str:
    path = Path(path).resolve()
    return str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)


def table(result: dict) -> str:
    base = result["baseline"]
    lines = [
        f"maps: {result['maps']}, {result['steps']} random-action steps per round (seed "
        f"{result['seed']}), median of {result['repeats']} interleaved rounds, {result['cores']} "
        f"core (vector env: {result['vector_cores']} cores); camera {result['camera']}, thermal "
        f"{result['thermal']}, LiDAR {result['lidar_beams']} beams; commit {result['commit']}"
        + (f", baseline {base}" if base else ""),
        "",
    ]
    cur = result["rows"]["current"]
    if base:
        old = result["rows"]["baseline"]
        lines += ["| variant | steps/s | ms/step | baseline steps/s | speed-up (median of round ratios) "
                  "| rounds (now; baseline) |",
                  "|---|---:|---:|---:|---:|---|"]  # fmt: skip
    else:
        lines += ["| variant | steps/s | ms/step | rounds |", "|---|---:|---:|---|"]
    for name, r in cur.items():
        v = r["steps_per_s"]
        rounds = ", ".join(f"{x:.0f}" for x in r["rounds"])
        row = f"| {LABELS.get(name, name)} | {v:.0f} | {1e3 / v:.2f} |"
        if base and name in old:
            b = old[name]["steps_per_s"]
            rounds += "; " + ", ".join(f"{x:.0f}" for x in old[name]["rounds"])
            row += f" {b:.0f} | {r['speedup']:.2f}x |"
        elif base:
            row += " - | - |"
        lines.append(f"{row} {rounds} |")
    profs = result["profiles"]
    p = profs["current"]
    lines += [
        "",
        f"Where the time goes in (a) ({p['steps']} steps, {p['camera_frames']} camera frames; "
        f"{p['steps_per_s']:.0f} steps/s with the timers on), ms per env step:",
        "",
    ]
    if base:
        q = profs["baseline"]
        lines += ["| part | ms | share | baseline ms |", "|---|---:|---:|---:|"]
        for (stage, ms), (_, old_ms) in zip(p["rows"], q["rows"]):
            lines.append(
                f"| {stage} | {ms:.3f} | {100 * ms / p['total_ms']:.0f} % | {old_ms:.3f} |"
            )
        lines.append(f"| **total** | {p['total_ms']:.3f} | 100 % | {q['total_ms']:.3f} |")
    else:
        lines += ["| part | ms | share |", "|---|---:|---:|"]
        for stage, ms in p["rows"]:
            lines.append(f"| {stage} | {ms:.3f} | {100 * ms / p['total_ms']:.0f} % |")
        lines.append(f"| **total** | {p['total_ms']:.3f} | 100 % |")
    t = result.get("thermal_rgb")
    if t:
        lines += [
            "",
            f"`thermal.source=rgb` against the thermal camera's own render ({t['views']} views facing "
            f"fires and heat sources, noise off): {100 * t['other_body']:.2f} % of pixels on another "
            f"body, {100 * t['other_temperature']:.2f} % at another temperature (edges of hot objects); "
            f"|dT| mean {t['abs_dt_mean']:.2f}, p99 {t['abs_dt_p99']:.1f}, max {t['abs_dt_max']:.0f} degC; "
            f"thermal read {t['read_ms_render']:.2f} -> {t['read_ms_rgb']:.2f} ms",
        ]
    return "\n".join(lines)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--maps", default=str(ROOT / "maps" / "train"), help="folder of maps or one map YAML"
    )
    ap.add_argument("--steps", type=int, default=1500, help="steps per variant and round")
    ap.add_argument("--repeats", type=int, default=3, help="rounds (the median is reported)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--baseline", metavar="REV", help="also time fireugv at this git revision")
    ap.add_argument("--json", type=Path, help="also write the numbers here")
    ap.add_argument("--out", type=Path, help="also write the Markdown table here")
    ap.add_argument("--all-cores", action="store_true", help="do not pin the process to one core")
    ap.add_argument("--no-vector", action="store_true", help="skip the AsyncVectorEnv variant")
    ap.add_argument("--thermal-views", type=int, default=40,
                    help="views per map for the thermal.source=rgb agreement check (0: skip)")  # fmt: skip
    args = ap.parse_args(argv)
    result = run(args.maps, args.steps, args.seed, args.repeats, pin=not args.all_cores,
                 vector=not args.no_vector, baseline=args.baseline, thermal_views=args.thermal_views)  # fmt: skip
    text = table(result)
    print(text)
    for path, body in ((args.json, json.dumps(result, indent=2)), (args.out, text + "\n")):
        if path:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(body)


if __name__ == "__main__":
    main()
