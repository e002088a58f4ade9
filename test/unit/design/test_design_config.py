from __future__ import annotations

import copy

import pytest
from pneuservo_design.design_config import load_design_config, parse_design_config
from pneuservo_design.errors import DesignConfigError
from pneuservo_sim.yamlio import load_yaml


@pytest.fixture(scope='module')
def doc():
    from pneuservo_design.design_config import default_design_path
    return load_yaml(default_design_path())


def test_repository_design_config_loads():
    d = load_design_config()
    assert set(d.cases) == {'small', 'wide'} and d.shift == 0.1
    assert d.case('small').controller_order == 3 and d.case('wide').controller_order == 5


@pytest.mark.parametrize('path, value, words', [
    (('common', 'shift'), -0.1, ['shift', '-0.1']),
    (('common', 'epsilon'), 'small', ['epsilon', 'small']),
    (('common', 'qft_form'), 'linear', ['qft_form', 'linear']),
    (('cases', 'small', 'search', 'beta'), [10.0, 1.0], ['search.beta', '[10.0, 1.0]']),
    (('cases', 'small', 'controller_order'), 0, ['controller_order', '0']),
    (('cases', 'wide', 'bounds', 'T_L', 'num'), [3600.0], ['T_L', 'DC gain']),
    (('cases', 'small', 'table2', 'zeta1'), -1.0, ['zeta1', '-1.0']),
    (('cases', 'small', 'colour'), 'red', ['unknown', 'colour']),
    (('pso', 'method'), 'annealing', ['pso.method', 'annealing']),
])
def test_bad_values_name_the_key_and_value(doc, path, value, words):
    d = copy.deepcopy(doc)
    node = d
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    with pytest.raises(DesignConfigError) as exc:
        parse_design_config(d, 'design.yaml')
    for w in words:
        assert w in str(exc.value)


def test_unknown_case_is_refused():
    with pytest.raises(DesignConfigError, match="'medium'"):
        load_design_config().case('medium')
