"""Monte Carlo samples: sample i is a function of the seed and i alone (any chunking), inside its
ranges, mass log-uniform, valve models mixed; bad configs name the value."""
from __future__ import annotations

import math

import numpy as np
import pytest
from pneuservo_sim.errors import ConfigError
from pneuservo_sim.montecarlo.sampling import LHS_BLOCK, Sampler, load_montecarlo_config, parse_montecarlo_config
from pneuservo_sim.plant_config import load_plant_config
from pneuservo_sim.uncertainty import uncertainty_set


@pytest.fixture(scope='module')
def uset():
    return uncertainty_set(load_plant_config(), 'wide')


@pytest.mark.parametrize('sampler', ['sobol', 'lhs'])
def test_sample_i_is_the_same_whatever_the_chunking(uset, sampler):
    cfg = parse_montecarlo_config({**_doc(), 'sampler': sampler})
    s = Sampler(uset, cfg, seed=7)
    start = LHS_BLOCK - 40                                   # the LHS pieces straddle a block boundary
    whole = s.params(start, 100)
    pieces = s.params(start, 13) + s.params(start + 13, 50) + s.params(start + 63, 37)
    assert whole == pieces
    assert s.params(start + 55, 1) == [whole[55]]            # a replay of one sample
    again = Sampler(uset, cfg, seed=7).params(start, 100)
    assert again == whole
    other = Sampler(uset, cfg, seed=8).params(start, 100)
    assert other != whole


@pytest.mark.parametrize('sampler', ['sobol', 'lhs'])
def test_coordinates_drawn_once_for_a_run_are_each_chunks_own(uset, sampler):
    """The driver draws samples 0 .. N - 1 at once and hands each task its rows: the same numbers,
    bit for bit, as the task's own draw."""
    s = Sampler(uset, parse_montecarlo_config({**_doc(), 'sampler': sampler}), seed=3)
    n = LHS_BLOCK + 77
    whole = s.unit(0, n)
    for start, count in ((0, 5), (LHS_BLOCK - 3, 9), (n - 11, 11)):
        assert np.array_equal(whole[start:start + count], s.unit(start, count))
        assert s.draw(start, count, whole[start:start + count])[2] == s.params(start, count)
    with pytest.raises(ConfigError, match=r'shape \(4, .*expected \(5, '):
        s.draw(0, 5, whole[:4])


def test_samples_lie_in_their_ranges_mass_log_uniform_models_mixed(uset):
    cfg = load_montecarlo_config()
    s = Sampler(uset, cfg, seed=0)
    ps = s.params(0, 2048)
    lo_m, hi_m = uset.bounds['load_mass']
    masses = np.array([p.load_mass for p in ps])
    assert masses.min() >= lo_m and masses.max() <= hi_m
    assert abs(np.mean(masses < math.sqrt(lo_m * hi_m)) - 0.5) < 0.02      # log-uniform: half below the geometric mean
    for key, (lo, hi) in uset.bounds.items():
        v = np.array([getattr(p, key) for p in ps])
        assert v.min() >= lo and v.max() <= hi and v.max() - v.min() > 0.9 * (hi - lo), key
    ps_nom = uset.nominal.supply_pressure
    sp = np.array([p.supply_pressure for p in ps]) / ps_nom - 1
    assert sp.min() >= -0.1 - 1e-12 and sp.max() <= 0.1 + 1e-12 and sp.max() - sp.min() > 0.19
    assert all(p.static_friction >= p.coulomb_friction for p in ps)
    models = [p.valve_model for p in ps]
    assert abs(models.count('orifice') / len(models) - 0.5) < 0.02
    assert len({p.sensor_seed for p in ps}) == len(ps)                    # every sample its own noise


def _doc() -> dict:
    return {'sampler': 'sobol', 'valve_models': ['linear', 'orifice'], 'ranges': {'coulomb_friction': [0.0, 20.0]}}


@pytest.mark.parametrize('change, words', [
    ({'ranges': {'coulomb_friction': [20.0, 0.0]}}, 'coulomb_friction = [20.0, 0.0]: min 20.0 > max 0.0'),
    ({'ranges': {'spin_rate': [0, 1]}}, 'ranges.spin_rate: unknown parameter'),
    ({'ranges': {'coulomb_friction': [0, 'x']}}, "coulomb_friction = [0, 'x']: expected [min, max]"),
    ({'sampler': 'halton'}, 'halton'),
    ({'valve_models': ['linear', 'magic']}, "valve_models = ['linear', 'magic']"),
    ({'extra': 1}, "unknown key(s) ['extra']"),
    ({'friction_model': 'lugre'}, "friction_model: 'lugre' is not one of stick, smooth"),
    ({'boxes': {'default': {}}}, "box name 'default'"),
    ({'boxes': {'seals': {'coulomb_friction': [50.0, 0.0]}}}, 'boxes.seals.coulomb_friction = [50.0, 0.0]: min'),
    ({'boxes': {'seals': {'pressure_gain_a': [0.9, 1.1]}}, 'pressure_ranges': {'pressure_gain_a': [0.99, 1.01]}},
     "boxes.seals: ['pressure_gain_a'] also in pressure_ranges"),
])
def test_bad_configs_name_the_value(change, words):
    with pytest.raises(ConfigError) as e:
        parse_montecarlo_config({**_doc(), **change}, 'montecarlo.yaml')
    assert words in str(e.value)


