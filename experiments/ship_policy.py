"""Choose the policy to ship on maps/val (never maps/test) and copy it into ``models/``.

    python experiments/ship_policy.py [--grid results/runs/main] [--episodes 30] [--out models]
                                      [--variant main]

Candidates: every ``<variant>_s<seed>/best.pt`` in ``--grid`` (each already the best of its run's
periodic evaluations on maps/val) and each run's final policy (``checkpoints/last.pt``, in a run
folder; a run kept by ``keep_runs.py`` has ``best.pt`` only). ``--variant main_maxheat --out /tmp/x``
ranks another preset's runs on the same episodes without touching ``models/``. Each is evaluated on
maps/val, episodes with seeds 200000 .. 200000 + N - 1 (not the periodic evaluation's 100000.., so
the choice is not made on the episodes that picked ``best.pt``), and ranked by extinguishing
success, then navigation success, then mean TTE with failures at the limit (lower is better), then
return. The winner goes to
``--out/fireugv_dqn.pt`` (its weights and its run's config, the checkpoint format
``fireugv evaluate --policy`` reads), its config to ``--out/fireugv_dqn.yaml``, and the ranking with
the winner's provenance (run, seed, step, commit, SHA-256) to ``--out/README.md``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

import torch
import yaml

from fireugv.agent.policy import load_checkpoint
from fireugv.evaluate import evaluate

sys.path.insert(0, str(Path(__file__).resolve().parent))  # lab
from lab import held_out  # noqa: E402

VAL_SEED = 200_000
POLICY_KEYS = ("format", "net", "config", "step", "version", "commit", "eval")


def candidates(grid: Path, variant: str = "main") -> list[Path]:
    out = []
    for run in sorted(grid.glob(f"{variant}_s*")):
        out += [p for p in (run / "best.pt", run / "checkpoints" / "last.pt") if p.is_file()]
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", default="results/runs/main",
                    help="runs of configs/main.yaml: a fireugv ablate folder or its kept runs")  # fmt: skip
    ap.add_argument("--variant", default="main",
                    help="the preset stem of the runs to choose from: --grid/<variant>_s<seed>/")  # fmt: skip
    ap.add_argument("--maps", default="maps/val")
    ap.add_argument("--episodes", type=int, default=30)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="models")
    ap.add_argument(
        "--work", default="runs/ship_selection", help="where the candidates' evaluations go"
    )
    args = ap.parse_args()
    if held_out(args.maps):
        print("the shipped policy is chosen on maps/val, never on maps/test")
        return 2
    pols = candidates(Path(args.grid), args.variant)
    if not pols:
        print(f"no policies in {args.grid}/{args.variant}_s*/: train configs/{args.variant}.yaml "
              "first (experiments/README.md)")  # fmt: skip
        return 1
    rows = []
    for p in pols:
        ck = load_checkpoint(p)
        name = f"{p.parent.name}_best" if p.stem == "best" else f"{p.parent.parent.name}_final"
        res = evaluate([str(p)], args.maps, args.episodes, VAL_SEED, Path(args.work) / name,
                       workers=args.workers, config=ck["run_config"].env)[str(p)]  # fmt: skip
        rows.append({"policy": str(p), "step": int(ck["step"]), "seed": ck["run_config"].train.seed,
                     "ext": res["ext_success"], "nav": res["nav_success"], "tte": res["tte_with_failures_mean"],
                     "collisions": res["collisions_per_episode"], "return": res["return_mean"]})  # fmt: skip
        print(json.dumps(rows[-1]))
    rows.sort(key=lambda r: (-r["ext"], -r["nav"], r["tte"], -r["return"]))
    win = rows[0]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    shipped = out / "fireugv_dqn.pt"
    ck = load_checkpoint(
        win["policy"]
    )  # the weights and provenance, not the optimizer or the replay's
    torch.save({k: ck[k] for k in POLICY_KEYS if k in ck}, shipped)
    ck = load_checkpoint(shipped)
    cfg = ck["config"]
    (out / "fireugv_dqn.yaml").write_text(
        f"# the config {win['policy']} was trained with (fireugv train --config this file reproduces it)\n"
        + yaml.safe_dump(cfg, sort_keys=False)
    )
    sha = hashlib.sha256(shipped.read_bytes()).hexdigest()
    lines = [
        "# models/",
        "",
        "`fireugv_dqn.pt`: the shipped DQN+PER policy (weights and the config it was trained with);",
        "`fireugv_dqn.yaml`: that config. Evaluate it with",
        "`fireugv evaluate --policy models/fireugv_dqn.pt --vs astar --maps maps/test`.",
        "",
        f"Chosen on {args.maps} (never maps/test) by `python experiments/ship_policy.py --grid {args.grid} "
        f"{'' if args.variant == 'main' else f'--variant {args.variant} '}--episodes {args.episodes}`: {args.episodes} episodes each, seeds {VAL_SEED}..{VAL_SEED + args.episodes - 1}, "
        "ranked by extinguishing, then navigation success, then TTE (failures at the limit), then return.",
        "",
        f"- source: `{win['policy']}` (seed {win['seed']}, step {win['step']:,}), commit {ck.get('commit')}",
        f"- SHA-256 `{sha}`",
        "",
        "| candidate | step | extinguishing | navigation | TTE s (failures at 125 s) | collisions / ep | return |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(f"| `{r['policy']}` | {r['step']:,} | {100 * r['ext']:.0f} % | {100 * r['nav']:.0f} % | "
                     f"{r['tte']:.1f} | {r['collisions']:.2f} | {r['return']:.1f} |")  # fmt: skip
    (out / "README.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
