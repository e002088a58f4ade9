"""The precompile groups: the demo's groups cover every kernel the demo's code path runs, and bad
group names are refused. The kernels come from the cache that ``make test`` filled, so no test
here compiles."""
from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from pneuservo_sim.precompile import DEMO, GROUPS, compile_group, main, precompile

ROOT = Path(__file__).resolve().parents[3]

# in a process of its own, so that no other test has loaded a kernel first: run the demo groups, then
# the demo's path (every run of demo.yaml through the offline loop, the lockstep cores the nodes run,
# and the bag metrics of the recorded signals), and list each dispatcher that gained a signature
_PROBE = textwrap.dedent('''
    import json, sys
    import numba
    from pneuservo_sim.precompile import DEMO, compile_group

    def signatures():
        seen = {}
        for name, mod in list(sys.modules.items()):
            if not name.startswith('pneuservo_sim'):
                continue
            for key, val in vars(mod).items():
                vals = val.values() if isinstance(val, dict) else [val]
                for i, d in enumerate(vals):
                    if isinstance(d, numba.core.registry.CPUDispatcher):
                        seen[f'{name}.{key}[{i}]'] = len(d.overloads)
        return seen

    for g in DEMO:
        compile_group(g)
    from pneuservo_sim.analysis.run_metrics import run_metrics
    from pneuservo_sim.analysis.signals import RunSignals
    from pneuservo_sim.loop import contract as c
    from pneuservo_sim.loop.scenario import load_scenario, run_offline
    before = signatures()
    sc = load_scenario(sys.argv[1])
    for run in sc.runs:
        res = run_offline(sc, run)
        cols = {c.JOINT_STATE: {'position': res.position, 'velocity': res.velocity},
                c.SETPOINT: {'position': res.setpoint}, c.VALVE_COMMAND: {'u': res.u},
                c.LOAD_FORCE: {'force': res.load_force}}
        sig = RunSignals(t={k: res.t for k in cols}, received={k: res.t for k in cols}, values=cols,
                         counts={k: len(res.t) for k in cols}, topics={k: k for k in cols})
        run_metrics(sig)
    after = signatures()
    print(json.dumps({k: [before.get(k, 0), v] for k, v in after.items() if v > before.get(k, 0)}))
''')


@pytest.mark.slow
def test_the_demo_groups_cover_every_kernel_of_the_demo_path():
    r = subprocess.run([sys.executable, '-c', _PROBE, str(ROOT / 'config' / 'scenarios' / 'demo.yaml')],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    grew = json.loads(r.stdout.strip().splitlines()[-1])
    assert grew == {}, f'kernels the demo runs but precompile {" ".join(DEMO)} does not compile: {grew}'


def test_demo_groups_are_groups_and_all_groups_are_named():
    assert set(DEMO) <= set(GROUPS)
    assert all(callable(f) for f in GROUPS.values())


@pytest.mark.parametrize('argv', [['nosuch'], ['demo', '--jobs', '0']])
def test_bad_arguments_exit_2_naming_the_value(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert argv[-1] in capsys.readouterr().err


def test_an_unknown_group_is_refused_by_the_library_too():
    with pytest.raises(ValueError, match="'nosuch'"):
        compile_group('nosuch')
    with pytest.raises(ValueError, match="'nosuch'"):
        precompile(['loop', 'nosuch'])


def test_a_group_runs_in_processes_and_reports_each_group():
    took = precompile(['loop'], jobs=1)          # loaded from the cache make test filled
    assert list(took) == ['loop'] and took['loop'] > 0.0


def test_a_cache_built_from_other_kernel_sources_is_dropped(tmp_path, monkeypatch):
    """numba checks a cached kernel against its own file only; a kernel that inlined model.py's
    right-hand side would survive a change to model.py. The fingerprint of the kernel sources
    drops the package's cache when they change, and leaves it alone when they do not."""
    from pneuservo_sim import precompile as pc
    monkeypatch.setenv('NUMBA_CACHE_DIR', str(tmp_path))
    ours = tmp_path / 'install' / 'pneuservo_sim' / 'model_lanes'
    other = tmp_path / 'site-packages' / 'scipy'
    for d in (ours, other):
        d.mkdir(parents=True)
        (d / 'k-1.py311.nbi').write_bytes(b'index')
        (d / 'k-1.py311.1.nbc').write_bytes(b'data')
    names = {Path(p).name for p in pc.kernel_sources()}
    assert {'model.py', 'model_lanes.py', 'law_kernel.py', 'kernel.py', 'sensor.py'} <= names
    assert 'precompile.py' not in names
    assert pc.drop_stale_cache() == 2                      # no fingerprint yet: what is there is of unknown sources
    assert not any(ours.iterdir()) and len(list(other.iterdir())) == 2
    (ours / 'k-1.py311.nbi').write_bytes(b'index')
    assert pc.drop_stale_cache() == 0                      # the same sources: the cache stays
    (tmp_path / pc.FINGERPRINT).write_text('0' * 64 + '\n')
    assert pc.drop_stale_cache() == 1
