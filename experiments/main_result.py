"""The paper's experiments on maps/test: the main result (Table 1), the ablations and robustness.

    python experiments/main_result.py [--grid results/runs/main] [--ablations results/runs/ablations]
                                      [--episodes 50] [--out results] [--unfinished]

The runs come from ``fireugv ablate``, read from its folders or from their finished runs kept in git
by ``keep_runs.py`` (see ``experiments/README.md`` for the commands):

1. **Main result.** Every run of ``configs/main.yaml`` in ``--grid`` (``main_s<seed>/``) is evaluated
   with its ``best.pt`` (kept by the periodic evaluation on maps/val, never maps/test) on maps/test,
   episodes with seeds ``0 .. N-1`` (10 per map for N = 50), and the A* baseline on the same
   episodes in the same env (``--astar-only`` evaluates the baseline alone, before any run ends,
   in every condition and on the inputs of the ablation presets beside ``--config``). ``dqn`` pools
   the episodes of every seed; each seed is reported too.
   The paper's tests compare the pooled DQN episodes with A*'s: Welch's t-test on TTE (failures at
   the 125 s limit) and chi-square on both success rates.
2. **Ablations.** Every run in ``--ablations`` (``<variant>_s<seed>/``: no_per, no_fusion,
   lidar_only) likewise, pooled per variant, with its change in TTE and success against ``dqn``.
   Where a variant changes the inputs (the perception mode), A* runs on that variant's inputs too,
   against A* on the main config's: the same ablation on the policy that finds fires.
3. **Robustness.** The shipped policy (``models/fireugv_dqn.pt``, chosen on maps/val by
   ``experiments/ship_policy.py``) and A* under heavy smoke (3x emission), doors opening and closing
   at random, and three carts on every cart loop, on the same episodes.

Every evaluation is kept under ``--out/main/<name>/`` (``fireugv evaluate``'s results.json, md and
PNGs) with ``inputs.json`` (the policies' SHA-256, maps, episodes, seed, env config); a rerun reuses
one whose inputs are unchanged. Writes ``--out/main.json`` (keys ``dqn``, ``astar``, ``astar_paper``, ``astar_fallback``, one per ablation,
``robustness``, ``tests``, ``meta``; each policy entry in ``results.json``'s form),
``--out/main/tables.md`` and ``--out/main/learning_curves.png``, and splices the tables into
``--out/README.md`` (the report) between its ``main_result.py: tables`` markers. Only runs that reached their budget
count unless ``--unfinished`` is given (then each is labelled with its steps).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import re
import sys
from pathlib import Path

from fireugv.ablate_report import json_safe
from fireugv.agent.policy import load_checkpoint
from fireugv.config import EnvConfig, to_dict
from fireugv.env import with_options
from fireugv.evaluate import PROTOCOL, compare, evaluate, summarize, summarize_per_map
from fireugv.report import seed_curves

sys.path.insert(0, str(Path(__file__).resolve().parent))  # lab
from lab import trained_steps  # noqa: E402

SHIPPED = "models/fireugv_dqn.pt"
ABLATIONS = {"no_per": "uniform replay (no PER)", "no_fusion": "RGB only (no thermal fusion)",
             "lidar_only": "no camera cue (LiDAR-only hotspots)"}  # fmt: skip
ROBUSTNESS = {  # name -> (env options, what it means)
    "heavy_smoke": ({"smoke": 3.0}, "3x every map's smoke emission"),
    "random_doors": ({"doors": "random"}, "every door opens and closes at random"),
    "more_carts": (
        {"carts": 3},
        "3 carts on every cart loop of the map (ring, t_junction, warehouse)",
    ),
}
PAPER = {  # the paper's numbers, as the issue quotes them
    "dqn": {"nav_success": 0.92, "ext_success": 0.88, "collisions_per_episode": 0.14},
    "astar": {"nav_success": 0.78, "ext_success": 0.65, "collisions_per_episode": 0.35},
    "no_per": {"ext_success": 0.75, "tte": "+18 %"},
    "no_fusion": {"nav_success": 0.80, "ext_success": 0.70},
}
TARGETS = {"ext_success": ">= 0.92", "nav_success": ">= 0.95", "collisions_per_episode": "<= 0.10",
           "tte_vs_astar": "lower, p < 0.01"}  # fmt: skip


# ---------------------------------------------------------------------- runs
def runs_in(grid: Path, variant: str, unfinished: bool) -> dict[int, tuple[Path, int]]:
    """seed -> (best.pt, trained steps) of the runs ``<grid>/<variant>_s<seed>/``, run folders or
    ones kept by ``keep_runs.py`` (finished ones unless ``unfinished``)."""
    out = {}
    for folder in sorted(grid.glob(f"{variant}_s*")):
        m = re.fullmatch(rf"{re.escape(variant)}_s(\d+)", folder.name)
        steps = trained_steps(folder) if m else None
        best = folder / "best.pt"
        if not best.is_file():  # a run without periodic evaluation: its final policy
            best = folder / "checkpoints" / "last.pt"
        if steps is None or not best.is_file():
            continue
        if steps[0] < steps[1] and not unfinished:
            print(f"skip {folder}: at {steps[0]} of {steps[1]} steps (--unfinished)")
            continue
        out[int(m.group(1))] = (best, steps[0])
    return out


_DEFAULT_ENV = json.loads(json.dumps(to_dict(EnvConfig())))  # as inputs.json reads back


def run_of(policy: Path) -> Path:
    """The run folder of ``best.pt`` or ``checkpoints/last.pt``."""
    return policy.parent.parent if policy.parent.name == "checkpoints" else policy.parent


# ---------------------------------------------------------------------- evaluations
def _sha(path: str) -> str:
    """A checkpoint's SHA-256; for a built-in heuristic (``fireugv.evaluate.HEURISTICS``), that of
    its sources, its preset and the ground-truth belief code (a code change is a new policy)."""
    from fireugv.evaluate import HEURISTICS, policy_config

    if path in HEURISTICS:
        from fireugv import failures, oracle
        from fireugv.agent import astar, frontier_baseline, heuristic, viewpoints

        cfg = policy_config(path)
        h = hashlib.sha256(json.dumps(cfg, sort_keys=True).encode())
        used = (
            (frontier_baseline,) if cfg["search"] == "frontier" else (heuristic, viewpoints, oracle)
        )
        for m in (astar, failures, *used):  # the code the policy runs, and its failure stages
            h.update(Path(m.__file__).read_bytes())
        return f"{path}:" + h.hexdigest()
    if not path.endswith(".pt"):
        return path
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def same_inputs(stored, now, default) -> bool:
    """``stored == now``, except that an option newer than the stored evaluation (absent from it)
    matches when ``now`` has it at its ``default``: an option's default keeps the behaviour
    without it (``experiments/diagnostics/same_episodes.py`` checks a stored evaluation)."""
    if isinstance(stored, dict) and isinstance(now, dict):
        d = default if isinstance(default, dict) else {}
        return set(stored) <= set(now) and all(
            same_inputs(stored[k], v, d.get(k)) if k in stored else k in d and v == d[k]
            for k, v in now.items()
        )
    return stored == now


def cached_evaluate(
    policies: list[str], maps: str, episodes: int, out: Path, cfg, workers: int
) -> tuple[dict, dict]:
    """``evaluate()`` into ``out`` unless it holds one of the same inputs; (results, episodes by policy)."""
    inputs = {"policies": [_sha(p) for p in policies], "maps": maps, "episodes": episodes, "seed": 0,
              "config": to_dict(cfg), "protocol": PROTOCOL}  # fmt: skip
    inputs = json.loads(json.dumps(inputs))  # as it reads back (tuples as lists)
    f_in, f_res, f_eps = out / "inputs.json", out / "results.json", out / "episodes.json"
    same = (
        f_in.is_file()
        and f_res.is_file()
        and f_eps.is_file()
        and same_inputs(json.loads(f_in.read_text()), inputs, {"config": _DEFAULT_ENV})
    )
    if same:
        results = json.loads(f_res.read_text())
    else:
        print(
            f"evaluating {', '.join(policies)} on {maps} ({episodes} episodes) -> {out}", flush=True
        )
        results = evaluate(policies, maps, episodes, 0, out, workers=workers, config=cfg)
        f_in.write_text(json.dumps(inputs, indent=1))
    eps = json.loads(f_eps.read_text())
    by = {
        p: sorted((e for e in eps if e["policy"] == p), key=lambda e: e["seed"]) for p in policies
    }
    return results, by


def change(a: dict, base: dict) -> dict:
    """``a`` against ``base``: TTE (failures at the limit) in %, success rates in points."""
    return {"tte_with_failures_pct": 100 * (a["tte_with_failures_mean"] / base["tte_with_failures_mean"] - 1),
            "nav_success_pts": 100 * (a["nav_success"] - base["nav_success"]),
            "ext_success_pts": 100 * (a["ext_success"] - base["ext_success"])}  # fmt: skip


# ---------------------------------------------------------------------- tables
def change_cell(c: dict) -> str:
    """``change()``'s figures as the ablation table's last cell."""
    return f"{c['tte_with_failures_pct']:+.0f} % / {c['nav_success_pts']:+.0f} / {c['ext_success_pts']:+.0f}"


def _pct(r, k):
    lo, hi = r[f"{k}_ci"]
    return f"{100 * r[k]:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}]"


def _num(r, k, ci):
    lo, hi = r[ci]
    if r[k] is None or r[k] != r[k]:  # no episode to average (no success: no TTE)
        return "—"
    return f"{r[k]:.2f} [{lo:.2f}, {hi:.2f}]"


def row(label: str, r: dict) -> str:
    return (f"| {label} | {r['episodes']} | {_pct(r, 'nav_success')} | {_pct(r, 'ext_success')} | "
            f"{_num(r, 'tte_mean', 'tte_mean_ci')} | {_num(r, 'tte_with_failures_mean', 'tte_with_failures_ci')} | "
            f"{_num(r, 'collisions_per_episode', 'collisions_per_episode_ci')} |")  # fmt: skip


HEAD = ("| policy | episodes | navigation success | extinguishing success | TTE s (successes) | "
        "TTE s (failures at 125 s) | collisions / episode |\n|---|---:|---:|---:|---:|---:|---:|")  # fmt: skip


def paper_row(label: str, p: dict) -> str:
    f = lambda k: f"{100 * p[k]:.0f} %" if k in p else "—"  # noqa: E731
    col = f"{p['collisions_per_episode']:.2f}" if "collisions_per_episode" in p else "—"
    return f"| {label} | — | {f('nav_success')} | {f('ext_success')} | — | {p.get('tte', '—')} | {col} |"


def tests_line(t: dict, first: str = "DQN") -> str:
    """The paper's tests of ``compare(first's episodes, the other's)``, in one line."""
    tt, nav, ext = t["tte_t_test"], t["nav_success_chi2"], t["ext_success_chi2"]
    return (f"TTE Welch t = {tt['t']:.2f} (> 0: {first} slower), p = {tt['p']:.3g}; navigation chi-square = {nav['chi2']:.2f}, "
            f"p = {nav['p']:.3g}; extinguishing chi-square = {ext['chi2']:.2f}, p = {ext['p']:.3g}")  # fmt: skip


