"""The QFT settings of design.yaml: defaults, the committed cases, and errors that name the value."""
from __future__ import annotations

import math
import re

import pytest
from pneuservo_design.design_config import load_design_config
from pneuservo_design.errors import DesignConfigError
from pneuservo_design.specs.qft_settings import parse_qft
from pneuservo_design.specs.rows import TABLE3_KEYS, row_goal

W = 'cases.small.qft'


def test_the_committed_cases_have_qft_settings_with_the_papers_column():
    d = load_design_config()
    for case in ('small', 'wide'):
        st = d.case(case).qft
        assert st is not None and st.frequencies == tuple(sorted(st.frequencies))
        # every row Table 3 prints, in both columns: its '–' overshoot is 0.0 (read as <= 0.1 %)
        assert set(st.paper) == set(TABLE3_KEYS) == set(d.case(case).table3)
        assert st.paper['overshoot_pct'] == 0.0 and row_goal('overshoot_pct', st.paper['overshoot_pct']) == 0.1


def test_margins_give_ms_and_the_structure_its_order():
    st = parse_qft({'frequencies': [1, 10], 'stability': {'pm_deg': 60.0},
                    'controller': {'real_zeros': 1, 'real_poles': 1, 'complex_poles': 1}}, W)
    assert st.ms == pytest.approx(1.0)
    assert st.order == 3 and st.dims == 1 + 2 + 2
    assert parse_qft({'frequencies': [1]}, W).ms is None          # no stability spec asked for


@pytest.mark.parametrize('doc, names', [
    ({'frequencies': []}, 'frequencies = []'),
    ({'frequencies': [1, -2]}, 'frequencies = [1, -2]'),
    ({'frequencies': [10, 1]}, 'increasing'),
    ({'frequencies': [1], 'stability': {'gm_db': -3}}, 'gm_db'),
    ({'frequencies': [1], 'stability': {'pm_deg': 200}}, 'pm_deg'),
    ({'frequencies': [1], 'controller': {'real_zeros': 3, 'real_poles': 1}}, 'more zeros than poles'),
    ({'frequencies': [1], 'controller': {'gain': [5, 1]}}, 'gain = [5, 1]'),
    ({'frequencies': [1], 'output_disturbance': 6}, 'output_disturbance = 6'),
    ({'frequencies': [1], 'spin': 1}, "unknown key(s) ['spin']"),
])
def test_bad_settings_name_the_value(doc, names):
    with pytest.raises(DesignConfigError, match=re.escape(names)):
        parse_qft(doc, W)


def test_the_output_disturbance_bound_is_a_function_of_frequency():
    from pneuservo_design.design_config import DesignCase
    from pneuservo_design.qft.case import case_bounds
    st = parse_qft({'frequencies': [0.5, 2.0, 50.0], 'samples': 0, 'stability_points': 0,
                    'output_disturbance': {'db': 6.0, 'corner_rad_s': 2.0}}, W)
    d = load_design_config()
    b = case_bounds(DesignCase(d, d.case('small')), st)
    for fb in b.frequencies:
        want = 6.0 + 20 * math.log10(fb.omega / math.hypot(fb.omega, 2.0))
        assert fb.specs['output_disturbance'][0] == pytest.approx(want)


def test_a_frequency_where_the_tracking_bounds_cross_is_refused_by_name():
    """The wide case's T_U dips 2e-5 dB below T_L at 0.01 rad/s: no loop can track there."""
    from pneuservo_design.design_config import DesignCase
    from pneuservo_design.qft.case import case_bounds
    d = load_design_config()
    st = parse_qft({'frequencies': [0.01, 1.0], 'samples': 0, 'stability_points': 0}, 'cases.wide.qft')
    with pytest.raises(DesignConfigError, match=re.escape('at 0.01 rad/s T_U lies')):
        case_bounds(DesignCase(d, d.case('wide')), st)
