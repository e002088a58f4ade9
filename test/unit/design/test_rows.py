"""Table 3's rows held against a worst case: '–' overshoot read as <= 0.1 % in every column, margins
no lower, the rest no higher, a time never reached meets nothing; the same reading in the Monte
Carlo rows."""
from __future__ import annotations

import math

import pytest
from pneuservo_design.montecarlo.summary import spec_rows
from pneuservo_design.specs.rows import OVERSHOOT_NONE_PCT, TABLE3_KEYS, beats_rows, row_goal

QFT_SMALL = {'rise_time_s': 0.661, 'settling_time_s': 1.06, 'overshoot_pct': 0.0, 'gm_db': 5.16, 'pm_deg': 30.8,
             'order': 4}


@pytest.mark.parametrize(('overshoot', 'met'), [(0.0, True), (0.1, True), (0.1000001, False), (0.88, False)])
def test_a_dash_overshoot_is_met_up_to_a_tenth_of_a_percent(overshoot, met):
    worst = {**QFT_SMALL, 'overshoot_pct': overshoot}
    assert beats_rows(QFT_SMALL, worst)['overshoot_pct'] is met


def test_a_printed_overshoot_is_its_own_goal():
    assert row_goal('overshoot_pct', 3.0) == 3.0 and row_goal('overshoot_pct', 0.0) == OVERSHOOT_NONE_PCT
    assert row_goal('rise_time_s', 0.0) == 0.0


def test_margins_no_lower_the_rest_no_higher_and_never_reached_meets_nothing():
    worst = {'rise_time_s': 0.66, 'settling_time_s': math.nan, 'overshoot_pct': 0.0, 'gm_db': 5.15,
             'pm_deg': 30.8, 'order': 5}
    beats = beats_rows(QFT_SMALL, worst)
    assert set(beats) == set(TABLE3_KEYS)
    assert beats == {'rise_time_s': True, 'settling_time_s': False, 'overshoot_pct': True, 'gm_db': False,
                     'pm_deg': True, 'order': False}


def test_the_monte_carlo_rows_read_the_dash_alike():
    rows = {r.metric: r.limit for r in spec_rows(QFT_SMALL, {}, None, None, 'Table 3 QFT')}
    assert rows['overshoot_pct'] == OVERSHOOT_NONE_PCT and rows['rise_time_s'] == 0.661
