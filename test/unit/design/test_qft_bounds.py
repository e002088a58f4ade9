"""Standard QFT bounds: the quadratic-inequality bounds of each spec kind
agree with a brute-force evaluation of every template point, on a textbook set and on the
pneumatic set."""
from __future__ import annotations

import math

import numpy as np
import pytest
from pneuservo_design.errors import DesignConfigError
from pneuservo_design.qft import bounds as qb
from pneuservo_design.specs.qft_settings import margin_ms

PHASES = np.arange(-360.0, 0.1, 10.0)
MAGS = np.arange(-40.0, 40.0, 0.02)


def _textbook(omega: float) -> tuple[np.ndarray, np.ndarray]:
    """k/(s(s+a)), k in [1, 10], a in [1, 5] (nominal k=1, a=1), and the load channel 1/(s+a)."""
    k, a = np.meshgrid(np.linspace(1, 10, 7), np.linspace(1, 5, 5))
    k, a = np.r_[1.0, k.ravel()], np.r_[1.0, a.ravel()]
    s = 1j * omega
    return k / (s * (s + a)), 1 / (s + a)


def _pneumatic(omega: float) -> tuple[np.ndarray, np.ndarray]:
    from pneuservo_design.design_config import DesignCase, load_design_config
    ps = DesignCase(load_design_config(), load_design_config().case('small')).plants
    p = ps.response(np.array([omega]))[:, 0]
    return p[:60], p[:60] / ps.sensor_gain            # a stand-in load channel of the same shape


def _agree(spec: qb.Spec) -> float:
    """The largest distance (dB) from a brute-force disagreement to an interval edge."""
    bounds = qb.forbidden(spec, PHASES)
    bad = qb.brute_force(spec, PHASES, MAGS)
    worst = 0.0
    for k, iv in enumerate(bounds):
        inside = np.zeros(MAGS.size, dtype=bool)
        edges = []
        for lo, hi in iv:
            lo_, hi_ = (-math.inf if lo is None else lo), (math.inf if hi is None else hi)
            inside |= (MAGS > lo_) & (MAGS < hi_)
            edges += [e for e in (lo, hi) if e is not None]
        wrong = MAGS[inside != bad[k]]
        for m in wrong:
            worst = max(worst, min((abs(m - e) for e in edges), default=math.inf))
    return worst


@pytest.mark.parametrize('plant_set', [_textbook, _pneumatic])
@pytest.mark.parametrize('omega', [0.5, 3.0, 20.0])
def test_every_spec_kind_agrees_with_brute_force_to_0_1_db(plant_set, omega):
    p, gd = plant_set(omega)
    specs = [qb.stability_spec(p, margin_ms(gm_db=6.0, pm_deg=45.0)), qb.sensitivity_spec(p, 2.0),
             qb.load_spec(p, gd, 2.0 * float(np.max(np.abs(gd)))), qb.effort_spec(p, 5.0 / abs(p[0]))]
    for spec in specs:
        assert qb.brute_force(spec, PHASES, MAGS).any(), spec.name      # a bound that forbids something
        assert _agree(spec) <= 0.1, spec.name
    combined = qb.combine(*(qb.forbidden(s, PHASES) for s in specs))
    any_bad = np.any([qb.brute_force(s, PHASES, MAGS) for s in specs], axis=0)
    for k, iv in enumerate(combined):                 # the intersection of the bounds: a union of forbidden sets
        inside = np.zeros(MAGS.size, dtype=bool)
        for lo, hi in iv:
            inside |= (MAGS > (-math.inf if lo is None else lo)) & (MAGS < (math.inf if hi is None else hi))
        assert np.mean(inside != any_bad[k]) < 0.01


def test_a_controller_that_violates_a_spec_is_flagged_and_one_that_meets_it_passes():
    p, _ = _textbook(1.0)
    spec = qb.stability_spec(p, 1.3)
    bounds = qb.forbidden(spec, [-180.0])[0]          # at -180 deg: the critical point's neighbourhood
    assert bounds and any(lo is not None and hi is not None for lo, hi in bounds)   # a closed band around 0 dB
    assert not spec.holds(np.array([1.0 * np.exp(1j * math.pi)]))[0]                # |L0| = 0 dB at -180: violates
    assert spec.holds(np.array([0.01 * np.exp(1j * math.pi)]))[0]                   # far below: meets it


def test_margins_give_the_textbook_ms():
    assert margin_ms(pm_deg=60.0) == pytest.approx(1.0)              # 2 asin(1/2) = 60 deg
    assert margin_ms(gm_db=20 * math.log10(2.0)) == pytest.approx(1.0)  # 1 + 1/M = 2


