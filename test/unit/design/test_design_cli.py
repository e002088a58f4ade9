from __future__ import annotations

import json

import pytest
from pneuservo_design.cli.design import main
from pneuservo_sim.loop.controller_file import load_controller

KEYS = {'rise_time_s', 'rise_time_10_90_s', 'settling_time_s', 'overshoot_pct', 'gm_db', 'pm_deg', 'order'}


def _schema(doc: dict) -> None:
    assert KEYS <= set(doc['nominal']) and KEYS <= set(doc['worst'])
    assert isinstance(doc['plants'], int) and doc['plants'] > 0
    assert isinstance(doc['robust_stability']['wm_t_inf'], float)
    assert isinstance(doc['bounds']['freq_ok'], bool) and isinstance(doc['bounds']['time_ok'], bool)


@pytest.mark.slow
def test_verify_paper_reports_both_parameter_sets(tmp_path, capsys):
    out = tmp_path / 'v.json'
    assert main(['verify-paper', '--samples', '40', '--json', str(out)]) == 0
    text = capsys.readouterr().out
    assert 'Table 3' in text and "parameter set 'printed'" in text and "parameter set 'extended'" in text
    assert 'random sample of 40' in text and 'load step 100 N' in text
    doc = json.loads(out.read_text())
    sizes = {('printed', 'small'): 324, ('printed', 'wide'): 360, ('extended', 'small'): 729,
             ('extended', 'wide'): 810}
    for (set_name, case), n in sizes.items():
        d = doc[set_name][case]
        _schema(d)
        assert d['plants'] == n and d['parameter_set'] == set_name and d['sample']['plants'] == 40
        assert d['bounds']['time_ok'] is False
        assert d['nominal']['order'] == {'small': 3, 'wide': 5}[case]
    # the reading matters: the paper's small controller keeps a usable gain margin only on the printed set
    assert doc['printed']['small']['worst']['gm_db'] > 5.0 > 1.0 > doc['extended']['small']['worst']['gm_db']
    assert doc['printed']['wide']['bound_dc_gains']['T_L']['printed'] == pytest.approx(0.1, rel=1e-3)


def test_verify_one_set_with_a_sample_of_the_given_size(tmp_path, capsys):
    out = tmp_path / 'v.json'
    rc = main(['verify', '--controller', 'paper_small', '--set', 'extended', '--samples', '30', '--json', str(out)])
    doc = json.loads(out.read_text())['paper_small']
    # exit 1 exactly when a Table 3 row is missed or robust stability is not certified (on `extended`
    # the paper's own small controller keeps a gain margin of 0.36 dB: it is not)
    assert doc['specs_met'] == (all(doc['beats'].values()) and doc['robust_stability_certified'])
    assert rc == (0 if doc['specs_met'] else 1) and not doc['specs_met']
    assert doc['parameter_set'] == 'extended' and doc['sample']['plants'] == 30 and doc['grid']['plants'] == 729
    assert set(doc['beats']) == {'rise_time_s', 'settling_time_s', 'overshoot_pct', 'gm_db', 'pm_deg', 'order'}
    text = capsys.readouterr().out
    assert "parameter set 'extended'" in text and 'specs (every Table 3 row met or beaten' in text and 'NOT met' in text


def test_verify_judges_a_pressure_law_with_both_loops_closed(tmp_path, capsys):
    out = tmp_path / 'v.json'
    assert main(['verify', '--controller', 'small_pressure', '--samples', '20', '--json', str(out)]) == 0
    text = capsys.readouterr().out
    assert 'both loops closed' in text and 'GM at the pressure loop (dB)' in text and 'orders K 3, H 1' in text
    doc = json.loads(out.read_text())['small_pressure']
    assert doc['specs_met'] and doc['certificate']['certified'] and doc['orders'] == {'H': 1}
    assert doc['plants'] == 325 + 20 and doc['worst']['gm_db'] == doc['worst']['position_gm_db']


