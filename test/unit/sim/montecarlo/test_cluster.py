"""Where the chunks run: a local run's threads and the Dask path's LocalCluster give every sample
the same numbers as the in-process loop, whatever the number of workers and the chunk size; the
Dask workers load no design tools; an unreachable or malformed scheduler address is a clear
error, and quickly; the default chunking gives every worker work."""
from __future__ import annotations

import time

import numpy as np
import pytest
from pneuservo_sim.errors import SchedulerError
from pneuservo_sim.montecarlo.chunk import run_in_process
from pneuservo_sim.montecarlo.cluster import (
    assemble,
    check_address,
    connect,
    local_chunk,
    local_workers,
    run_here,
    run_on_cluster,
)
from pneuservo_sim.montecarlo.job import McScenario
from pneuservo_sim.montecarlo.sampling import load_montecarlo_config

from ....conftest import free_port
from .test_kernel import _job

N = 20


@pytest.fixture(scope='module')
def job():
    return _job(load_montecarlo_config(), 'small', McScenario(load_time_s=0.3, duration_s=0.6))


@pytest.fixture(scope='module')
def reference(job):
    return assemble(job.sampler().names, N, run_in_process(job, [(0, N)]))


@pytest.mark.determinism
@pytest.mark.parametrize('workers, chunk, drawn_here', [(1, 20, False), (2, 3, True), (2, 7, False)])
@pytest.mark.slow
def test_local_cluster_equals_the_in_process_loop(job, reference, workers, chunk, drawn_here):
    """Exact equality: the workers run the same compiled kernel on the same samples; only the
    process differs, and whether the driver drew the samples' coordinates (as pneuservo-mc does)."""
    client, cluster = connect(None, workers)
    try:
        res = run_on_cluster(client, job, job.sampler().indices(N, chunk), progress=False,
                             unit=job.sampler().unit(0, N) if drawn_here else None)
        heavy = client.run(lambda: sorted(m for m in ('control', 'slycot', 'matplotlib', 'pneuservo_design')
                                          if m in __import__('sys').modules))
    finally:
        client.close()
        cluster.close()
    values, models, substeps, metrics, _ = reference
    assert res.workers == workers and res.chunks == -(-N // chunk)
    assert np.array_equal(res.metrics, metrics, equal_nan=True)
    assert np.array_equal(res.values, values) and res.models == models
    assert np.array_equal(res.substeps, substeps)
    assert all(v == [] for v in heavy.values()), heavy
    assert np.isfinite(res.metric('iae_m_s')).all()


@pytest.mark.determinism
@pytest.mark.parametrize('threads, chunk', [(1, 20), (2, 3), (2, 7)])
def test_a_local_run_on_threads_equals_the_in_process_loop(job, reference, threads, chunk):
    """Exact equality: the threads run the same compiled kernel on the same samples, in whatever
    order the tasks end; the results are put in place by sample index."""
    res = run_here(job, job.sampler().indices(N, chunk), threads, progress=False, unit=job.sampler().unit(0, N))
    values, models, substeps, metrics, _ = reference
    assert res.workers == threads and res.chunks == -(-N // chunk)
    assert np.array_equal(res.metrics, metrics, equal_nan=True)
    assert np.array_equal(res.values, values) and res.models == models
    assert np.array_equal(res.substeps, substeps)


@pytest.mark.parametrize('n, chunk, tasks', [(600, 600, 1), (3000, 1024, 3), (1, 1, 1)])
def test_a_local_run_takes_its_samples_in_tasks_as_large_as_a_kernel_block(n, chunk, tasks):
    from pneuservo_sim.montecarlo.cluster import MAX_CHUNK
    c = local_chunk(n)
    assert (c, -(-n // c)) == (chunk, tasks) and c <= MAX_CHUNK


@pytest.mark.parametrize('n, asked, threads', [(8, None, 1), (100, None, 1), (101, None, 2), (10_000, None, 2),
                                               (8, 2, 2), (10_000, 1, 1)])
def test_a_local_run_takes_a_thread_per_100_samples_up_to_the_cores(n, asked, threads, monkeypatch):
    monkeypatch.setattr('os.cpu_count', lambda: 2)
    assert local_workers(n, asked) == threads


@pytest.mark.slow
def test_an_unreachable_scheduler_fails_within_10_s():
    address = f'tcp://127.0.0.1:{free_port()}'            # nobody listens there
    t0 = time.monotonic()
    with pytest.raises(SchedulerError, match=address.replace('.', r'\.')):
        connect(address)
    assert time.monotonic() - t0 < 10.0


@pytest.mark.parametrize('address', ['127.0.0.1:8786', 'tcp://host', 'http://127.0.0.1:8786', ''])
def test_a_malformed_scheduler_address_is_named(address):
    with pytest.raises(SchedulerError, match='expected tcp://HOST:PORT'):
        check_address(address)


@pytest.mark.parametrize('n, workers, chunk, tasks', [(600, 2, 75, 8), (600, 1, 150, 4), (10_000, 2, 1024, 10),
                                                      (3, 2, 1, 3), (1, 8, 1, 1), (600, 0, 150, 4)])
def test_default_chunking_gives_every_worker_work(n, workers, chunk, tasks):
    from pneuservo_sim.montecarlo.cluster import MAX_CHUNK, TASKS_PER_WORKER, default_chunk
    c = default_chunk(n, workers)
    assert (c, -(-n // c)) == (chunk, tasks)
    assert c <= MAX_CHUNK and (c == MAX_CHUNK or tasks >= min(n, TASKS_PER_WORKER * max(1, workers)))