def test_bad_seeds_and_chunks_name_the_value(uset):
    cfg = parse_montecarlo_config(_doc())
    with pytest.raises(ConfigError, match='seed -1'):
        Sampler(uset, cfg, seed=-1)
    with pytest.raises(ConfigError, match='samples 0, chunk 10'):
        Sampler(uset, cfg).indices(0, 10)
    assert Sampler(uset, cfg).indices(25, 10) == [(0, 10), (10, 10), (20, 5)]


@pytest.mark.parametrize('sampler', ['sobol', 'lhs'])
def test_a_pressure_run_has_the_plants_of_the_position_only_run(uset, sampler):
    """The transducers' ranges come from a sequence of their own: sample i's cylinder is the same
    in both runs, only its transducer gains and offsets are added, inside their ranges."""
    cfg = parse_montecarlo_config({**_doc(), 'sampler': sampler,
                                   'pressure_ranges': {'pressure_gain_a': [0.99, 1.01],
                                                       'pressure_offset_b': [-5.0e3, 5.0e3]}})
    plain, with_p = Sampler(uset, cfg, seed=5), Sampler(uset, cfg, seed=5, pressure=True)
    assert with_p.dims == plain.dims + 2
    a, b = plain.params(LHS_BLOCK - 20, 300), with_p.params(LHS_BLOCK - 20, 300)
    assert [q.replace(pressure_gain_a=1.0, pressure_offset_b=0.0) for q in b] == a
    gains = np.array([q.pressure_gain_a for q in b])
    offsets = np.array([q.pressure_offset_b for q in b])
    assert gains.min() >= 0.99 and gains.max() <= 1.01 and gains.max() - gains.min() > 0.018
    assert offsets.min() >= -5e3 and offsets.max() <= 5e3 and offsets.max() - offsets.min() > 9e3
    assert all(q.pressure_gain_a == 1.0 and q.pressure_offset_b == 0.0 for q in a)


def test_every_sample_has_the_configs_friction_model(uset):
    """Sticking friction is the default; the friction model is no dimension, so the same cylinders
    run with either model."""
    stick = Sampler(uset, load_montecarlo_config(), seed=0).params(0, 64)
    assert {p.friction_model for p in stick} == {'stick'}
    smooth = Sampler(uset, parse_montecarlo_config({**_doc(), 'friction_model': 'smooth'}), seed=0).params(0, 64)
    ref = Sampler(uset, parse_montecarlo_config(_doc()), seed=0).params(0, 64)
    assert [p.replace(friction_model='stick') for p in smooth] == ref


def test_a_named_box_rescales_the_default_boxs_cylinders(uset):
    """montecarlo.yaml's standard_seals box: sample i is the default box's cylinder i with its
    friction drawn from the wider ranges (the same unit coordinates), the rest unchanged."""
    cfg = load_montecarlo_config()
    seals = cfg.with_box('standard_seals')
    assert seals.box == 'standard_seals' and cfg.with_box(None) is cfg
    assert seals.ranges['coulomb_friction'] == (0.0, 50.0) and seals.ranges['static_friction'] == (0.0, 75.0)
    a, b = Sampler(uset, cfg, seed=0), Sampler(uset, seals, seed=0)
    assert np.array_equal(a.unit(0, 256), b.unit(0, 256))
    pa, pb = a.params(0, 256), b.params(0, 256)
    same = {'coulomb_friction': 0.0, 'static_friction': 0.0}
    assert [p.replace(**same) for p in pa] == [p.replace(**same) for p in pb]
    fa, fb = np.array([p.coulomb_friction for p in pa]), np.array([p.coulomb_friction for p in pb])
    assert np.allclose(fb, 2.5 * fa, rtol=1e-12) and fb.max() > 45.0
    with pytest.raises(ConfigError, match=r"box 'tight': not a box of .*'default' or one of \['standard_seals'\]"):
        cfg.with_box('tight')
