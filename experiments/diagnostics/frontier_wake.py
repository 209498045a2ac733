"""Where the frontier searcher's exploration goals come from: space never seen, or a wake.

    python experiments/diagnostics/frontier_wake.py --maps maps/train --map storage_b --seed 9 \
        [--frontier-seen on|off] [--steps 500]

Runs one ``astar`` episode (maps/train and maps/val only) and, at every change of exploration goal,
looks at the unknown planning cells round the goal: if a LiDAR beam has passed or ended in every
one of them (``OccupancyGrid.seen``), the goal is a *wake*: cells the map holds unknown because
their log-odds are on their way between occupied and free (a cart that drove off), not space the
robot has yet to explore. Prints the count of each kind and the episode's outcome.
"""

from __future__ import annotations

import argparse
import dataclasses

import gymnasium as gym
import numpy as np

import fireugv  # noqa: F401
from fireugv.agent.heuristic import make_heuristic, preset
from fireugv.grid import block_all


def goal_kinds(maps: str, name: str, seed: int, frontier_seen: bool, steps: int = 500) -> dict:
    """{"wake": n, "never_seen": n, "extinguished": k, "fires": n} of one episode (its first
    ``steps`` steps)."""
    env = gym.make("FireUGV-v0", maps=maps)
    obs, _ = env.reset(seed=seed, options={"map": name})
    u = env.unwrapped
    pol = make_heuristic(dataclasses.replace(preset("default"), frontier_seen=frontier_seen))
    counts, last = {"wake": 0, "never_seen": 0}, None
    for _ in range(steps):
        b = u.belief()
        a = pol.act(obs, b)
        if pol.goal is not None and pol.goal != last and not pol.goal_is_fire:
            last = pol.goal
            g = pol._grids(b, False)
            seen = ~block_all(~b.seen, pol._block(b))  # any cell of the block seen
            (r, c), inside = g.spec.world_to_cell(np.array(pol.goal))
            if inside:
                win = (slice(max(r - 1, 0), r + 2), slice(max(c - 1, 0), c + 2))
                unknown = g.unknown[win]
                if unknown.any():
                    counts["wake" if seen[win][unknown].all() else "never_seen"] += 1
        obs, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            break
    counts.update(extinguished=int(u.metrics["extinguished"]), fires=int(u.metrics["fires"]))
    env.close()
    return counts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", default="maps/train")
    ap.add_argument("--map", default="storage_b")
    ap.add_argument("--seed", type=int, default=9)
    ap.add_argument("--frontier-seen", choices=("on", "off"), default="on")
    ap.add_argument("--steps", type=int, default=500)
    args = ap.parse_args()
    k = goal_kinds(args.maps, args.map, args.seed, args.frontier_seen == "on", args.steps)
    print(f"{args.map} seed {args.seed}, frontier_seen {args.frontier_seen}: goal changes at a wake "
          f"{k['wake']}, at space never seen {k['never_seen']}; fires put out {k['extinguished']} of {k['fires']}")


if __name__ == "__main__":
    main()
