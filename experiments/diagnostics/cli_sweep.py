"""Every ``fireugv`` subcommand given bad input: what it says and the exit code it ends with.

    python experiments/diagnostics/cli_sweep.py            # writes results/diagnostics/cli_sweep.md
    python experiments/diagnostics/cli_sweep.py --out /tmp/sweep.md --timeout 60

Each case runs ``python -m fireugv.cli ...`` as a subprocess in a temporary folder holding the
inputs (a small map, an empty folder, malformed maps and presets, files that are no checkpoints,
checkpoints of another kind or config, a file where a folder should be), with a timeout, so a hang
shows as one. The Markdown table (command, input, the message's first line, exit code) goes to
stdout and to ``--out``. Exit status 1 when a case exits 0, prints a traceback or runs past the
timeout: bad input is a clear message and a non-zero exit, never a hang or a traceback.
"""

from __future__ import annotations

import argparse
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Case:
    what: str
    """the bad input, in words"""
    argv: tuple[str, ...]
    """after ``fireugv``; paths relative to the case folder"""


def cases() -> list[Case]:
    """The sweep: per subcommand, missing files, empty folders, counts out of range, files of
    another kind, malformed YAML."""
    ev = ("evaluate", "--episodes", "1", "--out", "ev")
    tr = ("train", "--steps", "10", "--out", "run")
    ab = ("ablate", "--out", "grid", "--configs", "tiny.yaml")
    c = Case
    return [
        c("no subcommand", ()),
        c("unknown subcommand", ("fly",)),
        # evaluate
        c("maps folder that does not exist, 2 workers", (*ev, "--policy", "astar", "--maps", "nope", "--workers", "2")),
        c("maps folder with no maps", (*ev, "--policy", "astar", "--maps", "empty")),
        c("map that is not valid YAML", (*ev, "--policy", "astar", "--maps", "broken/broken.yaml")),
        c("map with a bad field", (*ev, "--policy", "astar", "--maps", "negative/negative.yaml")),
        c("--episodes 0", ("evaluate", "--policy", "astar", "--maps", "maps", "--episodes", "0")),
        c("--episodes -3", ("evaluate", "--policy", "astar", "--maps", "maps", "--episodes", "-3")),
        c("--workers 0", (*ev, "--policy", "astar", "--maps", "maps", "--workers", "0")),
        c("--max-steps 0", (*ev, "--policy", "astar", "--maps", "maps", "--max-steps", "0")),
        c("--seed -1", (*ev, "--policy", "astar", "--maps", "maps", "--seed", "-1")),
        c("--record -2", (*ev, "--policy", "astar", "--maps", "maps", "--record", "-2")),
        c("--carts -1", (*ev, "--policy", "astar", "--maps", "maps", "--carts", "-1")),
        c("--smoke -0.5", (*ev, "--policy", "astar", "--maps", "maps", "--smoke", "-0.5")),
        c("policy name that does not exist", (*ev, "--policy", "greedy", "--maps", "maps")),
        c("checkpoint that does not exist", (*ev, "--policy", "runs/x/best.pt", "--maps", "maps")),
        c("a run folder as the policy", (*ev, "--policy", "run_folder", "--maps", "maps")),
        c("random bytes named .pt", (*ev, "--policy", "random.pt", "--maps", "maps")),
        c("a replay .npz renamed .pt", (*ev, "--policy", "replay.pt", "--maps", "maps")),
        c("a torch file that is no fireugv checkpoint", (*ev, "--policy", "foreign.pt", "--maps", "maps")),
        c("checkpoint whose weights are of another network", (*ev, "--policy", "odd_net.pt", "--maps", "maps")),
        c("--vs: a checkpoint trained in another env", (*ev, "--policy", "best.pt", "--vs", "thermal.pt", "--maps", "maps")),
        c("--vs the same policy", (*ev, "--policy", "astar", "--vs", "astar", "--maps", "maps")),
        c("heuristic YAML with an unknown field", (*ev, "--policy", "heuristic.yaml", "--maps", "maps")),
        c("--out is a file", ("evaluate", "--policy", "astar", "--maps", "maps", "--out", "taken")),
        c("checkpoint whose env only a worker builds, 2 workers", ("evaluate", "--policy", "sonar.pt", "--maps", "maps", "--episodes", "2", "--workers", "2", "--max-steps", "2", "--out", "ev")),
        # train
        c("no --config, run outside the repository", tr),
        c("--config that does not exist", (*tr, "--config", "nope.yaml")),
        c("--config that is not valid YAML", (*tr, "--config", "broken_preset.yaml")),
        c("a map YAML as --config", (*tr, "--config", "maps/box_room.yaml")),
        c("preset whose train.maps does not exist", (*tr, "--config", "nomaps.yaml")),
        c("preset whose train.maps holds no maps", (*tr, "--config", "emptymaps.yaml")),
        c("preset with train.n_envs -2", (*tr, "--config", "neg_envs.yaml")),
        c("--steps 0", (*tr, "--config", "tiny.yaml", "--steps", "0")),
        c("--n-envs 0", (*tr, "--config", "tiny.yaml", "--n-envs", "0")),
        c("--eval-every -1", (*tr, "--config", "tiny.yaml", "--eval-every", "-1")),
        c("--actors 0", (*tr, "--config", "tiny.yaml", "--actors", "0")),
        c("--resume from a best.pt copied to last.pt", ("train", "--config", "tiny.yaml", "--out", "policy_run", "--resume")),
        c("--resume from random bytes as last.pt", ("train", "--config", "tiny.yaml", "--out", "junk_run", "--resume")),
        c("--resume from a last.pt of another config", ("train", "--config", "tiny.yaml", "--out", "other_run", "--resume")),
        c("a run folder without --resume", ("train", "--config", "tiny.yaml", "--out", "other_run")),
        c("--device cuda on a machine without one", (*tr, "--config", "tiny.yaml", "--device", "cuda")),
        c("--out is a file", ("train", "--config", "tiny.yaml", "--out", "taken")),
        # ablate
        c("--configs that does not exist", ("ablate", "--configs", "nope.yaml", "--out", "grid")),
        c("--eval-maps that does not exist", (*ab, "--eval-maps", "nope")),
        c("--seeds -1", (*ab, "--seeds", "-1")),
        c("--seeds 1 1", (*ab, "--seeds", "1", "1")),
        c("--parallel 0", (*ab, "--parallel", "0")),
        c("--steps 0", (*ab, "--steps", "0")),
        c("--eval-episodes 0", (*ab, "--eval-maps", "maps", "--eval-episodes", "0")),
        c("two presets with one name", (*ab, "sub/tiny.yaml")),
        c("a run whose last.pt is a best.pt", ("ablate", "--configs", "tiny.yaml", "--out", "policy_grid")),
        c("--out is a file", ("ablate", "--configs", "tiny.yaml", "--out", "taken")),
        # replay
        c("recording that does not exist", ("replay", "nope.rrd")),
        c("a file that is no .rrd", ("replay", "maps/box_room.yaml")),
        c("random bytes named .rrd", ("replay", "junk.rrd")),
        # maps
        c("check: a folder with no maps", ("maps", "check", "empty")),
        c("check: a map that is not valid YAML", ("maps", "check", "broken")),
        c("check: --robot-radius 0", ("maps", "check", "maps", "--robot-radius", "0")),
        c("show: a map that does not exist", ("maps", "show", "nope.yaml", "--out", "m.png")),
        c("show: a map with a bad field", ("maps", "show", "negative/negative.yaml", "--out", "m.png")),
        c("generate: unknown kind", ("maps", "generate", "--kind", "volcano", "--out", "g.yaml")),
        c("generate: --seed -1", ("maps", "generate", "--kind", "rooms", "--seed", "-1", "--out", "g.yaml")),
        # demo
        c("--steps 0", ("demo", "--steps", "0")),
        c("--seed -4", ("demo", "--seed", "-4")),
        c("map that does not exist", ("demo", "--map", "nope.yaml")),
        c("map that is not valid YAML", ("demo", "--map", "broken/broken.yaml")),
        c("--out is a file", ("demo", "--out", "taken")),
        # bench
        c("benchmark that does not exist", ("bench", "teleport")),
        c("argument the benchmark does not know", ("bench", "world", "--frobnicate")),
    ]  # fmt: skip


