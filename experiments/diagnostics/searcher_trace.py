"""What the heuristic searcher sees and chooses: snapshots of its belief, targets and goal.

    python experiments/diagnostics/searcher_trace.py --maps maps/val --map cross_a --seed 0 \
        --steps 100 200 300 --out /tmp/trace [--policy astar|astar_viewpoint|astar_fires|oracle]

Writes one PNG per step (occupancy grey, searched floor tinted, targets red, heat orange, path
blue, goal green, true fires magenta) and prints the actions, goals and per-step planning cost.
maps/train and maps/val only.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import cv2
import gymnasium as gym
import numpy as np

import fireugv  # noqa: F401
from fireugv.evaluate import belief_source, make_policy
from fireugv.oracle import belief_of, world_to_map


def snapshot(policy, b, env, path: Path) -> None:
    occ = b.occupancy
    img = np.stack([255 - occ] * 3, axis=-1).astype(np.uint8)
    if b.searched is not None:
        img[b.searched & (occ < 90)] = (200, 230, 200)
    img[b.heat >= 150] = (0, 140, 255)
    if b.passable is not None:
        img[b.passable] = (40, 90, 150)  # door leaves the camera saw (brown)
    g = getattr(policy, "_grid", None)
    if g is not None and hasattr(policy, "_targets"):
        target = policy._targets(b, g)
        k = int(round(g.spec.resolution / b.spec.resolution))
        r0, _, c0, _ = g.window
        rr, cc = np.nonzero(target)
        for r, c in zip(rr, cc):
            img[(r + r0) * k : (r + r0 + 1) * k, (c + c0) * k : (c + c0 + 1) * k] = (60, 60, 230)
    for x, y in policy.path:
        (r, c), ok = b.spec.world_to_cell(np.array([x, y]))
        if ok:
            img[r, c] = (230, 120, 0)
    goal = getattr(policy, "goal", None)
    if goal is not None and hasattr(goal, "heading"):
        (r, c), _ = b.spec.world_to_cell(np.array([goal.x, goal.y]))
        cv2.circle(img, (int(c), int(r)), 3, (0, 200, 0), -1)
        e = (int(c + 15 * np.cos(goal.heading)), int(r + 15 * np.sin(goal.heading)))
        cv2.line(img, (int(c), int(r)), e, (0, 200, 0), 1)
    f = env.unwrapped.truth.fires
    src = belief_source(policy_name)
    pts = f.position if src == "oracle" else world_to_map(env).transform(f.position)
    for (x, y), burning in zip(pts, f.burning):
        (r, c), _ = b.spec.world_to_cell(np.array([x, y]))
        cv2.circle(img, (int(c), int(r)), 4, (200, 0, 200) if burning else (90, 90, 90), 1)
    p = b.pose
    (r, c), _ = b.spec.world_to_cell(np.array([p.x, p.y]))
    cv2.circle(img, (int(c), int(r)), 3, (0, 0, 0), -1)
    known = np.argwhere(occ != 128)
    r0, c0 = np.maximum(known.min(axis=0) - 20, 0)
    r1, c1 = known.max(axis=0) + 20
    crop = img[r0:r1, c0:c1][::-1]  # north up
    cv2.imwrite(str(path), cv2.resize(crop, None, fx=3, fy=3, interpolation=cv2.INTER_NEAREST))


def main() -> None:
    global policy_name
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", default="maps/val")
    ap.add_argument("--map", default=None)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--policy", default="astar")
    ap.add_argument("--steps", type=int, nargs="*", default=[])
    ap.add_argument("--every", type=int, default=25, help="print a line every this many steps")
    ap.add_argument("--out", default="/tmp/trace")
    args = ap.parse_args()
    policy_name = args.policy
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    env = gym.make("FireUGV-v0", maps=args.maps)
    u = env.unwrapped
    pol = make_policy(args.policy, args.seed)
    belief = belief_of(belief_source(args.policy))
    opts = {"map": args.map} if args.map else None
    obs, info = env.reset(seed=args.seed, options=opts)
    pol.reset()
    cost = []
    for i in range(u.cfg.max_steps):
        b = belief(env)
        t0 = time.perf_counter()
        a = pol.act(obs, b)
        cost.append(time.perf_counter() - t0)
        if i in args.steps:
            snapshot(pol, b, env, out / f"step{i:03d}.png")
        obs, r, term, trunc, info = env.step(a)
        p = u.truth.robot_pose
        if i % args.every == 0 or term or trunc:
            goal = getattr(pol, "goal", None)
            g = (
                f"({goal.x:.1f}, {goal.y:.1f}, {np.degrees(goal.heading):.0f} deg, gain {goal.gain:.1f})"
                if goal is not None and hasattr(goal, "gain")
                else goal
            )
            print(
                f"{i:3d} a={a} pose=({p.x:.1f}, {p.y:.1f}) goal={g} fire={getattr(pol, 'fire', None)} "
                f"burning={info['burning']} reached={info['reached_fire']} coll={info['collisions']} "
                f"waited={getattr(pol, 'waited', '-')} held={len(getattr(pol, 'held', []))}"
            )
        if term or trunc:
            break
    c = np.array(cost) * 1e3
    print(
        f"{info['map']}: steps {info['step']}, extinguished {info['extinguished']}/{info['fires']}, "
        f"policy ms/step median {np.median(c):.1f}, p99 {np.percentile(c, 99):.1f}"
    )


if __name__ == "__main__":
    main()
