from __future__ import annotations

import pytest
from pneuservo_sim.loop.controller_file import WEIGHT_KEYS, DesignBlock, load_controller
from pneuservo_sim.loop.errors import ControllerConfigError

from test.conftest import ROOT

GOOD = """case: small
sensor_gain: 400.0
K: {num: [1.0, 2.0], den: [1.0, 3.0, 2.0]}
F: {num: [1.0], den: [0.1, 1.0]}
"""


def _w(tmp_path, text):
    p = tmp_path / 'c.yaml'
    p.write_text(text)
    return p


@pytest.mark.parametrize('name, order, case, eqs', [('paper_small', 3, 'small', ('eq 36', 'eq 37')),
                                                    ('paper_wide', 5, 'wide', ('eq 38', 'eq 39'))])
def test_paper_controllers_load(name, order, case, eqs):
    c = load_controller(name)
    assert c.K.order == order and c.case == case and c.sensor_gain == 400.0
    assert (c.source['K'], c.source['F']) == eqs
    assert c.F.dc_gain() == 1.0


@pytest.mark.parametrize('change, words', [
    (('K: {num: [1.0, 2.0], den: [1.0, 3.0, 2.0]}', 'K: {num: [1.0, 2.0, 3.0], den: [1.0, 3.0]}'), ['improper']),
    (('F: {num: [1.0], den: [0.1, 1.0]}', 'F: {num: [1.0], den: [0.1, -1.0]}'), ['F', 'unstable']),
    (('K: {num: [1.0, 2.0], den: [1.0, 3.0, 2.0]}', 'K: {num: [1.0, 2.0], den: [1.0, -3.0, 2.0]}'), ['K', 'unstable']),
    (('num: [1.0, 2.0]', 'num: [1.0, two]'), ["'two'", 'finite number']),
    (('case: small', 'case: my case'), ["'my case'", 'design case name']),
    (('sensor_gain: 400.0', 'sensor_gain: -4.0'), ['sensor_gain', '-4.0']),
    (('sensor_gain: 400.0\n', ''), ['missing', 'sensor_gain']),
    (('F: {num: [1.0], den: [0.1, 1.0]}', 'F: [1.0, 2.0]'), ['F', 'num']),
])
def test_bad_controller_files(tmp_path, change, words):
    old, new = change
    with pytest.raises(ControllerConfigError) as exc:
        load_controller(_w(tmp_path, GOOD.replace(old, new)))
    for w in words:
        assert w in str(exc.value)


def test_integrator_in_k_is_allowed(tmp_path):
    c = load_controller(_w(tmp_path, GOOD.replace('den: [1.0, 3.0, 2.0]', 'den: [1.0, 3.0, 0.0]')))
    assert c.K.order == 2


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(ControllerConfigError, match='nothere'):
        load_controller(tmp_path / 'nothere.yaml')
    with pytest.raises(ControllerConfigError, match='YAML'):
        load_controller(_w(tmp_path, 'case: [small\n'))


def test_a_rest_band_needs_version_3_and_a_length(tmp_path):
    c = load_controller(_w(tmp_path, 'version: 3\n' + GOOD + 'rest_band_m: 1.5e-4\n'))
    assert c.rest_band_m == 1.5e-4 and c.version == 3 and 'rest_band_m' not in c.extra
    assert load_controller(_w(tmp_path, GOOD)).rest_band_m == 0.0
    with pytest.raises(ControllerConfigError, match='rest_band_m: needs version: 3'):
        load_controller(_w(tmp_path, 'version: 2\n' + GOOD + 'rest_band_m: 1.5e-4\n'))
    with pytest.raises(ControllerConfigError, match='rest_band_m.*-0.001'):
        load_controller(_w(tmp_path, 'version: 3\n' + GOOD + 'rest_band_m: -0.001\n'))


def test_the_design_block_is_one_typed_record():
    """What the design left in a file is read once: the method, the weights, the certifying W_m,
    the verification (position law) or the certificate (pressure feedback); the rest as written."""
    small, qft, pressure = load_controller('small'), load_controller('qft_small'), load_controller('small_pressure')
    assert small.design.method == 'H-infinity/QFT' and set(small.design.weights) == set(WEIGHT_KEYS)
    assert len(small.design.wm[0]) == len(small.design.wm[1]) == 3 and small.design.wm_certificate > 0
    assert 'robust_stability' in small.design.verification and 'provenance' in small.design.other
    assert qft.design.method == 'standard QFT' and qft.design.weights is None
    assert pressure.design.certificate['certified'] is True and pressure.design.verification is None
    assert load_controller('paper_small').design == DesignBlock()


@pytest.mark.parametrize('block, words', [
    ('design: {weights: {beta: 1.0}}', ['design.weights', "missing key 'a'"]),
    ('design: {weights: {beta: -1, a: 1, wc: 1, zeta1: 1, zeta2: 1, wbc: 1, Mu: 1}}', ['design.weights', 'beta']),
    ('design: {wm: {num: one, den: [1.0]}}', ['design.wm.num']),
    ('design: {method: 3}', ['design.method = 3']),
    ('design: {verification: [1, 2]}', ['design.verification']),
    ('design: {cascade: {inner_pressure_gain_v_per_pa: -2.0e-6}}', ['design.cascade', 'inner_pressure_gain_v_per_pa',
                                                                     '-2e-06']),
])
def test_a_bad_design_block_is_refused_naming_the_key(tmp_path, block, words):
    text = (ROOT / 'config' / 'controllers' / 'paper_small.yaml').read_text() + '\n' + block + '\n'
    with pytest.raises(ControllerConfigError) as e:
        load_controller(_w(tmp_path, text))
    assert all(w in str(e.value) for w in words), str(e.value)


def test_a_cascades_inner_gain_is_read_once_into_the_design_record(tmp_path):
    text = (ROOT / 'config' / 'controllers' / 'paper_small.yaml').read_text()
    plain = load_controller(_w(tmp_path, text)).design
    cascade = load_controller(_w(tmp_path, text + '\ndesign: {cascade: {inner_pressure_gain_v_per_pa: 8.5e-6}}\n')).design
    assert plain.inner_pressure_gain == 0.0 and cascade.inner_pressure_gain == 8.5e-6
    assert cascade.other['cascade'] == {'inner_pressure_gain_v_per_pa': 8.5e-6}
