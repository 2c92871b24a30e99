"""Parallel execution of independent tasks, and BLAS thread limits for every heavy call.

One runner for every study of articss (parameter sweeps and maps, damper sweeps, the report's
studies): :func:`run` maps a pure function over items with joblib (any backend, including
dask through ``joblib.parallel_config(backend="dask")``), in chunks, with progress, under a
one-thread BLAS limit in each worker. On the 2-core benchmark machine multi-threaded BLAS made
~200-state eigen-solves about 10x slower, so workers parallelise across items instead.

The default number of workers follows the work's size: starting a pool of worker processes
(each imports articss) costs seconds, so a small study runs in this process (:func:`run`,
:data:`PARALLEL_MIN_S`).

One BLAS-limit mechanism: :func:`blas_limits` (a context) and :func:`limited_blas` (the same,
as a decorator of articss's heavy calls: frequency responses, H2 norms, the LQR and H2
designs, eigen-solves). It is re-entrant, so nested heavy calls pay for the limit once.
Measured on the 2-core machine (``benchmarks/bench_blas.py``): ``control.lqr`` of the 10-car
lateral plant (196 states) 13.9 s with the default two OpenBLAS threads, 0.37 s limited. Use
it around python-control's own calls too::

    with articss.parallel.blas_limits():
        K, S, E = control.lqr(plant, Q, R)
"""

from __future__ import annotations

import contextlib
import functools
import numbers
import os
import threading
import time
from collections.abc import Callable, Sequence

__all__ = ["blas_limits", "limited_blas", "default_jobs", "check_jobs", "run", "PARALLEL_MIN_S"]

#: Items per parallel task (at most; fewer for small studies, so every worker gets several
#: tasks). A 10-car critical-speed point takes ~0.1 s: tasks of ~1 s keep the last wait short.
CHUNK = 8

#: Serial work (s) below which a run with the default ``n_jobs`` stays in this process.
#: Two workers save at most half the serial work, so they pay only when it exceeds about
#: twice a pool's start, which is each worker importing articss: 1.7 s for the import on the
#: idle 2-core machine, a cold pool of two 10.5 s under a load average of 12. Measured there
#: (load ~10): ``articss sweep`` of 5 conicities (10 cars) took 25.3-27.6 s on a fresh pool
#: and 8.1-10.3 s with ``--jobs 1``; by this rule, 8.6-12.3 s.
PARALLEL_MIN_S = 8.0


class _BlasLimit:
    """One-thread BLAS while any holder is inside: the outermost entry sets the limit, the
    last exit restores it (threads of one process share the limit, so they count together)."""

    _lock = threading.Lock()
    _depth = 0
    _limiter = None

    def __enter__(self):
        with _BlasLimit._lock:
            if _BlasLimit._depth == 0:
                try:
                    from threadpoolctl import threadpool_limits
                except ImportError:  # pragma: no cover - threadpoolctl is a dependency
                    _BlasLimit._limiter = None
                else:
                    _BlasLimit._limiter = threadpool_limits(1, user_api="blas")
            _BlasLimit._depth += 1
        return self

    def __exit__(self, *exc):
        with _BlasLimit._lock:
            _BlasLimit._depth -= 1
            if _BlasLimit._depth == 0 and _BlasLimit._limiter is not None:
                _BlasLimit._limiter.restore_original_limits()
                _BlasLimit._limiter = None
        return False


def blas_limits():
    """Context limiting BLAS to one thread (small and mid-size dense solves run faster so).

    Re-entrant: inside another limit it costs nothing (entering the outermost one costs
    ~1.3 ms). The caller's thread settings are restored when the outermost limit ends.

    Returns
    -------
    contextlib.AbstractContextManager
        Use as ``with blas_limits(): ...``.
    """
    return _BlasLimit()


def limited_blas(fn: Callable) -> Callable:
    """Decorator: run ``fn`` under :func:`blas_limits` (the heavy calls of articss).

    Parameters
    ----------
    fn : callable
        The function.

    Returns
    -------
    callable
        ``fn`` with the same signature and docstring, called inside the limit.
    """
    @functools.wraps(fn)
    def limited(*args, **kwargs):
        with _BlasLimit():
            return fn(*args, **kwargs)

    return limited


def default_jobs(n_items: int) -> int:
    """Workers for ``n_items`` independent items: one per core, at most one per item.

    Parameters
    ----------
    n_items : int
        Number of items.

    Returns
    -------
    int
    """
    return max(1, min(n_items, os.cpu_count() or 1))


