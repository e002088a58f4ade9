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
    from pneuservo_ros.params import ParamSpec
    err = ParamSpec('p', default, 'd', lo, hi, choices).validate(value)
    assert err and err.startswith('p:')
    for w in words:
        assert w in err


def test_paramspec_accepts_valid_values_and_ints_for_floats():
    from pneuservo_ros.params import ParamSpec
    spec = ParamSpec('p', 1.0, 'd', 0.0, 2.0)
    assert spec.validate(2) is None
    assert spec.coerce(2) == 2.0 and type(spec.coerce(2)) is float
    assert ParamSpec('p', 1, 'd', 0, 5).coerce(2) == 2 and ParamSpec('p', True, 'd').coerce(True) is True
    assert ParamSpec('p', 'a', 'd', choices=('a', 'b')).validate('b') is None
    assert ParamSpec('p', 1.0, 'd', check=lambda v: 'too round' if v == 1.0 else None).validate(1.0) == 'too round'
    d = ParamSpec('p', 1.0, 'a rate', 0.5, 2.0, read_only=True).descriptor()
    assert d.read_only and d.floating_point_range[0].to_value == 2.0 and d.description == 'a rate'


def test_every_schema_loads_and_every_default_is_valid():
    """The schemas are the one source: each parameter has a type its default has, a description,
    and a default that passes its own validation (except a required value, which has none)."""
    from pneuservo_ros.params import NODES, load_schema
    for node in NODES:
        specs = load_schema(node)
        assert specs and len({s.name for s in specs}) == len(specs), node
        for s in specs:
            assert s.description, (node, s.name)
            assert (s.validate(s.default) is None) != s.not_empty, (node, s.name)
    setpoint = {s.name for s in load_schema('setpoint')}
    assert setpoint - {s.name for s in load_schema('disturbance')} == {'setpoint_limit'}


def test_schema_errors_name_the_parameter():
    from pneuservo_ros.params import _spec, load_schema
    with pytest.raises(ValueError, match='schema of plant: rate: default .* is not a integer'):
        _spec('plant', 'rate', {'type': 'integer', 'default_value': 'x', 'description': 'd'})
    with pytest.raises(ValueError, match="unknown validation \\['gt<>'\\]"):
        _spec('plant', 'rate', {'type': 'double', 'default_value': 1.0, 'description': 'd', 'validation': {'gt<>': [0]}})
    with pytest.raises(ValueError, match='node: expected one of plant'):
        load_schema('planet')
    with pytest.raises(ValueError, match='undeclared parameters of plant'):
        load_schema('plant', {'no_such': lambda v: None})


def test_config_node_files_and_readme_tables_are_generated_from_the_schemas():
    """config/<node>_node.yaml and the README's parameter tables equal what `make params` writes,
    and each node file holds exactly its node's parameters at their defaults."""
    import yaml
    from pneuservo_ros.param_files import expected_files
    from pneuservo_ros.params import NODES, load_schema

    from ...conftest import ROOT
    for path, text in expected_files(ROOT).items():
        assert path.read_text() == text, f'{path} differs from the schemas: run make params'
    for node in NODES:
        doc = yaml.safe_load((ROOT / 'config' / f'{node}_node.yaml').read_text())
        assert doc[f'/**/{node}']['ros__parameters'] == {s.name: s.default for s in load_schema(node)}


def test_help_lists_every_parameter_with_type_default_and_range():
    from pneuservo_ros.params import help_text, load_schema
    specs = load_schema('plant')
    text = help_text('plant', 'the plant', specs)
    assert text.startswith('usage: ros2 run pneuservo_ros plant')
    for s in specs:
        line = next(ln for ln in text.splitlines() if ln.startswith(f'  {s.name} '))
        assert s.type_name in line and s.expected().split(' in ')[0].split(', ')[0] in line, line
    rate = next(ln for ln in text.splitlines() if ln.startswith('  rate '))
    assert 'double' in rate and '1000.0' in rate and '[1, 10000]' in rate and 'read-only' in rate


def test_mapping_parameters_read_numbers_as_yaml_1_2():
    """-p 'plant:="{supply_pressure: 6e5}"': PyYAML's YAML 1.1 made 6e5 a string."""
    from pneuservo_ros.params import mapping_param
    v = mapping_param('{supply_pressure: 6e5, x: 6.0e5, n: 3, s: abc}', 'plant')
    assert v == {'supply_pressure': 6e5, 'x': 6e5, 'n': 3, 's': 'abc'}
    assert isinstance(v['supply_pressure'], float)
    with pytest.raises(ValueError, match='plant: expected a mapping'):
        mapping_param('[1, 2]', 'plant')
    with pytest.raises(ValueError, match='plant: not valid YAML'):
        mapping_param('{a: [1,', 'plant')
