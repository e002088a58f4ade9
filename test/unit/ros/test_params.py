"""Parameter specs: the validation every node's set-parameters callback runs."""
from __future__ import annotations

import math

import pytest


@pytest.mark.parametrize('default, lo, hi, choices, value, words', [
    (1.0, 0.0, 2.0, (), 3.0, ['outside', '[0, 2]']),
    (1.0, 0.0, 2.0, (), math.nan, ['finite', 'nan']),
    (1.0, 0.0, 2.0, (), math.inf, ['finite', 'inf']),
    (1.0, 0.0, 2.0, (), 'x', ['expected a float', "'x'"]),
    (1.0, 0.0, 2.0, (), True, ['expected a float', 'True']),
    (3, 1, 5, (), 2.5, ['expected a int', '2.5']),
    ('a', None, None, ('a', 'b'), 'c', ['not one of', 'a, b']),
])
def test_paramspec_rejects_with_the_value_and_what_was_expected(default, lo, hi, choices, value, words):
    from pneuservo_ros.common import ParamSpec
    err = ParamSpec('p', default, 'd', lo, hi, choices).validate(value)
    assert err and err.startswith('p:')
    for w in words:
        assert w in err


def test_paramspec_accepts_valid_values_and_ints_for_floats():
    from pneuservo_ros.common import ParamSpec
    assert ParamSpec('p', 1.0, 'd', 0.0, 2.0).validate(2) is None
    assert ParamSpec('p', 'a', 'd', choices=('a', 'b')).validate('b') is None
    assert ParamSpec('p', 1.0, 'd', check=lambda v: 'too round' if v == 1.0 else None).validate(1.0) == 'too round'
    d = ParamSpec('p', 1.0, 'a rate', 0.5, 2.0, read_only=True).descriptor()
    assert d.read_only and d.floating_point_range[0].to_value == 2.0 and d.description == 'a rate'


def test_every_config_node_file_matches_the_declared_parameters():
    """config/<node>_node.yaml holds exactly the node's parameters, each valid."""
    import yaml
    from pneuservo_ros import controller_node, plant_node
    from ...conftest import ROOT
    for name, specs in (('plant', plant_node._specs()), ('controller', controller_node._specs())):
        doc = yaml.safe_load((ROOT / 'config' / f'{name}_node.yaml').read_text())
        params = doc[f'/**/{name}']['ros__parameters']
        assert set(params) == {s.name for s in specs}, name
        for s in specs:
            assert s.validate(params[s.name]) is None, (name, s.name)
