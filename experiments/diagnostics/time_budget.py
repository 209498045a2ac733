"""Where the frontier searcher's 500 steps go: driving, turning, waiting, spraying, and detours.

    python experiments/diagnostics/time_budget.py --maps maps/train --episodes 20 [--seed 0] \
        [--workers 2] [--set frontier_seen=false]

Runs ``astar`` (``--set``: ``HeuristicConfig`` fields on top of the default preset) on the balanced
protocol (episode i on map i mod n, seed ``--seed`` + i) and sorts every step into *spray*, *wait*
(IDLE), turns and *forward*. A turn is toward the path (*new goal* within 10 steps of a change of
exploration goal, else *aim*), away from a blocked front (*escape*), or with no path (*no path*:
looking round, pushing without moving). The forward steps on a *detour* are those from a replan where
the path to the same exploration goal (within 0.5 m) grew past twice its length and 5 m longer
(a door that shut in front of the robot, a cart across a corridor), until the goal changes or the
path shrinks back under twice the length it had. A detour that ends with the same goal's path
short again (the door opened) is a *return*: the robot drove off and came back. Detours shorter
than 3 steps (a replan's blip) are not counted, their steps are. Prints the mean
steps per kind for the episodes that put every fire out and for the rest, per map and overall,
with the share of the building's floor the camera searched by the end (*searched*: the belief's
searched known-free floor over the true map's free floor, ground truth used for the denominator
only) and the *stalled* steps: those in a stretch of ``STALL`` steps that searched under
``STALL_AREA`` of new floor. A second table sorts the stalled steps by kind. maps/train and
maps/val only.
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import math
from concurrent.futures import ProcessPoolExecutor

import numpy as np

KINDS = ("forward", "detour", "aim", "new goal", "escape", "no path", "wait", "spray")
"""a step's kind: FORWARD (on a detour or not); a turn toward the path (within ``NEW_GOAL`` steps of
a new exploration goal or not), away from a blocked front, or with no path; IDLE; SPRAY"""
NEW_GOAL = 10  # [steps] a turn this soon after the exploration goal changed turns to the new goal
GROW, LONGER, SAME_GOAL = 2.0, 5.0, 0.5  # detour: x times the path before, and this many m more; [m]
MIN_STEPS = 3  # a detour lasts at least this many steps
STALL, STALL_AREA = 50, 1.0  # [steps], [m^2]: a stretch this long that searched less new floor stalls


def episode(job: tuple) -> dict:
    """One episode's (its first ``steps`` steps') counts per kind, detours and returns, and whether
    every fire was put out."""
    maps, i, seed, fields, steps = job
    import gymnasium as gym

    import fireugv  # noqa: F401
    from fireugv.agent.heuristic import make_heuristic, preset
    from fireugv.geometry import along_path
    from fireugv.oracle import oracle_belief
    from fireugv.types import Action

    env = gym.make("FireUGV-v0", maps=maps)
    u = env.unwrapped
    names = [s.name for s in u.specs]
    obs, _ = env.reset(seed=seed + i, options={"map": names[i % len(names)]})
    pol = make_heuristic(dataclasses.replace(preset("default"), **fields))
    truth = oracle_belief(env)
    floor = float((truth.occupancy < pol.cfg.free_u8).sum()) * truth.spec.resolution**2
    area, kinds = [], []  # per step: searched known-free floor [m^2] before it, its kind
    counts = collections.Counter()
    goal, length, ref, since, detours, returns, changed = None, math.inf, None, 0, 0, 0, -NEW_GOAL - 1
    terminated = truncated = False
    t = 0
    while not (terminated or truncated) and t < steps:
        t += 1
        b = u.belief()
        a = pol.act(obs, b)
        g = None if pol.goal_is_fire or pol.goal is None else pol.goal
        now = float(along_path(b.pose.x, b.pose.y, np.array(pol.path))[-1]) if pol.path else math.inf
        same = g is not None and goal is not None and math.dist(g, goal) < SAME_GOAL
        if ref is not None and (not same or now <= GROW * ref):
            if t - since >= MIN_STEPS:  # a replan's blip is no detour
                detours, returns = detours + 1, returns + same
            ref = None
        elif ref is None and same and now > GROW * length and now - length > LONGER:
            ref, since = length, t
        if g is not None and (goal is None or math.dist(g, goal) >= SAME_GOAL):
            changed = t
        goal, length = g, now
        if a in (Action.TURN_LEFT, Action.TURN_RIGHT):
            kind = "escape" if pol.escape else "no path" if not pol.path else (
                "new goal" if t - changed <= NEW_GOAL else "aim")
        else:
            kind = {Action.SPRAY: "spray", Action.IDLE: "wait"}.get(Action(a), "detour" if ref is not None else "forward")
        counts[kind] += 1
        kinds.append(kind)
        area.append(searched_area(b, pol.cfg.free_u8))
        obs, _, terminated, truncated, _ = env.step(a)
    if ref is not None and t - since >= MIN_STEPS:  # still on it at the end
        detours += 1
    area.append(searched_area(u.belief(), pol.cfg.free_u8))
    stalled = stalled_steps(np.array(area))
    out = {"map": u.world.spec.name, "seed": seed + i, "put_out": bool(terminated),
           "detours": detours, "returns": returns, **{k: counts[k] for k in KINDS},
           "searched": area[-1] / floor, "stalled": int(stalled.sum()),
           "stalled_kinds": dict(collections.Counter(k for k, st in zip(kinds, stalled) if st))}  # fmt: skip
    env.close()
    return out


def searched_area(b, free_u8: int) -> float:
    """[m^2] the belief's known-free floor the camera has searched."""
    return float((b.searched & (b.occupancy < free_u8)).sum()) * b.spec.resolution**2