def make_inputs(d: Path) -> None:
    """The files the cases name, in ``d``."""
    import dataclasses

    import numpy as np
    import torch
    import yaml

    from fireugv.agent.policy import FORMAT, build_network
    from fireugv.config import RunConfig, override, to_dict

    def write(name: str, text: str) -> None:
        (d / name).parent.mkdir(parents=True, exist_ok=True)
        (d / name).write_text(text)

    def checkpoint(name: str, training: bool = False, hidden: int | None = None, **fields) -> None:
        cfg = override(RunConfig(), fields)
        net = build_network(dataclasses.replace(cfg.dqn, hidden=hidden or cfg.dqn.hidden),
                            cfg.env.observation)  # fmt: skip
        ck = {"format": FORMAT, "net": net.state_dict(), "config": to_dict(cfg), "step": 0}
        if training:
            ck |= {"learner": {}, "episodes": 0, "restarts": 0, "recent": [], "rng": {},
                   "replay_file": None}  # fmt: skip
        (d / name).parent.mkdir(parents=True, exist_ok=True)
        torch.save(ck, d / name)

    (d / "maps").mkdir()
    shutil.copy(ROOT / "tests" / "data" / "box_room.yaml", d / "maps" / "box_room.yaml")
    for name in ("empty", "run_folder"):
        (d / name).mkdir()
    write("broken/broken.yaml", "walls: [[0, 0], [1\n")
    data = yaml.safe_load((d / "maps" / "box_room.yaml").read_text())
    data["spawn_zones"] = [{"center": [2, 3], "size": [2, -2]}]
    write("negative/negative.yaml", yaml.safe_dump(data))
    write("taken", "")
    write("random.pt", os.urandom(256).hex())
    np.savez(d / "replay.npz", a=np.zeros(3))
    os.replace(d / "replay.npz", d / "replay.pt")
    torch.save({"weights": 1}, d / "foreign.pt")
    checkpoint("best.pt")
    checkpoint("odd_net.pt", hidden=64)
    checkpoint("thermal.pt", env={"perception": {"mode": "thermal_only"}})
    checkpoint("sonar.pt", env={"perception": {"mode": "sonar"}})
    write("heuristic.yaml", "nope: 1\n")
    tiny = {"train": {"maps": "maps", "eval_every": 0}}
    write("tiny.yaml", yaml.safe_dump(tiny))
    write("sub/tiny.yaml", yaml.safe_dump(tiny))
    write("broken_preset.yaml", "train: {steps: [1\n")
    write("nomaps.yaml", yaml.safe_dump({"train": {"maps": "nope"}}))
    write("emptymaps.yaml", yaml.safe_dump({"train": {"maps": "empty"}}))
    write(
        "neg_envs.yaml", yaml.safe_dump({"train": {"maps": "maps", "eval_every": 0, "n_envs": -2}})
    )
    checkpoint("policy_run/checkpoints/last.pt")
    write("junk_run/checkpoints/last.pt", "not a checkpoint")
    checkpoint("other_run/checkpoints/last.pt", training=True)
    checkpoint("policy_grid/tiny_s0/checkpoints/last.pt")
    write("junk.rrd", os.urandom(64).hex())


