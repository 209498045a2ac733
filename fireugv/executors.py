"""Run jobs in parallel and get their results as they finish: ``executor.map(fn, jobs)`` yields
``(job, fn(job))``, or ``(job, Failure)`` for a job that raised or whose worker died, so one failure
never stops the others.

``LocalExecutor(parallel)`` runs each job in a fresh spawned process on this machine (a job may start
processes of its own: env workers, evaluation pools). ``RayExecutor(address)`` runs them as Ray tasks,
each asking for ``job.cpus`` CPUs; Ray is the optional extra ``fireugv[ray]``, imported only here.
``ProcessPool(workers, initializer)`` keeps ``workers`` processes for many short jobs (evaluation
episodes), ``InlinePool()`` runs them here; both have the same ``map``. ``fn`` and the jobs must
pickle (a module-level function, frozen dataclasses).
"""

from __future__ import annotations

import traceback
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

from .errors import ConfigError, FireUGVError


@dataclass(frozen=True)
class Failure:
    """A job that raised, or whose worker died: its error in one line and the traceback."""

    error: str
    traceback: str = ""


def guarded(fn: Callable, job):
    """``fn(job)``, or the ``Failure`` it raised (the other jobs go on)."""
    try:
        return fn(job)
    except Exception as e:
        msg = str(e) if isinstance(e, FireUGVError) else f"{type(e).__name__}: {e}"
        return Failure(msg, traceback.format_exc())


_DIED = object()


def _child(fn: Callable, job, conn, parent: int) -> None:
    _exit_with_parent(parent)
    conn.send(guarded(fn, job))
    conn.close()


def _exit_with_parent(parent: int, poll_s: float = 2.0) -> None:
    """Make SIGTERM a ``SystemExit`` (so a run's own clean-up, its env workers included, happens) and
    send it to ourselves when the parent dies: a killed ``fireugv ablate`` leaves no run training on
    behind it, writing into a folder the next grid may be using."""
    import os
    import signal
    import threading
    import time

    def stop(signum, frame):
        raise SystemExit(128 + signum)

    signal.signal(signal.SIGTERM, stop)

    def watch():
        while os.getppid() == parent:
            time.sleep(poll_s)
        os.kill(os.getpid(), signal.SIGTERM)

    threading.Thread(target=watch, daemon=True, name="exit-with-parent").start()


class LocalExecutor:
    """Jobs in up to ``parallel`` processes on this machine, a fresh (spawned) process per job."""

    def __init__(self, parallel: int = 1):
        if parallel < 1:
            raise ConfigError(f"--parallel: expected >= 1, got {parallel}")
        self.parallel = parallel

    def map(self, fn: Callable, jobs: Iterable) -> Iterator[tuple[object, object]]:
        """``(job, fn(job) or Failure)`` as each job finishes."""
        import multiprocessing as mp
        import os
        from multiprocessing.connection import wait

        ctx = mp.get_context("spawn")
        waiting, running = list(jobs), {}
        try:
            while waiting or running:
                while waiting and len(running) < self.parallel:
                    job = waiting.pop(0)
                    reader, writer = ctx.Pipe(duplex=False)
                    proc = ctx.Process(target=_child, args=(fn, job, writer, os.getpid()))
                    proc.start()
                    writer.close()  # ours: the reader sees EOF when the worker dies
                    running[reader] = (proc, job)
                for reader in wait(list(running)):
                    proc, job = running.pop(reader)
                    try:
                        value = reader.recv()
                    except EOFError:  # killed, out of memory: it died without a word
                        value = _DIED
                    reader.close()
                    proc.join()
                    if value is _DIED:
                        value = Failure(f"its worker process died (exit code {proc.exitcode})")
                    yield job, value
        finally:
            for proc, _ in running.values():
                proc.terminate()
                proc.join()


def _pool_worker(conn, initializer: Callable | None, fn: Callable, parent: int) -> None:
    _exit_with_parent(parent)
    if initializer is not None:
        initializer()
    while True:
        job = conn.recv()
        if job is None:
            break
        conn.send(guarded(fn, job))
    conn.close()


