"""Particle swarm optimisation (eqs 34-35) in a log-scaled box, seeded, with parallel evaluation.

Update rules (velocities and positions in :math:`\\log` of the parameters, ``r1, r2 ~ U(0, 1)``
per particle and dimension):

``paper`` (eqs 34-35): :math:`v \\leftarrow h v + c_1 r_1 (x^b - x) + c_2 r_2 (x^g - x)`,
:math:`x \\leftarrow x + v`, with the settings the paper reports as used (population 10,
h = 2, c1 = c2 = 2, 100 iterations; its other setting, inertia 1.5 with swarm 100, is the
text's earlier claim). Any h >= 1 makes the recursion divergent, so |v| is clamped to
``vmax`` x box width and x to the box: the swarm then behaves like a bounded random search.

``constricted`` (Clerc & Kennedy 2002, the default):
:math:`v \\leftarrow \\chi(v + c_1 r_1 (x^b - x) + c_2 r_2 (x^g - x))` with χ = 0.7298,
c1 = c2 = 2.05, which converges without clamping.

The random stream comes only from ``numpy.random.default_rng(seed)`` and evaluations are pure
functions of the position, so the same seed gives the same result with any number of workers.
"""
from __future__ import annotations

import atexit
import contextlib
import itertools
import math
import multiprocessing
import os
import pickle
import tempfile
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import DesignConfigError

__all__ = ['PsoResult', 'pso_minimize', 'default_workers', 'process_pool', 'WorkerPool', 'pool_call', 'side_by_side']


@dataclass(frozen=True)
class PsoResult:
    """Best position (in parameter units), its cost and the best cost after every iteration."""

    x: np.ndarray
    cost: float
    history: list[float] = field(default_factory=list)
    evaluations: int = 0
    archive: list[tuple[np.ndarray, float, Any]] = field(default_factory=list)


def pso_minimize(fn: Callable[[np.ndarray], float], bounds: Sequence[tuple[float, float]], *, seed: int = 0,
                 swarm: int = 10, iterations: int = 40, method: str = 'constricted',
                 settings: dict[str, Any] | None = None, workers: int = 1,
                 progress: bool = False, x0: Sequence[np.ndarray] = ()) -> PsoResult:
    """Minimise ``fn`` (a picklable callable of the parameter vector) over ``bounds``.

    ``fn`` returns a cost, or ``(cost, info)``; every evaluation's ``(x, cost, info)`` is kept in
    :attr:`PsoResult.archive` (e.g. to show trade-offs between candidates). The search runs in
    :math:`\\log x`; all bounds must be positive. ``x0`` seeds the first
    particles (e.g. the paper's Table 2 weights). ``workers > 1`` evaluates each generation on
    :func:`process_pool`, ``fn`` sent to each worker once (a function, a ``functools.partial`` or
    an object with ``__call__``, whose state the workers then keep).

    Raises
    ------
    DesignConfigError
        Unknown ``method``, non-positive bounds, swarm or iterations < 1.
    """
    cfg = dict(settings or {})
    if method not in ('constricted', 'paper'):
        raise DesignConfigError(f'pso method {method!r}: expected "constricted" or "paper"')
    if swarm < 1 or iterations < 1:
        raise DesignConfigError(f'pso swarm {swarm!r} / iterations {iterations!r}: expected >= 1')
    if not all(0 < b[0] < b[1] < math.inf for b in bounds):
        raise DesignConfigError(f'pso bounds {list(bounds)}: expected 0 < min < max for every parameter')
    lo = np.log([b[0] for b in bounds])
    hi = np.log([b[1] for b in bounds])
    rng = np.random.default_rng(seed)
    dim = lo.size
    width = hi - lo
    x = lo + rng.random((swarm, dim)) * width
    for i, p in enumerate(list(x0)[:swarm]):
        x[i] = np.clip(np.log(np.asarray(p, float)), lo, hi)
    v = (rng.random((swarm, dim)) - 0.5) * width * 0.1
    if method == 'paper':
        h, c1, c2 = cfg.get('inertia', 2.0), cfg.get('c1', 2.0), cfg.get('c2', 2.0)
        vmax = cfg.get('vmax', 0.2) * width
    else:
        chi, c1, c2 = cfg.get('chi', 0.7298), cfg.get('c1', 2.05), cfg.get('c2', 2.05)

    with contextlib.ExitStack() as stack:
        pool = stack.enter_context(process_pool(workers, fn)) if workers > 1 else None
        archive: list[tuple[np.ndarray, float, Any]] = []

        def evaluate(pos: np.ndarray) -> np.ndarray:
            pts = [np.exp(p) for p in pos]
            vals = list(pool.map(pts)) if pool else [fn(p) for p in pts]
            costs = []
            for p, v in zip(pts, vals):
                c, info = v if isinstance(v, tuple) else (v, None)
                c = float(c) if math.isfinite(c) else 1e12
                archive.append((p, c, info))
                costs.append(c)
            return np.array(costs)

        bar = None
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=iterations, desc='PSO', unit='gen', leave=True)
        try:
            cost = evaluate(x)
            pbest, pcost = x.copy(), cost.copy()
            g = int(np.argmin(pcost))
            history = [float(pcost[g])]
            evals = swarm
            for _ in range(iterations):
                r1, r2 = rng.random((swarm, dim)), rng.random((swarm, dim))
                pull = c1 * r1 * (pbest - x) + c2 * r2 * (pbest[g] - x)
                if method == 'paper':
                    v = np.clip(h * v + pull, -vmax, vmax)
                else:
                    v = chi * (v + pull)
                x = np.clip(x + v, lo, hi)
                cost = evaluate(x)
                evals += swarm
                better = cost < pcost
                pbest[better], pcost[better] = x[better], cost[better]
                g = int(np.argmin(pcost))
                history.append(float(pcost[g]))
                if bar is not None:
                    bar.set_postfix(best=f'{pcost[g]:.4g}')
                    bar.update()
        finally:
            if bar is not None:
                bar.close()
    return PsoResult(np.exp(pbest[g]), float(pcost[g]), history, evals, archive)


