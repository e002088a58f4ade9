"""docs/your-cylinder.md's walk-through, line by line, as a user runs it from the repository root:
a copy of an example project, limits, auto, sil over ROS 2 topics and the bag's metrics. The one
change: ``auto`` gets a small search without refinement or pressure feedback (:data:`SMALL`) and
small samples, so that the test takes seconds, not minutes. It is also the test of what ``auto``
writes for a project (the same command as a user types it)."""
from __future__ import annotations

import json
import os
import re
import shlex
import subprocess

import pytest
from pneuservo_design.cli.auto import next_run_dir
from pneuservo_sim.loop.controller_file import load_controller
from pneuservo_sim.loop.scenario import load_scenario

from .procs import ENV_SH, ROOT

SMALL = ['--swarm', '3', '--iterations', '1', '--samples', '20', '--mc', '16', '--no-refine', '--no-pressure', '--no-qft',
         '--no-cascade', '--no-progress']


def tutorial_commands() -> list[list[str]]:
    text = (ROOT / 'docs' / 'your-cylinder.md').read_text()
    block = re.search(r'<!-- tutorial -->\s*```bash\n(.*?)```', text, flags=re.S)
    assert block, 'docs/your-cylinder.md: no ```bash block after <!-- tutorial -->'
    return [shlex.split(line, comments=True) for line in block.group(1).splitlines() if line.strip()]


def test_the_walk_through_runs_as_written(tmp_path, domain_id):
    commands = tutorial_commands()
    assert [c[0] for c in commands] == ['mkdir', 'cp', 'pneuservo-design', 'pneuservo-design', 'sil', 'pneuservo-metrics']
    (tmp_path / 'examples').symlink_to(ROOT / 'examples')
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    codes, outputs = [], []
    for argv in commands:
        if argv[:2] == ['pneuservo-design', 'auto'] or argv[1:4] == ['--project', 'my_cylinder', 'auto']:
            argv = [*argv, *SMALL]
        proc = subprocess.run([str(ENV_SH), *argv], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=400)
        codes.append(proc.returncode)
        outputs.append(proc.stdout)
        assert proc.returncode in (0, 1) and 'Traceback' not in proc.stderr, (argv, proc.stdout[-2000:], proc.stderr[-2000:])
        if argv[0] in ('mkdir', 'cp', 'sil') or 'limits' in argv:
            assert proc.returncode == 0, (argv, proc.stdout[-2000:], proc.stderr[-2000:])
    project = tmp_path / 'my_cylinder'
    run = project / 'out' / 'auto-001'
    summary = json.loads((run / 'summary.json').read_text())
    assert codes[3] == (0 if summary['met'] and summary['load_met'] else 1)
    _auto_wrote_its_run(run, summary, codes[3], outputs[3])
    assert {p.name for p in (project / 'out' / 'sil').iterdir()} >= {'light', 'heavy'}
    metrics = json.loads((project / 'out' / 'light.json').read_text())
    steps = metrics['metrics']['steps']
    # the scenario's two setpoint changes, judged against the derived case's envelope
    assert metrics['case'] == 'cyl32' and len(steps) == 2 and steps[0]['to'] == 0.01
    assert all(s['envelope'] is not None for s in steps)


def _auto_wrote_its_run(run, summary, rc, out) -> None:
    """What ``auto`` writes for the tutorial's copy of cyl32x100 on :data:`SMALL`: the law, the
    scenario of its two masses, the summary of every stage it ran, the report; the next run gets a
    folder of its own."""
    assert ('binding spec' in out) is (rc == 1) and 'written' in out
    spec = load_controller(run / 'cyl32.yaml')
    assert spec.case == 'cyl32' and spec.K.order <= 4 and spec.sensor_gain == 100.0
    assert spec.design.weights is not None and spec.design.wm is not None
    sc = load_scenario(run / 'scenario.yaml')
    assert sc.controller_spec().case == 'cyl32' and [r.name for r in sc.runs] == ['light', 'heavy']
    assert sc.plant_params(sc.run('heavy')).load_mass == 2.0 and sc.plant_params(sc.run('light')).piston_area == 8.042e-4
    assert summary['monte_carlo']['samples'] == 16 and 0.0 <= summary['monte_carlo']['yield_goal'] <= 1.0
    assert summary['plants'] == 378 + 20 and {f['spec'] for f in summary['floors']} == {'rise_time_s', 'load.recovery_s'}
    assert summary['qft'] is None and not (run / 'qft_cyl32.yaml').exists()          # --no-qft: no QFT stage
    mass = summary['margins_against_mass']          # the margins against cyl32's 0.1-2 kg, on all 398 plants
    assert mass['range_kg'] == pytest.approx([0.1, 2.0]) and mass['specs'] == {'gm_db': 6.0, 'pm_deg': 45.0}
    assert mass['worst']['gm_db'][0] == pytest.approx(summary['worst']['gm_db'], rel=1e-12)
    assert f'margins against the mass range: {mass["text"]}' in out
    report = (run / 'report.md').read_text()
    assert 'rise time 0–90 % (s)' in report and (run / 'report' / 'steps.png').stat().st_size > 0
    assert 'Table 3' not in report and 'paper' not in report
    assert next_run_dir(run.parent).name == 'auto-002'          # the next run's folder; this one is kept
