"""The ``fireugv`` command line: the only place that prints and turns errors into exit codes."""

from __future__ import annotations

import argparse
import dataclasses
import signal
import sys
from pathlib import Path

from . import __version__
from .errors import FireUGVError

DEFAULT_CONFIG = Path("configs/main.yaml")
"""``fireugv train``'s preset when no --config is given (the main result's DQN+PER), read from the
current folder: configs/ and the maps its paths name are the repository's, not an installed
package's"""
"""what a training checkpoint (a run's checkpoints/last.pt) holds beyond a policy file (best.pt)"""

EPILOG = """examples:
  fireugv demo                                  scripted drive on a shipped test map, table + PNGs
  fireugv train --out runs/main_s0 --seed 0     train configs/main.yaml (run from the repository root)
  fireugv evaluate --policy runs/main_s0/best.pt --vs astar --maps maps/test --episodes 50
  fireugv slam out/drive.clf --out out/slam    map a 2D laser log: trajectory, ROS map, PNG, Rerun
  fireugv maps check maps/train/*.yaml          validate maps (exit 1 and say why if any is bad)
  fireugv maps show maps/test/ring_a.yaml --out ring.png
  fireugv maps generate --kind rooms --seed 7 --out my_rooms.yaml
  fireugv bench world --json out/bench_world.json
  fireugv bench env --baseline HEAD --out results/bench_env.md   env steps/s now vs the last commit
  fireugv ablate --configs configs/paper.yaml configs/no_per.yaml --seeds 0 1 2 --out runs/ablate \\
      --parallel 2 --eval-maps maps/test     preset x seed grid, resumable; report.md/json
"""


# ---------------------------------------------------------------------- argument checks
def positive_int(text: str) -> int:
    """argparse type of a count (episodes, steps, workers): an integer >= 1."""
    v = int(text)
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {v}")
    return v


def nonnegative_int(text: str) -> int:
    """argparse type of a seed or an optional count: an integer >= 0."""
    v = int(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {v}")
    return v


def nonnegative_float(text: str) -> float:
    """argparse type of a multiplier: a number >= 0."""
    v = float(text)
    if not v >= 0:  # NaN too
        raise argparse.ArgumentTypeError(f"expected a number >= 0, got {text}")
    return v


def positive_float(text: str) -> float:
    """argparse type of a length: a number > 0."""
    v = float(text)
    if not v > 0:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text}")
    return v


