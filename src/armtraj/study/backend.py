"""Where a study's cases run: a local process pool (the default) or a Ray cluster.

:func:`run_tasks` calls ``fn(payload)`` for every ``(index, payload)`` task on a backend and
hands each outcome to ``emit`` as it arrives (in any order). It is generic: the study runner
(:func:`armtraj.study.run_study`) and the stress tiers (``benchmarks/stress.py``) both use it.

Faults:

* ``fn`` raising is an :class:`Outcome` with ``raised`` set (its type and message), never the
  end of the run.
* A worker that dies (killed, out of memory) takes its task with it. On the pool, the dead
  worker breaks the whole pool (:class:`concurrent.futures.process.BrokenProcessPool`), so
  every task in flight then is a suspect: the pool is restarted and the other tasks go on;
  the suspects are then run one at a time in a pool of one worker, where a death is the task's
  own. A task whose worker died ``1 + max_retries`` times is ``lost``. On Ray, Ray's own task
  retries (``max_retries``) do this, and a task still failing is ``lost``.
* Ctrl-C (``KeyboardInterrupt``, or any ``BaseException`` raised in the caller's thread)
  stops the workers and is raised again after the outcomes already received were emitted.

Ray is imported only when a :class:`RayBackend` is used (``pip install armtraj[ray]``).
"""

from __future__ import annotations

import itertools
import multiprocessing
import os
import signal
import sys
import traceback
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

from armtraj.errors import ArmtrajError

__all__ = ["Backend", "Outcome", "PoolBackend", "RayBackend", "run_tasks"]


@dataclass(frozen=True)
class PoolBackend:
    """A local process pool.

    Args:
        jobs: Worker processes (``None``: the machine's cores, :func:`os.cpu_count`).
    """

    jobs: int | None = None

    @property
    def workers(self) -> int:
        """The number of worker processes."""
        return max(1, self.jobs if self.jobs is not None else (os.cpu_count() or 1))

    def describe(self) -> str:
        """One line for logs and the table's metadata."""
        return f"process pool, {self.workers} workers"


@dataclass(frozen=True)
class RayBackend:
    """A Ray cluster: an existing one at ``address``, or a local one that the run starts.

    Args:
        address: ``"auto"``: the cluster this machine is part of, or a local instance started
            (and stopped) by the run when there is none; else a cluster address
            (``ray://host:10001``, ``host:6379``). When Ray is already initialised in this
            process (``ray.init(...)`` by the caller) that instance is used as it is.
        num_cpus: CPUs of a local instance started by the run (``None``: Ray's choice).
    """

    address: str = "auto"
    num_cpus: int | None = None

    def describe(self) -> str:
        """One line for logs and the table's metadata."""
        return f"ray ({self.address})"


Backend = PoolBackend | RayBackend


@dataclass(frozen=True)
class Outcome:
    """What one task gave.

    Args:
        index: The task's index.
        value: ``fn``'s result (``None`` when it raised or was lost).
        raised: ``(type name, message)`` when ``fn`` raised.
        lost: The worker died on every try.
        attempts: How many times the task was started.
    """

    index: int
    value: Any = None
    raised: tuple[str, str] | None = None
    lost: bool = False
    attempts: int = 1


def _one_thread() -> None:
    """Run the compiled kernels on one thread in a worker.

    The backend gives the parallelism: two workers of two kernel threads each on two cores run
    slower than two of one.
    """
    numba = sys.modules.get("numba")
    if numba is not None and numba.get_num_threads() != 1:
        numba.set_num_threads(1)


def _call(fn: Callable[[Any], Any], index: int, payload: Any) -> tuple[int, Any, Any]:
    """Run one task in a worker: ``(index, value, None)`` or ``(index, None, (type, msg))``."""
    _one_thread()
    try:
        return index, fn(payload), None
    except Exception as exc:  # noqa: BLE001 - a task that raises is an outcome
        msg = exc.message if isinstance(exc, ArmtrajError) else str(exc)
        tail = "" if isinstance(exc, ArmtrajError) else " | " + " ".join(
            traceback.format_exc(limit=-2).split())[-1500:]
        return index, None, (type(exc).__name__, " ".join(msg.split()) + tail)


