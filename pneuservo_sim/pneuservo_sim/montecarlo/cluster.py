"""Where the chunks of a run go: this process's threads for a local run (:func:`run_here`), or
the scheduler of a Dask cluster (:func:`run_on_cluster`; :func:`connect` also starts an embedded
:class:`~distributed.LocalCluster` of processes, which the tests and benches use to run the cluster
path on one machine). A local run has no cluster to start: the kernel releases the GIL, so
threads use every core, where worker processes first spend seconds importing (measured:
docs/performance.md).

One chunk is one task (:func:`.chunk.run_chunk`), the job passed with it. A
worker lost mid-run costs only its tasks, which the scheduler runs again elsewhere; the results
are put in place by sample index, so they are the same whatever ran where. Only this module
imports ``distributed``; the workers import the kernel modules (numpy, scipy, numba).
"""
from __future__ import annotations

import logging
import os
import re
import time
import uuid
from collections.abc import Iterable
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import MonteCarloError, SchedulerError

if TYPE_CHECKING:
    from .chunk import ChunkResult
    from .job import Job

__all__ = ['McResult', 'connect', 'connect_in_background', 'run_on_cluster', 'run_here', 'WORKER_PRELOAD', 'assemble',
           'CONNECT_TIMEOUT_S', 'check_address', 'default_chunk', 'local_workers', 'local_chunk',
           'worker_count', 'TASKS_PER_WORKER', 'MAX_CHUNK', 'SAMPLES_PER_WORKER']

CONNECT_TIMEOUT_S = 5.0
TASKS_PER_WORKER = 4     # default chunking: at least this many tasks per worker ...
MAX_CHUNK = 1024         # ... of at most this many samples (one kernel block, chunk.BLOCK)
SAMPLES_PER_WORKER = 100  # a local run's default: one thread per this many samples (local_workers)
# imported by every local worker as it starts, while this process builds the job: the kernel
# modules (numba, ~0.5 s) then overlap with the driver's work. Loading the cached kernels there
# too was measured slower (the worker became the longer path): 3.65 against 3.28 s.
WORKER_PRELOAD = ('pneuservo_sim.montecarlo.chunk',)
_ADDRESS = re.compile(r'^(tcp|tls)://[A-Za-z0-9_.\-\[\]:]+:\d{1,5}$')


@dataclass
class McResult:
    """Every sample of a run, by index: sampled ``values`` (n, len(names)), valve ``models``,
    ``substeps`` and ``metrics`` (n, len(METRICS)); ``wall_s`` of the whole run, the summed
    kernel time of its chunks ``task_s`` and the number of chunks and workers."""

    names: tuple[str, ...]
    values: np.ndarray
    models: list[str]
    substeps: np.ndarray
    metrics: np.ndarray
    wall_s: float
    task_s: float
    chunks: int
    workers: int

    def metric(self, name: str) -> np.ndarray:
        from .job import METRICS
        return self.metrics[:, METRICS.index(name)]


def check_address(address: str) -> str:
    """``tcp://HOST:PORT`` (or ``tls://``), else a :class:`SchedulerError` naming it."""
    if not _ADDRESS.match(address):
        raise SchedulerError(f'--scheduler {address!r}: expected tcp://HOST:PORT (e.g. tcp://127.0.0.1:8786)')
    return address


def connect(scheduler: str | None = None, workers: int | None = None,
            timeout: float = CONNECT_TIMEOUT_S) -> tuple[Any, Any]:
    """A ``(client, cluster)`` pair: the scheduler at ``scheduler`` (``cluster`` None) or a new
    :class:`~distributed.LocalCluster` of ``workers`` single-thread processes on 127.0.0.1
    (default: one per core). Raises :class:`SchedulerError` within ``timeout`` seconds if the
    scheduler does not answer."""
    from distributed import Client, LocalCluster
    if scheduler:
        check_address(scheduler)
        t0 = time.monotonic()
        try:
            return Client(scheduler, timeout=timeout, set_as_default=False), None
        except (OSError, TimeoutError) as exc:
            raise SchedulerError(f'--scheduler {scheduler}: no Dask scheduler answered within '
                                 f'{time.monotonic() - t0:.1f} s ({type(exc).__name__}: {exc})') from None
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host='127.0.0.1',
                           dashboard_address=None, silence_logs=logging.ERROR, preload=list(WORKER_PRELOAD))
    return Client(cluster, set_as_default=False), cluster


def connect_in_background(scheduler: str | None = None, workers: int | None = None,
                          timeout: float = CONNECT_TIMEOUT_S) -> Future:
    """:func:`connect` in a thread: its ``result()`` is the ``(client, cluster)`` pair (or raises
    what :func:`connect` raised). A local cluster's workers start and import the kernel modules
    while the caller builds the job (measured on 2 cores: a run of 8 samples from 4.7 to 3.3 s)."""
    pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix='pneuservo-mc-connect')
    try:
        return pool.submit(connect, scheduler, workers, timeout)
    finally:
        pool.shutdown(wait=False)


def worker_count(client: Any) -> int:
    """The number of workers the scheduler of ``client`` has now."""
    return len(client.scheduler_info().get('workers', {}))


