"""specs.yaml: what is read, and every bad value refused with its name (exit 2 at the CLI)."""
from __future__ import annotations

import copy

import pytest
from pneuservo_design.errors import DesignConfigError
from pneuservo_design.specs.spec_file import SPEC_ROWS, load_specs, parse_specs

from test.conftest import ROOT

GOOD = {'case': 'cyl50', 'mass': {'min': 0.5, 'max': 20.0, 'points': 6}, 'step_m': 0.01,
        'rows': {'rise_time_s': 0.5, 'settling_time_s': 0.8, 'overshoot_pct': 2.0, 'gm_db': 6.0, 'pm_deg': 45.0,
                 'order': 4},
        'load': {'force_n': 50.0, 'band_m': 2.0e-4, 'recovery_s': 2.0}}


def test_a_specs_file_reads_into_its_rows_mass_range_and_load_step():
    s = parse_specs(GOOD, 'specs.yaml')
    assert s.case == 'cyl50' and s.mass == (0.5, 20.0) and s.mass_points == 6 and s.step_m == 0.01
    assert dict(s.rows) == GOOD['rows'] and set(s.rows) == set(SPEC_ROWS)
    assert (s.load.force_n, s.load.band_m, s.load.recovery_s) == (50.0, 2.0e-4, 2.0)
    assert s.bounds is None and s.search == {}


@pytest.mark.parametrize('name', ['cyl32x100', 'cyl50x200', 'cyl63x300'])
def test_the_example_projects_specs_load(name):
    s = load_specs(ROOT / 'examples' / name / 'specs.yaml')
    assert s.case.startswith('cyl') and s.rows['settling_time_s'] >= s.rows['rise_time_s']


def _bad(path: tuple, value) -> dict:
    d = copy.deepcopy(GOOD)
    node = d
    for k in path[:-1]:
        node = node[k]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return d


@pytest.mark.parametrize('path, value, words', [
    (('case',), 'my cylinder', "'my cylinder'"),
    (('case',), 'small/wide', "'small/wide'"),
    (('rows', 'rise_time_s'), -0.1, 'rise_time_s'),
    (('rows', 'rise_time_s'), KeyError, "'rise_time_s'"),
    (('rows', 'settling_time_s'), 0.2, 'settling_time_s = 0.2'),
    (('rows', 'order'), 2.5, 'order'),
    (('rows', 'speed'), 1.0, "'speed'"),
    (('mass', 'min'), 0.0, 'mass.min'),
    (('mass', 'min'), -1.0, 'mass.min'),
    (('mass', 'max'), 0.1, 'expected min <= max'),
    (('load', 'force_n'), -5.0, 'force_n'),
    (('load', 'band_m'), KeyError, 'load'),
    (('step_m',), 0.0, 'step_m'),
    (('bounds',), {'T_L': {'num': [1], 'den': [1, 1]}}, 'bounds'),
])
def test_a_bad_spec_is_refused_naming_the_value(path, value, words):
    with pytest.raises(DesignConfigError) as e:
        parse_specs(_bad(path, value), 'specs.yaml')
    assert words in str(e.value) and 'specs.yaml' in str(e.value)


def test_an_overshoot_spec_of_zero_is_table_3s_dash():
    from pneuservo_design.specs.rows import OVERSHOOT_NONE_PCT, row_goal
    s = parse_specs(_bad(('rows', 'overshoot_pct'), 0.0))
    assert row_goal('overshoot_pct', s.rows['overshoot_pct']) == OVERSHOOT_NONE_PCT