_THREAD_VARS = ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS')


_FN: dict[str, Any] = {}             # a pool worker's objective and the file it came from (the one pool state)
_EXECUTORS: dict[int, ProcessPoolExecutor] = {}


def pool_call(path: str, x: Any) -> Any:
    """In a pool worker: the objective pickled in ``path`` (loaded at its first task), called on ``x``."""
    if _FN.get('path') != path:
        with open(path, 'rb') as fh:
            _FN['fn'] = pickle.load(fh)
        _FN['path'] = path
    return _FN['fn'](x)


class WorkerPool:
    """:func:`process_pool`'s processes with one objective: ``map`` calls it on the workers,
    ``submit`` sends any picklable call whole."""

    def __init__(self, executor: ProcessPoolExecutor, path: str | None) -> None:
        self._executor, self._path = executor, path

    def map(self, xs: Iterable[Any]) -> Iterator[Any]:
        """The objective on each of ``xs``, in their order."""
        if self._path is None:
            raise ValueError('this pool was opened without an objective: submit calls instead')
        return self._executor.map(pool_call, itertools.repeat(self._path), xs)

    def submit(self, fn: Callable[..., Any], *args: Any) -> Future[Any]:
        return self._executor.submit(fn, *args)


def _executor(workers: int, keep: bool) -> ProcessPoolExecutor:
    """``workers`` spawned processes with single-threaded BLAS; with ``keep`` those of this run,
    started at the first use and kept for the next (a spawn costs each worker an interpreter and
    the design's imports, 2-3 s). Forked workers inherit a multi-threaded OpenBLAS and
    oversubscribe the cores: 2 forked workers ran a PSO 4x *slower* than one process."""
    ex = _EXECUTORS.get(workers) if keep else None
    if ex is not None:
        try:
            ex.submit(int, 0)            # raises at once if a worker died since (the pool is broken)
            return ex
        except BrokenProcessPool:
            del _EXECUTORS[workers]
    saved = {k: os.environ.get(k) for k in _THREAD_VARS}
    os.environ.update({k: '1' for k in _THREAD_VARS})
    try:
        ex = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context('spawn'))
        # one task per worker while the variables are set: each spawns a process (none is idle yet)
        for f in [ex.submit(time.sleep, 0.01) for _ in range(workers)]:
            f.result()
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    if keep:
        _EXECUTORS[workers] = ex
    return ex


@contextlib.contextmanager
def process_pool(workers: int, fn: Callable[[Any], Any] | None = None) -> Iterator[WorkerPool]:
    """The searches' worker processes, ``workers`` of them, holding ``fn``: it is pickled once to a
    file each worker loads at its first task (a problem's precomputed state crosses once per
    worker, not per evaluation); without ``fn`` calls are submitted whole. The processes stay up
    for the next pool of the run; where one died (killed), the next pool starts new ones. A pool
    opened inside a pool worker (:func:`side_by_side` with more workers than calls) is its own
    and closes with the block, so no process outlives the worker that started it."""
    keep = multiprocessing.parent_process() is None
    ex = _executor(workers, keep)
    path = None
    if fn is not None:
        fd, path = tempfile.mkstemp(prefix='pneuservo-pool-', suffix='.pickle')
        with os.fdopen(fd, 'wb') as fh:
            pickle.dump(fn, fh, protocol=pickle.HIGHEST_PROTOCOL)
    try:
        yield WorkerPool(ex, path)
    finally:
        if path is not None:
            os.unlink(path)
        if not keep:
            ex.shutdown()


def side_by_side(fn: Callable[..., Any], calls: Sequence[tuple[Any, ...]], workers: int, progress: bool = False
                 ) -> list[Any]:
    """``fn(*call, workers, progress)`` for each of ``calls``, which do not depend on each other:
    with a worker for each, all at once on :func:`process_pool`, each with ``workers // len(calls)``
    of its own (its searches' pool) and no progress bar; else one after the other with all
    ``workers``. For searches whose serial part (a Nelder-Mead polish) would leave cores idle; the
    results are the same either way where ``fn``'s are with any number of workers."""
    if len(calls) < 2 or workers < len(calls):
        return [fn(*c, workers, progress) for c in calls]
    with process_pool(len(calls)) as pool:
        runs = [pool.submit(fn, *c, workers // len(calls), False) for c in calls]
        return [r.result() for r in runs]


@atexit.register
def _shutdown() -> None:
    for ex in _EXECUTORS.values():
        ex.shutdown(wait=True, cancel_futures=True)
    _EXECUTORS.clear()


def default_workers() -> int:
    """Cores available to this process."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:           # pragma: no cover - non-Linux
        return os.cpu_count() or 1