#: Tasks per Ray task: a Ray task costs a few milliseconds of scheduling and transfer on top of
#: its work (about 8.6 ms per case one by one on this 2-core machine), so cases go in batches.
RAY_BATCH = 8


def _call_batch(fn: Callable[[Any], Any], batch: list[tuple[int, Any]]
                ) -> list[tuple[int, Any, Any]]:
    """Run a batch of tasks in a Ray worker, each as :func:`_call` does."""
    return [_call(fn, index, payload) for index, payload in batch]


def _worker_init() -> None:
    # Ctrl-C goes to the whole process group: the parent alone decides to stop, and then
    # stops the workers itself (they would otherwise print a traceback each and break the pool).
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # and a worker the parent stops (SIGTERM) just ends, whatever handler it inherited by fork
    for name in ("SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is not None:
            signal.signal(sig, signal.SIG_DFL)


def run_tasks(
    fn: Callable[[Any], Any],
    tasks: Iterable[tuple[int, Any]],
    backend: Backend,
    emit: Callable[[Outcome], None],
    *,
    max_retries: int = 2,
) -> None:
    """Run ``fn(payload)`` for every task on ``backend``; ``emit`` each outcome as it arrives.

    Args:
        fn: A picklable function (module level) of one argument; run in the workers.
        tasks: ``(index, payload)`` pairs; consumed lazily, a bounded number in flight.
        backend: :class:`PoolBackend` or :class:`RayBackend`.
        emit: Called in the caller's thread with each :class:`Outcome`.
        max_retries: Tries after the first of a task whose worker died, before it is lost.

    Raises:
        ArmtrajError: Ray was asked for and cannot be imported or reached.
        KeyboardInterrupt: Ctrl-C (after the workers were stopped).
    """
    if isinstance(backend, RayBackend):
        _run_ray(fn, tasks, backend, emit, max_retries)
    else:
        _run_pool(fn, tasks, backend.workers, emit, max_retries)


# ------------------------------------------------------------------------------ the pool
def _context() -> Any:
    # fork where there is one: the workers start in milliseconds with armtraj already imported
    # (the compiled kernels' cache loaded once per worker either way)
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods else None)


def _new_pool(workers: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(max_workers=workers, mp_context=_context(),
                               initializer=_worker_init)


def _stop_pool(ex: ProcessPoolExecutor, *, now: bool = True) -> None:
    """Stop a pool.

    Without ``now`` (all ran) the workers exit by themselves; with it, what has not started is
    cancelled and the workers that are running are ended.
    """
    if not now:
        ex.shutdown(wait=True)
        return
    procs = list((getattr(ex, "_processes", None) or {}).values())  # no public handle on them
    ex.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=5)


def _drain(ex: ProcessPoolExecutor, fn: Callable[[Any], Any], source: Iterator[tuple[int, Any]],
           limit: int, emit: Callable[[Outcome], None],
           attempts: dict[int, int]) -> list[tuple[int, Any]]:
    """Run ``source`` on ``ex`` with ``limit`` tasks in flight.

    Returns:
        The tasks in flight when the pool broke (``[]`` when all ran).
    """
    in_flight: dict[Future[Any], tuple[int, Any]] = {}
    exhausted = False
    while True:
        while not exhausted and len(in_flight) < limit:
            try:
                task = next(source)
            except StopIteration:
                exhausted = True
                break
            try:
                fut = ex.submit(_call, fn, task[0], task[1])
            except BrokenProcessPool:
                return [*in_flight.values(), task]
            in_flight[fut] = task
        if not in_flight:
            return []
        done, _ = wait(in_flight, return_when=FIRST_COMPLETED)
        broken: list[tuple[int, Any]] = []
        for fut in done:
            task = in_flight.pop(fut)
            try:
                index, value, raised = fut.result()
            except BrokenProcessPool:
                broken.append(task)
                continue
            emit(Outcome(index, value, raised, attempts=attempts.get(index, 0) + 1))
        if broken:
            return broken + list(in_flight.values())