@pytest.mark.parametrize('command', ['refine', 'report'])
def test_single_loop_commands_refuse_a_pressure_law_by_name(tmp_path, capsys, command):
    assert main([command, '--controller', 'wide_pressure', '--out', str(tmp_path / 'x')]) == 2
    err = capsys.readouterr().err
    assert 'wide_pressure.yaml: a law with chamber-pressure feedback' in err and f'{command} works on a position' in err
    assert 'Traceback' not in err and not (tmp_path / 'x').exists()


@pytest.mark.slow
def test_reduced_synthesis_writes_a_loadable_controller(tmp_path, capsys):
    y, j = tmp_path / 'small.yaml', tmp_path / 'c.json'
    rc = main(['synthesize', '--case', 'small', '--seed', '1', '--swarm', '4', '--iterations', '2', '--workers', '1',
               '--tradeoff', '1', '--out', str(tmp_path), '--json', str(j), '--no-progress'])
    assert rc == 0
    spec = load_controller(str(y))
    assert spec.case == 'small' and spec.K.order <= 3 and spec.sensor_gain == 400.0
    design = spec.design
    assert design.other['provenance']['seed'] == 1 and set(design.weights) >= {'beta', 'Mu'}
    assert design.wm_certificate >= 0 and design.other['gamma'] > 0 and design.method == 'H-infinity/QFT'
    doc = json.loads(j.read_text())
    _schema(doc['small'])
    assert 'trade-off' in capsys.readouterr().out
    # an existing file is not replaced unless asked: refused before the search runs, the file intact
    before = y.read_bytes()
    assert main(['synthesize', '--case', 'small', '--seed', '1', '--swarm', '4', '--iterations', '2', '--workers', '1',
                 '--tradeoff', '0', '--out', str(tmp_path), '--no-progress']) == 2
    assert 'small.yaml: a controller file exists; give --force' in capsys.readouterr().err and y.read_bytes() == before
    # same seed, same controller (--force replaces it)
    assert main(['synthesize', '--case', 'small', '--seed', '1', '--swarm', '4', '--iterations', '2', '--workers', '1',
                 '--tradeoff', '0', '--out', str(tmp_path), '--no-progress', '--force']) == 0
    assert load_controller(str(y)).K == spec.K


def _heavy_load_design(tmp_path) -> str:
    from pneuservo_design.design_config import default_design_path
    text = default_design_path().read_text().replace('load: {force_n: 100.0', 'load: {force_n: 3000.0', 1)
    p = tmp_path / 'design.yaml'
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize('argv, code, word', [
    (['synthesize', '--case', 'small', '--iterations', '0'], 2, '--iterations'),
    (['verify-paper', '--set', 'wider'], 2, "'wider'"),
    (['verify', '--controller', 'small', '--set', 'wider'], 2, "'wider'"),
    (['synthesize', '--case', 'small', '--set', 'wider'], 2, "'wider'"),
    (['verify', '--controller', 'small', '--samples', '0'], 2, "--samples: '0'"),
    (['verify-paper', '--samples', '-3'], 2, "--samples: '-3'"),
    (['--design', 'HEAVY', 'verify', '--controller', 'small'], 2, 'force_n = 3000.0'),
    (['--design', '/nonexistent/design.yaml', 'verify-paper'], 2, 'design.yaml'),
    (['report', '--controller', 'nope', '--out', 'x'], 2, 'nope'),
    (['limits', '--set', 'wider'], 2, "'wider'"),
    (['refine', '--controller', 'wide', '--seed', '-1'], 2, "--seed: '-1'"),
    (['verify-paper', '--sample-seed', '-2'], 2, "--sample-seed: '-2'"),
    (['refine', '--controller', 'nope'], 2, 'nope'),
])
def test_bad_input_exits_2_with_a_message(argv, code, word, capsys, tmp_path):
    argv = [_heavy_load_design(tmp_path) if a == 'HEAVY' else a for a in argv]
    try:
        rc = main(argv)
    except SystemExit as exc:                 # argparse's own refusals (argument types): exit 2 too
        rc = exc.code
    assert rc == code
    err = capsys.readouterr().err
    assert word in err and 'Traceback' not in err


