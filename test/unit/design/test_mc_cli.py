"""pneuservo-mc: spec rows and their yields, a whole (small) run with its files, replay of one
sample, the runs table, and bad input (exit 2, the value named, no traceback)."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from pneuservo_design.cli.mc import main
from pneuservo_design.montecarlo.summary import SpecRow, goal_rows, meets_rows, read_samples_csv, spec_rows, summarise
from pneuservo_sim.montecarlo.cluster import McResult
from pneuservo_sim.montecarlo.job import METRICS

from ...conftest import free_port

ROOT = Path(__file__).resolve().parents[3]


def _result(metrics: np.ndarray) -> McResult:
    n = len(metrics)
    return McResult(('load_mass',), np.linspace(1, 2, n)[:, None], ['linear'] * n, np.full(n, 10),
                    metrics, 1.0, 1.0, 1, 1)


def test_rows_yield_and_worst_nan_fails():
    m = np.zeros((5, len(METRICS)))
    rise = METRICS.index('rise_time_s')
    m[:, rise] = [0.2, 0.3, math.nan, 0.25, 0.5]
    m[:, METRICS.index('stable')] = [1, 1, 0, 1, 1]
    rows = [SpecRow('rise', 'rise_time_s', 0.29, 'Table 3'), SpecRow('stable', 'stable', 1.0, 's', at_least=True)]
    s = summarise(_result(m), rows)
    r = {x['row']: x for x in s['rows']}
    assert r['rise']['passed'] == 2 and r['rise']['failed'] == 3 and r['rise']['yield'] == pytest.approx(0.4)
    assert [w['index'] for w in s['worst']['rise'][:3]] == [2, 4, 1]          # NaN first, then the largest
    assert r['stable']['passed'] == 4 and s['worst']['stable'][0]['index'] == 2
    assert s['yield_all_rows'] == pytest.approx(0.4)
    assert s['quantiles']['rise_time_s']['nan'] == 1 and s['quantiles']['rise_time_s']['max'] == 0.5


def test_the_goal_rows_are_the_table_the_load_goal_and_rest():
    """yield_goal counts the rows a controller is qualified on; the constraints, the envelope and
    the end stops count only in yield_all_rows."""
    rows = spec_rows({'overshoot_pct': 0.0, 'rise_time_s': 0.3}, {'rise_time_s': 0.2}, 0.5, 1e-5)
    goals = goal_rows(rows)
    assert [r.name for r in goals] == ['rise_time_s (Table 3)', 'overshoot_pct (Table 3)', 'load recovery', 'stable']
    m = np.zeros((4, len(METRICS)))
    m[:, METRICS.index('rise_time_s')] = [0.25, 0.25, 0.35, 0.25]
    m[:, METRICS.index('stable')] = [1, 1, 1, 0]
    m[:, METRICS.index('envelope_violation_m')] = 1.0              # outside: only yield_all_rows cares
    s = summarise(_result(m), rows)
    assert s['yield_goal'] == pytest.approx(0.5) and s['yield_all_rows'] == 0.0
    assert meets_rows(m, goals).tolist() == [True, True, False, False]


def test_table3_dash_overshoot_reads_as_at_most_0_1_pct():
    rows = spec_rows({'overshoot_pct': 0.0, 'rise_time_s': 0.3}, {'settling_time_s': 0.5}, 0.5, 1e-5)
    names = {r.name: r for r in rows}
    assert names['overshoot_pct (Table 3)'].limit == 0.1
    assert {'rise_time_s (Table 3)', 'settling_time_s (constraints)', 'inside T_L/T_U', 'load recovery',
            'stable'} <= set(names)


@pytest.fixture(scope='module')
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp('mc')
    sc = d / 'short.yaml'
    sc.write_text(yaml.safe_dump({'load_time_s': 0.4, 'duration_s': 0.8}))
    rc = main(['--controller', 'paper_small', '--samples', '12', '--seed', '4', '--chunk', '5', '--workers', '1',
               '--scenario', str(sc), '--no-progress', '--out', str(d / 'run')])
    assert rc == 0
    return d / 'run'


@pytest.fixture(scope='module')
def pressure_run_dir(run_dir):
    """small_pressure on the cylinders of ``run_dir`` (same seed, samples and scenario)."""
    d = run_dir.parent
    rc = main(['--controller', 'small_pressure', '--samples', '12', '--seed', '4', '--chunk', '5', '--workers', '1',
               '--scenario', str(d / 'short.yaml'), '--no-progress', '--no-report', '--out', str(d / 'pressure')])
    assert rc == 0
    return d / 'pressure'


@pytest.mark.slow
def test_a_run_writes_samples_summary_and_report(run_dir):
    head, rows = read_samples_csv(run_dir / 'samples.csv')
    assert len(rows) == 12 and rows[:, 0].tolist() == list(range(12))
    s = json.loads((run_dir / 'summary.json').read_text())
    assert s['samples'] == 12 and s['run']['chunks'] == 3 and s['job']['scenario']['duration_s'] == 0.8
    # every yield is what samples.csv says
    for r in s['rows']:
        v = rows[:, head.index(r['metric'])]
        ok = (v >= r['limit']) if r['at_least'] else (v <= r['limit'])
        assert r['passed'] == int(np.sum(ok & ~np.isnan(v))), r['row']
        assert len(s['worst'][r['row']]) == 10
    assert (run_dir / 'report.md').read_text().startswith('# Monte Carlo: paper_small (small), 12 samples')
    assert s['job']['montecarlo']['friction_model'] == 'stick' and s['job']['montecarlo']['box'] == 'default'
    assert 0.0 <= s['yield_all_rows'] <= s['yield_goal'] <= 1.0
    for png in ('histograms.png', 'scatter_rise.png', 'worst.png'):
        assert (run_dir / png).stat().st_size > 10_000


@pytest.mark.slow
def test_replay_gives_the_sample_again_with_its_time_series(run_dir, capsys):
    assert main(['replay', str(run_dir), '--sample', '7']) == 0
    doc = json.loads((run_dir / 'replay_7' / 'replay.json').read_text())
    assert doc['equals_run'] and all(doc['offline_equals_kernel'].values())
    series = np.genfromtxt(run_dir / 'replay_7' / 'series.csv', delimiter=',', names=True)
    assert series.size == 800 and np.ptp(series['load_force']) == 100.0
    assert 'metrics equal the run' in capsys.readouterr().out


@pytest.mark.slow
def test_a_pressure_law_run_replays_with_its_transducer_errors(pressure_run_dir):
    """The run's summary keeps its pressure ranges: the replayed sample has the transducer gains and
    offsets of its samples.csv line, and its metrics equal the run's."""
    head, rows = read_samples_csv(pressure_run_dir / 'samples.csv')
    assert np.ptp(rows[:, head.index('pressure_offset_a')]) > 1e3
    assert main(['replay', str(pressure_run_dir), '--sample', '3']) == 0
    doc = json.loads((pressure_run_dir / 'replay_3' / 'replay.json').read_text())
    assert doc['equals_run'] and all(doc['offline_equals_kernel'].values())


