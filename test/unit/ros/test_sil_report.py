"""The sil report of a scenario whose runs use two laws: each run's node parameters name its own
controller, the tables gain a controller column, and the design note quotes each file."""
from __future__ import annotations

from pathlib import Path


def test_each_run_gets_its_own_controller_and_the_report_names_both(tmp_path):
    from pneuservo_ros.sil import design_note, node_parameters, summary_table
    from pneuservo_sim.loop.scenario import load_scenario
    sc = load_scenario('demo')
    ctl = {r.name: node_parameters(sc, r, tmp_path)['/**/controller']['ros__parameters']['controller'] for r in sc.runs}
    assert Path(ctl['heavy']).name == 'wide.yaml' and Path(ctl['heavy_pressure']).name == 'wide_pressure.yaml'
    step = {'t_start_s': 0.1, 'from': 0.0, 'to': 0.01, 'rise_time_s': 0.7, 'rise_time_10_90_s': 0.5,
            'settling_time_s': 0.9, 'overshoot_pct': 1.0, 'steady_state_error': 0.0, 'envelope': None}
    event = {'t_s': 7.6, 'from_n': 0.0, 'to_n': 100.0, 'peak_deviation_m': 0.004, 'peak_at_s': 0.05,
             'recovery_time_s': 0.9}
    docs = [{'run': r.name, 'controller': ctl[r.name], 'load_mass_kg': sc.plant_params(r).load_mass,
             'metrics': {'steps': [step], 'disturbances': [event]}} for r in sc.runs]
    table = summary_table(docs)
    assert '| run | controller | M kg | step |' in table and '| heavy_pressure | wide_pressure | 50 | 1 |' in table
    assert '| run | controller | M kg | load event |' in table
    assert '| run | M kg | step |' in summary_table(docs[:2])           # one law: no controller column
    note = design_note(sc)
    assert note.startswith('`wide`: Design verification') and '`wide_pressure`: Two-loop certificate' in note
    assert 'certified; load step back within 0.2 mm after 0.93 s at worst' in note


def test_a_child_started_nice_runs_nice_and_the_others_do_not(tmp_path):
    """sil's recorder runs at RECORDER_NICE (off the loop's critical path), every other node at
    the caller's priority; the value is the kernel's, read back from /proc."""
    import os
    import sys

    from pneuservo_ros.sil import RECORDER_NICE, Child
    base = os.getpriority(os.PRIO_PROCESS, 0)
    code = 'import time; time.sleep(5)'
    kids = [Child(name, [sys.executable, '-c', code], tmp_path / f'{name}.log', nice=nice)
            for name, nice in (('recorder', RECORDER_NICE), ('plant', 0))]
    try:
        seen = [os.getpriority(os.PRIO_PROCESS, k.proc.pid) for k in kids]
    finally:
        for k in kids:
            k.stop(grace=2.0)
    assert seen == [max(RECORDER_NICE, base), base]
