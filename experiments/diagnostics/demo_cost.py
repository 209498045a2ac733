"""What the A* demonstrator costs the training envs: the env step's time in demonstration episodes
(``train.demo_fraction``: the A* baseline chooses every action) against the agent's own.

    python experiments/diagnostics/demo_cost.py [--steps 3000] [--config configs/main.yaml]

One training env of the config (``fireugv.train.training_env``) in this process, random actions in
the agent's episodes; prints ms per step of each kind and the demonstration steps' share of the
env's time.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from fireugv.train import load_run_config, training_env


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--config", default="configs/main.yaml")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    cfg = load_run_config(args.config)
    env = training_env(cfg, cfg.train.n_envs)
    rng = np.random.default_rng(args.seed)
    _, info = env.reset(seed=args.seed)
    seconds, steps = {True: 0.0, False: 0.0}, {True: 0, False: 0}
    for _ in range(args.steps):
        demo = bool(info.get("expert_action", -1) >= 0)
        t0 = time.perf_counter()
        _, _, terminated, truncated, info = env.step(int(rng.integers(5)))
        seconds[demo] += time.perf_counter() - t0
        steps[demo] += 1
        if terminated or truncated:
            _, info = env.reset()
    env.close()
    ms = {k: 1e3 * seconds[k] / max(steps[k], 1) for k in seconds}
    print(f"demonstration steps: {steps[True]}, {ms[True]:.2f} ms each; the agent's: {steps[False]}, "
          f"{ms[False]:.2f} ms each; demonstrations' share of the env time "
          f"{seconds[True] / max(sum(seconds.values()), 1e-9):.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
