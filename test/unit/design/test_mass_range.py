"""The margins against the mass range (verify/mass_range.py): the interval of masses about the
nominal on which every plant judged meets both margin specs."""
from __future__ import annotations

import math

import numpy as np
import pytest
from pneuservo_design.verify.mass_range import margins_over_mass

SPECS = {'gm_db': 6.0, 'pm_deg': 45.0}


def _judge(mass, gm, pm, nominal):
    return margins_over_mass(np.array(mass, float), {'gm_db': np.array(gm, float), 'pm_deg': np.array(pm, float)},
                             SPECS, nominal)


def test_the_interval_stops_at_the_nearest_missing_mass_on_each_side():
    # heavy plants lose GM (their resonance comes down to the crossover), the lightest loses PM
    r = _judge([0.5, 1, 2, 5, 10, 20, 2], [9, 10, 10, 9, 5.5, 4, 7], [44, 60, 60, 60, 60, 60, 50], nominal=2)
    assert r.held_kg == (1.0, 5.0) and r.range_kg == (0.5, 20.0) and not r.held_everywhere
    assert r.worst == {'gm_db': (4.0, 20.0), 'pm_deg': (44.0, 0.5)}
    text = r.text()
    assert 'hold for masses 1 kg-5 kg of the range 0.5 kg-20 kg' in text
    assert 'worst GM 4 dB at 20 kg' in text and 'worst PM 44 deg at 0.5 kg' in text


def test_margins_met_on_every_plant_hold_on_the_whole_range():
    r = _judge([0.5, 2, 20], [7, 8, 6], [45, 50, 60], nominal=2)
    assert r.held_everywhere and r.held_kg == (0.5, 20.0)
    assert 'whole mass range 0.5 kg-20 kg' in r.text()


def test_a_miss_at_the_nominal_mass_is_not_a_matter_of_the_range():
    r = _judge([0.5, 2, 2, 20], [7, 8, 5, 7], [50] * 4, nominal=2)
    assert r.held_kg is None and not r.held_everywhere
    assert 'miss at the nominal mass 2 kg already' in r.text()


def test_an_unstable_plant_misses_and_its_margin_is_reported_as_not_a_number():
    r = _judge([1, 2, 4], [7, 8, math.nan], [50, 50, 50], nominal=2)
    assert r.held_kg == (1.0, 2.0)
    assert math.isnan(r.worst['gm_db'][0]) and r.worst['gm_db'][1] == 4.0


def test_mismatched_lengths_are_refused():
    with pytest.raises(ValueError, match='gm_db has'):
        margins_over_mass(np.array([1.0, 2.0]), {'gm_db': np.array([7.0]), 'pm_deg': np.array([50.0, 50.0])},
                          SPECS, 1.0)
