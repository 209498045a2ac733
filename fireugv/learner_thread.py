"""Gradient updates in a thread of the trainer's process, beside its collecting loop.

In lockstep, the trainer runs the updates due between starting a vector step and collecting it:
with one update per ``train_freq`` env steps and two envs, every other vector step carries a whole
update and the next none, so the env worker idles through the first and the learner through the
second. ``LearnerThread`` takes the updates off that loop. The loop hands it work in env-step order
(``submit``: updates due at a step, ``sync_target``: a target-network copy) and goes on collecting;
the thread runs the work in that order, each update on a batch sampled when it runs. Torch and
NumPy release the GIL in their kernels, so the two threads overlap on two cores.

- **Replay ratio.** The queue holds at most ``max_lag`` updates: past that ``submit`` waits, so the
  run keeps one update per ``train_freq`` env steps, as in lockstep.
- **Acting.** The loop acts with ``actor``, a CPU copy of the online network the thread refreshes
  every ``refresh_every`` updates (the loop never reads weights the optimiser is writing, and on a
  GPU learner it acts without a round trip to the device).
- **Replay access.** ``lock`` guards the replay: the loop's ``add`` and the thread's ``sample`` and
  ``update_priorities`` take it in turn.
- **Checkpoints and evaluation.** ``drain`` waits until the queue is empty and the thread idle: the
  network, the optimiser and the replay are then what a lockstep run would hold at that step.
- **Errors.** An exception in the thread is raised again in the loop by the next call.

Not bit-for-bit reproducible: which transitions a batch can see depends on how far the loop got.
``train.overlap: false`` keeps the lockstep loop, which is.
"""

from __future__ import annotations

import copy
import threading
import time
from collections import deque


class LearnerThread:
    def __init__(self, learner, replay, batch_size: int, max_lag: int = 4, refresh_every: int = 8):
        self.learner, self.replay, self.batch_size = learner, replay, batch_size
        self.max_lag, self.refresh_every = max_lag, refresh_every
        self.lock = threading.Lock()  # the replay's
        self._cv = threading.Condition()
        self._queue: deque = deque()  # ("update", env step) | ("sync", None) | ("stop", None)
        self._pending_updates = 0
        self._busy = False
        self._error: BaseException | None = None
        self.stats: list[tuple[float, float]] = []  # (loss, mean Q) per update since ``take_stats``
        self.busy_s = 0.0  # [s] spent in updates (sampling and priorities included)
        self.updates = 0
        self.actor = self._copy()
        self._thread = threading.Thread(target=self._run, name="fireugv-learner", daemon=True)
        self._thread.start()

    # ------------------------------------------------------------------ the loop's side
    def submit(self, n: int, step: int) -> float:
        """Queue ``n`` updates due at env ``step``; returns the seconds it waited for room."""
        if n <= 0:
            self._check()
            return 0.0
        t0 = time.perf_counter()
        with self._cv:
            while self._pending_updates + n > max(self.max_lag, n) and self._error is None:
                self._cv.wait()
            self._check()
            for _ in range(n):
                self._queue.append(("update", step))
            self._pending_updates += n
            self._cv.notify_all()
        return time.perf_counter() - t0

    def sync_target(self) -> None:
        """Copy the online network into the target after the updates queued so far."""
        with self._cv:
            self._check()
            self._queue.append(("sync", None))
            self._cv.notify_all()

    def drain(self) -> None:
        """Wait until every queued piece of work is done."""
        with self._cv:
            while (self._queue or self._busy) and self._error is None:
                self._cv.wait()
            self._check()
        self.actor.load_state_dict(self.learner.net.state_dict())

    def take_stats(self) -> list[tuple[float, float]]:
        with self._cv:
            out, self.stats = self.stats, []
        return out

    def take_busy_s(self) -> float:
        """[s] spent in updates since the last call."""
        with self._cv:
            out, self.busy_s = self.busy_s, 0.0
        return out

    def close(self) -> None:
        with self._cv:
            self._queue.clear()
            self._queue.append(("stop", None))
            self._cv.notify_all()
        self._thread.join(timeout=60)

    def _check(self) -> None:
        if self._error is not None:
            raise self._error

    # ------------------------------------------------------------------ the thread
    def _run(self) -> None:
        while True:
            with self._cv:
                while not self._queue:
                    self._cv.wait()
                kind, step = self._queue.popleft()
                self._busy = kind != "stop"
            if kind == "stop":
                return
            try:
                if kind == "sync":
                    self.learner.sync_target()
                else:
                    self._update(step)
            except BaseException as e:  # noqa: BLE001 - raised again in the loop
                with self._cv:
                    self._error, self._busy = e, False
                    self._cv.notify_all()
                return
            with self._cv:
                self._busy = False
                if kind == "update":
                    self._pending_updates -= 1
                self._cv.notify_all()

    def _copy(self):
        """The online network's weights as a CPU module to act with."""
        return copy.deepcopy(self.learner.net).requires_grad_(False).to("cpu")

    def _update(self, step: int) -> None:
        t0 = time.perf_counter()
        with self.lock:
            batch = self.replay.sample(self.batch_size, step)
        info = self.learner.update(batch)
        with self.lock:
            self.replay.update_priorities(batch.indices, info["td_abs"])
        self.updates += 1
        if self.updates % self.refresh_every == 0:
            self.actor = self._copy()  # one reference swap: the loop acts with the old copy or the new
        with self._cv:
            self.stats.append((info["loss"], info["q"]))
            self.busy_s += time.perf_counter() - t0
