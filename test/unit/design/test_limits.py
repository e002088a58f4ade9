"""The load-recovery limit robust stability leaves (pneuservo_design/limits.py)."""
from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_design.design_config import DesignCase, load_design_config
from pneuservo_design.hinf.refine import load_recovery
from pneuservo_design.verify.limits import recovery_bound, recovery_bound_any_nominal
from pneuservo_sim.loop.controller_file import load_controller


@pytest.fixture(scope='module')
def cases():
    d = load_design_config()
    return {c: DesignCase(d, d.case(c)) for c in ('small', 'wide')}


def _masses(ctx):
    return np.array([p.load_mass for p in ctx.plants.params])


def test_a_certified_controller_can_at_most_double_the_damping_of_a_heavy_resonance(cases):
    ctx = cases['wide']
    b = recovery_bound(ctx.plants, 100.0, 2e-4)
    heavy = _masses(ctx) >= 20
    ratio = b.max_extra_rate[heavy] / b.natural_rate[heavy]
    assert np.all(ratio > 0.3) and np.all(ratio < 1.1) and ratio.max() > 0.95
    # static deflection of the air spring, A = F V_o / (2 n A_p^2 P_i): the same for every mass
    assert b.amplitude_m.max() == pytest.approx(b.amplitude_m[_masses(ctx) == 100].max())
    assert b.worst_s > 1.3 > recovery_bound(cases['small'].plants, 100.0, 2e-4).worst_s


def test_the_estimate_grows_with_mass_and_with_a_narrower_band(cases):
    ctx = cases['wide']
    m = _masses(ctx)
    wide = recovery_bound(ctx.plants, 100.0, 2e-4).recovery_s
    by_mass = [wide[m == v].max() for v in sorted(set(m))]
    assert all(a < b for a, b in zip(by_mass, by_mass[1:]))
    assert np.all(recovery_bound(ctx.plants, 100.0, 1e-4).recovery_s >= wide)
    assert np.all(recovery_bound(ctx.plants, 1e-3, 2e-4).recovery_s == 0.0)    # never leaves the band


@pytest.mark.parametrize('case', ['small', 'wide'])
def test_no_committed_controller_recovers_faster_than_the_estimate(cases, case):
    ctx = cases[case]
    spec = load_controller(case)
    k = control.tf(spec.K.num, spec.K.den)
    rec, _ = load_recovery(ctx, k, 100.0, 2e-4, 1e-3)
    bound = recovery_bound(ctx.plants, 100.0, 2e-4).recovery_s
    assert np.all(rec >= 0.9 * bound)                     # first-order estimate: 10 % slack
    heavy = _masses(ctx) == _masses(ctx).max()
    assert np.all(rec[heavy] >= 0.9 * bound[heavy]) and bound[heavy].max() > 0


def test_no_nominal_of_the_wide_grid_brings_the_goal_within_reach(cases):
    s, i = recovery_bound_any_nominal(cases['wide'].plants, 100.0, 2e-4)
    assert s > 1.3 and s <= recovery_bound(cases['wide'].plants, 100.0, 2e-4).worst_s
    assert 0 <= i < len(cases['wide'].plants)
