"""Demonstrations for the DQN's replay: some training episodes are driven by the A* baseline.

``ExpertDemos(env, fraction, until, seed, expert)`` wraps a training env (``expert``: the
``HeuristicConfig`` of the demonstrator, the run config's ``heuristic``). At each reset it makes the coming
episode a demonstration with probability ``fraction`` (while the env has taken fewer than ``until``
steps; 0 = always); in a demonstration, every ``info`` carries ``expert_action``, the A* baseline's
action for the observation just returned (-1 otherwise), and ``demo`` (bool). The trainer executes
those actions instead of its own, and stores the transitions in the replay like any other: Q-learning
is off-policy, so the agent learns the value of what the expert did, including the fires it reached
and put out, which its own epsilon-greedy driving rarely does early on (a bootstrap in the spirit of
Hester et al. 2018, "Deep Q-learning from Demonstrations"). The trainer flags those transitions in the
replay (``demo``), so that ``dqn.demo_weight`` can add DQfD's large-margin loss on them.

The A* runs inside the env's worker process, on the env's own belief (the same inputs as the DQN's,
before cropping), so demonstrations cost no inter-process traffic.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from .heuristic import make_heuristic


def expert_steps(env: gym.Env, expert, seeds):
    """Yield ``(observation, belief, action)`` at every step of the episodes ``expert`` (an
    ``act(obs, belief)`` policy such as ``HeuristicPolicy``) drives in ``env``, one per seed."""
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        expert.reset()
        while True:
            belief = env.unwrapped.belief()
            a = expert.act(obs, belief)
            yield obs, belief, a
            obs, _, terminated, truncated, _ = env.step(a)
            if terminated or truncated:
                break


class ExpertDemos(gym.Wrapper):
    def __init__(self, env: gym.Env, fraction: float, until: int = 0, seed: int = 0, expert=None):
        super().__init__(env)
        if not 0.0 <= fraction <= 1.0:
            raise ValueError(f"demo fraction must be in [0, 1], got {fraction}")
        self.fraction, self.until = float(fraction), int(until)
        self.rng = np.random.default_rng(seed)
        self.expert = make_heuristic(expert)  # a HeuristicConfig (the run's ``heuristic``)
        self.active, self.steps = False, 0

    def _tag(self, obs, info: dict) -> dict:
        a = self.expert.act(obs, self.env.unwrapped.belief()) if self.active else -1
        return {**info, "expert_action": int(a), "demo": self.active}

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self.rng = np.random.default_rng([seed, 0xDE40])
        obs, info = self.env.reset(seed=seed, options=options)
        live = self.until == 0 or self.steps < self.until
        self.active = bool(live and self.rng.random() < self.fraction)
        self.expert.reset()
        return obs, self._tag(obs, info)

    def step(self, action):
        self.steps += 1
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, reward, terminated, truncated, self._tag(obs, info)