@pytest.mark.slow
def test_compare_holds_two_laws_on_the_same_cylinders(run_dir, pressure_run_dir, tmp_path, capsys):
    from pneuservo_design.montecarlo.compare import compare_runs
    text = compare_runs(run_dir, pressure_run_dir, by='load_mass', bins=3)
    ha, ra = read_samples_csv(run_dir / 'samples.csv')
    hb, rb = read_samples_csv(pressure_run_dir / 'samples.csv')
    assert np.array_equal(ra[:, ha.index('load_mass')], rb[:, hb.index('load_mass')])   # the same cylinders
    s = json.loads((run_dir / 'summary.json').read_text())
    row = next(r for r in s['rows'] if r['row'] == 'load recovery')
    a = ra[:, ha.index('load_recovery_s')] <= row['limit']
    b = rb[:, hb.index('load_recovery_s')] <= row['limit']
    assert (f'| load recovery | ≤ {row["limit"]:g} | {100 * a.mean():.2f} % | {100 * b.mean():.2f} % | '
            f'{int(np.sum(a & ~b))} | {int(np.sum(b & ~a))} |') in text
    assert text.count('\n| [') == 3 and '| load_mass | cylinders |' in text
    # another seed draws other cylinders: refused, naming what differs
    other = tmp_path / 'other'
    other.mkdir()
    for name in ('samples.csv', 'summary.json'):
        (other / name).write_bytes((pressure_run_dir / name).read_bytes())
    doc = json.loads((other / 'summary.json').read_text())
    doc['job']['seed'] = 5
    (other / 'summary.json').write_text(json.dumps(doc))
    assert main(['compare', str(run_dir), str(other)]) == 2
    assert 'job seed differs (4 vs 5)' in capsys.readouterr().err
    assert main(['compare', str(run_dir), str(pressure_run_dir), '--by', 'spin']) == 2
    assert "--by 'spin'" in capsys.readouterr().err


