"""docs/your-cylinder.md's walk-through, line by line, as a user runs it from the repository root:
a copy of an example project, limits, auto, sil over ROS 2 topics and the bag's metrics. The one
change: ``auto`` gets a small search without refinement or pressure feedback (:data:`SMALL`) and
small samples, so that the test takes seconds, not minutes."""
from __future__ import annotations

import json
import os
import re
import shlex
import subprocess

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
    assert [c[0] for c in commands] == ['cp', 'pneuservo-design', 'pneuservo-design', 'sil', 'pneuservo-metrics']
    (tmp_path / 'examples').symlink_to(ROOT / 'examples')
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    codes = []
    for argv in commands:
        if argv[:2] == ['pneuservo-design', 'auto'] or argv[1:4] == ['--project', 'my_cylinder', 'auto']:
            argv = [*argv, *SMALL]
        proc = subprocess.run([str(ENV_SH), *argv], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=400)
        codes.append(proc.returncode)
        assert proc.returncode in (0, 1) and 'Traceback' not in proc.stderr, (argv, proc.stdout[-2000:], proc.stderr[-2000:])
        if argv[0] in ('cp', 'sil') or 'limits' in argv:
            assert proc.returncode == 0, (argv, proc.stdout[-2000:], proc.stderr[-2000:])
    project = tmp_path / 'my_cylinder'
    run = project / 'out' / 'auto-001'
    summary = json.loads((run / 'summary.json').read_text())
    assert codes[2] == (0 if summary['met'] and summary['load_met'] else 1)
    assert {p.name for p in (project / 'out' / 'sil').iterdir()} >= {'light', 'heavy'}
    metrics = json.loads((project / 'out' / 'light.json').read_text())
    steps = metrics['metrics']['steps']
    # the scenario's two setpoint changes, judged against the derived case's envelope
    assert metrics['case'] == 'cyl32' and len(steps) == 2 and steps[0]['to'] == 0.01
    assert all(s['envelope'] is not None for s in steps)
