from __future__ import annotations

import numpy as np
import pytest
from pneuservo_sim.errors import ParameterError
from pneuservo_sim.uncertainty import CORNER_PARAMETERS, grid_values, uncertainty_set

# Table 1 as printed: min / nominal / max where the table prints them
PRINTED = {'volume_mid': [1.5e-4, 2.5e-4, 4.0e-4], 'chamber_pressure': [3.0e5, 4.0e5],
           'viscous_friction': [50.0, 60.0, 80.0], 'valve_gain': [3.2e-3, 3.4e-3]}


def test_default_set_spans_only_the_printed_values(plant_config):
    assert plant_config.parameter_set == 'printed'
    for key, values in PRINTED.items():
        assert grid_values(plant_config, key) == pytest.approx(values)
        r = plant_config.ranges[key]
        assert (r.min, r.max) == (values[0], values[-1])


def test_extended_set_is_the_named_symmetric_alternative(plant_config):
    ext = plant_config.with_set('extended')
    assert grid_values(ext, 'chamber_pressure') == [2.0e5, 3.0e5, 4.0e5]
    assert grid_values(ext, 'valve_gain') == pytest.approx([3.2e-3, 3.4e-3, 3.6e-3])
    assert grid_values(ext, 'volume_mid') == grid_values(plant_config, 'volume_mid')
    assert plant_config.ranges['valve_gain'].max == 3.4e-3          # the original is untouched


@pytest.mark.parametrize('name, lo, hi, n_min, per_mass', [('small', 0.1, 5.0, 8, 36), ('wide', 0.1, 100.0, 10, 36)])
def test_grid_is_the_full_factorial_times_log_masses(plant_config, name, lo, hi, n_min, per_mass):
    s = uncertainty_set(plant_config, name)
    masses = sorted({p.load_mass for p in s.grid})
    assert masses[0] == lo and masses[-1] == hi and 1.0 in masses and len(masses) >= n_min
    spaced = np.geomspace(lo, hi, plant_config.sets[name].n_masses)
    extra = [m for m in masses if not np.any(np.isclose(m, spaced, rtol=1e-9))]
    assert len(masses) == len(spaced) + len(extra) and extra in ([], [1.0])   # log-spaced, 1 kg added
    assert len(s) == len(masses) * per_mass
    for k in CORNER_PARAMETERS:
        assert sorted({getattr(p, k) for p in s.grid}) == pytest.approx(PRINTED[k])
    assert len({tuple(sorted(p.as_dict().items())) for p in s.grid}) == len(s)
    assert len(uncertainty_set(plant_config.with_set('extended'), name)) == len(masses) * 81


def test_sampling_is_seeded_reproducible_and_inside_the_box(plant_config):
    s = uncertainty_set(plant_config, 'wide')
    a, b = s.sample(50, seed=4), s.sample(50, seed=4)
    assert a == b and a != s.sample(50, seed=5)
    for p in a:
        for k, (lo, hi) in s.bounds.items():
            assert lo <= getattr(p, k) <= hi
    big = s.sample(2000, seed=1)
    masses = np.log([p.load_mass for p in big])
    assert abs(np.median(masses) - np.log(np.sqrt(0.1 * 100))) < 0.3   # log-uniform
    pi = np.array([p.chamber_pressure for p in big])
    assert pi.min() >= 3.0e5 and pi.max() <= 4.0e5 and abs(np.mean(pi) - 3.5e5) < 0.1e5   # uniform


@pytest.mark.parametrize('n', [0, -5, 2.5, True])
def test_sample_size_must_be_a_positive_integer(plant_config, n):
    with pytest.raises(ParameterError, match='sample size'):
        uncertainty_set(plant_config, 'small').sample(n)


def test_unknown_set(plant_config):
    with pytest.raises(ParameterError, match='medium'):
        uncertainty_set(plant_config, 'medium')
    with pytest.raises(ParameterError, match="'wider'.*expected one of \\['extended', 'printed'\\]"):
        plant_config.with_set('wider')