def check_jobs(n_jobs) -> None:
    """Refuse an ``n_jobs`` that joblib would misread or that means nothing.

    Parameters
    ----------
    n_jobs : int or None
        None (the default: by the size of the work, :func:`run`), a positive number of
        workers, or joblib's negative count (-1 every core, -2 all but one).

    Raises
    ------
    ValueError
        For 0, a bool, or anything that is not an integer.
    """
    if n_jobs is None:
        return
    if isinstance(n_jobs, bool) or not isinstance(n_jobs, numbers.Integral) or n_jobs == 0:
        raise ValueError(f"n_jobs must be None (by the size of the work), a positive number of "
                         f"workers or joblib's negative count (-1: every core), got {n_jobs!r}")


def _default_context() -> bool:
    """True when no joblib context chose a backend or a number of workers (a
    ``joblib.parallel_config(backend="dask")`` block is the user's choice: kept)."""
    from joblib.parallel import LokyBackend, get_active_backend

    backend, jobs = get_active_backend()
    return isinstance(backend, LokyBackend) and jobs is None


def _chunk(fn: Callable, items: list, parent_pid: int) -> list:
    """One task: several items under one BLAS limit.

    A task running in the parent process (a thread backend) runs inside the parent's limit,
    held for the whole run (the limit is process-wide and re-entrant)."""
    with blas_limits() if os.getpid() != parent_pid else contextlib.nullcontext():
        return [fn(item) for item in items]


def run(fn: Callable, items: Sequence, n_jobs: int | None = None,
        progress: Callable[[float], None] | None = None, backend: str | None = None,
        chunk: int | None = None) -> list:
    """``[fn(item) for item in items]``, in parallel, in order.

    Parameters
    ----------
    fn : callable
        A pure function of one item (picklable for process backends).
    items : sequence
        The items.
    n_jobs : int, optional
        joblib workers; 1 runs in this process. Default: by the size of the work. The first
        two items run in this process, the second timed (the first pays for lazy imports and
        caches); when the rest would take less than :data:`PARALLEL_MIN_S` serially, it runs
        here too, otherwise on one worker per core (:func:`default_jobs`). Only without an
        explicit ``backend`` or ``chunk`` (tasks the caller sized, e.g. calibration starts)
        and outside a joblib context that sets a backend or ``n_jobs`` (e.g. dask's): there,
        one worker per core. The results are the
        same either way (``fn`` is pure).
    progress : callable, optional
        Called with the fraction of items done (0..1).
    backend : str, optional
        joblib backend (``"loky"``, ``"threading"``, ``"dask"`` ...); default joblib's.
    chunk : int, optional
        Items per task (default up to :data:`CHUNK`, fewer so that every worker gets
        several tasks).

    Returns
    -------
    list
        ``fn(item)`` per item, in the order of ``items``.

    Raises
    ------
    ValueError
        An ``n_jobs`` of 0 or not an integer (:func:`check_jobs`).
    """
    items = list(items)
    check_jobs(n_jobs)
    if (n_jobs is None and backend is None and chunk is None and len(items) > 2
            and _default_context()):
        # Two items here: the first warms up (its lazy imports and caches would count), the
        # second is timed and estimates the rest.
        done = []
        with blas_limits():
            for item in items[:2]:
                t0 = time.perf_counter()
                done.append(fn(item))
                if progress:
                    progress(len(done) / len(items))
        rest = items[2:]
        serial = (time.perf_counter() - t0) * len(rest) < PARALLEL_MIN_S

        def more(frac: float) -> None:
            progress((2 + frac * len(rest)) / len(items))

        return done + run(fn, rest, n_jobs=1 if serial else default_jobs(len(rest)),
                          progress=more if progress else None)
    if n_jobs is None:
        n_jobs = default_jobs(len(items))
    if n_jobs == 1 or len(items) <= 1:
        out = []
        with blas_limits():
            for i, item in enumerate(items):
                out.append(fn(item))
                if progress:
                    progress((i + 1) / len(items))
        return out
    import joblib

    size = chunk or max(1, min(CHUNK, len(items) // (4 * n_jobs)))
    chunks = [items[i:i + size] for i in range(0, len(items), size)]
    parallel = joblib.Parallel(n_jobs=n_jobs, backend=backend, return_as="generator")
    out: list = []
    pid = os.getpid()
    with blas_limits():  # for tasks run as threads of this process
        for res in parallel(joblib.delayed(_chunk)(fn, c, pid) for c in chunks):
            out.extend(res)
            if progress:
                progress(len(out) / len(items))
    return out
