"""The ablation report (``fireugv ablate``): every variant over its seeds.

Per run: its periodic evaluation (the last row of its ``eval.csv``, and its best row by extinguishing
then navigation success, as ``best.pt`` is kept), steps, wall time, and its test evaluation when the
grid had ``--eval-maps``. Per variant: the mean, sample standard deviation, min and max of each over
the seeds that finished, with the per-seed values. ``report.json`` holds every value (NaN as null);
``report.md`` the tables.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

PERIODIC = ("ext_success", "nav_success")  # eval.csv columns
# test metric (evaluate()'s summary key) -> its column in report.md
TEST = {"nav_success": "navigation success", "ext_success": "extinguishing success",
        "tte_mean": "TTE s (successes)", "tte_with_failures_mean": "TTE s (failures at limit)",
        "collisions_per_episode": "collisions / episode"}  # fmt: skip
PERCENT = {"ext_success", "nav_success"}


def periodic_eval(run_dir: Path) -> dict:
    """The final and the best row of a run's ``eval.csv`` (None without one) and its row count."""
    from .report import read_csv

    rows = read_csv(Path(run_dir) / "eval.csv")
    best = max(rows, key=lambda r: (r["ext_success"], r["nav_success"])) if rows else None
    return {"final": rows[-1] if rows else None, "best": best, "evaluations": len(rows)}


def spread(per_seed: dict[int, float | None]) -> dict:
    """Mean, sample sd (None under two values), min and max of the per-seed values that exist."""
    x = [v for v in per_seed.values() if v is not None and not math.isnan(v)]
    n = len(x)
    mean = sum(x) / n if n else None
    sd = math.sqrt(sum((v - mean) ** 2 for v in x) / (n - 1)) if n > 1 else None
    return {"n": n, "mean": mean, "sd": sd, "min": min(x) if x else None,
            "max": max(x) if x else None, "per_seed": dict(per_seed)}  # fmt: skip


def run_entry(row: dict) -> dict:
    """A run's row (from the runner) with its periodic evaluation read from its folder."""
    return row | {"periodic": periodic_eval(Path(row["folder"]))}


def variant_summary(entries: list[dict]) -> dict:
    """One variant: its seeds' training and test metrics as ``spread``s (finished runs only)."""
    ok = [e for e in entries if e["status"] == "finished"]

    def over(value) -> dict:
        return spread({e["seed"]: value(e) for e in ok})

    def row(e, which, key):
        r = e["periodic"][which]
        return r[key] if r else None

    out = {"seeds": [e["seed"] for e in entries], "finished": len(ok),
           "failed": [e["name"] for e in entries if e["status"] != "finished"],
           "steps": over(lambda e: e["step"]), "wall_s": over(lambda e: e["wall_s"])}  # fmt: skip
    for key in PERIODIC:
        out[f"final_{key}"] = over(lambda e, k=key: row(e, "final", k))
        out[f"best_{key}"] = over(lambda e, k=key: row(e, "best", k))
    with_test = [e for e in ok if e.get("test")]
    out["test"] = {k: spread({e["seed"]: e["test"][k] for e in with_test}) for k in TEST} if with_test else None  # fmt: skip
    return out


def build(rows: list[dict], meta: dict) -> dict:
    """The report: ``meta`` (the grid; version and commit added), ``runs``, ``variants``."""
    from . import __version__
    from .runmeta import git_commit

    entries = [run_entry(r) for r in rows]
    variants = {}
    for e in entries:
        variants.setdefault(e["variant"], []).append(e)
    return {"meta": meta | {"version": __version__, "commit": git_commit()}, "runs": entries,
            "variants": {v: variant_summary(es) for v, es in variants.items()}}  # fmt: skip


# ---------------------------------------------------------------------- writing
def _num(v, key: str = "") -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    return f"{100 * v:.0f} %" if key in PERCENT else f"{v:.2f}" if isinstance(v, float) else str(v)


def cell(s: dict, key: str = "") -> str:
    """``mean ± sd (per-seed values)``, or the one value of a single seed."""
    if s["n"] < 2:
        return _num(s["mean"], key)
    pct = 100 if key in PERCENT else 1
    seeds = ", ".join(_num(v, key) for v in s["per_seed"].values())
    return f"{_num(s['mean'], key)} ± {pct * s['sd']:.{0 if pct == 100 else 2}f} ({seeds})"


