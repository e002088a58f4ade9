from __future__ import annotations

import json

import pytest
from pneuservo_design.controller_io import load_controller
from pneuservo_design.design_cli import main

KEYS = {'rise_time_s', 'rise_time_10_90_s', 'settling_time_s', 'overshoot_pct', 'gm_db', 'pm_deg', 'order'}


def _schema(doc: dict) -> None:
    assert KEYS <= set(doc['nominal']) and KEYS <= set(doc['worst'])
    assert isinstance(doc['plants'], int) and doc['plants'] > 0
    assert isinstance(doc['robust_stability']['wm_t_inf'], float)
    assert isinstance(doc['bounds']['freq_ok'], bool) and isinstance(doc['bounds']['time_ok'], bool)


def test_verify_paper_prints_table3_and_writes_the_schema(tmp_path, capsys):
    out = tmp_path / 'v.json'
    assert main(['verify-paper', '--json', str(out)]) == 0
    text = capsys.readouterr().out
    assert 'Table 3' in text and 'time domain:      NOT met' in text and 'why they differ' in text
    doc = json.loads(out.read_text())
    for case, n in (('small', 96), ('wide', 112)):
        _schema(doc[case])
        assert doc[case]['plants'] == n
        assert doc[case]['bounds']['time_ok'] is False
        assert doc[case]['nominal']['order'] == {'small': 3, 'wide': 5}[case]
    assert doc['wide']['bound_dc_gains']['T_L']['printed'] == pytest.approx(0.1, rel=1e-3)


def test_reduced_synthesis_writes_a_loadable_controller(tmp_path, capsys):
    y, j = tmp_path / 'c.yaml', tmp_path / 'c.json'
    rc = main(['synthesize', '--case', 'small', '--seed', '1', '--swarm', '4', '--iterations', '2', '--workers', '1',
               '--tradeoff', '1', '--out', str(y), '--json', str(j), '--no-progress'])
    assert rc == 0
    spec = load_controller(str(y))
    assert spec.case == 'small' and spec.K.order <= 3 and spec.sensor_gain == 400.0
    design = spec.extra['design']
    assert design['provenance']['seed'] == 1 and set(design['weights']) >= {'beta', 'Mu'}
    assert design['wm']['certificate'] >= 0 and design['gamma'] > 0
    doc = json.loads(j.read_text())
    _schema(doc['small'])
    assert 'trade-off' in capsys.readouterr().out
    # same seed, same controller
    y2 = tmp_path / 'c2.yaml'
    assert main(['synthesize', '--case', 'small', '--seed', '1', '--swarm', '4', '--iterations', '2', '--workers', '1',
                 '--tradeoff', '0', '--out', str(y2), '--no-progress']) == 0
    assert load_controller(str(y2)).K == spec.K


@pytest.mark.parametrize('argv, code, word', [
    (['synthesize', '--case', 'small', '--iterations', '0'], 2, '--iterations'),
    (['--design', '/nonexistent/design.yaml', 'verify-paper'], 2, 'design.yaml'),
    (['report', '--controller', 'nope', '--out', 'x'], 2, 'nope'),
])
def test_bad_input_exits_2_with_a_message(argv, code, word, capsys):
    assert main(argv) == code
    assert word in capsys.readouterr().err


def test_unknown_case_is_an_argparse_error(capsys):
    with pytest.raises(SystemExit) as exc:
        main(['synthesize', '--case', 'medium'])
    assert exc.value.code == 2 and 'medium' in capsys.readouterr().err


def test_report_writes_plots_and_markdown(tmp_path):
    assert main(['report', '--controller', 'paper_small', '--out', str(tmp_path)]) == 0
    for name in ('bode', 'sensitivity', 'weighted', 'steps', 'nichols'):
        png = tmp_path / f'{name}.png'
        assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b'\x89PNG'
        assert f'({name}.png)' in (tmp_path / 'report.md').read_text()
