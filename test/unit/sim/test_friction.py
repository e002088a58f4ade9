"""The friction models of eq 9 (model.py's notes): the stick/slip model holds a piston still below
the breakaway, breaks away above it and follows the Stribeck curve while sliding; the smooth one
creeps; a plant without Coulomb/Stribeck friction is the one it was."""
from __future__ import annotations

import hashlib
import math

import numpy as np
import pytest
from pneuservo_sim.errors import ParameterError
from pneuservo_sim.plant import equilibrium_state

from pneuservo_sim import model

FC, FS = 10.0, 30.0          # N: Coulomb level and Stribeck peak (the breakaway)
DT, NSUB = 1e-3, 10


@pytest.fixture
def rough(nominal):
    """A frictional cylinder whose chambers are so large (0.1 m^3) that the air spring changes the
    applied force by 0.2 N per mm: with the valve closed (linear valve, u = 0) the net force on the
    piston is the load force alone, constant whatever it does."""
    return nominal.replace(coulomb_friction=FC, static_friction=FS, volume_mid=0.1)


def _run(p, applied: float, seconds: float, v0: float = 0.0) -> np.ndarray:
    """Positions (m) every period of ``p`` from rest at mid-stroke (velocity ``v0``) under the
    applied force ``applied`` (N) with the valve closed: F_L = -applied."""
    x = np.asarray(equilibrium_state(p, 0.0), float).copy()
    x[1] = v0
    pk = model.pack_params(p)
    ys = np.empty(round(seconds / DT))
    for k in range(len(ys)):
        model.advance(x, 0.0, -applied, DT, NSUB, pk)
        ys[k] = x[0]
    return ys


@pytest.mark.parametrize('applied', [5.0, 20.0, -29.0, 0.999 * FS])
def test_a_sticking_piston_stays_still_below_the_breakaway(rough, applied):
    ys = _run(rough, applied, 1.0)
    # no pre-sliding in a switching model: the piston does not move at all, let alone 1 um
    assert np.max(np.abs(ys)) < 1e-6
    assert np.all(ys == 0.0)


def test_the_smooth_model_creeps_where_the_sticking_one_holds(rough):
    """tanh(v / v_r) holds a force F only while sliding at v ~ v_r atanh(F / F_s): 20 N of a 30 N
    peak creep at 0.8 mm/s, the defect the stick/slip model removes."""
    creep = _run(rough.replace(friction_model='smooth'), 20.0, 1.0)
    speed = (creep[-1] - creep[len(creep) // 2]) / 0.5
    expected = rough.friction_smoothing_velocity * math.atanh(20.0 / FS)
    assert speed == pytest.approx(expected, rel=0.05)


@pytest.mark.parametrize('sign', [1.0, -1.0])
def test_above_the_breakaway_it_breaks_away(rough, sign):
    ys = _run(rough, sign * 1.01 * FS, 0.2)
    assert sign * ys[-1] > 1e-3         # past the peak friction drops to F_c: it slides away
    # without a Stribeck peak the breakaway is the Coulomb level; 0.1 N above it the piston slides
    # until the air spring (210 N/m) has taken the 0.1 N: about 0.48 mm
    coulomb = rough.replace(static_friction=0.0)
    assert np.all(_run(coulomb, sign * 0.99 * FC, 0.5) == 0.0)
    moved = sign * _run(coulomb, sign * 1.01 * FC, 1.0)[-1]
    assert 0.3e-3 < moved < 0.5e-3


def test_a_sliding_piston_comes_to_rest_and_stays(rough):
    """A piston thrown at 50 mm/s with no applied force slides, stops on its friction and stays
    exactly where it stopped."""
    ys = _run(rough, 0.0, 1.0, v0=0.05)
    stop = ys[len(ys) // 2]
    assert 1e-5 < stop < 1e-3           # it slid
    assert np.all(ys[len(ys) // 2:] == stop)


@pytest.mark.parametrize('v', [-0.3, -0.01, -2.5e-4, 2.5e-4, 1e-3, 0.005, 0.01, 0.02, 0.3])
def test_sliding_friction_follows_the_stribeck_curve(rough, v):
    """Sliding (|v| >= the stick band), friction is f v + (F_c + (F_s - F_c) exp(-(v/v_s)^2)) sgn v:
    read from the acceleration, F_f = F_a - M dv/dt, at any applied force."""
    for applied in (0.0, 12.0, -45.0):
        x = np.asarray(equilibrium_state(rough, 0.0), float).copy()
        x[1] = v
        d = model.derivative(x, 0.0, -applied, model.pack_params(rough))
        ff = applied - rough.load_mass * d[1]
        curve = (rough.viscous_friction * v
                 + math.copysign(FC + (FS - FC) * math.exp(-(v / rough.stribeck_velocity) ** 2), v))
        assert ff == pytest.approx(curve, rel=1e-12, abs=1e-9)


def test_inside_the_stick_band_friction_holds_the_applied_force(rough):
    x = np.asarray(equilibrium_state(rough, 0.0), float).copy()
    pk = model.pack_params(rough)
    for v in (0.0, 0.5 * rough.stick_velocity, -0.9 * rough.stick_velocity):
        x[1] = v
        for applied, accel in ((20.0, 0.0), (-29.0, 0.0), (40.0, (40.0 - FS) / rough.load_mass),
                               (-50.0, (-50.0 + FS) / rough.load_mass)):
            assert model.derivative(x, 0.0, -applied, pk)[1] == pytest.approx(accel, abs=1e-12)


# sha256 (first 16 hex digits) of the trajectory below, made by the plant before the stick/slip
# model existed (commit 9315be6): a plant without Coulomb/Stribeck friction is the same bit for bit.
_FRICTIONLESS = {('linear', 0.0): 'c2d77490d8b0b040', ('linear', 2e-3): 'dd583331249ba56f',
                 ('orifice', 0.0): '6b7b301266aea3bf', ('orifice', 2e-3): '2d7be2fa8abe0ea4'}


@pytest.mark.parametrize(('valve', 'tau'), list(_FRICTIONLESS))
@pytest.mark.parametrize('friction_model', ['stick', 'smooth'])
def test_the_frictionless_plant_is_unchanged_bit_for_bit(nominal, valve, tau, friction_model):
    p = nominal.replace(valve_model=valve, valve_time_constant=tau, friction_model=friction_model)
    pk = model.pack_params(p)
    x = np.asarray(equilibrium_state(p, 0.0), float).copy()
    traj = np.empty((2000, 5))
    for k in range(2000):
        u = 4.0 * math.sin(0.004 * k) + (3.0 if (k // 300) % 2 else -2.0)
        model.advance(x, u, 0.0 if k < 1000 else 150.0, DT, NSUB, pk)
        traj[k] = x
    assert hashlib.sha256(traj.tobytes()).hexdigest()[:16] == _FRICTIONLESS[(valve, tau)]


def test_an_unknown_friction_model_is_refused(nominal):
    with pytest.raises(ParameterError, match=r"friction_model: 'lugre' is not one of \('stick', 'smooth'\)"):
        nominal.replace(friction_model='lugre')
    with pytest.raises(ParameterError, match='stick_velocity'):
        nominal.replace(stick_velocity=0.0)
