"""What a checkpoint's greedy policy does: per episode, its action counts and reward terms.

    python experiments/diagnostics/policy_trace.py runs/main/main_s0/best.pt [--maps maps/val] [--episodes 4]
                                       [--curriculum] [--seed 1000] [--shield]
    python experiments/diagnostics/policy_trace.py astar [--config configs/main.yaml] ...

``astar`` traces the A* baseline instead, in the env of ``--config``, for a side-by-side.

Runs the policy in the env it was trained in (``--curriculum``: with the run's near-fire training
spawns) and prints one line per episode: map, steps, return, how often each action was taken,
whether it reached a fire, fires put out, collisions, the sum of each reward term, and when its heat
grid first held a fire (a cell at A*'s ``heat_threshold``) with the path distance to the nearest
burning fire then, its least afterwards and at the end: whether a failure is not finding a fire or
not going to one it found. The failure cases in ``results/README.md``,
``results/deviations/`` and ``results/diagnostics/policy_trace/`` come from it (standing still,
left-right dithering, spraying in place, driving away from a fire it had seen). ``--shield`` puts the forward shield
(``fireugv.agent.shield``) on a policy trained without one, to see what the shield alone changes.
"""

from __future__ import annotations

import argparse
import collections
import dataclasses

import gymnasium as gym
import numpy as np

import fireugv  # noqa: F401  (registers FireUGV-v0)
from fireugv.agent.heuristic import make_heuristic
from fireugv.agent.policy import DQNPolicy
from fireugv.agent.shield import shield_for
from fireugv.config import DQNConfig, HeuristicConfig
from fireugv.reward import nearest_fire_distance
from fireugv.train import load_run_config, training_env_config
from fireugv.types import Action


def main(argv: list[str] | None = None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("policy", help="a checkpoint .pt, or astar")
    ap.add_argument("--config", default="configs/main.yaml", help="astar's env (default: main's)")
    ap.add_argument("--maps", default="maps/val")
    ap.add_argument("--episodes", type=int, default=4)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--curriculum", action="store_true", help="the run's near-fire training spawns")
    ap.add_argument(
        "--shield", action="store_true", help="the forward shield on a DQN, whatever its config"
    )
    args = ap.parse_args(argv)
    if args.policy == "astar":
        pol, config = make_heuristic(), load_run_config(args.config)
    else:
        pol = DQNPolicy(args.policy)
        config = pol.config
        if args.shield:  # the default forward shield over the policy's occupancy channel
            shielded = dataclasses.replace(DQNConfig(), shield=True)
            pol.shield = shield_for(shielded, config.env.observation)
    cfg = training_env_config(config) if args.curriculum else config.env
    env = gym.make("FireUGV-v0", maps=args.maps, config=cfg)
    rows = []
    for ep in range(args.episodes):
        row = trace(env, pol, args.seed + ep)
        print(line(row))
        rows.append(row)
    env.close()
    return rows


def trace(env, pol, seed: int) -> dict:
    """One episode: its final info, action counts, return, reward-term sums and fire sighting."""
    obs, info = env.reset(seed=seed)
    pol.reset()
    acts, terms, ret = collections.Counter(), collections.Counter(), 0.0
    seen, after = None, []
    while True:
        a = pol.act(obs, env.unwrapped.belief())
        acts[Action(a).name] += 1
        obs, r, term, trunc, info = env.step(a)
        ret += r
        terms.update(info["reward_terms"])
        seen = fire_sighting(env.unwrapped, info, seen, after, obs["heat"])
        if term or trunc:
            break
    return {"info": info, "actions": dict(acts), "return": ret, "terms": dict(terms),
            "seen": seen, "after": after}  # fmt: skip


def fire_sighting(env, info: dict, seen, after: list, crop: np.ndarray):
    """(step, path distance, the heat crop's hottest pixel, its pixels at the threshold) of the
    first step the heat grid holds a cell at A*'s threshold while a fire burns, else ``seen``; from
    then on the path distance to the nearest burning fire (the reward's) is appended to ``after``
    each step until no fire burns. The crop (0.125 m, bilinear) can show a lone 0.1 m grid cell
    below the threshold."""
    if info["burning"] == 0:
        return seen
    hot = HeuristicConfig.heat_threshold
    if seen is None and env.heat.as_uint8().max() < hot:
        return None  # the path distance is needed only from the sighting on
    d = nearest_fire_distance(env.truth, env.distance)
    if seen is None:
        seen = (info["step"], d, int(crop.max()), int((crop >= hot).sum()))
    after.append(d)
    return seen


def line(row: dict) -> str:
    info, seen, after = row["info"], row["seen"], row["after"]
    found = "never held fire-level heat" if seen is None else (
        f"held fire-level heat from step {seen[0]} at {seen[1]:.1f} m (heat crop max {seen[2]}, "
        f"{seen[3]} pixels at {HeuristicConfig.heat_threshold}), nearest after "
        f"{min(after):.1f} m, at the end {after[-1]:.1f} m"
    )  # fmt: skip
    terms = {k: round(v, 1) for k, v in row["terms"].items()}
    return (f"{info['map']}: {info['step']} steps, return {row['return']:.1f}, "
            f"actions {row['actions']}, reached {info['reached_fire']}, "
            f"put out {info['extinguished']}/{info['fires']}, collisions {info['collisions']}, "
            f"terms {terms}; heat grid {found}")  # fmt: skip


if __name__ == "__main__":
    main()
