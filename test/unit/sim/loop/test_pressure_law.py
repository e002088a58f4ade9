"""The pressure feedback in the law, the controller file and the loop protocol: version-2 files,
bit-for-bit position-only laws, the pairing of a state with its pressures, the transducers."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from pneuservo_sim.loop.controller_core import ControllerCore
from pneuservo_sim.loop.controller_file import load_controller
from pneuservo_sim.loop.errors import ControllerConfigError
from pneuservo_sim.loop.law import TwoDofLaw
from pneuservo_sim.plant_config import load_plant_config
from pneuservo_sim.sensor import PressureSensors, lag_factor

T_NS = 1_000_000
V2 = '''version: 2
case: wide
sensor_gain: 400.0
K: {num: [0.05, 0.1], den: [1.0, 0.2]}
F: {num: [1.0], den: [0.1, 1.0]}
pressure: {signal: load_pressure, H: {num: [3.0e-6, 0.0], den: [1.0, 12.0]}}
'''


def _file(tmp_path: Path, text: str, name: str = 'c.yaml') -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_a_version_1_file_loads_as_a_law_without_pressure_feedback():
    spec = load_controller('wide')
    assert spec.version == 1 and spec.H is None and not spec.uses_pressure
    assert not TwoDofLaw(spec).uses_pressure


def test_a_version_2_file_carries_h_and_asks_for_the_pressures(tmp_path):
    spec = load_controller(str(_file(tmp_path, V2)))
    assert spec.version == 2 and spec.uses_pressure and spec.H.num == (3e-6, 0.0) and spec.H.den == (1.0, 12.0)
    committed = load_controller('wide_pressure')
    assert committed.uses_pressure and committed.K == load_controller('wide').K


@pytest.mark.parametrize('text, says', [
    (V2.replace('version: 2', 'version: 1'), 'needs version: 2'),
    (V2.replace('version: 2', 'version: 4'), 'version: 4'),
    (V2.replace('load_pressure', 'chamber_a'), "'chamber_a' is not one of"),
    (V2.replace('den: [1.0, 12.0]', 'den: [1.0, -12.0]'), 'unstable poles'),
    (V2.replace('signal: load_pressure, ', ''), 'expected {signal'),
])
def test_bad_pressure_sections_are_refused_with_the_value(tmp_path, text, says):
    with pytest.raises(ControllerConfigError, match=says.replace('[', r'\[').replace('{', r'\{')):
        load_controller(str(_file(tmp_path, text)))


def test_a_position_only_law_ignores_the_pressure_bit_for_bit():
    a, b = TwoDofLaw(load_controller('wide')), TwoDofLaw(load_controller('wide'))
    rng = np.random.default_rng(0)
    for k in range(200):
        y = 1e-3 * math.sin(0.05 * k)
        assert a.step(0.01, y, float(rng.normal(3e5, 1e4))) == b.step(0.01, y)


def test_the_dynamic_pressure_feedback_has_no_steady_command_and_opposes_a_pressure_rise(tmp_path):
    """H = g s/(s + w_h): at rest for 1 bar of load pressure it commands nothing; a step of the
    pressure subtracts g times it at once (Tustin's direct feed, 2g/(2 + w_h T)), then decays."""
    spec = load_controller(str(_file(tmp_path, V2)))
    law, ref = TwoDofLaw(spec), TwoDofLaw(spec.__class__(spec.case, spec.K, spec.F, spec.sensor_gain))
    law.reset(0.0)
    law.rest_pressure(1e5)
    ref.reset(0.0)
    for _ in range(50):
        assert law.step(0.0, 0.0, 1e5) == pytest.approx(ref.step(0.0, 0.0), abs=1e-15)
    du = law.step(0.0, 0.0, 1.1e5) - ref.step(0.0, 0.0)
    assert du == pytest.approx(-2 * 3e-6 / (2 + 12.0e-3) * 1e4, rel=1e-9)
    for _ in range(2000):
        du = law.step(0.0, 0.0, 1.1e5) - ref.step(0.0, 0.0)
    assert abs(du) < 1e-10


def test_the_batch_law_equals_the_scalar_law_with_pressures_bit_for_bit(tmp_path):
    spec = load_controller('wide_pressure')
    n = 4
    laws = [TwoDofLaw(spec) for _ in range(n)]
    batch = TwoDofLaw(spec)
    state = batch.batch(n)
    rng = np.random.default_rng(1)
    for _ in range(300):
        y, p = rng.normal(0, 1e-3, n), rng.normal(0, 2e4, n)
        u = batch.step_batch(state, 0.01, y, p)
        assert u.tolist() == [laws[i].step(0.01, y[i], p[i]) for i in range(n)]


def _pressure_law() -> TwoDofLaw:
    return TwoDofLaw(load_controller('wide_pressure'))


def test_lockstep_answers_a_state_once_both_of_its_pressures_are_in_whatever_the_order():
    core, ref = ControllerCore(_pressure_law()), _pressure_law()
    ref.reset(0.0)
    assert core.setpoint(0.01, 0) == []
    assert core.feedback(0.0, 0) == []                       # no pressure of period 0 yet
    assert core.pressure(1, 3.0e5, 0) == []                  # chamber b alone: still waiting
    (c0,) = core.pressure(0, 3.1e5, 0)
    ref.rest_pressure(1e4)
    assert c0.stamp_ns == 0 and c0.u == ref.step(0.01, 0.0, 1e4)
    # period 1: the pressures come before the state
    assert core.pressure(0, 3.2e5, T_NS) == [] and core.pressure(1, 2.9e5, T_NS) == []
    assert core.setpoint(0.01, T_NS) == []
    (c1,) = core.feedback(0.0001, T_NS)
    assert c1.u == ref.step(0.01, 0.0001, 3e4)
    (again,) = core.feedback(0.0001, T_NS)                   # re-sent state: the same command
    assert again == c1


def test_lockstep_refuses_a_pressure_that_is_not_finite_and_holds_the_last_one():
    core, ref = ControllerCore(_pressure_law()), _pressure_law()
    ref.reset(0.0)
    core.setpoint(0.0, 0)
    core.pressure(0, 3.1e5, 0)
    core.pressure(1, 3.0e5, 0)
    core.feedback(0.0, 0)
    ref.rest_pressure(1e4)
    ref.step(0.0, 0.0, 1e4)
    core.setpoint(0.0, T_NS)
    core.feedback(0.0, T_NS)
    core.pressure(0, math.nan, T_NS)
    (c1,) = core.pressure(1, 3.0e5, T_NS)
    assert core.counts['pressures_refused'] == 1 and any('refused chamber a pressure nan' in t for _, t in core.events)
    assert c1.u == ref.step(0.0, 0.0, 1e4)


def test_real_time_waits_for_a_reading_of_each_chamber_and_a_position_only_law_needs_none():
    core = ControllerCore(_pressure_law(), mode='realtime', clock=lambda: 0.0)
    core.setpoint(0.0, 0)
    assert core.feedback(0.0, 0) == []
    core.pressure(0, 3.0e5, 0)
    assert core.feedback(0.0, T_NS) == []
    core.pressure(1, 3.0e5, 0)
    assert len(core.feedback(0.0, 2 * T_NS)) == 1
    plain = ControllerCore(TwoDofLaw(load_controller('wide')), mode='realtime', clock=lambda: 0.0)
    assert plain.pressure(0, 3e5, 0) == [] and len(plain.feedback(0.0, 0)) == 1


def test_ideal_transducers_read_the_pressure_and_real_ones_lag_offset_scale_and_clip():
    nom = load_plant_config().nominal.replace(pressure_noise_std=0.0, pressure_quantisation=0.0,
                                              pressure_bandwidth=0.0)
    s = PressureSensors(nom, 1000.0)
    assert s.measure(3.0e5, 2.5e5) == (3.0e5, 2.5e5)
    assert s.measure(4.0e5, 2.0e5) == (4.0e5, 2.0e5)        # no lag: the new pressure at once
    lagged = PressureSensors(nom.replace(pressure_bandwidth=100.0, pressure_gain_a=1.01, pressure_offset_b=-2e3,
                                         pressure_quantisation=100.0), 1000.0)
    a0, b0 = lagged.measure(3.0e5, 3.0e5)                    # at rest: the lag starts there
    assert (a0, b0) == (3.03e5, 2.98e5)
    a1, _ = lagged.measure(4.0e5, 3.0e5)                     # one period into a 1 bar step
    alpha = lag_factor(100.0, 1000.0)
    assert alpha == pytest.approx(1 - math.exp(-2 * math.pi * 0.1))
    assert a1 == pytest.approx(100.0 * round(1.01 * (3e5 + alpha * 1e5) / 100.0))
    clip = PressureSensors(nom.replace(pressure_offset_a=5e5), 1000.0)
    assert clip.measure(7.0e5, 1.0e5)[0] == nom.pressure_full_scale


def test_transducer_noise_is_seeded_zero_mean_and_of_the_given_spread():
    nom = load_plant_config().nominal
    assert nom.pressure_noise_std == 1e3 and nom.pressure_bandwidth == 1000.0   # plant.yaml's transducer
    p = nom.replace(pressure_quantisation=0.0)
    a, b = PressureSensors(p, 1000.0), PressureSensors(p, 1000.0)
    ra = np.array([a.measure(3e5, 3e5) for _ in range(4000)])
    assert np.array_equal(ra, np.array([b.measure(3e5, 3e5) for _ in range(4000)]))
    e = ra - 3e5
    assert abs(e.mean()) < 4 * 1e3 / math.sqrt(e.size) and e.std() == pytest.approx(1e3, rel=0.05)
    assert abs(np.corrcoef(e[:, 0], e[:, 1])[0, 1]) < 0.1     # the two chambers' draws are apart


def test_lockstep_steps_with_no_pressure_feedback_while_a_chamber_has_no_valid_reading_yet():
    """A refused first reading has nothing to hold: the state is still answered (a lockstep loop
    never stalls on it), with a finite command, H adding nothing; H is put at rest at the first
    valid load pressure, so that one adds nothing either."""
    core, ref = ControllerCore(_pressure_law()), _pressure_law()
    ref.reset(0.0)
    core.setpoint(0.01, 0)
    core.feedback(0.0, 0)
    core.pressure(0, math.nan, 0)
    (c0,) = core.pressure(1, 3.0e5, 0)
    assert math.isfinite(c0.u) and c0.u == ref.step(0.01, 0.0, 0.0)
    core.setpoint(0.01, T_NS)
    core.pressure(0, 3.1e5, T_NS)
    core.pressure(1, 3.0e5, T_NS)
    (c1,) = core.feedback(0.0001, T_NS)
    ref.rest_pressure(1e4)
    assert c1.u == ref.step(0.01, 0.0001, 1e4)