@pytest.mark.slow
def test_runs_table_has_one_line_per_row(run_dir):
    from pneuservo_design.cli.mc import runs_table
    text = runs_table([run_dir], linear=False)
    s = json.loads((run_dir / 'summary.json').read_text())
    assert text.count('\n| ') == len(s['rows']) + 1 and '**paper_small** (small): 12 samples' in text


def _bad(tmp_path: Path, doc: dict) -> str:
    p = tmp_path / 'mc.yaml'
    p.write_text(yaml.safe_dump(doc))
    return str(p)


@pytest.mark.parametrize('args, words', [
    (['--controller', 'nosuch', '--samples', '4'], "'nosuch'"),
    (['--controller', 'small', '--samples', '0'], "--samples: '0'"),
    (['--controller', 'small', '--samples', '-3'], "--samples: '-3'"),
    (['--controller', 'small', '--samples', '4', '--chunk', '0'], "--chunk: '0'"),
    (['--controller', 'small', '--samples', '4', '--set', 'nosuch'], 'nosuch'),
    (['--controller', 'small', '--samples', '4', '--scheduler', 'localhost'], "'localhost'"),
    (['--controller', 'small', '--samples', '4', '--config', {'ranges': {'coulomb_friction': [5.0, 1.0]}}],
     'min 5.0 > max 1.0'),
    (['--controller', 'small', '--samples', '4', '--config', {'ranges': {'warp_drive': [0, 1]}}], 'warp_drive'),
    (['--controller', 'small', '--samples', '4', '--box', 'tight'], "box 'tight': not a box of"),
])
def test_bad_input_exits_2_naming_the_value(tmp_path, capsys, args, words):
    args = [_bad(tmp_path, a) if isinstance(a, dict) else a for a in args]
    try:
        rc = main(args + ['--out', str(tmp_path / 'out'), '--no-progress'])
    except SystemExit as exc:                 # argparse's own refusals
        rc = exc.code
    assert rc == 2
    err = capsys.readouterr().err
    assert words in err and 'Traceback' not in err
    assert not (tmp_path / 'out' / 'samples.csv').exists()


@pytest.mark.slow
def test_an_unreachable_scheduler_exits_2(tmp_path, capsys):
    port = free_port()
    rc = main(['--controller', 'small', '--samples', '4', '--scheduler', f'tcp://127.0.0.1:{port}', '--no-progress',
               '--out', str(tmp_path / 'out')])
    assert rc == 2
    assert f'tcp://127.0.0.1:{port}: no Dask scheduler answered' in capsys.readouterr().err


def test_a_standard_qft_design_answers_to_table_3s_qft_column():
    from pneuservo_design.montecarlo.job import build_job, case_rows
    job, design = build_job('qft_small')
    rows = {r.name: r.limit for r in case_rows(design, job)}
    qft = design.case('small').qft
    assert rows['rise_time_s (Table 3 QFT)'] == qft.paper['rise_time_s']
    assert rows['settling_time_s (constraints)'] == qft.constraints['settling_time_s']
    job, design = build_job('paper_small')
    rows = {r.name: r.limit for r in case_rows(design, job)}
    assert rows['rise_time_s (Table 3)'] == design.case('small').table3['rise_time_s']
    assert not any('QFT' in name for name in rows)