def first_line(text: str) -> str:
    """The line that says what is wrong: the first ``error`` or ``FAIL`` line (argparse's, the CLI's,
    a failed map check or grid run), else the last line."""
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    for ln in lines:
        if ln.startswith(("error:", "FAIL")) or ": error:" in ln or ": FAILED: " in ln:
            return ln
    return lines[-1] if lines else ""


def run_case(case: Case, cwd: Path, timeout: float, width: int = 200) -> dict:
    """Run one case in ``cwd``; its row, the message cut at ``width`` characters and the folders
    named as ``<tmp>`` (the case folder) and ``<repo>`` so that the table reads the same each run."""
    env = os.environ | {"PYTHONPATH": str(ROOT), "CUDA_VISIBLE_DEVICES": ""}
    cmd = [sys.executable, "-m", "fireugv.cli", *case.argv]
    try:
        p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
        text, code = p.stderr + "\n" + p.stdout, p.returncode
    except subprocess.TimeoutExpired:
        text, code = f"TIMEOUT: no exit within {timeout:.0f} s", None
    ok = code not in (0, None) and "Traceback" not in text
    msg = first_line(text).replace(str(cwd), "<tmp>").replace(str(ROOT), "<repo>")
    msg = msg if len(msg) <= width else msg[: width - 1] + "…"
    return {"command": shlex.join(["fireugv", *case.argv]), "input": case.what,
            "message": msg, "exit": code, "traceback": "Traceback" in text, "ok": ok}  # fmt: skip


