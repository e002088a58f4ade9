from __future__ import annotations

import numpy as np
import pytest
from pneuservo_sim.errors import ParameterError
from pneuservo_sim.uncertainty import CORNER_PARAMETERS, uncertainty_set


@pytest.mark.parametrize('name, lo, hi', [('small', 0.1, 5.0), ('wide', 0.1, 100.0)])
def test_grid_is_corners_times_masses(plant_config, name, lo, hi):
    s = uncertainty_set(plant_config, name)
    masses = sorted({p.load_mass for p in s.grid})
    assert masses[0] == lo and masses[-1] == hi and 1.0 in masses
    assert len(s) == len(masses) * 2 ** len(CORNER_PARAMETERS)
    for k in CORNER_PARAMETERS:
        vals = {getattr(p, k) for p in s.grid}
        assert vals == {plant_config.ranges[k].min, plant_config.ranges[k].max}
    assert len({tuple(sorted(p.as_dict().items())) for p in s.grid}) == len(s)


def test_sampling_is_seeded_and_inside_bounds(plant_config):
    s = uncertainty_set(plant_config, 'wide')
    a, b = s.sample(50, seed=4), s.sample(50, seed=4)
    assert a == b and a != s.sample(50, seed=5)
    for p in a:
        for k, (lo, hi) in s.bounds.items():
            assert lo <= getattr(p, k) <= hi
    masses = np.log([p.load_mass for p in s.sample(2000, seed=1)])
    assert abs(np.median(masses) - np.log(np.sqrt(0.1 * 100))) < 0.3   # log-uniform


def test_unknown_set(plant_config):
    with pytest.raises(ParameterError, match='medium'):
        uncertainty_set(plant_config, 'medium')
