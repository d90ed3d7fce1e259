"""Where stage 2 runs: local worker processes (the default) or Ray actors (``--engine ray``).

Both engines run the same tasks on the same :class:`~.task.Worker` (the stack imported and the
cell loaded once per worker) and return the same plain results; the study sorts them itself, so
the ranking does not depend on which engine ran them or in which order they finished.

- ``local``: a spawned process pool; each process builds its worker in the pool's initializer.
- ``ray``: one actor per worker (``num_cpus=1`` each) on a local Ray that olpsim starts (and
  stops) with as many CPUs as workers, or on the cluster at ``address`` (``ray start --head`` on
  the head node; docs/place.md). A Ray that the caller already started (``ray.init``) is used as
  it is and left running. Ray is the optional extra ``olpsim[ray]``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from ..errors import InputError

ENGINES = ("local", "ray")
INSTALL_RAY = ("--engine ray needs Ray, the optional extra olpsim[ray]: pip install 'olpsim[ray]' "
               "(or pip install ray); --engine local needs nothing")

#: Seconds a local worker waits for the others to have the cell loaded before it starts anyway.
READY_TIMEOUT_S = 600.0

#: The worker of this process (local engine): built once by the pool's initializer.
_WORKER = None


@dataclass(frozen=True)
class CellFiles:
    """What a worker needs to load the cell anywhere: its name and its files' bytes."""

    name: str
    step: bytes
    toml: bytes | None
    robot: str | None
    replay: bool | None


@dataclass(frozen=True)
class EngineRun:
    """The results (in task order) and what the engine cost."""

    results: tuple[dict, ...]
    engine: str
    workers: int
    startup_s: float  # until every worker had the cell loaded
    wall_s: float  # the tasks, from the first submitted to the last done
    task_s: float  # the sum of the verifications' own seconds, measured inside the workers


def require_ray() -> None:
    """An :class:`InputError` naming the extra when Ray cannot be imported (not installed, or broken)."""
    try:
        import ray  # noqa: F401
    except ImportError as e:
        raise InputError(f"{INSTALL_RAY} ({type(e).__name__}: {e})") from None


def _init_local(files: CellFiles, ready) -> None:
    """A pool process: its worker built, then it waits at ``ready`` (a barrier of every process) so
    that the study's tasks start when every worker has the cell loaded."""
    import threading
    import warnings

    from .task import Worker

    global _WORKER
    warnings.filterwarnings("ignore", category=RuntimeWarning)
    _WORKER = Worker(files.name, files.step, files.toml, files.robot, files.replay)
    try:
        ready.wait(READY_TIMEOUT_S)
    except threading.BrokenBarrierError:  # a worker that never came: the tasks run on those that did
        pass


def _local_task(index: int, T_U_M: list) -> dict:
    assert _WORKER is not None  # the pool's initializer built it
    return _WORKER.verify(index, T_U_M)


def _ping() -> bool:
    return True


def run_local(files: CellFiles, tasks: Sequence[tuple[int, list]], workers: int,
              done: Callable[[dict], None]) -> EngineRun:
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    t0 = time.perf_counter()
    out: dict[int, dict] = {}
    ctx = mp.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_local,
                             initargs=(files, ctx.Barrier(workers))) as ex:
        try:
            # one ping per worker: the pool starts a process for each (none is idle yet), and every one
            # answers once all have passed the barrier, with the cell loaded
            for f in [ex.submit(_ping) for _ in range(workers)]:
                f.result()
            t1 = time.perf_counter()
            futs = [ex.submit(_local_task, i, T) for i, T in tasks]
            for fut in as_completed(futs):
                r = fut.result()
                out[r["index"]] = r
                done(r)
        except BaseException:
            ex.shutdown(wait=False, cancel_futures=True)
            raise
    wall = time.perf_counter() - t1
    results = tuple(out[i] for i, _ in tasks)
    return EngineRun(results, "local", workers, t1 - t0, wall, sum(r["seconds"] for r in results))


@contextmanager
def ray_session(workers: int, address: str | None):
    """Ray, started here (local, ``workers`` CPUs, or connected to ``address``) and stopped at the
    end; a Ray the caller started is used and left running."""
    require_ray()
    import logging

    import ray

    started = False
    if not ray.is_initialized():
        kw = {"address": address} if address else {"num_cpus": workers}
        try:
            ray.init(include_dashboard=False, log_to_driver=False, logging_level=logging.ERROR, **kw)
        except Exception as e:  # no cluster at that address, or a local Ray that cannot start
            where = f"--address {address}: cannot connect to the Ray cluster" if address else "cannot start a local Ray"
            raise InputError(f"{where}: {type(e).__name__}: {e}") from None
        started = True
    try:
        yield ray
    finally:
        if started:
            ray.shutdown()


def run_ray(files: CellFiles, tasks: Sequence[tuple[int, list]], workers: int, address: str | None,
            done: Callable[[dict], None]) -> EngineRun:
    from .task import Worker

    t0 = time.perf_counter()
    with ray_session(workers, address) as ray:
        from ray.util import ActorPool

        remote: Any = ray.remote(num_cpus=1)(Worker)
        actors: list[Any] = [remote.remote(files.name, files.step, files.toml, files.robot, files.replay)
                             for _ in range(workers)]
        ray.get([a.ping.remote() for a in actors])  # every actor has the cell loaded
        t1 = time.perf_counter()
        out: dict[int, dict] = {}
        pool = ActorPool(actors)
        for r in pool.map_unordered(lambda a, v: a.verify.remote(*v), list(tasks)):
            out[r["index"]] = r
            done(r)
        wall = time.perf_counter() - t1
        for a in actors:
            ray.kill(a)
    results = tuple(out[i] for i, _ in tasks)
    return EngineRun(results, "ray", workers, t1 - t0, wall, sum(r["seconds"] for r in results))


class Host:
    """A Ray actor that keeps the stack imported (``init()`` once) and runs module-level functions."""

    def __init__(self, init: Callable[[], None] | None = None):
        if init is not None:
            init()

    def call(self, fn: Callable, index: int, args: tuple) -> tuple[int, Any]:
        return index, fn(*args)


def map_ray(fn: Callable, arglist: Sequence[tuple], workers: int, address: str | None,
            done: Callable[[int, Any], None], init: Callable[[], None] | None = None) -> list:
    """``[fn(*args) for args in arglist]`` on ``workers`` Ray actors (:class:`Host`), in ``arglist``'s
    order; ``done(index, result)`` as each finishes (``olpsim regress --engine ray``)."""
    with ray_session(workers, address) as ray:
        from ray.util import ActorPool

        remote: Any = ray.remote(num_cpus=1)(Host)
        actors: list[Any] = [remote.remote(init) for _ in range(workers)]
        out: dict[int, Any] = {}
        pool = ActorPool(actors)
        for i, r in pool.map_unordered(lambda a, v: a.call.remote(fn, v[0], v[1]), list(enumerate(arglist))):
            out[i] = r
            done(i, r)
        for a in actors:
            ray.kill(a)
    return [out[i] for i in range(len(arglist))]