class ProcessPool:
    """``workers`` long-lived (spawned) processes on this machine, each running ``initializer()``
    once and then job after job: for many short jobs (evaluation episodes), where a fresh process per
    job would spend its time on imports. Unlike ``multiprocessing.Pool`` a worker that dies, or an
    exception that would not unpickle, never hangs the caller: it comes back as a ``Failure``, and
    a dead worker is replaced for the jobs left."""

    def __init__(self, workers: int, initializer: Callable | None = None):
        if workers < 1:
            raise ConfigError(f"--workers: expected >= 1, got {workers}")
        self.workers, self.initializer = workers, initializer

    def map(self, fn: Callable, jobs: Iterable) -> Iterator[tuple[object, object]]:
        """``(job, fn(job) or Failure)`` as each job finishes; closing the iterator early stops the
        workers."""
        import multiprocessing as mp
        import os
        from multiprocessing.connection import wait

        ctx = mp.get_context("spawn")
        waiting, idle, busy = list(jobs), [], {}  # busy: connection -> its job
        procs = {}  # connection -> its process

        def start() -> None:
            conn, child = ctx.Pipe()
            proc = ctx.Process(target=_pool_worker, args=(child, self.initializer, fn, os.getpid()))
            proc.start()
            child.close()  # ours: recv sees EOF when the worker dies
            procs[conn] = proc
            idle.append(conn)

        def died(conn) -> Failure:  # killed, out of memory, or its initializer raised
            proc = procs.pop(conn)
            proc.join()
            conn.close()
            if waiting:
                start()  # a replacement for the jobs left
            return Failure(f"its worker process died (exit code {proc.exitcode})")

        try:
            for _ in range(min(self.workers, len(waiting))):
                start()
            while waiting or busy:
                while waiting and idle:
                    conn, job = idle.pop(), waiting.pop(0)
                    try:
                        conn.send(job)
                    except OSError:  # it died while idle
                        yield job, died(conn)
                        continue
                    busy[conn] = job
                for conn in wait(list(busy)):
                    job = busy.pop(conn)
                    try:
                        value = conn.recv()
                        idle.append(conn)
                    except EOFError:
                        value = died(conn)
                    yield job, value
        finally:  # idle workers are told to stop, busy ones (the caller stopped early) stopped
            for conn in idle:
                try:
                    conn.send(None)
                except OSError:
                    pass
            for conn, proc in procs.items():
                proc.join(timeout=0 if conn in busy else 10.0)
                if proc.is_alive():
                    proc.terminate()
                    proc.join()
                conn.close()


class InlinePool:
    """``ProcessPool``'s interface in this process (one worker: nothing to spawn); a job that raises
    is a ``Failure`` as there."""

    def map(self, fn: Callable, jobs: Iterable) -> Iterator[tuple[object, object]]:
        for job in jobs:
            yield job, guarded(fn, job)


def _import_ray():
    try:
        import ray
    except ImportError as e:
        raise FireUGVError(
            "--executor ray: Ray is not installed; pip install 'fireugv[ray]'"
        ) from e
    return ray


class RayExecutor:
    """Jobs as Ray tasks on the cluster at ``address`` (None: the running ``ray.init``, or a new local
    one), each asking for ``job.cpus`` CPUs. Every node must see the run folders at the same path."""

    def __init__(self, address: str | None = None):
        self.ray = _import_ray()
        if not self.ray.is_initialized():
            self.ray.init(address=address)

    def map(self, fn: Callable, jobs: Iterable) -> Iterator[tuple[object, object]]:
        """``(job, fn(job) or Failure)`` as each task finishes."""
        ray = self.ray
        task = ray.remote(guarded)
        pending = {task.options(num_cpus=job.cpus).remote(fn, job): job for job in jobs}
        try:
            while pending:
                [ref], _ = ray.wait(list(pending), num_returns=1)
                job = pending.pop(ref)
                try:
                    value = ray.get(ref)
                except Exception as e:  # the task's worker died
                    value = Failure(f"{type(e).__name__}: {e}")
                yield job, value
        finally:
            for ref in pending:
                ray.cancel(ref, force=True)


def make_executor(kind: str, parallel: int = 1, address: str | None = None):
    """``local`` (``parallel`` processes) or ``ray`` (the cluster at ``address``)."""
    if kind == "local":
        if address:
            raise ConfigError("--address: only with --executor ray")
        return LocalExecutor(parallel)
    if kind == "ray":
        return RayExecutor(address)
    raise ConfigError(f"--executor: expected local or ray, got {kind!r}")