# ---------------------------------------------------------------------- main
def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--grid",
        default="results/runs/main",
        help="runs of configs/main.yaml: a fireugv ablate folder, or its runs kept by keep_runs.py",
    )
    ap.add_argument(
        "--ablations",
        default="results/runs/ablations",
        help="runs of the ablations: a fireugv ablate folder, or its runs kept by keep_runs.py",
    )
    ap.add_argument("--maps", default="maps/test")
    ap.add_argument("--episodes", type=int, default=50)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="results")
    ap.add_argument("--unfinished", action="store_true", help="also runs short of their budget")
    ap.add_argument(
        "--shipped",
        default=SHIPPED,
        help="policy of the robustness tests (experiments/ship_policy.py)",
    )
    ap.add_argument("--skip-robustness", action="store_true")
    ap.add_argument(
        "--astar-only",
        action="store_true",
        help="only the A* baseline in every condition, in --config's env (no runs needed)",
    )
    ap.add_argument(
        "--config",
        default="configs/main.yaml",
        help="the env of --astar-only (and the ablation presets beside it: no_fusion.yaml ...)",
    )
    args = ap.parse_args()
    out, ev = Path(args.out), Path(args.out) / "main"
    conditions = {"map_default": {}, **{k: v[0] for k, v in ROBUSTNESS.items()}}

    def astar_in(
        name: str, cfg, policy: str = "astar"
    ) -> list[dict]:  # a heuristic in one env, once
        _, by = cached_evaluate([policy], args.maps, args.episodes, ev / name, cfg, args.workers)
        return by[policy]

    def astar(name: str, env) -> list[dict]:  # A* in each robustness condition
        return astar_in(f"astar_{name}", with_options(env, **conditions[name]))

    if (
        args.astar_only
    ):  # the baseline alone, in the env configs/main.yaml trains in (before any run ends)
        from fireugv.train import load_run_config

        env = load_run_config(args.config).env
        runs = {
            name: (f"astar_{name}", with_options(env, **conditions[name])) for name in conditions
        }
        # and on the inputs of each ablation preset beside --config whose inputs differ
        for variant in ABLATIONS:
            preset = Path(args.config).parent / f"{variant}.yaml"
            v_env = load_run_config(preset).env if preset.is_file() else env
            if to_dict(v_env) != to_dict(env):
                runs[variant] = (f"astar_{variant}", v_env)
        for name, (folder, cfg) in runs.items():
            r = summarize(astar_in(folder, cfg))
            print(
                f"A* {name}: navigation {r['nav_success']:.2f}, extinguishing {r['ext_success']:.2f}"
            )
        return 0
    seeds = runs_in(Path(args.grid), "main", args.unfinished)
    if not seeds:
        print(
            f"no runs of configs/main.yaml in {args.grid}: train them first (experiments/README.md)"
        )
        return 1
    env = load_checkpoint(next(iter(seeds.values()))[0])[
        "run_config"
    ].env  # the env every DQN trained in
    report: dict = {"meta": {"maps": args.maps, "episodes": args.episodes, "seed": 0, "grid": args.grid,
                             "paper": PAPER, "targets": TARGETS}}  # fmt: skip
    astar_eps = astar("map_default", env)
    paper_eps = astar_in("astar_paper_map_default", env, "astar_paper")
    fallback_eps = astar_in("astar_fallback_map_default", env, "astar_fallback")
    viewpoint_eps = astar_in("astar_viewpoint_map_default", env, "astar_viewpoint")
    oracle_eps = astar_in("oracle_map_default", env, "oracle")
    per_seed, dqn_eps = {}, []
    for seed, (best, steps) in seeds.items():
        _, by = cached_evaluate(
            [str(best)], args.maps, args.episodes, ev / f"main_s{seed}", env, args.workers
        )
        dqn_eps += by[str(best)]
        per_seed[seed] = summarize(by[str(best)]) | {"steps": steps, "policy": str(best),
                                                      "tests_vs_astar": compare(by[str(best)], astar_eps)}  # fmt: skip
    report["dqn"] = summarize_per_map(dqn_eps) | {"seeds": sorted(seeds), "per_seed": per_seed}
    report["astar"] = summarize_per_map(astar_eps)
    report["astar_paper"] = summarize_per_map(paper_eps)
    report["astar_fallback"] = summarize_per_map(fallback_eps)
    report["astar_viewpoint"] = summarize_per_map(viewpoint_eps)
    report["oracle"] = summarize_per_map(oracle_eps)
    report["tests"] = {"dqn_vs_astar": compare(dqn_eps, astar_eps)}
    lines = [f"## Main result ({args.maps})", "", HEAD,
             row(f"DQN+PER, {len(seeds)} seed{'s' * (len(seeds) > 1)} pooled", report["dqn"])]  # fmt: skip
    for seed, r in per_seed.items():
        lines.append(row(f"DQN+PER seed {seed} ({r['steps']:,} steps)", r))
    lines += [row("A* searcher: frontier search, doors, spraying (`astar`)", report["astar"]),
              row("A* searcher with doors only where the LiDAR map has no way (`astar_fallback`)",
                  report["astar_fallback"]),
              row("A* baseline as the paper describes it (`astar_paper`)", report["astar_paper"]),
              row("viewpoint searcher (`astar_viewpoint`)", report["astar_viewpoint"]),
              row("oracle: true map, fires and pose (the ceiling)", report["oracle"]),
              paper_row("paper: DQN+PER", PAPER["dqn"]),
              paper_row("paper: heuristic baseline", PAPER["astar"]), "",
              f"DQN (pooled) vs A*: {tests_line(report['tests']['dqn_vs_astar'])}.", ""]  # fmt: skip
    for seed, r in per_seed.items():
        lines.append(f"- seed {seed} vs A*: {tests_line(r['tests_vs_astar'])}")
    # ---- ablations
    curves = {"main (DQN+PER)": [run_of(b) for b, _ in seeds.values()]}
    abl_lines, abl_tests = [], []
    for variant, what in ABLATIONS.items():
        runs = runs_in(Path(args.ablations), variant, args.unfinished)
        if not runs:
            continue
        eps, steps = [], []
        for seed, (best, trained) in runs.items():
            v_env = load_checkpoint(best)["run_config"].env  # a variant's seeds share their env
            _, by = cached_evaluate([str(best)], args.maps, args.episodes, ev / f"{variant}_s{seed}", v_env, args.workers)  # fmt: skip
            eps += by[str(best)]
            steps.append(trained)
        r = summarize_per_map(eps) | {"seeds": sorted(runs), "steps": steps, "what": what}
        r["change_vs_dqn"] = change(r, report["dqn"])
        r["tests_vs_dqn"] = compare(eps, dqn_eps)
        report[variant] = r
        curves[variant] = [run_of(b) for b, _ in runs.values()]
        c = r["change_vs_dqn"]
        abl_tests.append(f"- {variant} vs main DQN: {tests_line(r['tests_vs_dqn'], variant)}")
        abl_lines.append(row(f"{variant}: {what}, {len(runs)} seed(s), {min(steps):,} steps", r) +
                         f" {change_cell(c)} |")  # fmt: skip
        if to_dict(v_env) != to_dict(env):  # its inputs differ (perception): A* on them too
            a_eps = astar_in(f"astar_{variant}", v_env)
            a = summarize_per_map(a_eps)
            r["astar"] = a | {"change_vs_astar": change(a, report["astar"]),
                              "tests_vs_astar": compare(a_eps, astar_eps)}  # fmt: skip
            c = r["astar"]["change_vs_astar"]
            abl_tests.append(
                f"- A* on {variant}'s inputs vs A*: {tests_line(r['astar']['tests_vs_astar'], 'A* on them')}"
            )
            abl_lines.append(row(f"A* on {variant}'s inputs", a) + f" {change_cell(c)} (vs A*) |")
    if abl_lines:
        lines += ["", f"## Ablations ({args.maps})", "",
                  HEAD.split("\n")[0] + " vs main: TTE / nav pts / ext pts |",
                  HEAD.split("\n")[1] + "---:|", row("main: DQN+PER", report["dqn"]) + " — |", *abl_lines,
                  paper_row("paper: without PER", PAPER["no_per"]) + " — |",
                  paper_row("paper: without fusion", PAPER["no_fusion"]) + " — |", "", *abl_tests]  # fmt: skip
    # ---- robustness
    shipped = Path(args.shipped)
    if shipped.is_file() and not args.skip_robustness:
        report["robustness"] = {}
        lines += ["", f"## Robustness ({args.maps}, shipped policy `{shipped}` vs A*)", "",
                  "| condition | policy | episodes | navigation success | extinguishing success | TTE s (successes) | "
                  "TTE s (failures at 125 s) | collisions / episode |", "|---|---|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
        base_env = load_checkpoint(shipped)["run_config"].env
        for name, (opts, what) in ROBUSTNESS.items():
            cfg = with_options(base_env, **opts)
            _, by = cached_evaluate([str(shipped)], args.maps, args.episodes, ev / f"robust_{name}", cfg, args.workers)  # fmt: skip
            d, a = by[str(shipped)], astar(name, base_env)
            res = {
                "what": what,
                "dqn": summarize_per_map(d),
                "astar": summarize_per_map(a),
                "tests": compare(d, a),
            }
            report["robustness"][name] = res
            for label, key in (("DQN", "dqn"), ("A*", "astar")):
                lines.append(row(f"{name} | {label}", res[key]))
            lines.append(f"| | DQN vs A* | {tests_line(res['tests'])} | | | | | |")
    ev.mkdir(parents=True, exist_ok=True)
    seed_curves(
        curves, ev / "learning_curves.png", "DQN on maps/train: mean and min-max over seeds"
    )
    lines += ["", "![learning curves](main/learning_curves.png)", "",
              f"Command: `python {' '.join(sys.argv)}`"]  # fmt: skip
    (ev / "tables.md").write_text("\n".join(lines) + "\n")
    splice(out / "README.md", "\n".join(lines).replace("](main/", f"]({ev.name}/"))
    (out / "main.json").write_text(json.dumps(json_safe(report), indent=1))
    print("\n".join(lines))
    print(f"wrote {out / 'main.json'}, {ev / 'tables.md'}, {ev / 'learning_curves.png'}")
    return 0


BEGIN, END = "<!-- main_result.py: tables begin -->", "<!-- main_result.py: tables end -->"


def splice(report: Path, tables: str) -> None:
    """Put ``tables`` between the markers of the hand-written report, so its numbers are the script's."""
    if not report.is_file():
        return
    text = report.read_text()
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        report.write_text(f"{head}{BEGIN}\n{tables}\n{END}{rest.split(END, 1)[1]}")


if __name__ == "__main__":
    sys.exit(main())