def _run_pool(fn: Callable[[Any], Any], tasks: Iterable[tuple[int, Any]], workers: int,
              emit: Callable[[Outcome], None], max_retries: int) -> None:
    attempts: dict[int, int] = {}
    suspects: deque[tuple[int, Any]] = deque()
    source = iter(tasks)
    ex = _new_pool(workers)
    try:
        while True:
            broken = _drain(ex, fn, source, 2 * workers, emit, attempts)
            if not broken:
                break
            for task in broken:
                attempts[task[0]] = attempts.get(task[0], 0) + 1
                suspects.append(task)
            _stop_pool(ex)
            ex = _new_pool(workers)
        _stop_pool(ex, now=False)
        # the suspects, one at a time: a death now is the task's own
        ex = _new_pool(1)
        while suspects:
            task = suspects.popleft()
            if attempts[task[0]] > max_retries:
                emit(Outcome(task[0], lost=True, attempts=attempts[task[0]]))
                continue
            if _drain(ex, fn, iter([task]), 1, emit, attempts):
                attempts[task[0]] += 1
                suspects.appendleft(task)
                _stop_pool(ex)
                ex = _new_pool(1)
        _stop_pool(ex, now=False)
    finally:
        _stop_pool(ex)


# ------------------------------------------------------------------------------ Ray
def require_ray() -> Any:
    """The ``ray`` module.

    Raises:
        ArmtrajError: Ray is not installed (the message says how to install it).
    """
    try:
        import ray
    except ImportError:
        raise ArmtrajError(
            "--ray: Ray is not installed; install the extra: pip install 'armtraj[ray]'",
            field="ray",
        ) from None
    return ray


def _run_ray(fn: Callable[[Any], Any], tasks: Iterable[tuple[int, Any]], backend: RayBackend,
             emit: Callable[[Outcome], None], max_retries: int) -> None:
    ray = require_ray()
    started = False
    if not ray.is_initialized():
        kw: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False,
                              "configure_logging": False}
        try:
            if backend.address == "auto":
                # an existing cluster of this machine if there is one, else a local instance
                ray.init(num_cpus=backend.num_cpus, **kw)
            else:
                ray.init(address=backend.address, **kw)
        except (ConnectionError, RuntimeError, ValueError) as exc:
            raise ArmtrajError(f"--ray {backend.address}: cannot start or reach Ray: "
                               f"{' '.join(str(exc).split())}", field="ray",
                               value=backend.address) from None
        started = True
    try:
        remote = ray.remote(max_retries=max_retries, retry_exceptions=False)(_call_batch)
        fn_ref = ray.put(fn)
        limit = max(2, 4 * int(ray.cluster_resources().get("CPU", 1)))
        pending: dict[Any, list[int]] = {}
        source = iter(tasks)
        exhausted = False
        try:
            while True:
                while not exhausted and len(pending) < limit:
                    batch = list(itertools.islice(source, RAY_BATCH))
                    if not batch:
                        exhausted = True
                        break
                    pending[remote.remote(fn_ref, batch)] = [i for i, _p in batch]
                if not pending:
                    break
                done, _ = ray.wait(list(pending), num_returns=1)
                for ref in done:
                    indices = pending.pop(ref)
                    try:
                        results = ray.get(ref)
                    except ray.exceptions.RayError:
                        # the worker died on every try Ray gave it: the batch is lost
                        for index in indices:
                            emit(Outcome(index, lost=True, attempts=1 + max_retries))
                        continue
                    for index, value, raised in results:
                        emit(Outcome(index, value, raised))
        except BaseException:
            for ref in pending:
                ray.cancel(ref, force=True)
            raise
    finally:
        if started:
            ray.shutdown()
