"""The ``fireugv`` command line: the only place that prints and turns errors into exit codes."""

from __future__ import annotations

import argparse
import dataclasses
import signal
import sys
from pathlib import Path

from .errors import FireUGVError

EPILOG = """examples:
  fireugv demo                                  scripted drive on a shipped test map, table + PNGs
  fireugv maps check maps/train/*.yaml          validate maps (exit 1 and say why if any is bad)
  fireugv maps show maps/test/ring_a.yaml --out ring.png
  fireugv maps generate --kind rooms --seed 7 --out my_rooms.yaml
  fireugv bench world --json out/bench_world.json
  fireugv bench env --baseline HEAD --out results/bench_env.md   env steps/s now vs the last commit
  fireugv ablate --configs configs/paper.yaml configs/no_per.yaml --seeds 0 1 2 --out runs/ablate \
      --parallel 2 --eval-maps maps/test     preset x seed grid, resumable; report.md/json
"""


def _map_files(paths: list[str]) -> list[Path]:
    files: list[Path] = []
    for p in map(Path, paths):
        files.extend(sorted(p.glob("*.yaml")) if p.is_dir() else [p])
    return files


def cmd_maps_check(args) -> int:
    from .sim.mapfile import load_map

    bad = 0
    for path in _map_files(args.files):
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

    with tqdm(total=args.steps, desc="scripted drive", unit="step") as bar:
        s = run(args.map, steps=args.steps, seed=args.seed, out=args.out, progress=bar)
    print()
    print("| " + " | ".join(k for k in s if k != "pngs") + " |")
    print("|" + "---|" * (len(s) - ("pngs" in s)))
    print("| " + " | ".join(str(v) for k, v in s.items() if k != "pngs") + " |")
    for png in s.get("pngs", []):
        print(f"wrote {png}")
    return 0


def cmd_bench(args) -> int:
    import runpy

    script = Path(__file__).resolve().parents[1] / "benchmarks" / f"bench_{args.name}.py"
    if not script.is_file():
        raise FireUGVError(
            f"{script}: benchmark not found (benchmarks live in the source checkout)"
        )
    sys.argv = [str(script), *args.rest]
    runpy.run_path(str(script), run_name="__main__")
    return 0


def cmd_evaluate(args) -> int:
    from .config import EnvConfig
    from .env import with_options
    from .evaluate import evaluate

    policies = [args.policy] + ([args.vs] if args.vs else [])
    cfg = EnvConfig(max_steps=args.max_steps)
    ckpts = [p for p in policies if p.endswith(".pt")]
    if (
        ckpts
    ):  # the env a checkpoint was trained in (its fusion mode, observation), for every policy
        from .agent.policy import load_checkpoint

        cfg = load_checkpoint(ckpts[0])["run_config"].env
        cfg = dataclasses.replace(cfg, max_steps=args.max_steps)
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
                   record=True if args.record < 0 else args.record, config=cfg)  # fmt: skip
    print((Path(args.out) / "results.md").read_text())
    print(f"wrote {args.out}/results.json, results.md, metrics.png, trajectories_*.png")
    return 0 if res else 1


