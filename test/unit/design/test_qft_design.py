"""Standard QFT design: the bounds of a case, the automatic loop shaping (every bound met, every
plant stable, the same seed the same K), the manual check and the bounds JSON schema."""
from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from pneuservo_design.design_config import DesignCase, load_design_config
from pneuservo_design.qft.case import case_bounds
from pneuservo_design.qft.design import check_against_bounds
from pneuservo_design.qft.shaping import shape_loop


@pytest.fixture(scope='module')
def small():
    d = load_design_config()
    ctx = DesignCase(d, d.case('small'))
    st = dataclasses.replace(d.case('small').qft, samples=100, stability_points=12, swarm=12, iterations=25)
    return ctx, st, case_bounds(ctx, st)


@pytest.mark.determinism
@pytest.mark.slow
def test_automatic_loop_shaping_meets_every_bound_and_stabilises_every_plant(small):
    """The same seed twice in one process gives the same K bit for bit: a seeded search is deterministic."""
    ctx, st, b = small
    r = shape_loop(b, st, seed=3)
    chk = check_against_bounds(b, r.num, r.den)
    assert chk['all_met'], chk['met']
    assert chk['robust_stable'] and chk['plants'] == len(ctx.plants) + 100
    again = shape_loop(b, st, seed=3)
    assert np.array_equal(r.x, again.x)                   # the same seed gives the same K
    other = shape_loop(b, st, seed=4)
    assert not np.array_equal(r.x, other.x)               # and the seed matters


def test_a_controller_that_violates_the_bounds_is_flagged(small):
    _, _, b = small
    hot = check_against_bounds(b, [50.0], [1.0])          # K = 50: far too much gain for |T| <= M_s
    assert not hot['met']['stability'] and not hot['all_met']
    cold = check_against_bounds(b, [1e-4], [1.0])         # K = 1e-4: no tracking at low frequency
    assert not cold['met']['tracking']


def test_the_bounds_json_has_the_readme_schema(small):
    _, st, b = small
    doc = json.loads(json.dumps(b.to_json(), allow_nan=False))
    assert doc['case'] == 'small' and doc['phase_deg'][0] == -360.0 and doc['phase_deg'][-1] == 0.0
    f0 = doc['frequencies'][0]
    assert set(f0) == {'omega', 'nominal', 'template', 'specs', 'combined_forbidden_db'}
    assert f0['template'][0] == f0['nominal'] and len(f0['template']) == len(b.templates.plants)
    assert 20 * math.log10(math.hypot(*f0['nominal'])) == pytest.approx(
        20 * math.log10(abs(b.templates.plants[0, 0])))
    assert f0['specs']['stability']['value_db'] == pytest.approx(20 * math.log10(st.ms))
    for fr in doc['frequencies']:
        assert len(fr['combined_forbidden_db']) == len(doc['phase_deg'])
        for spec in fr['specs'].values():
            for iv in spec['forbidden_db']:
                for lo, hi in iv:
                    assert lo is None or hi is None or lo < hi
