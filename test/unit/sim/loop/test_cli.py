from __future__ import annotations

import json

import pytest
from pneuservo_sim.loop.cli import main


def test_closed_loop_cli_writes_metrics(tmp_path, capsys):
    out = tmp_path / 'm.json'
    csv = tmp_path / 'ts.csv'
    rc = main(['closed-loop', '--controller', 'paper_small', '--load-mass', '2.0', '--step', '0.005',
               '--duration', '1.5', '--json', str(out), '--csv', str(csv)])
    assert rc == 0
    r = json.loads(out.read_text())
    assert r['load_mass_kg'] == 2.0 and r['case'] == 'small'
    m = r['metrics']
    assert 0.2 < m['rise_time_s'] < 0.4 and m['rise_time_10_90_s'] < m['rise_time_s']
    assert m['overshoot_pct'] < 1.0 and abs(m['steady_state_error']) < 1e-4
    assert m['position_max_m'] <= 0.025
    lines = csv.read_text().splitlines()
    assert lines[0].startswith('t,setpoint,position') and len(lines) == 1501


@pytest.mark.parametrize('args, words', [
    (['--controller', 'nope'], ['nope']),
    (['--controller', 'paper_small', '--step', '0.1'], ['--step', '0.1']),
    (['--controller', 'paper_small', '--load-mass', '-3'], ['load_mass', '-3']),
    (['--controller', 'paper_small', '--duration', '0'], ['duration']),
])
def test_closed_loop_cli_errors(capsys, args, words):
    assert main(['closed-loop', *args]) == 2
    err = capsys.readouterr().err
    for w in words:
        assert w in err
