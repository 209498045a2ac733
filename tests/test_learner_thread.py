"""The learner thread: the same updates as in the loop, in order; the target copy after the updates
queued before it; errors back in the loop; the acting copy on the CPU."""

from __future__ import annotations

import dataclasses

import pytest
import torch
from test_dqn import _batch

from fireugv.agent.dqn import DQNLearner
from fireugv.config import DQNConfig
from fireugv.learner_thread import LearnerThread


def filled_replay(seed: int = 0, n: int = 80):
    return _batch(n, seed, kind="per")  # prioritized: the thread's priority updates count


def learner():
    return DQNLearner(dataclasses.replace(DQNConfig(), batch_size=8), seed=1)


def same_weights(a: torch.nn.Module, b: torch.nn.Module) -> bool:
    return all(
        torch.equal(x.cpu(), y.cpu())
        for x, y in zip(a.state_dict().values(), b.state_dict().values())
    )


def test_queued_updates_are_the_loops_updates_in_order():
    ref_learner, ref_replay = learner(), filled_replay()
    for step in (100, 100, 104, 108, 112):
        batch = ref_replay.sample(8, step)
        info = ref_learner.update(batch)
        ref_replay.update_priorities(batch.indices, info["td_abs"])
        if step == 104:
            ref_learner.sync_target()
    lrn, replay = learner(), filled_replay()
    bg = LearnerThread(lrn, replay, 8, max_lag=2)
    try:
        bg.submit(2, 100)  # two updates due at once
        bg.submit(1, 104)
        bg.sync_target()  # after the three queued before it, as in the loop
        bg.submit(1, 108)
        bg.submit(1, 112)
        bg.drain()
        assert lrn.updates == ref_learner.updates == 5 and bg.updates == 5
        assert same_weights(lrn.net, ref_learner.net) and same_weights(
            lrn.target, ref_learner.target
        )
        assert len(bg.take_stats()) == 5 and bg.take_stats() == []
        # after a drain the acting copy holds the trained weights, on the CPU
        assert same_weights(bg.actor, lrn.net)
        assert next(bg.actor.parameters()).device.type == "cpu"
        assert not any(p.requires_grad for p in bg.actor.parameters())
    finally:
        bg.close()


def test_an_error_in_the_thread_is_raised_in_the_loop():
    lrn, replay = learner(), filled_replay()

    def broken(batch):
        raise RuntimeError("learner broke")

    lrn.update = broken
    bg = LearnerThread(lrn, replay, 8)
    try:
        bg.submit(1, 100)
        with pytest.raises(RuntimeError, match="learner broke"):
            bg.drain()
        with pytest.raises(RuntimeError, match="learner broke"):
            bg.submit(1, 104)
    finally:
        bg.close()


def test_submit_waits_while_max_lag_updates_are_pending():
    """The replay ratio: the queue never holds more than max_lag updates."""
    import threading

    lrn, replay = learner(), filled_replay()
    gate, seen = threading.Event(), []
    real = lrn.update

    def slow(batch):
        gate.wait(10)
        return real(batch)

    lrn.update = slow
    bg = LearnerThread(lrn, replay, 8, max_lag=2)
    try:
        bg.submit(2, 100)
        t = threading.Thread(target=lambda: seen.append(bg.submit(1, 104)))
        t.start()
        t.join(0.3)
        assert t.is_alive()  # blocked: two updates pending already
        gate.set()
        t.join(10)
        assert not t.is_alive() and seen[0] > 0.2
        bg.drain()
        assert lrn.updates == 3
    finally:
        gate.set()
        bg.close()