def stalled_steps(area: np.ndarray, window: int = STALL, least: float = STALL_AREA) -> np.ndarray:
    """(n,) bool for the n steps of ``area`` (n + 1 values: the searched floor before each step and
    after the last): the steps inside a stretch of ``window`` steps that searched under ``least``."""
    n = len(area) - 1
    out = np.zeros(n, bool)
    for t in range(n - window + 1):
        if area[t + window] - area[t] < least:
            out[t : t + window] = True
    return out


def table(rows: list[dict]) -> str:
    """Markdown: mean steps per kind, per map and overall, for episodes put out and the rest."""
    lines = ["| map | episodes | outcome | " + " | ".join(KINDS) + " | detours | returns | searched | stalled |",
             "|---|---:|---|" + "---:|" * (len(KINDS) + 4)]  # fmt: skip
    maps = sorted({r["map"] for r in rows}) + ["all"]
    for m in maps:
        for ok in (True, False):
            sel = [r for r in rows if (m == "all" or r["map"] == m) and r["put_out"] == ok]
            if not sel:
                continue
            cells = [f"{np.mean([r[k] for r in sel]):.0f}" for k in KINDS]
            cells += [str(sum(r["detours"] for r in sel)), str(sum(r["returns"] for r in sel))]
            cells += [f"{100 * np.mean([r['searched'] for r in sel]):.0f} %", f"{np.mean([r['stalled'] for r in sel]):.0f}"]
            lines.append(f"| {m} | {len(sel)} | {'put out' if ok else 'not'} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def stall_table(rows: list[dict]) -> str:
    """Markdown: the mean stalled steps per kind, for episodes put out and the rest."""
    lines = ["| outcome | episodes | stalled | " + " | ".join(KINDS) + " |", "|---|---:|---:|" + "---:|" * len(KINDS)]
    for ok in (True, False):
        sel = [r for r in rows if r["put_out"] == ok]
        if sel:
            cells = [f"{np.mean([r['stalled_kinds'].get(k, 0) for r in sel]):.0f}" for k in KINDS]
            stalled = np.mean([r["stalled"] for r in sel])
            lines.append(f"| {'put out' if ok else 'not'} | {len(sel)} | {stalled:.0f} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def parse_set(items: list[str]) -> dict:
    """``["frontier_seen=false"]`` -> ``{"frontier_seen": False}`` (the fields' own types)."""
    from fireugv.agent.heuristic import parse_fields

    return parse_fields(",".join(items)) if items else {}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", default="maps/train")
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--set", action="append", default=[], help="HeuristicConfig field=value")
    args = ap.parse_args()
    if "test" in args.maps:
        raise SystemExit("time_budget.py: maps/test is for the report, not for reading failures")
    fields = parse_set(args.set)
    jobs = [(args.maps, i, args.seed, fields, 500) for i in range(args.episodes)]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(episode, jobs))
    print(table(rows))
    print(f"\nStalled steps ({STALL} steps that searched under {STALL_AREA:g} m^2 of new floor) by kind:\n")
    print(stall_table(rows))


if __name__ == "__main__":
    main()
