"""Two training runs of the main config that differ in one speed option, same seed, one after the
other: is the option's learning the same, and how much faster is it?

    python experiments/learner_pair.py --a-set learner.bf16=false --set learner.bf16=true \
        --steps 100000 --out results/bf16_pair [--runs runs/bf16_pair] [--val-episodes 30]

Run A is ``--config`` (default ``configs/main.yaml``) with ``--a-set`` applied (none by default),
run B the same with ``--set`` (``section.field=value``, YAML values). Both train ``--steps`` env steps from seed
``--seed`` on the default loop (periodic maps/val evaluation every ``train.eval_every``), in
``--runs`` (default ``runs/<--out's name>/a`` and ``b``; a killed run resumes from its checkpoint
when the command is given again). Writes ``--out/curves.png`` (episode return, extinguishing and
navigation rate of the last 20 training episodes, the periodic maps/val extinguishing success: A
and B overlaid), ``--out/README.md`` (the learning-phase steps/s of each and their ratio,
and each run's final policy on ``--val-episodes`` episodes of ``--val-maps`` with 95 % intervals
and Fisher's exact test of the difference), ``--out/pair.json``, and each run's config and logs in
``--out/a`` and ``--out/b``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path

import numpy as np

from fireugv.config import ConfigError, dotted_overrides

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from lab import held_out, learning_curves, log_rows  # noqa: E402


def train(config: Path, folder: Path, overrides: dict, steps: int, seed: int) -> float:
    """Train (or resume) the run in ``folder``; its wall time [s] in this call."""
    from fireugv.config import override
    from fireugv.train import Trainer, load_run_config

    cfg = override(load_run_config(config, overrides), {"train": {"steps": steps, "seed": seed}})
    resume = (folder / "checkpoints" / "last.pt").is_file()
    t0 = time.perf_counter()
    Trainer(cfg, folder, resume=resume, progress=False,
            command="experiments/learner_pair.py").run()  # fmt: skip
    return time.perf_counter() - t0


def shown(path: str) -> str:
    """``path`` relative to the repository when it lies inside it."""
    p = Path(path).resolve()
    return str(p.relative_to(ROOT)) if p.is_relative_to(ROOT) else str(path)


def learning_rate(folder: Path, after: int) -> float:
    """Harmonic mean of train.csv's steps/s over the windows past ``after`` (equal windows; all of
    them if none is past it)."""
    logged = log_rows(folder / "train.csv")
    r = [float(x["steps_per_s"]) for x in logged if int(x["step"]) > after]
    r = r or [float(x["steps_per_s"]) for x in logged]
    return len(r) / sum(1.0 / v for v in r)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--set", action="append", required=True, help="run B's change: section.field=value")
    ap.add_argument("--a-set", action="append", default=[], help="run A's change (default: none)")
    ap.add_argument("--config", default=str(ROOT / "configs" / "main.yaml"), help="run A's config")
    ap.add_argument("--val-maps", default=str(ROOT / "maps" / "val"))
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--runs", default=None, help="the two run folders (checkpoints: hundreds of MB) go "
                    "here (default: runs/<--out's name>)")
    ap.add_argument("--val-episodes", type=int, default=30)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    if held_out(args.val_maps):
        raise SystemExit(f"--val-maps {args.val_maps}: a held-out set; compare on maps/val")
    try:
        changes = dotted_overrides(args.a_set), dotted_overrides(args.set)
    except ConfigError as e:
        raise SystemExit(str(e)) from e
    out = Path(args.out)
    base = Path(args.runs) if args.runs else ROOT / "runs" / out.name
    a_name = f"A: {Path(args.config).name}" + (f" + {', '.join(args.a_set)}" if args.a_set else "")
    runs = {a_name: base / "a", f"B: {Path(args.config).name} + {', '.join(args.set)}": base / "b"}
    walls = {}
    for (name, folder), overrides in zip(runs.items(), changes):
        walls[name] = train(Path(args.config), folder, overrides, args.steps, args.seed)
        print(f"{name}: trained in {walls[name]:.0f} s", flush=True)
    out.mkdir(parents=True, exist_ok=True)
    for key, folder in zip("ab", runs.values()):  # each run's config and logs beside the report
        (out / key).mkdir(exist_ok=True)
        for f in ("config.yaml", "meta.json", "train.csv", "eval.csv"):
            if (folder / f).is_file():
                shutil.copy(folder / f, out / key / f)
    learning_curves([(folder, name, colour, 1.3) for (name, folder), colour in zip(runs.items(), ("0.4", "C3"))],
                    out / "curves.png")  # fmt: skip

    from scipy.stats import fisher_exact

    from fireugv.evaluate import evaluate

    policies = [str(folder / "checkpoints" / "last.pt") for folder in runs.values()]
    res = evaluate(policies, args.val_maps, args.val_episodes, 0, out / "val",
                   workers=args.workers, progress=False)  # fmt: skip
    from fireugv.train import load_run_config

    starts = load_run_config(Path(args.config)).train.learning_starts
    rate = {name: learning_rate(folder, starts) for name, folder in runs.items()}
    (a, ra), (b, rb) = rate.items()
    flags = " ".join([f"--a-set {x}" for x in args.a_set] + [f"--set {x}" for x in args.set])
    lines = [f"# Learning with and without `{', '.join(args.set)}`", "",
             f"Written by `python experiments/learner_pair.py {flags} "
             f"--steps {args.steps} --seed {args.seed} --out {args.out}` (run A: `{shown(args.config)}`): the two runs one after the other "
             "on this machine, the same seed, the default training loop.", "",
             "| run | learning-phase steps/s (train.csv's windows past learning_starts) |", "|---|---:|"]  # fmt: skip
    lines += [f"| {name} | {rate[name]:.1f} |" for name in runs]
    lines += ["", f"B / A learning-phase steps/s: **{rb / ra:.2f}x**.", "", "![curves](curves.png)", "",
              f"Each run's final policy on {args.val_episodes} maps/val episodes (balanced protocol, the same "
              "episodes for both):", "",
              "| run | navigation | extinguishing | collisions / episode |", "|---|---:|---:|---:|"]  # fmt: skip
    for name, p in zip(runs, policies):
        r = res[p]
        (lo, hi), (elo, ehi) = r["nav_success_ci"], r["ext_success_ci"]
        lines.append(f"| {name} | {100 * r['nav_success']:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}] | "
                     f"{100 * r['ext_success']:.0f} % [{100 * elo:.0f}, {100 * ehi:.0f}] | "
                     f"{r['collisions_per_episode']:.2f} |")  # fmt: skip
    # Fisher's exact test, not evaluate.compare's chi-square: a few successes in 30 (expected
    # counts under 5) are outside the chi-square's approximation
    n = args.val_episodes
    tests = {}
    for key in ("nav_success", "ext_success"):
        k = [round(res[p][key] * n) for p in policies]
        tests[key] = float(fisher_exact([[k[0], n - k[0]], [k[1], n - k[1]]])[1])
    lines += ["", f"Fisher's exact test, A against B: navigation p = {tests['nav_success']:.2f}, "
              f"extinguishing p = {tests['ext_success']:.2f}."]  # fmt: skip
    (out / "README.md").write_text("\n".join(lines) + "\n")
    (out / "pair.json").write_text(json.dumps({
        "set": args.set, "a_set": args.a_set, "steps": args.steps, "seed": args.seed, "wall_s": walls, "steps_per_s": rate,
        "ratio": rb / ra, "fisher_p": tests,  # wall_s: this command's training time per run
        "val": {name: {k: res[p][k] for k in ("nav_success", "ext_success", "nav_success_ci", "ext_success_ci",
                                            "collisions_per_episode")} for name, p in zip(runs, policies)},
    }, indent=1))  # fmt: skip
    print("\n".join(lines))
    print(f"final training rates: {np.round(list(rate.values()), 1).tolist()}")


if __name__ == "__main__":
    main()
