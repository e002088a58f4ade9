"""The cascade: the static pressure feedback the outer law is designed through, the two-sided gain
margin of its conditionally stable pressure loop, the corner choice and the whole design on a
small search."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from pneuservo_design.controller_doc import controller_document
from pneuservo_design.design_config import DesignCase
from pneuservo_design.freq import margins
from pneuservo_design.pressure.cascade import cascade_gain, choose_corner, outer_case
from pneuservo_design.pressure.certificate import certify
from pneuservo_design.pressure.loop import TwoLoopPlants, _ss
from pneuservo_design.project import load_project
from pneuservo_sim.loop.controller_file import TransferFunctionSpec

from test.conftest import ROOT


@pytest.fixture(scope='module')
def cyl50():
    p = load_project(ROOT / 'examples' / 'cyl50x200')
    return p, DesignCase(p.design, p.design.case(p.specs.case))


def test_the_damped_set_is_the_position_path_with_the_static_pressure_loop_closed(cyl50):
    _, ctx = cyl50
    g = cascade_gain(ctx.plants)
    w = np.geomspace(0.1, 1e3, 200)
    two = TwoLoopPlants.from_params(ctx.plants.params)
    closed = ctx.plants.sensor_gain * two.position_response(w) / (1.0 + g * two.pressure_response(w))
    assert np.allclose(ctx.plants.with_pressure_feedback(g).response(w), closed, rtol=1e-9, atol=0.0)
    assert DesignCase(ctx.design, ctx.case, inner_pressure_gain=g).plants.a1 == pytest.approx(
        ctx.plants.with_pressure_feedback(g).a1, rel=1e-15)
    assert ctx.plants.with_pressure_feedback(0.0) is ctx.plants
    with pytest.raises(ValueError, match='-1'):
        ctx.plants.with_pressure_feedback(-1.0)


def test_the_gain_puts_the_nominal_leak_at_the_lowest_resonance_and_damps_every_plant(cyl50):
    _, ctx = cyl50
    p = ctx.plants
    g = cascade_gain(p)
    kq0 = 2 * (q := p.params[0]).polytropic_exponent * q.gas_constant * q.temperature * q.valve_gain / q.volume_mid
    assert g * kq0 == pytest.approx(np.sqrt(p.a0).min(), rel=1e-12)
    d = p.with_pressure_feedback(g)
    zeta, zeta_d = p.a1 / (2 * np.sqrt(p.a0)), d.a1 / (2 * np.sqrt(d.a0))
    assert np.all(zeta_d > zeta) and zeta_d.min() > 5 * zeta.min()
    assert np.all(d.b0 / d.a0 < p.b0 / p.a0)        # the leak costs velocity gain, never adds it


def test_the_two_sided_gain_margin_reads_a_conditionally_stable_crossing_as_a_margin_down():
    w = np.geomspace(0.01, 100, 4000)
    s = 1j * w
    low = 2.0 / (s + 1) ** 3                         # crosses -180 deg at sqrt(3) rad/s with |L| = 1/4
    for k in (1.0, 8.0):                             # 8x: |L| = 2 at the crossing
        signed, both = margins(w, k * low).gm_db[0], margins(w, k * low, two_sided=True).gm_db[0]
        expect = 20 * np.log10(4.0 / k)
        assert signed == pytest.approx(expect, abs=1e-3) and both == pytest.approx(abs(expect), abs=1e-3)


def test_a_static_block_has_no_states():
    a, b, c, d = _ss(TransferFunctionSpec((3.0,), (2.0,)))
    assert a.shape == (0, 0) and b.shape == (0, 1) and c.shape == (1, 0) and d[0, 0] == 1.5


def test_the_outer_case_asks_more_margin_and_nothing_else(cyl50):
    _, ctx = cyl50
    c = outer_case(ctx.case)
    assert c.constraints['gm_db'] > ctx.case.constraints['gm_db'] and c.constraints['pm_deg'] > ctx.case.constraints['pm_deg']
    rest = {k: v for k, v in c.constraints.items() if k not in ('gm_db', 'pm_deg')}
    assert rest == {k: v for k, v in ctx.case.constraints.items() if k not in ('gm_db', 'pm_deg')}
    assert dataclasses.replace(c, constraints=ctx.case.constraints) == ctx.case


@pytest.mark.xdist_group('small_cascade')   # one small_cascade per run, on one worker
def test_a_small_cascade_design_is_the_law_it_certifies(small_cascade):
    """On a tiny search: H is g s/(s + w_h) with the corner choose_corner picks from the corners
    tried, K is the outer design's, which saw the damped set, and the certificate is that of the
    law as returned."""
    _, ctx, s, casc = small_cascade
    assert casc.outer.inner_pressure_gain == casc.gain == cascade_gain(ctx.plants)
    assert casc.law.H == casc.chosen.h and casc.law.H.num[0] == pytest.approx(casc.gain, rel=1e-12)
    assert casc.chosen is choose_corner(casc.found, s) and len(casc.found) == s.points
    outer = controller_document(casc.outer, casc.law.sensor_gain)
    assert casc.law.K.num == tuple(outer['K']['num']) and casc.law.K.den == tuple(outer['K']['den'])
    # the corner: among those with both loops' margins, the least worst-case recovery
    ok = [c for c in casc.found if c.evaluation.stable and all(c.evaluation.worst[k] >= v for k, v in s.margins.items())]
    if ok:
        assert casc.chosen.evaluation.worst['load_recovery_s'] == min(c.evaluation.worst['load_recovery_s'] for c in ok)
    again = certify(ctx, casc.law, s, samples=0)
    assert again.worst == casc.certificate.worst