def duration(seconds: float | None) -> str:
    if seconds is None:
        return "—"
    if seconds < 120:
        return f"{seconds:.0f} s"
    return f"{seconds / 60:.1f} min" if seconds < 7200 else f"{seconds / 3600:.1f} h"


def training_table(variants: dict) -> list[str]:
    lines = ["| variant | seeds finished | steps | final ext. success | final nav. success | "
             "best ext. success | best nav. success | wall time (mean) |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]  # fmt: skip
    for name, v in variants.items():
        steps = sorted({s for s in v["steps"]["per_seed"].values() if s is not None})
        lines.append(f"| {name} | {v['finished']}/{len(v['seeds'])} | {', '.join(map(str, steps)) or '—'} | "
                     f"{cell(v['final_ext_success'], 'ext_success')} | {cell(v['final_nav_success'], 'nav_success')} | "
                     f"{cell(v['best_ext_success'], 'ext_success')} | {cell(v['best_nav_success'], 'nav_success')} | "
                     f"{duration(v['wall_s']['mean'])} |")  # fmt: skip
    return lines


def test_table(variants: dict) -> list[str]:
    lines = ["| variant | seeds | " + " | ".join(TEST.values()) + " |",
             "|---|---:|" + "---:|" * len(TEST)]  # fmt: skip
    for name, v in variants.items():
        if v["test"]:
            n = len(v["test"]["nav_success"]["per_seed"])
            lines.append(
                f"| {name} | {n} | " + " | ".join(cell(v["test"][k], k) for k in TEST) + " |"
            )
    return lines


def _pair(r: dict | None) -> str:
    """``ext. / nav.`` success of an eval row or summary."""
    if not r:
        return "—"
    return f"{_num(r['ext_success'], 'ext_success')} / {_num(r['nav_success'], 'nav_success')}"


def runs_table(runs: list[dict]) -> list[str]:
    lines = ["| run | status | steps | wall time | final ext./nav. | best ext./nav. | test ext./nav. | error |",
             "|---|---|---:|---:|---:|---:|---:|---|"]  # fmt: skip
    for r in runs:
        f, b = r["periodic"]["final"], r["periodic"]["best"]
        err = (r["error"] or r.get("eval_error") or "").replace("|", "\\|").replace("\n", " ")
        lines.append(f"| {r['name']} | {r['status']} | {r['step']} of {r['steps']} | {duration(r['wall_s'])} | "
                     f"{_pair(f)} | {_pair(b)} | {_pair(r.get('test'))} | {err} |")  # fmt: skip
    return lines


def markdown(report: dict) -> str:
    m, variants = report["meta"], report["variants"]
    n_ok = sum(r["status"] == "finished" for r in report["runs"])
    lines = [f"# Ablation: {len(variants)} variants x {len(m['seeds'])} seeds", "",
             f"{n_ok} of {len(report['runs'])} runs finished. Presets: {', '.join(m['configs'])}; seeds "
             f"{', '.join(map(str, m['seeds']))}" + (f"; --steps {m['steps']}" if m["steps"] else "") +
             f". fireugv {m['version']} ({m['commit'][:12]}).", "",
             "## Training: periodic evaluation (each run's eval.csv, on its train.eval_maps)", "",
             "Mean ± sample sd over the seeds that finished (per-seed values in parentheses).", "",
             *training_table(variants)]  # fmt: skip
    if m["eval"]:
        e = m["eval"]
        lines += ["", f"## Test: best.pt (last.pt without one) on {e['maps']}, {e['episodes']} episodes "
                  f"from seed {e['seed']}, the same for every run", "", *test_table(variants)]  # fmt: skip
    lines += ["", "## Runs", "", *runs_table(report["runs"])]
    return "\n".join(lines) + "\n"


def json_safe(x):
    if isinstance(x, float) and math.isnan(x):
        return None
    if isinstance(x, dict):
        return {str(k): json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    return x


def write(report: dict, out: str | Path) -> tuple[Path, Path]:
    """``out/report.md`` and ``out/report.json``."""
    out = Path(out)
    md, js = out / "report.md", out / "report.json"
    md.write_text(markdown(report))
    js.write_text(json.dumps(json_safe(report), indent=2))
    return md, js
