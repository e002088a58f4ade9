from __future__ import annotations

import itertools

import numpy as np
import pytest
from pneuservo_sim.errors import SimulationError
from pneuservo_sim.linear import disturbance_tf, eq13_coefficients, linearize, plant_tf
from pneuservo_sim.plant import BatchPlant, Plant
from pneuservo_sim.sensor import Potentiometer
from pneuservo_sim.uncertainty import CORNER_PARAMETERS

from pneuservo_sim import model

from .reference import simulate_reference


def _corners(plant_config):
    keys = CORNER_PARAMETERS + ('load_mass',)
    vals = [(plant_config.ranges[k].min, plant_config.ranges[k].max) for k in keys]
    yield plant_config.nominal
    for combo in itertools.product(*vals):
        yield plant_config.nominal.replace(**dict(zip(keys, combo)))


@pytest.mark.parametrize('exponent', [1.4, 1.0])
def test_jacobian_reproduces_eq13_at_nominal_and_every_corner(plant_config, exponent):
    n = 0
    for params in _corners(plant_config):
        params = params.replace(polytropic_exponent=exponent)
        lin = linearize(params)
        b0, a1, a0 = eq13_coefficients(params)
        g = lin.plant_tf()
        num, den = np.asarray(g.num[0][0]), np.asarray(g.den[0][0])
        assert num[-1] == pytest.approx(b0, rel=1e-6)
        assert den[1] == pytest.approx(a1, rel=1e-6)
        assert den[2] == pytest.approx(a0, rel=1e-6)
        assert abs(den[3]) <= 1e-6 * a0                       # the free integrator of eq 13
        assert np.all(np.abs(num[:-1]) <= 1e-6 * abs(b0))
        gd = lin.disturbance_tf()
        dnum, dden = np.asarray(gd.num[0][0]), np.asarray(gd.den[0][0])
        assert dnum[-1] == pytest.approx(1 / params.load_mass, rel=1e-6)
        # no integrator in G_d: the constant term is the air-spring stiffness a0 (eq 14 as printed has s)
        assert dden[2] == pytest.approx(a0, rel=1e-6)
        n += 1
    assert n == 1 + 2 ** 5


def test_eq13_transfer_functions(nominal):
    g = plant_tf(nominal)
    b0, a1, a0 = eq13_coefficients(nominal)
    assert b0 == pytest.approx(2 * 3.4e-3 * 1.4 * 287 * 293.15 * 0.005 / (1.0 * 2.5e-4))
    assert a0 == pytest.approx(2 * 1.4 * 0.005 ** 2 * 3e5 / (1.0 * 2.5e-4))
    assert list(g.den[0][0]) == [1.0, a1, a0, 0.0]
    assert len(disturbance_tf(nominal, printed=True).den[0][0]) == 4
    assert len(disturbance_tf(nominal).den[0][0]) == 3


@pytest.mark.parametrize('valve', ['linear', 'orifice'])
def test_rk4_matches_solve_ivp(nominal, valve):
    p = nominal.replace(valve_model=valve, load_mass=0.5)
    n = 200
    t = np.arange(n) * 1e-3
    u = 0.3 * np.sin(2 * np.pi * 5 * t)
    fl = 20.0 * (t > 0.1)
    ref = simulate_reference(p, u, fl, 1e-3)
    plant = Plant(p, substeps=10)
    got = np.array([plant.step(uk, fk, 1e-3) and plant.x for uk, fk in zip(u, fl)])
    assert np.max(np.abs(ref[:, 0])) < p.half_stroke        # the reference has no end stops
    scale = np.array([np.ptp(ref[:, i]) for i in range(4)])
    err = np.max(np.abs(got[:, :4] - ref[:, :4]), axis=0) / scale
    assert np.all(err < 1e-6), err


@pytest.mark.determinism
def test_deterministic_bit_identical(nominal):
    """The same kernel twice on the same input in one binary."""
    rng = np.random.default_rng(3)
    u, fl = rng.normal(0, 2, 500), rng.normal(0, 50, 500)
    runs = []
    for _ in range(2):
        plant = Plant(nominal.replace(valve_model='orifice'))
        runs.append(np.array([plant.step(a, b, 1e-3) and plant.x for a, b in zip(u, fl)]))
    assert np.array_equal(runs[0], runs[1])


@pytest.mark.parametrize('valve, extra', [
    ('linear', {}), ('orifice', {}),                          # SIMD lane kernel
    ('linear', {'valve_time_constant': 2e-3}), ('orifice', {'valve_time_constant': 2e-3}),
    ('orifice', {'coulomb_friction': 20.0}),                  # friction: per-row scalar kernel
])
@pytest.mark.determinism
def test_batch_rows_equal_single_plants(plant_config, valve, extra):
    """Every batch row equals the single plant bit for bit, through saturation and the end stops.

    Exact equality: the batch rows run the single plant's operations in the same order."""
    from pneuservo_sim.uncertainty import uncertainty_set
    plants = [p.replace(valve_model=valve, **extra)
              for p in uncertainty_set(plant_config, 'small').grid[:150]]   # > 64: several chunks
    batch = BatchPlant(plants)
    singles = [Plant(p) for p in plants[::7]]
    u = np.linspace(-12, 12, len(plants))                     # beyond the valve limit at the ends
    hit_stop = False
    for k in range(120):
        fl = 200.0 * np.sin(k / 5)
        xb = batch.step(u * np.cos(k / 15), fl, 1e-3)
        hit_stop |= bool(np.any(np.abs(xb[:, 0]) == plant_config.nominal.half_stroke))
        for j, s in enumerate(singles):
            s.step(u[7 * j] * np.cos(k / 15), fl, 1e-3)
            assert np.array_equal(xb[7 * j], s.x), (k, 7 * j)
    assert hit_stop


