"""The floors a cylinder puts under its specs: the valve's flow against the rise time, and the load
recovery any certified single-loop law leaves (limits)."""
from __future__ import annotations

import dataclasses

import pytest
from pneuservo_design.design_config import DesignCase
from pneuservo_design.project import load_project
from pneuservo_design.verify.floors import cylinder_floors, valve_rise_floor
from pneuservo_design.verify.limits import recovery_bound, recovery_bound_any_nominal

from test.conftest import ROOT


@pytest.fixture(scope='module')
def cyl50():
    p = load_project(ROOT / 'examples' / 'cyl50x200')
    return p, DesignCase(p.design, p.design.case('cyl50'))


def test_the_valve_floor_is_the_slowest_pistons_saturated_speed(cyl50):
    _, ctx = cyl50
    t, v = valve_rise_floor(ctx.plants, 0.01)
    # eq 13's steady speed: u K R T / (A P_i), least K and most P_i of the grid
    slow = min(ctx.plants.params, key=lambda q: q.valve_gain / q.chamber_pressure)
    expect = slow.valve_limit * slow.valve_gain * slow.gas_constant * slow.temperature / (
        slow.piston_area * slow.chamber_pressure)
    assert v == pytest.approx(expect, rel=1e-12) and t == pytest.approx(0.009 / expect, rel=1e-12)
    assert valve_rise_floor(ctx.plants, 0.02)[0] == pytest.approx(2 * t, rel=1e-12)


def test_a_spec_below_a_floor_is_unreachable_and_says_so_with_the_number(cyl50):
    p, ctx = cyl50
    load = {f.spec: f for f in cylinder_floors(ctx, p.specs)}['load.recovery_s']
    b = recovery_bound(ctx.plants, p.specs.load.force_n, p.specs.load.band_m).worst_s
    best = min(b, recovery_bound_any_nominal(ctx.plants, p.specs.load.force_n, p.specs.load.band_m)[0])
    assert load.floor == best and load.reachable is (best <= p.specs.load.recovery_s)
    tight = dataclasses.replace(p.specs, load=dataclasses.replace(p.specs.load, recovery_s=0.5 * best))
    load = {f.spec: f for f in cylinder_floors(ctx, tight)}['load.recovery_s']
    assert not load.reachable and f'{best:.3g} s' in load.text
    fast = dataclasses.replace(p.specs, rows={**p.specs.rows, 'rise_time_s': 1e-3})
    rise = {f.spec: f for f in cylinder_floors(ctx, fast)}['rise_time_s']
    assert not rise.reachable and rise.floor > 1e-3
