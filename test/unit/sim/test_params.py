from __future__ import annotations

import math
from pathlib import Path

import pytest
from pneuservo_sim.errors import ConfigError, ParameterError
from pneuservo_sim.params import PlantParams
from pneuservo_sim.plant_config import load_plant_config


def _write(tmp_path: Path, body: str) -> Path:
    p = tmp_path / 'plant.yaml'
    p.write_text(body)
    return p


def test_table1_in_si_units(plant_config):
    n = plant_config.nominal
    assert n.volume_mid == pytest.approx(2.5e-4)          # "x10^4" header: printed 2.5 -> 2.5e-4 m^3
    assert n.valve_gain == pytest.approx(3.4e-3)          # "x10^3" header: printed 3.4 -> 3.4e-3 kg/(s.V)
    assert n.chamber_pressure == pytest.approx(3.0e5)     # 3 bar -> Pa
    assert n.sensor_gain == 400.0 and n.stroke == 0.05 and n.piston_diameter == 0.08
    r = plant_config.ranges
    assert (r['volume_mid'].min, r['volume_mid'].max) == (1.5e-4, 4.0e-4)
    assert (r['load_mass'].min, r['load_mass'].max) == (0.1, 100.0)
    assert (r['viscous_friction'].min, r['viscous_friction'].max) == (50.0, 80.0)
    assert (r['chamber_pressure'].min, r['chamber_pressure'].max) == (3.0e5, 4.0e5)   # as printed
    assert (r['valve_gain'].min, r['valve_gain'].max) == (3.2e-3, 3.4e-3)
    assert plant_config.sets['small'].load_mass == (0.1, 5.0)
    assert plant_config.sets['wide'].load_mass == (0.1, 100.0)


def test_params_are_immutable(nominal):
    with pytest.raises(AttributeError):
        nominal.load_mass = 2.0  # type: ignore[misc]
    assert nominal.replace(load_mass=2.0).load_mass == 2.0 and nominal.load_mass == 1.0


def test_scientific_notation_without_sign_is_a_float(tmp_path):
    cfg = load_plant_config(_write(tmp_path, 'parameters:\n  chamber_pressure: 3.5e5\n'))
    assert cfg.nominal.chamber_pressure == 3.5e5


@pytest.mark.parametrize('body, words', [
    ('parameters:\n  load_mass: -1.0\n', ['load_mass', '-1.0', 'range']),
    ('parameters:\n  volume_mid: 0.0\n', ['volume_mid', '0.0']),
    ('parameters:\n  volume_mid: 1.0e-4\n', ['volume_mid', 'swept']),
    ('parameters:\n  pistn_area: 0.005\n', ['pistn_area', 'unknown']),
    ('parameters:\n  load_mass: heavy\n', ['load_mass', "'heavy'", 'number']),
    ('parameters:\n  load_mass: .nan\n', ['load_mass', 'finite']),
    ('parameters:\n  load_mass: {nominal: 1.0, min: 5.0, max: 0.1}\n', ['load_mass', 'min 5.0 > max 0.1']),
    ('parameters:\n  load_mass: {nominal: 10.0, min: 0.1, max: 5.0}\n', ['load_mass', 'nominal 10.0']),
    ('parameters:\n  sensor_gain: {nominal: 400.0, min: 1.0, max: 500.0}\n', ['sensor_gain', 'range']),
    ('parameters:\n  valve_model: magic\n', ['valve_model', 'magic']),
    ('parameters:\n  chamber_pressure: 7.0e5\n', ['chamber_pressure', 'supply']),
    ('parameters:\n  polytropic_exponent: 2.0\n', ['polytropic_exponent', '2.0']),
    ('parameters: {}\nuncertainty_sets:\n  small: {load_mass: [5.0]}\n', ['small', 'load_mass']),
    ('parameters:\n  valve_gain: {nominal: 3.4e-3, min: 3.2e-3}\nparameter_sets:\n  wide: {valve_gain: {min: 3.6e-3}}\n',
     ['parameter_sets.wide.valve_gain', 'min 0.0036 > max 0.0034']),
    ('parameters: {}\nparameter_sets:\n  x: {sensor_gain: {min: 1.0}}\n', ['parameter_sets.x.sensor_gain', 'ranges']),
    ('parameters: {}\nparameter_sets:\n  x: {valve_gain: {lo: 1.0}}\n', ['parameter_sets.x.valve_gain', 'min']),
    ('parameters: {}\nparameter_sets:\n  x: {valve_gain: {min: 1.0e-3, max: 2.0e-3}}\n',
     ['parameter_sets.x.valve_gain', 'nominal']),
    ('parameters: {}\nparameter_set: wider\n', ['wider', 'printed']),
])
def test_bad_values_name_key_value_and_expectation(tmp_path, body, words):
    with pytest.raises(ParameterError) as exc:
        load_plant_config(_write(tmp_path, body))
    for w in words:
        assert w in str(exc.value)


@pytest.mark.parametrize('body', ['', 'parameters: 3\n', 'other: {}\nparameters: {}\n', 'parameters: [\n'])
def test_bad_structure_is_a_config_error(tmp_path, body):
    with pytest.raises(ConfigError):
        load_plant_config(_write(tmp_path, body))


def test_missing_file_names_it(tmp_path):
    with pytest.raises(ConfigError, match='nope.yaml'):
        load_plant_config(tmp_path / 'nope.yaml')


def test_overrides_are_validated(plant_config):
    cfg = load_plant_config(plant_config.source, {'load_mass': 5.0})
    assert cfg.nominal.load_mass == 5.0
    with pytest.raises(ParameterError, match='load_mass'):
        load_plant_config(plant_config.source, {'load_mass': math.inf})
    with pytest.raises(ParameterError, match='unknown'):
        PlantParams().replace(mass=1.0)