@pytest.mark.parametrize('call, words', [
    (lambda: qb.stability_spec(np.array([1 + 1j]), -1.2), 'stability M_s: expected a finite bound > 0, got -1.2'),
    (lambda: qb.sensitivity_spec(np.array([]), 2.0), 'template: expected a non-empty vector'),
    (lambda: margin_ms(gm_db=-3.0), 'gm_db: expected a gain margin > 0 dB, got -3.0'),
    (lambda: qb.load_spec(np.array([1j, 2j]), np.array([1.0]), 1.0), 'one value per template point (2)'),
    (lambda: qb.tracking_spec(np.array([1j, 2j]), -3.0), 'allowed spread of |T| > 0 dB (T_U above T_L), got -3.0'),
])
def test_bad_specs_name_the_value(call, words):
    with pytest.raises(DesignConfigError) as e:
        call()
    assert words in str(e.value)


def _tracking_agree(p: np.ndarray, spread: float) -> tuple[float, bool]:
    """Largest distance (dB) from an interval edge at which the tracking bound and the spread of
    |T_i| over *every* template point, evaluated directly, disagree."""
    spec = qb.tracking_spec(p, spread)
    bounds = qb.forbidden(spec, PHASES)
    l0 = 10 ** (MAGS[None, :] / 20) * np.exp(1j * np.radians(PHASES)[:, None])
    bad = qb.tracking_spread_db(p, l0) > spread
    worst = 0.0
    for k, iv in enumerate(bounds):
        inside = np.zeros(MAGS.size, dtype=bool)
        edges = []
        for lo, hi in iv:
            inside |= (MAGS > (-math.inf if lo is None else lo)) & (MAGS < (math.inf if hi is None else hi))
            edges += [e for e in (lo, hi) if e is not None]
        for m in MAGS[inside != bad[k]]:
            worst = max(worst, min((abs(m - e) for e in edges), default=math.inf))
    return worst, bool(bad.any())


@pytest.mark.parametrize('plant_set', [_textbook, _pneumatic])
@pytest.mark.parametrize('omega', [0.5, 3.0, 20.0])
def test_the_tracking_bound_agrees_with_the_spread_over_every_template_point(plant_set, omega):
    p, _ = plant_set(omega)
    for spread in (0.5, 3.0):
        worst, forbids = _tracking_agree(p, spread)
        assert forbids
        assert worst <= 0.1, (omega, spread, worst)


def test_the_tracking_bound_catches_a_spread_a_narrower_pair_set_would_miss():
    """Pairs with the nominal only (a common shortcut) miss the spread between two off-nominal plants
    when the nominal lies inside the template."""
    k, a = np.meshgrid(np.linspace(1, 10, 7), np.linspace(1, 5, 5))
    k, a = np.r_[5.0, k.ravel()], np.r_[3.0, a.ravel()]
    p = k / (3j * (3j + a))
    full = qb.tracking_spec(p, 1.0)
    nominal_only = qb.tracking_spec(p, 1.0, points=(np.array([0]), np.arange(p.size)))
    l0 = 10 ** (MAGS / 20) * np.exp(1j * math.radians(-150.0))
    spread = qb.tracking_spread_db(p, l0)
    truth = spread > 1.0
    # the bound (roots of quadratics) and the brute-force spread are two algorithms: they may
    # disagree only on a grid point that lies on the boundary to rounding (1e-9 dB); the shortcut
    # misses points well inside the forbidden region
    wrong = (~full.holds(l0)) != truth
    assert np.all(np.abs(spread[wrong] - 1.0) < 1e-9), spread[wrong]
    missed = (~nominal_only.holds(l0)) != truth
    assert np.any(np.abs(spread[missed] - 1.0) > 1e-3)


def test_each_spec_kind_flags_a_loop_that_violates_it_and_passes_one_that_meets_it():
    """On the textbook set at 3 rad/s: a loop far above the template (|L0| = 60 dB) and one far
    below (-60 dB) meet or violate each spec as its closed-loop function says they must."""
    p, gd = _textbook(3.0)
    high, low = np.array([1e3 * np.exp(-2.5j)]), np.array([1e-3 * np.exp(-2.5j)])
    near = np.array([1.0 * np.exp(1j * math.pi)])                     # L0 = -1: on the critical point
    cases = [  # spec, a loop that meets it, one that violates it
        (qb.stability_spec(p, 1.2), low, near),                       # |T| = |L| small / |T| huge
        (qb.sensitivity_spec(p, 2.0), high, near),                    # |S| = 1/|L| small / huge
        (qb.load_spec(p, gd, 0.5 * float(np.abs(gd).max())), high, low),   # |G_d S|: rejected / |G_d|
        (qb.effort_spec(p, 1.0), low, high),                          # |K S| = |L0/P0| / about 1/|P|
        (qb.tracking_spec(p, 0.5), high, low),                        # spread ~0 / spread of |g| in dB
    ]
    for spec, good, bad in cases:
        assert spec.holds(good)[0], spec.name
        assert not spec.holds(bad)[0], spec.name