@pytest.mark.slow
def test_a_replay_refuses_a_run_whose_rest_band_differs(run_dir, tmp_path, capsys):
    """The rest band is part of the law: a run made with another band is not replayed with this one."""
    other = tmp_path / 'banded'
    other.mkdir()
    for name in ('samples.csv', 'summary.json'):
        (other / name).write_bytes((run_dir / name).read_bytes())
    doc = json.loads((other / 'summary.json').read_text())
    assert doc['job']['rest_band_m'] == 0.0
    doc['job']['rest_band_m'] = 1e-4
    (other / 'summary.json').write_text(json.dumps(doc))
    assert main(['replay', str(other), '--sample', '1']) == 2
    assert 'has changed since the run' in capsys.readouterr().err


@pytest.mark.xdist_group('small_cascade')   # one small_cascade per run, on one worker
def test_a_projects_law_runs_and_replays_on_the_projects_cylinder(small_cascade, tmp_path, capsys):
    """--project: the case and the cylinder are the project's, the run records it, and the replay
    and the table read it back; without it the law's case is refused, naming --project."""
    from pneuservo_design.controller_doc import write_controller
    from pneuservo_design.pressure.cascade import cascade_document
    _, ctx, s, casc = small_cascade
    law = write_controller(tmp_path / 'cyl50_cascade.yaml', cascade_document(casc, s))
    sc = tmp_path / 'short.yaml'
    sc.write_text(yaml.safe_dump({'load_time_s': 0.6, 'duration_s': 1.0}))
    common = ['--controller', str(law), '--samples', '6', '--workers', '1', '--scenario', str(sc), '--no-progress',
              '--no-report']
    assert main(common + ['--out', str(tmp_path / 'plain')]) == 2
    assert '--project DIR' in capsys.readouterr().err
    project = str(ROOT / 'examples' / 'cyl50x200')
    assert main(common + ['--project', project, '--out', str(tmp_path / 'run')]) == 0
    job = json.loads((tmp_path / 'run' / 'summary.json').read_text())['job']
    assert job['project'] == project and job['case'] == 'cyl50'
    head, rows = read_samples_csv(tmp_path / 'run' / 'samples.csv')
    masses = rows[:, head.index('load_mass')]
    assert masses.min() >= 0.5 and masses.max() <= 20.0          # the specs' mass range, not config/'s
    assert main(['replay', str(tmp_path / 'run'), '--sample', '2']) == 0
    assert json.loads((tmp_path / 'run' / 'replay_2' / 'replay.json').read_text())['equals_run']
    # over ROS (sil --mc-run) the sample's scenario is judged by the project's design, not config/'s
    from pneuservo_design.montecarlo.replay import sample_plant, sil_scenario
    from pneuservo_sim.analysis.envelope import case_envelope
    from pneuservo_sim.errors import ConfigError
    from pneuservo_sim.loop.scenario import load_scenario
    summary, job_, p, nsub = sample_plant(tmp_path / 'run', 2)
    dest = tmp_path / 'sil_2'
    dest.mkdir()
    (dest / 'scenario.yaml').write_text(yaml.safe_dump(sil_scenario(job_, p, nsub, 'mc_sample_2', summary, dest)))
    ros = load_scenario(dest / 'scenario.yaml')
    assert Path(ros.design) == (dest / 'design.yaml').resolve() and Path(ros.plant_config).parent.name == 'cyl50x200'
    assert ros.plant_params(ros.run('sample')) == p and ros.controller_spec().case == 'cyl50'
    lo, hi = case_envelope('cyl50', ros.design).around(np.array([0.2, 1.0]), 0.0, 0.0, 0.01)
    assert lo[1] >= 0.9 * 0.01 and hi[1] >= 0.01 - 1e-12       # cyl50's rise spec, 0.5 s: T_L is up by 1 s
    with pytest.raises(ConfigError, match="no design case 'cyl50'"):
        case_envelope('cyl50')                                          # what config/design.yaml would say
