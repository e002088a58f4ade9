"""Health: the windowed and whole-run verdicts of a real-time loop, and what the cores show."""
from __future__ import annotations

import pytest
from pneuservo_sim.loop.health import DEGRADED_FRACTION, Health, Tally, degraded_text


def test_a_window_is_judged_when_it_completes_and_the_run_over_all_of_them():
    h = Health('valve command', window=1000)
    assert not any(h.add(1) for _ in range(999))
    assert h.add(1, missing=0, late=0) and h.status()[0] == 'ok'
    assert 'running, 1000 periods so far' in h.status()[1]
    for i in range(1000):                                  # 5 % without a command, 2 deadlines missed
        h.add(1, missing=int(i % 20 == 0), late=int(i in (3, 4)))
    level, text = h.status()
    assert level == 'warn' and 'a new valve command in 95.0 % of 1000 periods, 2 deadlines missed (0.2 %)' in text
    assert h.run == Tally(2000, 50, 2)
    warning = h.run_warning()
    assert warning.startswith('degraded run: a new valve command in 97.5 % of 2000 periods') and '1 %' in warning


@pytest.mark.parametrize('missing, late, degraded', [(10, 0, False), (11, 0, True), (0, 10, False), (0, 11, True)])
def test_degraded_means_above_the_threshold_of_either_figure(missing, late, degraded):
    assert DEGRADED_FRACTION == 0.01
    assert Tally(1000, missing, late).degraded() is degraded


def test_a_healthy_run_has_no_warning_and_the_words_need_no_deadlines():
    h = Health('feedback sample', window=10, deadlines=False)
    h.add(10)
    assert h.run_warning() is None
    assert degraded_text('feedback sample', Tally(10, 1, 0), deadlines=False) == \
        'a new feedback sample in 90.0 % of 10 periods'
    with pytest.raises(ValueError, match='window: expected a positive number of periods, got 0'):
        Health('x', 0)
