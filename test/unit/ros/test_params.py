"""Parameter specs: the validation every node's set-parameters callback runs."""
from __future__ import annotations

import math

import pytest


@pytest.mark.parametrize('default, lo, hi, choices, value, words', [
    (1.0, 0.0, 2.0, (), 3.0, ['outside', '[0, 2]']),
    (1.0, 0.0, 2.0, (), math.nan, ['finite', 'nan']),
    (1.0, 0.0, 2.0, (), math.inf, ['finite', 'inf']),
    (1.0, 0.0, 2.0, (), 'x', ['expected a double in [0, 2]', "'x'", '(string)']),
    (1.0, 0.0, 2.0, (), True, ['expected a double', 'True', '(bool)']),
    (3, 1, 5, (), 2.5, ['expected an integer in [1, 5]', '2.5', '(double)']),
    ([''], None, None, (), [1], ['expected a string array', '[1]']),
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
    spec = ParamSpec('p', 1.0, 'd', 0.0, 2.0)
    assert spec.validate(2) is None
    assert spec.coerce(2) == 2.0 and type(spec.coerce(2)) is float
    assert ParamSpec('p', 1, 'd', 0, 5).coerce(2) == 2 and ParamSpec('p', True, 'd').coerce(True) is True
    assert ParamSpec('p', 'a', 'd', choices=('a', 'b')).validate('b') is None
    assert ParamSpec('p', 1.0, 'd', check=lambda v: 'too round' if v == 1.0 else None).validate(1.0) == 'too round'
    d = ParamSpec('p', 1.0, 'a rate', 0.5, 2.0, read_only=True).descriptor()
    assert d.read_only and d.floating_point_range[0].to_value == 2.0 and d.description == 'a rate'


def test_every_config_node_file_matches_the_declared_parameters():
    """config/<node>_node.yaml holds exactly the node's parameters, each valid."""
    import yaml
    from pneuservo_ros import controller_node, plant_node, player_node, recorder_node, signal_node
    from ...conftest import ROOT
    nodes = (('plant', plant_node.params()), ('controller', controller_node.params()),
             ('setpoint', signal_node.params('setpoint')), ('disturbance', signal_node.params('disturbance')),
             ('recorder', recorder_node.params()), ('player', player_node.params()))
    for name, specs in nodes:
        doc = yaml.safe_load((ROOT / 'config' / f'{name}_node.yaml').read_text())
        params = doc[f'/**/{name}']['ros__parameters']
        assert set(params) == {s.name for s in specs}, name
        for s in specs:
            assert s.validate(params[s.name]) is None, (name, s.name)


def test_help_lists_every_parameter_with_type_default_and_range():
    from pneuservo_ros import plant_node
    from pneuservo_ros.common import help_text
    specs = plant_node.params()
    text = help_text('plant', 'the plant', specs)
    assert text.startswith('usage: ros2 run pneuservo_ros plant')
    for s in specs:
        line = next(ln for ln in text.splitlines() if ln.startswith(f'  {s.name} '))
        assert s.type_name in line and s.expected().split(' in ')[0].split(', ')[0] in line, line
    rate = next(ln for ln in text.splitlines() if ln.startswith('  rate '))
    assert 'double' in rate and '1000.0' in rate and '[1, 10000]' in rate and 'read-only' in rate


def test_mapping_parameters_read_numbers_as_yaml_1_2():
    """-p 'plant:="{supply_pressure: 6e5}"': PyYAML's YAML 1.1 made 6e5 a string."""
    from pneuservo_ros.common import mapping_param
    v = mapping_param('{supply_pressure: 6e5, x: 6.0e5, n: 3, s: abc}', 'plant')
    assert v == {'supply_pressure': 6e5, 'x': 6e5, 'n': 3, 's': 'abc'}
    assert isinstance(v['supply_pressure'], float)
    with pytest.raises(ValueError, match='plant: expected a mapping'):
        mapping_param('[1, 2]', 'plant')
    with pytest.raises(ValueError, match='plant: not valid YAML'):
        mapping_param('{a: [1,', 'plant')
