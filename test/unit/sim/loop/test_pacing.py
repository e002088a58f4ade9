"""pacing: the real-time loop's deadline accounting and bounded statistics, with a fake clock."""
from __future__ import annotations

import numpy as np
import pytest


class FakeClock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


def test_window_stats_quantiles_are_exact_within_the_window_and_memory_is_bounded():
    from pneuservo_sim.loop.pacing import WindowStats
    w = WindowStats(capacity=1000)
    rng = np.random.default_rng(1)
    x = rng.exponential(1e-5, 700)
    for v in x:
        w.add(float(v))
    assert w.quantiles((0.5, 0.99)) == pytest.approx(tuple(np.quantile(x, (0.5, 0.99))))
    more = rng.exponential(1e-5, 5000)
    for v in more:
        w.add(float(v))
    allx = np.concatenate([x, more])
    assert w.count == 5700 and w.maximum == allx.max()
    np.testing.assert_array_equal(w.window(), allx[-1000:])          # the last 1000, oldest first
    assert w.quantiles((0.5,))[0] == pytest.approx(np.quantile(allx[-1000:], 0.5))
    assert w._buf.size == 1000                                         # nothing grew
    s = w.summary('e')
    assert set(s) == {'e_p50_s', 'e_p99_s', 'e_max_s', 'e_n'} and s['e_n'] == 5700


def test_window_stats_empty_and_bad_capacity():
    from pneuservo_sim.loop.pacing import WindowStats
    w = WindowStats(10)
    assert w.summary('e') == {} and all(np.isnan(q) for q in w.quantiles())
    with pytest.raises(ValueError, match='capacity'):
        WindowStats(0)


def test_pacer_spins_at_least_once_per_period_however_short():
    """At 2 kHz with a 0.3 ms margin the budget is gone after a 0.25 ms tick: the loop must still
    handle callbacks once per period (the old loop never did within a 1 ms period)."""
    from pneuservo_sim.loop.pacing import Pacer
    clock = FakeClock()
    p = Pacer(0.5e-3, 0.3e-3, clock=clock)
    assert p.margin == pytest.approx(0.2e-3)                 # capped at 0.4 T
    p.start()
    spins = ticks = 0
    for _ in range(100):                                     # a loop like plant_node._loop
        clock.t += 0.25e-3                                   # the tick's own work
        while True:
            budget = p.budget()
            if budget > 0 or p.must_spin():
                clock.t += max(budget, 0.0) + 10e-6          # spin_once: its timeout plus overhead
                p.spun()
                spins += 1
                if budget > 0:
                    continue
            break
        clock.t = max(clock.t, p.next)                       # busy-wait
        p.tick()
        ticks += 1
    assert ticks == 100 and spins >= ticks and p.missed == 0


def test_pacer_counts_late_ticks_and_missed_deadlines_on_the_grid():
    from pneuservo_sim.loop.pacing import Pacer
    clock = FakeClock()
    p = Pacer(1e-3, clock=clock)
    p.start()
    t0 = p.next
    clock.t = p.next + 20e-6
    assert p.tick() == pytest.approx(20e-6)
    assert p.next == pytest.approx(t0 + 1e-3)
    clock.t = p.next + 3.5e-3                                 # a 3.5 ms stall: 3 deadlines skipped
    assert p.tick() == pytest.approx(3.5e-3)
    assert p.missed == 3 and p.ticks == 2
    assert p.next == pytest.approx(t0 + 5e-3)                 # still on the grid t0 + k T
    assert p.errors.maximum == pytest.approx(3.5e-3)
    with pytest.raises(ValueError, match='period'):
        Pacer(0.0)


def test_pacer_waits_up_to_the_deadline_while_an_input_is_missing():
    from pneuservo_sim.loop.pacing import Pacer
    clock = FakeClock()
    p = Pacer(1e-3, 0.3e-3, clock=clock)
    p.start()
    clock.t = p.next - 0.2e-3                                 # inside the busy-wait margin
    assert p.budget() < 0 < p.budget(waiting=True) == pytest.approx(0.2e-3)
