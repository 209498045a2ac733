"""What a checkpoint's greedy policy does: per episode, its action counts and reward terms.

    python experiments/policy_trace.py runs/main/main_s0/best.pt [--maps maps/val] [--episodes 4]
                                       [--curriculum] [--seed 1000] [--shield]

Runs the policy in the env it was trained in (``--curriculum``: with the run's near-fire training
spawns) and prints one line per episode: map, steps, return, how often each action was taken,
whether it reached a fire, fires put out, collisions, and the sum of each reward term. This is how
the failure cases in ``results/README.md`` and ``results/dev_runs/`` were read (standing still,
left-right dithering, spraying in place). ``--shield`` puts the forward shield
(``fireugv.agent.shield``) on a policy trained without one, to see what the shield alone changes.
"""

from __future__ import annotations

import argparse
import collections

import gymnasium as gym

import fireugv  # noqa: F401  (registers FireUGV-v0)
from fireugv.agent.policy import DQNPolicy
from fireugv.agent.shield import ForwardShield
from fireugv.train import training_env_config
from fireugv.types import Action


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("policy")
    ap.add_argument("--maps", default="maps/val")
    ap.add_argument("--episodes", type=int, default=4)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--curriculum", action="store_true", help="the run's near-fire training spawns")
    ap.add_argument(
        "--shield", action="store_true", help="the forward shield on, whatever its config"
    )
    args = ap.parse_args()
    pol = DQNPolicy(args.policy)
    if args.shield:
        obs_cfg = pol.config.env.observation
        pol.shield = ForwardShield(obs_cfg.size, obs_cfg.cell)
    cfg = training_env_config(pol.config) if args.curriculum else pol.config.env
    env = gym.make("FireUGV-v0", maps=args.maps, config=cfg)
    for ep in range(args.episodes):
        obs, info = env.reset(seed=args.seed + ep)
        acts, terms, ret = collections.Counter(), collections.Counter(), 0.0
        while True:
            a = pol.act(obs)
            acts[Action(a).name] += 1
            obs, r, term, trunc, info = env.step(a)
            ret += r
            terms.update(info["reward_terms"])
            if term or trunc:
                break
        print(f"{info['map']}: {info['step']} steps, return {ret:.1f}, actions {dict(acts)}, "
              f"reached {info['reached_fire']}, put out {info['extinguished']}/{info['fires']}, "
              f"collisions {info['collisions']}, terms {({k: round(v, 1) for k, v in terms.items()})}")  # fmt: skip
    env.close()


if __name__ == "__main__":
    main()
