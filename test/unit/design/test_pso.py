from __future__ import annotations

import numpy as np
import pytest
from pneuservo_design.errors import DesignConfigError
from pneuservo_design.pso import pso_minimize

TARGET = np.array([3.0, 0.02, 40.0])


def bowl(x: np.ndarray) -> float:
    return float(np.sum(np.log(x / TARGET) ** 2))


BOX = [(0.1, 100.0), (1e-3, 1.0), (1.0, 1000.0)]


@pytest.mark.determinism
def test_constricted_pso_finds_the_minimum_and_is_seeded():
    """A seeded swarm run twice in one process is bit-for-bit the same run (one code path, one binary)."""
    a = pso_minimize(bowl, BOX, seed=3, swarm=12, iterations=60)
    b = pso_minimize(bowl, BOX, seed=3, swarm=12, iterations=60)
    assert a.cost < 1e-4 and np.allclose(a.x, TARGET, rtol=0.02)
    assert np.array_equal(a.x, b.x) and a.history == b.history
    assert np.all(np.diff(a.history) <= 0) and a.evaluations == 12 * 61 and len(a.archive) == a.evaluations
    c = pso_minimize(bowl, BOX, seed=4, swarm=12, iterations=5)
    assert not np.array_equal(c.x, a.x)


@pytest.mark.determinism
def test_parallel_evaluation_gives_the_same_result():
    """Exact equality: the worker processes evaluate the same cost function on the same particles; only the process differs."""
    a = pso_minimize(bowl, BOX, seed=1, swarm=6, iterations=8, workers=1)
    b = pso_minimize(bowl, BOX, seed=1, swarm=6, iterations=8, workers=2)
    assert np.array_equal(a.x, b.x) and a.cost == b.cost


def test_paper_rule_stays_inside_the_box():
    r = pso_minimize(bowl, BOX, seed=0, swarm=10, iterations=30, method='paper',
                     settings={'inertia': 2.0, 'c1': 2.0, 'c2': 2.0, 'vmax': 0.2})
    for x, _, _ in r.archive:
        assert all(lo <= v <= hi for v, (lo, hi) in zip(x, BOX))
    assert r.cost < bowl(np.array([1.0, 0.1, 10.0]))


@pytest.mark.parametrize('kw, word', [({'method': 'genetic'}, 'method'), ({'swarm': 0}, 'swarm'),
                                      ({'bounds': [(0.0, 1.0)]}, 'bounds')])
def test_bad_settings_are_refused(kw, word):
    bounds = kw.pop('bounds', BOX)
    with pytest.raises(DesignConfigError, match=word):
        pso_minimize(bowl, bounds, **kw)


class _Shifted:
    """A stateful objective, as the searches pass them: its state crosses to each worker once."""

    def __init__(self, target: np.ndarray) -> None:
        self.target = target

    def __call__(self, x: np.ndarray) -> float:
        return float(np.sum(np.log(x / self.target) ** 2))


@pytest.mark.determinism
def test_a_stateful_objective_runs_the_same_on_the_pool():
    """Exact equality: the pool's workers hold a copy of the same object and evaluate the same
    particles (one code path); the state is what it was when the pool started."""
    import functools
    obj = _Shifted(TARGET * 2)
    a = pso_minimize(obj, BOX, seed=5, swarm=6, iterations=6, workers=1)
    b = pso_minimize(obj, BOX, seed=5, swarm=6, iterations=6, workers=2)
    c = pso_minimize(functools.partial(_Shifted.__call__, obj), BOX, seed=5, swarm=6, iterations=6, workers=2)
    assert np.array_equal(a.x, b.x) and np.array_equal(a.x, c.x) and a.cost == b.cost == c.cost


def test_the_pool_keeps_its_processes_and_takes_each_search_its_own_objective():
    """Two searches one after the other run on the same two processes (no second spawn), each
    worker holding the objective of the search it serves."""
    import os

    from pneuservo_design.pso import process_pool
    with process_pool(2, _Shifted(TARGET)) as pool:
        first = list(pool.map([TARGET, TARGET * 2]))
        pids = {pool.submit(os.getpid).result() for _ in range(8)}
    with process_pool(2, _Shifted(TARGET * 2)) as pool:
        second = list(pool.map([TARGET, TARGET * 2]))
        again = {pool.submit(os.getpid).result() for _ in range(8)}
    assert first[0] == 0.0 < first[1] and second[1] == 0.0 < second[0] and first[1] == second[0]
    assert again <= pids and os.getpid() not in pids and len(pids) <= 2


def test_a_pool_whose_worker_died_is_replaced_by_the_next_one():
    import os
    import signal
    import time
    from concurrent.futures.process import BrokenProcessPool

    from pneuservo_design.pso import process_pool
    with process_pool(2, _Shifted(TARGET)) as pool:
        pid = pool.submit(os.getpid).result()
        os.kill(pid, signal.SIGKILL)
        deadline, broken = time.monotonic() + 10.0, False
        while not broken and time.monotonic() < deadline:      # until the pool has seen the death
            try:
                pool.submit(int, 0).result(timeout=5.0)
            except BrokenProcessPool:
                broken = True
        assert broken, 'the pool did not notice the killed worker within 10 s'
        with pytest.raises(BrokenProcessPool):
            list(pool.map([TARGET, TARGET]))
    with process_pool(2, _Shifted(TARGET)) as pool:
        assert list(pool.map([TARGET])) == [0.0] and pool.submit(os.getpid).result() != pid


def _search(scale: float, seed: int, workers: int, progress: bool) -> tuple[np.ndarray, float, int, int]:
    import os
    r = pso_minimize(_Shifted(TARGET * scale), BOX, seed=seed, swarm=4, iterations=3, workers=workers)
    return r.x, r.cost, os.getpid(), workers


@pytest.mark.determinism
def test_independent_searches_side_by_side_give_what_they_give_one_after_the_other():
    """Exact equality: each search on a pool process (workers 2), or with a pool of its own
    inside it (workers 4), is the search one process runs."""
    import os

    from pneuservo_design.pso import process_pool, side_by_side
    calls = [(2.0, 1), (3.0, 2)]
    runs = {w: side_by_side(_search, calls, w) for w in (1, 2, 4)}
    assert [r[3] for r in runs[1]] == [1, 1] and [r[3] for r in runs[2]] == [1, 1] and [r[3] for r in runs[4]] == [2, 2]
    assert {r[2] for r in runs[1]} == {os.getpid()} and len({r[2] for r in runs[2]} - {os.getpid()}) == 2
    for w in (2, 4):
        for a, b in zip(runs[1], runs[w]):
            assert np.array_equal(a[0], b[0]) and a[1] == b[1]
    # the pools the searches opened inside the workers closed with them: no process outlives its user
    with process_pool(2) as pool:
        assert [pool.submit(_children).result() for _ in range(6)] == [0] * 6


def _children() -> int:
    import multiprocessing
    return len(multiprocessing.active_children())
