"""`pneuservo-design qft` and `compare` end to end, on a reduced design.yaml (fewer plants and
frequencies, a small swarm): the written controller is a controller file the law runs, the check
mode judges any controller file, bad input exits 2 naming the value."""
from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from pneuservo_design.cli.design import main
from pneuservo_design.design_config import default_design_path
from pneuservo_sim.loop.controller_file import load_controller
from pneuservo_sim.loop.law import TwoDofLaw


@pytest.fixture(scope='module')
def design(tmp_path_factory):
    doc = yaml.safe_load(default_design_path().read_text())
    for case in doc['cases'].values():
        case['qft'].update(samples=50, stability_points=20, phase_step_deg=2.0, pso={'swarm': 12, 'iterations': 15})
    p = tmp_path_factory.mktemp('qft') / 'design.yaml'
    p.write_text(yaml.safe_dump(doc))
    return p


@pytest.mark.slow
def test_qft_writes_a_controller_file_the_law_runs_and_the_bounds_json(design, tmp_path, capsys):
    out, bj = tmp_path / 'qft_small.yaml', tmp_path / 'b.json'
    assert main(['--design', str(design), 'qft', '--case', 'small', '--seed', '1', '--workers', '1', '--out', str(tmp_path),
                 '--bounds-json', str(bj), '--report', str(tmp_path / 'rep'), '--no-progress']) == 0
    text = capsys.readouterr().out
    assert 'Table 3 (standard QFT)' in text and 'closed loop stable for' in text
    spec = load_controller(str(out))
    assert spec.case == 'small' and spec.design.method == 'standard QFT'
    law = TwoDofLaw(spec, 1000.0)
    u = [law.step(0.01, 0.0) for _ in range(5)]
    assert all(np.isfinite(u)) and u[0] > 0                 # a setpoint above the piston drives it up
    for name in ('templates', 'bounds', 'tracking', 'steps'):
        png = tmp_path / 'rep' / f'{name}.png'
        assert png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and f'({name}.png)' in (tmp_path / 'rep' / 'report.md').read_text()
    doc = json.loads(bj.read_text())
    assert doc['case'] == 'small' and len(doc['frequencies']) > 20
    # the check mode on the file just written: its own bounds are met
    assert main(['--design', str(design), 'qft', '--check', str(out), '--no-progress']) == 0
    assert 'stability met' in capsys.readouterr().out


def test_qft_check_flags_a_controller_outside_the_bounds(design, tmp_path, capsys):
    bad = tmp_path / 'hot.yaml'
    with open(load_controller('paper_small').path) as f:
        spec = yaml.safe_load(f)
    spec['K'] = {'num': [50.0], 'den': [1.0]}               # far too much gain for |T| <= M_s
    bad.write_text(yaml.safe_dump(spec))
    assert main(['--design', str(design), 'qft', '--check', str(bad), '--no-progress']) == 1
    assert 'stability NOT met' in capsys.readouterr().out


@pytest.mark.parametrize('argv, words', [
    (['qft'], 'give --case small|wide'),
    (['qft', '--check', 'no_such_controller'], 'no_such_controller'),
    (['qft', '--case', 'small', '--workers', '0'], "--workers: '0'"),
    (['qft', '--case', 'small', '--seed', '-1'], "--seed: '-1'"),
])
def test_bad_input_exits_2_naming_the_value(argv, words, capsys):
    try:
        rc = main(argv)
    except SystemExit as exc:                 # argparse's own refusals (argument types): exit 2 too
        rc = exc.code
    assert rc == 2
    assert words in capsys.readouterr().err
