"""What a policy collides with, and what its forward shield saw then: one line per episode.

    python experiments/diagnostics/collision_probe.py POLICY.pt [--maps maps/val] --seeds 200014 200000
                                          [--shield-start 0]

Replays ``fireugv evaluate``'s episodes of those seeds (the same env, the policy's epsilon stream
seeded by the episode seed) and counts the collision steps by (action, what was hit, whether the
shield blocked FORWARD, the highest occupancy-crop value in the shield's window, in steps of 20).
Collisions while FORWARD was allowed and the window read free (< 128) are obstacles the map does
not show where the robot is. maps/test is refused: this is for reading failures while tuning.
"""

from __future__ import annotations

import argparse
import collections
import sys
from pathlib import Path

import gymnasium as gym

import fireugv  # noqa: F401  (registers FireUGV-v0)
from fireugv.agent.policy import DQNPolicy
from fireugv.agent.shield import ForwardShield
from fireugv.types import Action

sys.path[:0] = [
    str(Path(__file__).resolve().parent),
    str(Path(__file__).resolve().parents[1]),
]  # demos, lab
from lab import held_out  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("policy")
    ap.add_argument("--maps", default="maps/val")
    ap.add_argument("--seeds", type=int, nargs="+", required=True)
    ap.add_argument("--shield-start", type=float, default=None,
                    help="[m] act with a shield whose path starts here (default: the policy's own)")  # fmt: skip
    args = ap.parse_args()
    if held_out(args.maps):
        raise SystemExit(f"{args.maps}: failures are read on maps/train or maps/val")
    env = None
    for seed in args.seeds:
        pol = DQNPolicy(args.policy, seed=seed)  # as fireugv evaluate seeds it
        obs_cfg = pol.obs_cfg
        if "occupancy" not in obs_cfg.channels:
            raise SystemExit(f"{args.policy}: its observation has no occupancy crop to read")
        occ_at = obs_cfg.channels.index("occupancy")  # the shield's channel in the grid
        if args.shield_start is not None:  # act with this shield instead of the policy's own
            pol.shield = ForwardShield(obs_cfg.size, obs_cfg.cell, start=args.shield_start,
                                       channel=occ_at)  # fmt: skip
        shield = pol.shield  # a policy without one is read through the default forward shield
        if not isinstance(shield, ForwardShield):
            shield = ForwardShield(obs_cfg.size, obs_cfg.cell, channel=occ_at)
        env = env or gym.make("FireUGV-v0", maps=args.maps, config=pol.config.env)
        obs, info = env.reset(seed=seed)
        hits = collections.Counter()
        while True:
            occ = obs["occupancy"][None]
            blocked = bool(shield.forward_blocked(occ)[0])
            window = int(occ[0, shield.rows, shield.cols].max())
            a = pol.act(obs)
            obs, _, term, trunc, info = env.step(a)
            truth = env.unwrapped.world.truth()
            if truth.collided:
                hits[(Action(a).name, truth.collision_with, blocked, window // 20 * 20)] += 1
            if term or trunc:
                break
        print(f"{info['map']} seed {seed}: {info['collisions']} collision steps, reached "
              f"{info['reached_fire']}, put out {info['extinguished']}/{info['fires']}")  # fmt: skip
        for (act, what, blk, win), n in hits.most_common(6):
            print(f"  {n:4d}  {act} into {what}, shield {'blocked' if blk else 'allowed'} FORWARD, "
                  f"window max {win}-{win + 19}")  # fmt: skip
    if env is not None:
        env.close()


if __name__ == "__main__":
    main()