def default_chunk(samples: int, workers: int) -> int:
    r"""Samples per task when none is asked for: :math:`\lceil N / (4 w) \rceil`, at most
    :data:`MAX_CHUNK`. Every worker gets work, and the last tasks are small enough that no worker
    waits long for another (600 samples on 2 workers: 8 tasks of 75, where a fixed 256 gave 3 and
    left one worker 256 samples behind the other)."""
    return max(1, min(MAX_CHUNK, -(-samples // (TASKS_PER_WORKER * max(1, workers)))))


def assemble(names: tuple[str, ...], n: int, results: Iterable[ChunkResult]) -> tuple[np.ndarray, list[str],
                                                                                     np.ndarray, np.ndarray, float]:
    """Put chunk results in sample order: values, models, substeps, metrics and the summed task time."""
    values = np.full((n, len(names)), np.nan)
    from .job import METRICS
    metrics = np.full((n, len(METRICS)), np.nan)
    substeps = np.zeros(n, dtype=np.int64)
    models = [''] * n
    task = 0.0
    for r in results:
        s = slice(r.start, r.start + r.count)
        values[s], metrics[s], substeps[s] = r.values, r.metrics, r.substeps
        models[s] = r.models
        task += r.seconds
    return values, models, substeps, metrics, task


def local_workers(samples: int, workers: int | None = None) -> int:
    r"""Threads of a local run: ``workers`` if given, else one per core but at most
    :math:`\lceil N / N_w \rceil` for ``N`` samples, :math:`N_w` = :data:`SAMPLES_PER_WORKER`
    (a few samples are done before a second thread would be busy)."""
    if workers:
        return workers
    return max(1, min(os.cpu_count() or 1, -(-samples // SAMPLES_PER_WORKER)))


def local_chunk(samples: int) -> int:
    """Samples per task of a local run: all of them, at most :data:`MAX_CHUNK`. A local run's threads
    share each task's lane groups (:func:`~.chunk.run_params`), so a task need not be split for
    them, and the larger the task, the fuller each group (:func:`~.chunk.block_size`)."""
    return max(1, min(MAX_CHUNK, samples))


def _progress(job: Job, n: int, results: Iterable[ChunkResult], progress: bool) -> list[ChunkResult]:
    """Collect the chunk results as they come, with a progress bar (samples, samples/s and
    closed-loop plant-s/s)."""
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=n, unit='sample', desc='pneuservo-mc', smoothing=0.1)
    done: list[ChunkResult] = []
    t0 = time.perf_counter()
    try:
        for r in results:
            done.append(r)
            if bar is not None:
                bar.update(r.count)
                bar.set_postfix_str(f'{job.scenario.duration_s * bar.n / (time.perf_counter() - t0):.0f} plant-s/s')
    finally:
        if bar is not None:
            bar.close()
    return done


def _result(job: Job, done: list[ChunkResult], n: int, wall: float, chunks: int, workers: int) -> McResult:
    values, models, substeps, metrics, task = assemble(job.sampler().names, n, done)
    return McResult(job.sampler().names, values, models, substeps, metrics, wall, task, chunks, workers)


def run_here(job: Job, chunks: list[tuple[int, int]], workers: int = 1, progress: bool = True,
             unit: np.ndarray | None = None) -> McResult:
    """``chunks`` of ``job`` in this process, one after the other, each chunk's lane groups on
    ``workers`` threads (:func:`~.chunk.run_params`): a local run, with no cluster to start. The
    kernel releases the GIL and is all but the whole of a task (the Python around it: under 2 %),
    so the threads use every core; each task is :func:`run_on_cluster`'s task function, and the
    numbers are its numbers."""
    from .chunk import run_chunk
    n = sum(c for _, c in chunks)
    t0 = time.perf_counter()
    done = _progress(job, n, (run_chunk(job, s, c, None if unit is None else unit[s:s + c], workers)
                              for s, c in chunks), progress)
    return _result(job, done, n, time.perf_counter() - t0, len(chunks), workers)


def run_on_cluster(client: Any, job: Job, chunks: list[tuple[int, int]], progress: bool = True,
                   unit: np.ndarray | None = None) -> McResult:
    """Run ``chunks`` of ``job`` as tasks on ``client``'s cluster and wait for all of them, with a
    progress bar (samples, samples/s and closed-loop plant-s/s). ``unit``, if given, holds the
    unit coordinates of samples ``0 ..`` (:meth:`~.sampling.Sampler.unit`): each task gets its
    rows, and the workers need not load the sampler (scipy.stats: ~0.7 s each)."""
    from distributed import as_completed
    n = sum(c for _, c in chunks)
    t0 = time.perf_counter()
    token = uuid.uuid4().hex[:8]
    # the job goes with every task (tens of kB), not scattered: a task that is run again after
    # its worker died needs nothing that died with it
    from .chunk import run_chunk
    futures = [client.submit(run_chunk, job, s, c, None if unit is None else unit[s:s + c],
                             key=f'pneuservo-mc-{token}-{s}', pure=False) for s, c in chunks]

    def results() -> Iterable[ChunkResult]:
        for fut in as_completed(futures, loop=client.loop):
            try:
                yield fut.result()
            except Exception as exc:  # noqa: BLE001 - a task raised, or was lost too often (KilledWorker)
                raise MonteCarloError(f'chunk {fut.key}: {type(exc).__name__}: {exc}') from None
    try:
        done = _progress(job, n, results(), progress)
    finally:
        for f in futures:
            f.release()
    return _result(job, done, n, time.perf_counter() - t0, len(chunks), worker_count(client))