@pytest.mark.determinism
def test_advance_batch_equals_advance(plant_config):
    """The array-level entry point (used without a BatchPlant) gives the same rows as the scalar kernel.

    Exact equality: the batch kernel runs the single kernel's operations in the same order."""
    from pneuservo_sim.uncertainty import uncertainty_set

    from pneuservo_sim import model, model_lanes
    plants = list(uncertainty_set(plant_config, 'wide').sample(100, seed=2))
    ps = np.stack([model.pack_params(p) for p in plants])
    xs = np.stack([[0.0, 0.0, p.chamber_pressure, p.chamber_pressure, 0.0] for p in plants])
    ref = xs.copy()
    us, fls = np.linspace(-3, 3, 100), np.linspace(-100, 100, 100)
    model_lanes.advance_batch(xs, us, fls, 1e-3, 10, ps)
    for i in range(100):
        model.advance(ref[i], us[i], fls[i], 1e-3, 10, ps[i])
    assert np.array_equal(xs, ref)


@pytest.mark.parametrize('valve', ['linear', 'orifice'])
@pytest.mark.parametrize('u, fl', [(10.0, 0.0), (-10.0, 0.0), (0.0, 4000.0), (0.0, -4000.0), (10.0, -500.0)])
def test_end_stops_are_never_passed(nominal, valve, u, fl):
    plant = Plant(nominal.replace(valve_model=valve, load_mass=0.1))
    half = nominal.half_stroke
    ys = [plant.step(u, fl, 1e-3).position for _ in range(400)]
    assert max(abs(y) for y in ys) <= half
    assert abs(ys[-1]) == pytest.approx(half)               # it did reach the stop
    assert plant.state.velocity == 0.0


def test_orifice_pressures_stay_between_exhaust_and_supply(nominal):
    p = nominal.replace(valve_model='orifice')
    plant = Plant(p)
    for k in range(2000):
        s = plant.step(10.0 if (k // 300) % 2 else -10.0, 0.0, 1e-3)
        assert p.atmospheric_pressure * 0.999 <= min(s.pressure_a, s.pressure_b)
        assert max(s.pressure_a, s.pressure_b) <= p.supply_pressure * 1.001


def test_orifice_choked_flow_and_calibration(nominal):
    b, rl = nominal.critical_pressure_ratio, nominal.laminar_pressure_ratio
    # choked: independent of downstream pressure below the critical ratio
    assert model.orifice_flow(1.0, 6e5, 1e5, b, rl) == model.orifice_flow(1.0, 6e5, 1.5e5, b, rl)
    # continuous at r = b and r = r_lam, zero at r = 1, reverses sign
    for r in (b, rl):
        assert model.flow_function(r - 1e-9, b, rl) == pytest.approx(model.flow_function(r + 1e-9, b, rl), abs=1e-6)
    assert model.flow_function(1.0, b, rl) == 0.0
    assert model.orifice_flow(1.0, 2e5, 3e5, b, rl) == -model.orifice_flow(1.0, 3e5, 2e5, b, rl)
    # the orifice valve's small-signal gain at P_i equals the linear valve's K
    p = model.pack_params(nominal.replace(valve_model='orifice'))
    x = np.array([0.0, 0.0, nominal.chamber_pressure, nominal.chamber_pressure, 0.0])
    h = 1e-6
    d = []
    for sgn in (1, -1):
        x[4] = sgn * h                                     # static valve: its state is the command
        dx = model.derivative(x, sgn * h, 0.0, p)
        d.append(dx[2] - dx[3])
    rt, v0, n = nominal.gas_constant * nominal.temperature, nominal.volume_mid, nominal.polytropic_exponent
    gain = (d[0] - d[1]) / (2 * h) * v0 / (n * rt) / 2      # d(m_a - m_b)/du / 2
    assert gain == pytest.approx(nominal.valve_gain, rel=1e-4)


def test_coulomb_friction_removes_energy(nominal):
    free, rough = Plant(nominal), Plant(nominal.replace(coulomb_friction=50.0, friction_smoothing_velocity=0.01))
    for pl in (free, rough):
        for _ in range(30):
            pl.step(2.0, 0.0, 1e-3)
    assert abs(rough.state.position) < abs(free.state.position)


def test_non_finite_inputs_raise(nominal):
    plant = Plant(nominal)
    before = plant.x
    for u, fl, dt in ((np.nan, 0.0, 1e-3), (0.0, np.inf, 1e-3), (0.0, 0.0, np.nan), (0.0, 0.0, -1e-3)):
        with pytest.raises(SimulationError):
            plant.step(u, fl, dt)
    assert np.array_equal(plant.x, before)
    with pytest.raises(SimulationError):
        BatchPlant([nominal]).step(np.nan, 0.0, 1e-3)


def test_potentiometer_noise_is_seeded_and_quantised():
    a = Potentiometer(400.0, noise_std=0.01, quantisation=0.005, seed=7)
    b = Potentiometer(400.0, noise_std=0.01, quantisation=0.005, seed=7)
    va = [a.measure(0.001 * k) for k in range(50)]
    assert va == [b.measure(0.001 * k) for k in range(50)]
    assert all(abs(v / 0.005 - round(v / 0.005)) < 1e-9 for v in va)
    assert Potentiometer(400.0).measure(0.01) == pytest.approx(4.0)


def test_valve_lag_delays_the_response(nominal):
    fast, slow = Plant(nominal), Plant(nominal.replace(valve_time_constant=0.01))
    for _ in range(5):
        fast.step(1.0, 0.0, 1e-3)
        slow.step(1.0, 0.0, 1e-3)
    assert 0 < slow.state.position < fast.state.position
    assert 0 < slow.state.valve < 1.0 == fast.state.valve