def cmd_train(args) -> int:
    from .train import Trainer, load_run_config

    overrides = {"train": {k: v for k, v in (("steps", args.steps), ("seed", args.seed),
                 ("n_envs", args.n_envs), ("eval_every", args.eval_every), ("executor", args.executor),
                 ("actors", args.actors), ("ray_address", args.address)) if v is not None}}  # fmt: skip
    if args.device is not None:
        overrides["learner"] = {"device": args.device}
    cfg = load_run_config(args.config, overrides)
    from .agent.dqn import resolve_device

    resolve_device(cfg.learner.device)  # a device this machine lacks fails before any work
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
    sub = ap.add_subparsers(dest="command", required=True)

    maps = sub.add_parser("maps", help="check, show and generate map files").add_subparsers(
        dest="maps_cmd", required=True
    )
    p = maps.add_parser("check", help="validate map files; exit 1 and print why when one is bad")
    p.add_argument("files", nargs="+", help="map YAMLs or folders of them")
    p.add_argument(
        "--robot-radius", type=float, default=0.25, help="[m] robot radius for free space"
    )
    p.set_defaults(fn=cmd_maps_check)
    p = maps.add_parser(
        "show", help="render a map to PNG (walls, doors, cart paths, fire zones, heat sources)"
    )
    p.add_argument("file")
    p.add_argument("--out", required=True, help="PNG to write")
    p.add_argument("--title")
    p.set_defaults(fn=cmd_maps_show)
    p = maps.add_parser("generate", help="write a new procedural layout")
    p.add_argument(
        "--kind",
        required=True,
        help="corridor, rooms, l_corridor, hall, storage, ... (see maps/README.md)",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", required=True, help="YAML to write")
    p.add_argument("--png", help="also render it here")
    p.set_defaults(fn=cmd_maps_generate)

    default_map = Path(__file__).resolve().parents[1] / "maps" / "test"
    p = sub.add_parser("demo", help="scripted drive with every sensor on one map: table and PNGs")
    p.add_argument("--map", default=str(next(iter(sorted(default_map.glob("*.yaml"))), default_map)),
                   help="map YAML (default: the first shipped test map)")  # fmt: skip
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="out/demo", help="folder for trajectory.png and frames.png")
    p.set_defaults(fn=cmd_demo)

    p = sub.add_parser(
        "evaluate", help="run policies on fixed-seed episodes: paper metrics, tests, table, PNGs"
    )
    p.add_argument(
        "--policy", required=True,
        help="astar (the paper's frontier baseline), astar_viewpoint (the camera-viewpoint "
             "searcher), random, a DQN checkpoint (runs/X/best.pt), a HeuristicConfig YAML, or a "
             "labelled ground-truth variant: astar_fires (astar with the true fires in its heat "
             "belief) or oracle (true building, fires and pose: the task's ceiling)",
    )  # fmt: skip
    p.add_argument(
        "--vs", help="a second policy on the same episodes (adds the t-test and chi-square tests)"
    )
    p.add_argument("--maps", default="maps/test", help="map folder or file")
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument(
        "--seed", type=int, default=0, help="episode i uses seed S + i, for every policy"
    )
    p.add_argument("--out", default="out/eval")
    p.add_argument("--workers", type=int, default=2, help="parallel worker processes")
    p.add_argument("--max-steps", type=int, default=500)
    p.add_argument("--record", nargs="?", type=int, const=-1, default=0, metavar="K",
                   help="write Rerun .rrd recordings into --out: of every episode, or with K of each "
                        "policy's first K (fireugv replay FILE shows one)")  # fmt: skip
    p.add_argument("--fusion", choices=["fused", "thermal_only", "rgb_only", "none"],
                   help="detector mode (default: fused, or the checkpoint's)")  # fmt: skip
    p.add_argument("--pose", choices=["kiss_icp", "ground_truth", "wheel_odometry"],
                   help="pose source (default kiss_icp; ground_truth is the labelled oracle)")  # fmt: skip
    p.add_argument(
        "--smoke", type=float, help="smoke emission multiplier (1 = the map's; 3 = heavy)"
    )
    p.add_argument("--doors", choices=["map", "random", "open", "closed"],
                   help="door behaviour (default: as the map says)")  # fmt: skip
    p.add_argument("--carts", type=int, metavar="K",
                   help="carts on each of the map's cart loops (default 1; 2-3 = more carts)")  # fmt: skip
    p.set_defaults(fn=cmd_evaluate)

    p = sub.add_parser(
        "train",
        help="train the DQN (+PER): checkpoints, CSV logs, periodic eval on maps/val, resume",
    )
    p.add_argument("--config", default="configs/paper.yaml",
                   help="run preset (configs/paper.yaml, no_per.yaml, no_fusion.yaml, lidar_only.yaml)")  # fmt: skip
    p.add_argument("--steps", type=int, help="env steps (default: the config's, 300000)")
    p.add_argument("--out", default="runs/paper", help="run folder")
    p.add_argument(
        "--resume", action="store_true", help="continue the run in --out from its last checkpoint"
    )
    p.add_argument("--seed", type=int, help="run seed (default: the config's, 0)")
    p.add_argument("--n-envs", type=int, help="envs collecting in parallel (default 2)")
    p.add_argument(
        "--eval-every", type=int, help="env steps between evaluations on maps/val (0 = never)"
    )
    p.add_argument("--device", help="where the learner trains: cpu (default), cuda, cuda:N, or auto "
                   "(CUDA when torch sees a GPU); the envs always run on the CPU cores")  # fmt: skip
    p.add_argument("--executor", choices=["local", "ray"],
                   help="where the envs run: local worker processes (default) or Ray actors")  # fmt: skip
    p.add_argument("--actors", type=int, help="--executor ray: Ray actors the envs are split over "
                   "(default one per env; --n-envs sets the envs)")  # fmt: skip
    p.add_argument("--address", help="--executor ray: the cluster (HEAD:6379; default a local Ray)")
    p.set_defaults(fn=cmd_train)

    p = sub.add_parser(
        "ablate",
        help="train a grid of presets x seeds (parallel, resumable), evaluate it, report per variant",
        description="Train every preset x seed into OUT/<preset stem>_s<seed>/. Rerunning the same "
        "command skips finished runs, resumes unfinished ones from their last checkpoint and starts "
        "over the ones killed before their first. Writes OUT/report.md and OUT/report.json.",
    )
    p.add_argument("--configs", nargs="+", required=True, metavar="YAML",
                   help="run presets, one variant each (configs/paper.yaml configs/no_per.yaml ...)")  # fmt: skip
    p.add_argument(
        "--seeds", nargs="+", type=int, default=[0], metavar="S", help="run seeds (default: 0)"
    )
    p.add_argument("--out", default="runs/ablate", help="grid folder")
    p.add_argument("--steps", type=int, metavar="N",
                   help="env steps of every run (default: each preset's); part of a run's identity: "
                   "a larger value resumes finished runs to it")  # fmt: skip
    p.add_argument("--parallel", type=int, default=1, metavar="K",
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
    p.add_argument("--eval-episodes", type=int, default=10, metavar="N")
    p.add_argument("--eval-seed", type=int, default=0, metavar="S",
                   help="episode i uses seed S + i, for every run")  # fmt: skip
    p.set_defaults(fn=cmd_ablate)

    p = sub.add_parser("replay", help="open an episode recording (.rrd) in the Rerun viewer")
    p.add_argument("file", help=".rrd file written by --record")
    p.set_defaults(fn=cmd_replay)

    p = sub.add_parser(
        "bench", help="run a benchmark from benchmarks/ (e.g. `fireugv bench world --json x.json`)"
    )
    p.add_argument("name", choices=["world", "slam", "fusion", "env", "agent", "searcher"],
                   help="benchmarks/bench_NAME.py: world (sim and sensor timings), slam, fusion "
                   "(detection quality), env (env steps/s per variant and per-stage profile), agent "
                   "(replay, learner options, training steps/s, SB3 side by side), searcher (each "
                   "heuristic policy's cost per step beside the env's)")  # fmt: skip
    p.add_argument("rest", nargs=argparse.REMAINDER, help="arguments for the benchmark")
    p.set_defaults(fn=cmd_bench)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.fn(args) or 0)
    except FireUGVError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