def table(rows: list[dict]) -> str:
    def cell(s) -> str:
        return str(s).replace("|", "\\|")

    lines = ["| command | input | message (first line) | exit code |", "|---|---|---|---:|"]
    for r in rows:
        msg = ("TRACEBACK: " if r["traceback"] else "") + r["message"]
        code = "—" if r["exit"] is None else r["exit"]
        lines.append(f"| `{cell(r['command'])}` | {cell(r['input'])} | {cell(msg)} | {code} |")
    bad = [r for r in rows if not r["ok"]]
    lines += ["", f"{len(rows)} cases, {len(rows) - len(bad)} a clear message and a non-zero exit"
              + (f"; not: {', '.join(r['command'] for r in bad)}" if bad else "") + "."]  # fmt: skip
    return "\n".join(lines) + "\n"


def header() -> str:
    return ("# fireugv on bad input\n\n"
            "Written by `python experiments/diagnostics/cli_sweep.py`: every case a subprocess in a "
            "temporary folder `<tmp>` holding its inputs (paths are relative to it), outside the repository "
            "`<repo>`; messages cut at 200 characters. "
            "Exit code 2: bad input; 1: a check or a run that failed (`maps check`, `ablate`).\n\n")  # fmt: skip


def run(out: str | Path | None = ROOT / "results" / "diagnostics" / "cli_sweep.md", timeout: float = 120.0,
        only: str | None = None) -> list[dict]:  # fmt: skip
    """Run every case (those of subcommand ``only``, when given); write the table to
    ``out`` (None: nowhere) and return its rows."""
    with tempfile.TemporaryDirectory(prefix="fireugv_sweep_") as tmp:
        d = Path(tmp)
        make_inputs(d)
        rows = [run_case(c, d, timeout) for c in cases() if only in (None, *c.argv[:1])]
    if out is not None:
        Path(out).parent.mkdir(parents=True, exist_ok=True)
        Path(out).write_text(header() + table(rows))
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--out",
        default=str(ROOT / "results" / "diagnostics" / "cli_sweep.md"),
        help="Markdown file",
    )
    ap.add_argument("--timeout", type=float, default=120.0, help="[s] per case")
    ap.add_argument(
        "--only", metavar="COMMAND", help="only this subcommand's cases (evaluate, ...)"
    )
    args = ap.parse_args(argv)
    rows = run(args.out, args.timeout, args.only)
    print(table(rows), end="")
    return 0 if all(r["ok"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