def test_limits_says_which_load_goal_is_out_of_reach(tmp_path, capsys):
    out = tmp_path / 'l.json'
    assert main(['limits', '--json', str(out)]) == 0
    text = capsys.readouterr().out
    assert text.count('within reach') == 1 and 'OUT OF REACH' in text and '100 N load step' in text
    doc = json.loads(out.read_text())
    assert doc['small']['reachable'] and not doc['wide']['reachable']
    assert doc['wide']['best_nominal_worst_s'] > doc['wide']['goal_s'] == 1.3
    assert len(doc['wide']['per_plant_s']) == 361


def test_an_unknown_case_is_refused_naming_the_known_ones(capsys):
    assert main(['synthesize', '--case', 'medium']) == 2
    assert "case 'medium': expected one of ['small', 'wide']" in capsys.readouterr().err


@pytest.mark.slow
def test_report_writes_plots_and_markdown(tmp_path):
    assert main(['report', '--controller', 'paper_small', '--out', str(tmp_path)]) == 0
    with pytest.raises(FileExistsError):                    # a second report into it: refused unless --force
        from pneuservo_sim.cli_support import refuse_existing
        refuse_existing(tmp_path, False, 'a folder that is not empty')
    for name in ('bode', 'sensitivity', 'weighted', 'steps', 'load', 'nichols'):
        png = tmp_path / f'{name}.png'
        assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b'\x89PNG'
        assert f'({name}.png)' in (tmp_path / 'report.md').read_text()


def _tiny_refine_design(tmp_path):
    import yaml
    from pneuservo_design.design_config import default_design_path
    doc = yaml.safe_load(default_design_path().read_text())
    doc['pso']['refine'] = {'swarm': 3, 'iterations': 1, 'window': 0.3, 'polish': 15}
    p = tmp_path / 'design.yaml'
    p.write_text(yaml.safe_dump(doc))
    return str(p)


@pytest.mark.slow
def test_refine_improves_a_detuned_controller_file_and_keeps_a_better_one(tmp_path, capsys):
    import yaml
    from pneuservo_design.design_config import load_design_config
    from pneuservo_design.judge.qualify import qualify
    from pneuservo_sim.files import find_config
    dy = _tiny_refine_design(tmp_path)
    doc = yaml.safe_load(find_config('controllers/small.yaml').read_text())
    doc['K']['num'] = [0.8 * v for v in doc['K']['num']]          # detuned: slower than Table 3
    src = tmp_path / 'detuned.yaml'
    src.write_text(yaml.safe_dump(doc))
    out = tmp_path / 'refined' / 'detuned.yaml'
    assert main(['--design', dy, 'refine', '--controller', str(src), '--out', str(out.parent), '--workers', '1',
                 '--no-progress']) == 0
    text = capsys.readouterr().out
    assert 'refined again: rows first' in text and ('adopted' in text) == out.exists()
    if out.exists():
        spec = load_controller(str(out))
        assert spec.design.other['tradeoff'][-1]['label'].endswith('(chosen)')
        q = qualify(load_design_config(dy), spec, samples=0)
        assert q.robust is spec.design.verification['robust_stability']['certified']
    # the committed small design beats every row: a tiny refinement does not rank above it
    assert main(['--design', dy, 'refine', '--controller', 'small', '--out', str(tmp_path / 'x'),
                 '--workers', '1', '--no-progress']) == 0
    assert 'kept the file as it is' in capsys.readouterr().out and not (tmp_path / 'x' / 'small.yaml').exists()


def test_refine_does_not_replace_the_file_it_reads_unless_asked(tmp_path, capsys):
    """``--out`` its own folder names the controller file itself: refused without --force, before
    any work, and the file is left as it was."""
    src = tmp_path / 'small.yaml'
    from pneuservo_sim.files import find_config
    src.write_bytes(find_config('controllers/small.yaml').read_bytes())
    assert main(['refine', '--controller', str(src), '--out', str(tmp_path), '--workers', '1', '--no-progress']) == 2
    assert 'a controller file exists; give --force' in capsys.readouterr().err
    assert src.read_bytes() == find_config('controllers/small.yaml').read_bytes()


def test_refine_refuses_a_prefilter_of_another_form(capsys):
    assert main(['refine', '--controller', 'paper_small', '--workers', '1', '--no-progress']) == 2
    assert 'real zeros' in capsys.readouterr().err