def out_folder(path: str, flag: str = "--out") -> Path:
    """``path`` as an output folder: absent (it is made) or a folder, never a file."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise FireUGVError(f"{flag} {p}: exists and is not a folder")
    return p


def checked_checkpoint(path: str | Path, flag: str, training: bool = False) -> dict:
    """The fireugv checkpoint at ``path``, checked in this process before any worker starts: a
    policy file (a run's best.pt or checkpoints/last.pt) or, with ``training``, a training checkpoint
    (checkpoints/last.pt, which also holds the learner and the loop's state)."""
    import zipfile

    from .agent.policy import load_checkpoint

    p = Path(path)
    if not p.is_file():
        raise FireUGVError(f"{flag} {p}: checkpoint not found")
    if not zipfile.is_zipfile(p):
        raise FireUGVError(f"{flag} {p}: not a torch checkpoint (torch.save writes a zip archive; "
                           "this file is not one)")  # fmt: skip
    try:
        ck = load_checkpoint(p)
    except FireUGVError as e:  # torch's own reasons run to many lines: the first says it
        raise FireUGVError(f"{flag} {str(e).splitlines()[0]}") from None
    from .checkpoint import missing_training_state

    missing = missing_training_state(ck)
    if training and missing:
        raise FireUGVError(f"{flag} {p}: a policy file (like best.pt), not a training checkpoint: "
                           f"it holds no training state ({', '.join(missing)}) to resume from")  # fmt: skip
    return ck


def default_config() -> Path:
    """``DEFAULT_CONFIG`` in the current folder, or a clear error saying where to run from."""
    if DEFAULT_CONFIG.is_file():
        return DEFAULT_CONFIG
    checkout = Path(__file__).resolve().parents[1]
    where = (f"the repository root ({checkout})" if (checkout / DEFAULT_CONFIG).is_file() else
             "the repository root (an installed package has no configs/ or maps/)")  # fmt: skip
    raise FireUGVError(f"--config: the default {DEFAULT_CONFIG} is not in the current folder "
                       f"{Path.cwd()}; run from {where} or pass --config PRESET.yaml")  # fmt: skip


# ---------------------------------------------------------------------- commands
def cmd_maps_check(args) -> int:
    from .sim.mapfile import load_map

    bad, files = 0, []
    for p in map(Path, args.files):
        found = sorted(p.glob("*.yaml")) if p.is_dir() else [p]
        if not found:
            print(f"FAIL {p}: a folder with no map files (*.yaml) in it")
            bad += 1
        files += found
    for path in files:
        try:
            m = load_map(path, args.robot_radius)
        except FireUGVError as exc:
            print(f"FAIL {exc}")
            bad += 1
            continue
        x0, x1, y0, y1 = m.grid.extent
        print(
            f"ok   {path}: {m.geometry} map {x1 - x0:.1f} x {y1 - y0:.1f} m, {len(m.walls)} wall boxes, "
            f"{len(m.doors)} doors, {len(m.carts)} carts, {len(m.fire_zones)} fire zones, "
            f"{len(m.heat_sources)} heat sources"
        )
    return 1 if bad else 0


def cmd_maps_show(args) -> int:
    from .mapview import render_map
    from .sim.mapfile import load_map

    spec = load_map(args.file)
    out = render_map(spec, args.out, title=args.title)
    print(f"wrote {out}")
    return 0


def cmd_maps_generate(args) -> int:
    from .sim.mapfile import load_map
    from .sim.mapgen import generate, write_map

    data = generate(args.kind, args.seed)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_map(data, out)
    spec = load_map(out)  # what we write must load
    x0, x1, y0, y1 = spec.grid.extent
    print(f"wrote {out}: {args.kind} seed {args.seed}, {x1 - x0:.1f} x {y1 - y0:.1f} m")
    if args.png:
        from .mapview import render_map

        print(f"wrote {render_map(spec, args.png)}")
    return 0


def cmd_demo(args) -> int:
    from tqdm import tqdm

    from .demo import run

    shipped = sorted((Path(__file__).resolve().parents[1] / "maps" / "test").glob("*.yaml"))
    if args.map is None and not shipped:
        raise FireUGVError("--map: no shipped test maps next to this package (an installed package "
                           "has no maps/): pass --map FILE.yaml")  # fmt: skip
    out_folder(args.out)
    if args.carmen is not None and Path(args.carmen).suffix == ".relations":
        raise FireUGVError(f"--carmen {args.carmen}: expected a log path other than the "
                           "relations file's (.relations, written beside it)")  # fmt: skip
    with tqdm(total=args.steps, desc="scripted drive", unit="step") as bar:
        s = run(args.map or shipped[0], steps=args.steps, seed=args.seed, out=args.out,
                progress=bar, carmen=args.carmen)  # fmt: skip
    files = [*s.get("pngs", []), *(s[k] for k in ("carmen", "relations") if k in s)]
    row = {k: v for k, v in s.items() if k not in ("pngs", "carmen", "relations")}
    print()
    print("| " + " | ".join(row) + " |")
    print("|" + "---|" * len(row))
    print("| " + " | ".join(str(v) for v in row.values()) + " |")
    for path in files:
        print(f"wrote {path}")
    return 0


def cmd_slam(args) -> int:
    import yaml
    from tqdm import tqdm

    from .config import MappingConfig, dotted_overrides, override
    from .geometry import relative_pose
    from .mapping.logs import read_log
    from .mapping.metrics import ate_rmse, read_relations, relation_error
    from .mapping.noise import fit_wheel_noise, prior_of, robot_profile
    from .slam import run_log, summary_table, within, write_outputs

    carmen = args.format == "carmen" or (args.format == "auto" and Path(args.log).suffix.lower() != ".csv")
    kw = {"fov_deg": args.fov_deg, "max_range": args.flaser_max_range} if carmen else {}
    log = read_log(args.log, args.format, **kw)
    out_folder(args.out)
    sensor_range = max(s.max_range for s in log.scans)
    cfg = override(MappingConfig(pose=args.pose, cell=args.cell,
                                 max_range=min(sensor_range, args.max_range)),
                   {"graph": {"front_end": args.front_end}}, "--front-end")  # fmt: skip
    robot = None
    if args.robot:
        path = Path(args.robot)
        if not path.is_file():
            raise FireUGVError(f"--robot {path}: file not found")
        robot = yaml.safe_load(path.read_text()) or {}
        if not isinstance(robot, dict):
            raise FireUGVError(f"--robot {path}: expected a mapping with a `mapping:` section")
    cfg = override(robot_profile(cfg, robot), dotted_overrides(args.set), "--set")
    if args.fit_noise:
        fit = fit_wheel_noise(((within(s, cfg.max_range), o) for _, s, o in log.readings()), cfg)
        body = {"mapping": fit["mapping"]}
        note = (f"# wheel-odometry prior fitted by `fireugv slam --fit-noise` from {args.log}\n"
                f"# well-fixed steps used: {fit['steps']}; left at the generic profile: "
                f"{fit['unfitted'] or 'none'}\n")  # fmt: skip
        Path(args.fit_noise).parent.mkdir(parents=True, exist_ok=True)
        Path(args.fit_noise).write_text(note + yaml.safe_dump(body, sort_keys=False))
        print(f"wrote {args.fit_noise}: {fit['mapping']}")
        cfg = override(cfg, fit["mapping"], "fitted")
    with tqdm(total=len(log), desc=f"slam ({cfg.pose})", unit="scan") as bar:
        result = run_log(log, cfg, bar)
    summary = {"log": str(args.log), **result.stats, "prior": prior_of(cfg)}
    if args.relations:
        rel_stamps, rel = read_relations(args.relations)
        try:
            summary["relations"] = relation_error(result.stamps, result.trajectory, rel_stamps, rel)
        except ValueError as e:  # no relation's stamps in the log: a relations file for another log
            raise FireUGVError(f"--relations {args.relations}: {e}") from e
    if log.truth is not None:
        summary["ate_m"] = ate_rmse(result.trajectory, relative_pose(log.truth[:1], log.truth))
    files = write_outputs(result, log, args.out, summary, args.record_every)
    print()
    print(summary_table(summary))
    for path in files.values():
        print(f"wrote {path}")
    return 0


def cmd_bench(args) -> int:
    import runpy

    script = Path(__file__).resolve().parents[1] / "benchmarks" / f"bench_{args.name}.py"
    if not script.is_file():
        raise FireUGVError(
            f"{script}: benchmark not found (benchmarks live in the source checkout)"
        )
    argv, sys.argv = sys.argv, [str(script), *args.rest]
    try:
        runpy.run_path(str(script), run_name="__main__")
    except SystemExit as e:  # the benchmark's own exit: a usage error (2), its verdict
        if isinstance(e.code, str):
            print(f"error: {e.code}", file=sys.stderr)
        return e.code if isinstance(e.code, int) else int(e.code is not None)
    finally:
        sys.argv = argv
    return 0


def cmd_evaluate(args) -> int:
    from .config import EnvConfig
    from .env import with_options
    from .evaluate import evaluate

    policies = [args.policy] + ([args.vs] if args.vs else [])
    if args.vs == args.policy:
        raise FireUGVError(f"--vs {args.vs}: the same policy as --policy; compare two policies")
    out_folder(args.out)
    cfg = EnvConfig(max_steps=args.max_steps)
    flags = {args.policy: "--policy", args.vs: "--vs"}
    ckpts = [p for p in policies if p.endswith(".pt")]
    envs = [checked_checkpoint(p, flags[p])["run_config"].env for p in ckpts]
    if envs:  # the env a checkpoint was trained in (its fusion mode, observation), for every policy
        cfg = dataclasses.replace(envs[0], max_steps=args.max_steps)
        diff = [f.name for f in dataclasses.fields(cfg) if f.name != "max_steps"
                and getattr(envs[0], f.name) != getattr(envs[-1], f.name)]  # fmt: skip
        if diff:
            raise FireUGVError(f"--vs {ckpts[1]}: trained in another env than --policy {ckpts[0]} "
                               f"(env.{', env.'.join(diff)} differ); one evaluation runs one env: "
                               "evaluate them one at a time")  # fmt: skip
        print(f"env config from {ckpts[0]} (fusion {cfg.perception.mode})")
    cfg = with_options(
        cfg,
        fusion=args.fusion,
        pose=args.pose,
        smoke=args.smoke,
        doors=args.doors,
        carts=args.carts,
    )
    res = evaluate(policies, args.maps, args.episodes, args.seed, args.out, workers=args.workers,
                   record=args.record, config=cfg)  # fmt: skip
    print((Path(args.out) / "results.md").read_text())
    print(f"wrote {args.out}/results.json, results.md, metrics.png, trajectories_*.png")
    return 0 if res else 1


def cmd_train(args) -> int:
    from .evaluate import check_maps
    from .train import Trainer, load_run_config

    config = Path(args.config) if args.config else default_config()
    out = out_folder(args.out)
    overrides = {"train": {k: v for k, v in (("steps", args.steps), ("seed", args.seed),
                 ("n_envs", args.n_envs), ("eval_every", args.eval_every), ("executor", args.executor),
                 ("actors", args.actors), ("ray_address", args.address)) if v is not None}}  # fmt: skip
    if args.device is not None:
        overrides["learner"] = {"device": args.device}
    cfg = load_run_config(config, overrides)
    from .agent.dqn import resolve_device

    resolve_device(cfg.learner.device)  # a device this machine lacks fails before any work
    # what the env workers would fail on, said here first (relative paths: from the current folder)
    check_maps(cfg.train.maps, f"{config}: train.maps", cfg.env.sim.robot.radius)
    if cfg.train.eval_every:
        check_maps(cfg.train.eval_maps, f"{config}: train.eval_maps", cfg.env.sim.robot.radius)
    last = out / "checkpoints" / "last.pt"
    if args.resume and last.exists():
        checked_checkpoint(last, "--resume", training=True)
    res = Trainer(cfg, args.out, resume=args.resume).run()
    print(f"trained {res['step']} steps, {res['episodes']} episodes; best eval (extinguished, "
          f"navigation, return) on {cfg.train.eval_maps}: {res['best']}")  # fmt: skip
    print(
        f"wrote {args.out}/: config.yaml meta.json train.csv eval.csv best.pt checkpoints/ learning_curve.png"
    )
    return 0


def cmd_ablate(args) -> int:
    from .ablate import failed, run
    from .executors import make_executor

    def stop(signum, frame):  # SIGTERM: clean up like Ctrl-C, the running jobs stopped first
        raise SystemExit(128 + signum)

    signal.signal(signal.SIGTERM, stop)
    out_folder(args.out)
    executor = make_executor(args.executor, args.parallel, args.address)
    report = run(args.configs, args.seeds, args.out, steps=args.steps, executor=executor,
                 eval_maps=args.eval_maps, eval_episodes=args.eval_episodes, eval_seed=args.eval_seed)  # fmt: skip
    print((Path(args.out) / "report.md").read_text())
    print(f"wrote {args.out}/report.md, report.json")
    bad = failed(report)
    if bad:
        print(f"failed: {', '.join(bad)} (rerun the same command to retry them; finished runs are "
              "skipped)", file=sys.stderr)  # fmt: skip
    return 1 if bad else 0


def cmd_replay(args) -> int:
    from .record import replay

    return replay(args.file)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="fireugv",
        description="Train and evaluate a firefighting ground robot in a simulated PyBullet building.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--version", action="version", version=f"fireugv {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)

    def command(parent, name: str, example: str, **kw) -> argparse.ArgumentParser:
        """A subcommand whose --help ends with an example."""
        return parent.add_parser(name, epilog=f"example:\n  {example}",
                                 formatter_class=argparse.RawDescriptionHelpFormatter, **kw)  # fmt: skip

    maps = command(sub, "maps", "fireugv maps check maps/train maps/val maps/test",
                   help="check, show and generate map files").add_subparsers(
        dest="maps_cmd", required=True
    )  # fmt: skip
    p = command(maps, "check", "fireugv maps check maps/train/*.yaml maps/test",
                help="validate map files; exit 1 and print why when one is bad")  # fmt: skip
    p.add_argument("files", nargs="+", help="map YAMLs or folders of them")
    p.add_argument(
        "--robot-radius", type=positive_float, default=0.25, help="[m] robot radius for free space"
    )
    p.set_defaults(fn=cmd_maps_check)
    p = command(maps, "show", "fireugv maps show maps/test/ring_a.yaml --out ring.png",
                help="render a map to PNG (walls, doors, cart paths, fire zones, heat sources)")  # fmt: skip
    p.add_argument("file")
    p.add_argument("--out", required=True, help="PNG to write")
    p.add_argument("--title")
    p.set_defaults(fn=cmd_maps_show)
    p = command(maps, "generate", "fireugv maps generate --kind rooms --seed 7 --out my_rooms.yaml "
                "--png my_rooms.png", help="write a new procedural layout")  # fmt: skip
    p.add_argument(
        "--kind",
        required=True,
        help="corridor, rooms, l_corridor, hall, storage, ... (see maps/README.md)",
    )
    p.add_argument("--seed", type=nonnegative_int, default=0)
    p.add_argument("--out", required=True, help="YAML to write")
    p.add_argument("--png", help="also render it here")
    p.set_defaults(fn=cmd_maps_generate)

    p = command(sub, "demo", "fireugv demo --map maps/test/ring_a.yaml --steps 200 --out out/demo",
                help="scripted drive with every sensor on one map: table and PNGs")  # fmt: skip
    p.add_argument("--map", help="map YAML (default: the first shipped test map, maps/test/*.yaml)")
    p.add_argument("--steps", type=positive_int, default=300)
    p.add_argument("--seed", type=nonnegative_int, default=0)
    p.add_argument("--out", default="out/demo", help="folder for trajectory.png and frames.png")
    p.add_argument("--carmen", metavar="FILE",
                   help="also log the drive's scans, wheel odometry and true poses to this CARMEN "
                   "log, and its true relative motions to FILE with the suffix .relations")  # fmt: skip
    p.set_defaults(fn=cmd_demo)

    p = command(sub, "slam", "fireugv demo --steps 400 --carmen out/drive.clf && fireugv slam "
                "out/drive.clf --relations out/drive.relations --out out/slam",
                help="map a 2D laser log (CARMEN or CSV): trajectory, ROS map, PNG, Rerun, summary",
                description="Run a 2D laser log through the SLAM estimator (point-to-line scan "
                "matching with a loop-closing pose graph by default) and write trajectory.tum (a pose per scan, "
                "the scan's timestamp), map.yaml + map.pgm (a ROS map_server map that `fireugv maps "
                "check` accepts and FireUGV-v0 loads), trajectory.png, slam.rrd and summary.json/.md "
                "into --out. The wheel-odometry prior is a generic robot's unless --robot gives "
                "one; --fit-noise fits it from the log and writes it as a robot file.")  # fmt: skip
    p.add_argument("log", help="the log: CARMEN (FLASER / ROBOTLASER1 / ODOM lines) or CSV")
    p.add_argument("--format", choices=["auto", "carmen", "csv"], default="auto",
                   help="auto: .csv is CSV, anything else CARMEN")  # fmt: skip
    p.add_argument("--out", default="out/slam", help="folder for the outputs")
    p.add_argument("--pose", choices=["pose_graph", "point_to_line", "kiss_icp", "wheel_odometry"],
                   default="pose_graph", help="the estimator (mapping.pose)")  # fmt: skip
    p.add_argument("--front-end", choices=["point_to_line", "kiss_icp"], default="point_to_line",
                   help="the pose graph's odometry between keyframes (mapping.graph.front_end): "
                   "point-to-line ICP to a local map (default: drifts less with a 180-degree "
                   "laser) or kiss-icp (faster)")  # fmt: skip
    p.add_argument("--robot", metavar="FILE.yaml",
                   help="the robot's `mapping:` fields (its wheel-odometry prior_*), e.g. one "
                   "written by --fit-noise")  # fmt: skip
    p.add_argument("--fit-noise", metavar="FILE.yaml",
                   help="fit the wheel-odometry prior from this log, write it here, and use it")
    p.add_argument("--relations", metavar="FILE",
                   help="a relations file (t1 t2 x y z roll pitch yaw): relation error in the summary")
    p.add_argument("--cell", type=positive_float, default=0.1, help="[m] map cell")
    p.add_argument("--max-range", type=positive_float, default=30.0,
                   help="[m] returns farther than this are not used (the sensor's range if shorter)")
    p.add_argument("--fov-deg", type=positive_float, default=180.0,
                   help="[deg] FLASER field of view (CARMEN logs do not say it)")
    p.add_argument("--flaser-max-range", type=positive_float, default=None,
                   help="[m] FLASER readings at or beyond this are no return (default 81)")
    p.add_argument("--record-every", type=positive_int, default=10,
                   help="the Rerun recording shows every this many scans")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                   help="override a MappingConfig field, e.g. --set graph.min_fitness=0.8")
    p.set_defaults(fn=cmd_slam)

    p = command(sub, "evaluate", "fireugv evaluate --policy runs/main_s0/best.pt --vs astar "
                "--maps maps/test --episodes 50 --out out/eval",
                help="run policies on fixed-seed episodes: paper metrics, tests, table, PNGs")  # fmt: skip
    p.add_argument(
        "--policy", required=True,
        help="astar (frontier search; through the door leaves the camera saw where the LiDAR "
             "map has no way, and to a known fire every time), astar_fallback (astar with doors only "
             "where the LiDAR map has no way, the fire's plan too), astar_paper (the paper's "
             "frontier baseline: LiDAR map only), "
             "astar_viewpoint (the camera-viewpoint searcher), random, a DQN checkpoint (runs/X/best.pt), a HeuristicConfig YAML, or a "
             "labelled ground-truth variant: astar_fires (astar with the true fires in its heat "
             "belief) or oracle (true building, fires and pose: the task's ceiling)",
    )  # fmt: skip
    p.add_argument(
        "--vs", help="a second policy on the same episodes (adds the t-test and chi-square tests)"
    )
    p.add_argument("--maps", default="maps/test", help="map folder or file")
    p.add_argument("--episodes", type=positive_int, default=10)
    p.add_argument("--seed", type=nonnegative_int, default=0,
                   help="episode i uses seed S + i, for every policy")  # fmt: skip
    p.add_argument("--out", default="out/eval")
    p.add_argument("--workers", type=positive_int, default=2, help="parallel worker processes")
    p.add_argument("--max-steps", type=positive_int, default=500)
    p.add_argument("--record", nargs="?", type=nonnegative_int, const=True, default=0, metavar="K",
                   help="write Rerun .rrd recordings into --out: of every episode, or with K of each "
                        "policy's first K (fireugv replay FILE shows one)")  # fmt: skip
    p.add_argument("--fusion", choices=["fused", "thermal_only", "rgb_only", "none"],
                   help="detector mode (default: fused, or the checkpoint's)")  # fmt: skip
    p.add_argument("--pose", choices=["kiss_icp", "ground_truth", "wheel_odometry"],
                   help="pose source (default kiss_icp; ground_truth is the labelled oracle)")  # fmt: skip
    p.add_argument("--smoke", type=nonnegative_float,
                   help="smoke emission multiplier (1 = the map's; 3 = heavy)")  # fmt: skip
    p.add_argument("--doors", choices=["map", "random", "open", "closed"],
                   help="door behaviour (default: as the map says)")  # fmt: skip
    p.add_argument("--carts", type=nonnegative_int, metavar="K",
                   help="carts on each of the map's cart loops (default 1; 2-3 = more carts)")  # fmt: skip
    p.set_defaults(fn=cmd_evaluate)

    p = command(sub, "train", "fireugv train --out runs/main_s0 --seed 0    (configs/main.yaml; run "
                "from the repository root)",
                help="train the DQN (+PER): checkpoints, CSV logs, periodic eval on maps/val, resume")  # fmt: skip
    p.add_argument("--config", metavar="YAML",
                   help=f"run preset (default: {DEFAULT_CONFIG}, the main result's DQN+PER, read from "
                   "the current folder: run from the repository root; others: configs/paper.yaml, "
                   "no_per.yaml, no_fusion.yaml, lidar_only.yaml). Its map paths are from the "
                   "current folder too")  # fmt: skip
    p.add_argument("--steps", type=positive_int, help="env steps (default: the config's, 300000)")
    p.add_argument("--out", default="runs/main", help="run folder (default: runs/main)")
    p.add_argument(
        "--resume", action="store_true", help="continue the run in --out from its last checkpoint"
    )
    p.add_argument("--seed", type=nonnegative_int, help="run seed (default: the config's, 0)")
    p.add_argument("--n-envs", type=positive_int, help="envs collecting in parallel (default 2)")
    p.add_argument("--eval-every", type=nonnegative_int,
                   help="env steps between evaluations on maps/val (0 = never)")  # fmt: skip
    p.add_argument("--device", help="where the learner trains: cpu (default), cuda, cuda:N, or auto "
                   "(CUDA when torch sees a GPU); the envs always run on the CPU cores")  # fmt: skip
    p.add_argument("--executor", choices=["local", "ray"],
                   help="where the envs run: local worker processes (default) or Ray actors")  # fmt: skip
    p.add_argument("--actors", type=positive_int, help="--executor ray: Ray actors the envs are split over "
                   "(default one per env; --n-envs sets the envs)")  # fmt: skip
    p.add_argument("--address", help="--executor ray: the cluster (HEAD:6379; default a local Ray)")
    p.set_defaults(fn=cmd_train)

    p = command(
        sub,
        "ablate",
        "fireugv ablate --configs configs/paper.yaml configs/no_per.yaml --seeds 0 1 2 "
        "--out runs/ablate --parallel 2 --eval-maps maps/test",
        help="train a grid of presets x seeds (parallel, resumable), evaluate it, report per variant",
        description="Train every preset x seed into OUT/<preset stem>_s<seed>/. Rerunning the same "
        "command skips finished runs, resumes unfinished ones from their last checkpoint and starts "
        "over the ones killed before their first. Writes OUT/report.md and OUT/report.json.",
    )
    p.add_argument("--configs", nargs="+", required=True, metavar="YAML",
                   help="run presets, one variant each (configs/paper.yaml configs/no_per.yaml ...)")  # fmt: skip
    p.add_argument("--seeds", nargs="+", type=nonnegative_int, default=[0], metavar="S",
                   help="run seeds (default: 0)")  # fmt: skip
    p.add_argument("--out", default="runs/ablate", help="grid folder")
    p.add_argument("--steps", type=positive_int, metavar="N",
                   help="env steps of every run (default: each preset's); part of a run's identity: "
                   "a larger value resumes finished runs to it")  # fmt: skip
    p.add_argument("--parallel", type=positive_int, default=1, metavar="K",
                   help="runs at once on this machine (default 1); each run has train.n_envs env "
                   "workers and its learner, so K x (n_envs + 1) processes share the cores")  # fmt: skip
    p.add_argument("--executor", choices=["local", "ray"], default="local",
                   help="local processes (default) or Ray tasks (pip install 'fireugv[ray]'; each asks "
                   "for n_envs + 1 CPUs; --parallel is then Ray's to decide)")  # fmt: skip
    p.add_argument(
        "--address", metavar="ADDR", help="Ray cluster address (default: a new local Ray)"
    )
    p.add_argument("--eval-maps", metavar="MAPS",
                   help="also evaluate each run's best.pt (last.pt without one) on these maps")  # fmt: skip
    p.add_argument("--eval-episodes", type=positive_int, default=10, metavar="N")
    p.add_argument("--eval-seed", type=nonnegative_int, default=0, metavar="S",
                   help="episode i uses seed S + i, for every run")  # fmt: skip
    p.set_defaults(fn=cmd_ablate)

    p = command(sub, "replay", "fireugv replay out/eval/astar_ep000.rrd",
                help="open an episode recording (.rrd) in the Rerun viewer")  # fmt: skip
    p.add_argument("file", help=".rrd file written by --record")
    p.set_defaults(fn=cmd_replay)

    p = command(sub, "bench", "fireugv bench world --json out/bench_world.json",
                help="run a benchmark from benchmarks/ (e.g. `fireugv bench world --json x.json`)")  # fmt: skip
    p.add_argument("name", choices=["world", "slam", "fusion", "env", "agent", "searcher"],
                   help="benchmarks/bench_NAME.py: world (sim and sensor timings), slam, fusion "
                   "(detection quality), env (env steps/s per variant and per-stage profile), agent "
                   "(replay, learner options, training steps/s, SB3 side by side), searcher (each "
                   "heuristic policy's cost per step beside the env's)")  # fmt: skip
    p.add_argument("rest", nargs=argparse.REMAINDER, help="arguments for the benchmark")
    p.set_defaults(fn=cmd_bench)
    return ap


def main(argv: list[str] | None = None) -> int:
    """Run ``fireugv ARGV``; the exit code: 0 done, 1 a check or run that failed, 2 bad input (a
    usage error, a ``FireUGVError``, a file that cannot be read or written), 130 interrupted."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # --help, --version (0), or a usage error argparse printed (2)
        return exc.code if isinstance(exc.code, int) else 0
    try:
        return int(args.fn(args) or 0)
    except (FireUGVError, OSError) as exc:  # OSError: a folder that cannot be written, a full disk
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
