"""Faults: a controller killed and restarted, lost commands in lockstep, a recorder killed again
and again. bench/faults.py runs the full counted campaign."""
from __future__ import annotations

import json
import os
import random
import signal
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from pneuservo_sim.loop import contract as c

from .procs import NS, exe, machine_note, ros_args, spin_until
from .procs import run_sil as _sil


@pytest.mark.realtime
def test_controller_killed_watchdog_neutral_then_bumpless_restart(spawn, probe, tmp_path):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from sensor_msgs.msg import JointState
    node, ex = probe
    rate, timeout = 200.0, 0.05
    cmds: list[tuple[float, float]] = []
    states: list[JointState] = []
    errors: list[tuple[float, str]] = []
    node.create_subscription(JointState, c.VALVE_COMMAND, lambda m: cmds.append(
        (m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec, m.effort[0])), 1000)
    node.create_subscription(JointState, c.JOINT_STATE, states.append, 1000)
    node.create_subscription(DiagnosticArray, c.DIAGNOSTICS, lambda m: errors.extend(
        (m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec, s.message) for s in m.status
        if s.name.endswith('/plant') and s.level == DiagnosticStatus.ERROR), 100)
    rec_status = tmp_path / 'rec.json'
    rec = spawn(exe('recorder'), *ros_args(f'output:={tmp_path / "bag"}', f'status_file:={rec_status}',
                                           'flush_interval:=0.1'))
    plant = spawn(exe('plant'), *ros_args('mode:=realtime', f'rate:={rate}', f'watchdog_timeout:={timeout}'))
    args = ('mode:=realtime', f'rate:={rate}', 'controller:=paper_small')
    sp = spawn(exe('setpoint'), *ros_args('mode:=realtime', 'rate:=50.0', 'profile:="{type: step, time: 1.0, value: 0.008}"'))
    ctl = spawn(exe('controller'), *ros_args(*args))
    def recorded(topic: str) -> int:
        try:
            return json.loads(rec_status.read_text())['counts'].get(f'{NS}/{topic}', 0)
        except (OSError, ValueError, KeyError):
            return 0
    # kill once the loop has settled at the setpoint (the last 0.2 s within 0.5 mm), not while the
    # piston passes it: the plant holds the last command for the watchdog timeout
    settled = lambda: len(states) > 40 and all(abs(s.position[0] - 0.008) < 5e-4 for s in states[-40:])  # noqa: E731
    assert spin_until(ex, lambda: len(cmds) > 200 and settled() and recorded(c.VALVE_COMMAND) > 100, 60.0), (
        ctl.output(), plant.output(), rec.output())
    os.killpg(ctl.proc.pid, signal.SIGKILL)
    ctl.proc.wait(10)
    # the commands that had reached the probe's reader but not yet its callback when the controller
    # died: spin until none has come for 0.1 s (a probe that lags would take its last command early)
    seen = -1
    while seen != len(cmds):
        seen, end = len(cmds), time.monotonic() + 0.1
        while time.monotonic() < end:
            ex.spin_once(timeout_sec=0.02)
    t_last_cmd = max(t for t, _ in cmds)
    # the trip the kill caused: the first ERROR stamped after the last command (the plant also
    # tripped at start-up, before the controller ran, and that report may arrive late)
    after = lambda: [e for e in errors if e[0] > t_last_cmd]   # noqa: E731
    assert spin_until(ex, lambda: bool(after()), 5.0), plant.output()
    t_trip, msg = after()[0]
    assert 'valve neutral' in msg
    # the plant's own measure: the command it last received was this old when the valve went to
    # neutral, at most the timeout plus two control periods
    import re
    silent = float(re.search(r'no valve command for ([0-9.]+) s', msg).group(1))
    assert timeout <= silent <= timeout + 2 / rate, (msg, machine_note())
    # and on the shared clock, from the last command's stamp (its delivery adds a little)
    assert t_trip - t_last_cmd <= timeout + 2 / rate + 0.05, (t_trip - t_last_cmd, machine_note())
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        ex.spin_once(timeout_sec=0.02)
    assert max(abs(s.position[0]) for s in states) <= 0.025
    # restart: bumpless, the first command is ~0 V and the loop holds the setpoint again
    n_cmd, n_state = len(cmds), len(states)
    y_before = states[-1].position[0]
    ctl2 = spawn(exe('controller'), *ros_args(*args))
    assert spin_until(ex, lambda: len(cmds) > n_cmd + 200, 60.0), ctl2.output()
    first = cmds[n_cmd][1]
    assert abs(first) < 0.05, first
    # no kick: from where the neutral valve left it, the piston goes back to the setpoint without
    # leaving the band between the two by more than 1 mm
    assert spin_until(ex, lambda: settled() and len(states) > n_state + 40, 30.0), states[-1].position[0]
    lo, hi = min(y_before, 0.008) - 1e-3, max(y_before, 0.008) + 1e-3
    path = [s.position[0] for s in states[n_state:]]
    assert lo <= min(path) and max(path) <= hi, (y_before, min(path), max(path))
    for p in (ctl2, sp, plant, rec):
        assert p.stop() == 0, p.output()
    # the bag holds it: the gap in the commands and the plant's ERROR diagnostic
    from pneuservo_sim.analysis.reader import open_bag, read_topics
    from pneuservo_sim.analysis.writer import TYPESTORE
    from rosbags.rosbag2 import Reader
    with Reader(tmp_path / 'bag') as reader:
        diag = [conn for conn in reader.connections if conn.topic == c.DIAGNOSTICS]
        texts = [s.message for _, _, raw in reader.messages(connections=diag)
                 for s in TYPESTORE.deserialize_cdr(raw, 'diagnostic_msgs/msg/DiagnosticArray').status]
    assert any('watchdog' in t and 'valve neutral' in t for t in texts)
    # header stamps (log times are when the recorder took them, late on a loaded machine)
    sig, _ = read_topics(open_bag(tmp_path / 'bag'), [f'{NS}/{c.VALVE_COMMAND}'])
    t_cmd = np.sort(sig[f'{NS}/{c.VALVE_COMMAND}']['stamp'])
    gap = np.diff(t_cmd)
    # the absence starts at the last command: the probe's last one, or one period or two later when
    # the killed writer's final samples reached the recorder but not the probe
    t_gap = t_cmd[np.argmax(gap)]
    assert gap.max() > 0.5 and t_last_cmd - 1e-6 <= t_gap <= t_last_cmd + 2 / rate + 1e-6, (t_gap, t_last_cmd)


@pytest.mark.determinism
def test_lockstep_lost_commands_are_re_requested_never_skipped(tmp_path, domain_id):
    """Exact equality: the ROS plant node and the offline loop run the same compiled plant and law
    kernels in the same binary on the same inputs, so a skipped or doubled period is the only way
    to differ."""
    from pneuservo_sim.analysis.signals import read_run
    from pneuservo_sim.loop.scenario import load_scenario, run_offline
    sc = tmp_path / 'lossy.yaml'
    sc.write_text(yaml.safe_dump({
        'name': 'lossy', 'controller': 'small', 'mode': 'lockstep', 'duration': 0.3, 'watchdog_timeout': 0.01,
        'setpoint': {'type': 'step', 'time': 0.05, 'value': 0.01},
        'disturbance': {'type': 'step', 'time': 0.2, 'value': 30.0},
        'relay': {'drop_fraction': 0.2, 'seed': 5}, 'runs': [{'name': 'a'}]}))
    proc = _sil(sc, tmp_path / 'o', domain_id)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    status = json.loads((tmp_path / 'o' / 'a' / 'plant_status.json').read_text())
    assert status['steps'] == 300
    assert status['counts']['states_resent'] > 20 and status['counts']['lockstep_waits_reported'] > 20
    # nothing skipped: the trajectory equals the loss-free offline loop
    ref = run_offline(load_scenario(sc))
    sig = read_run(tmp_path / 'o' / 'a' / 'bag')
    t, y = sig.t[c.JOINT_STATE], sig.values[c.JOINT_STATE]['position']
    keep = np.concatenate([[True], np.diff(t) > 0])            # re-sent states appear twice
    assert np.array_equal(y[keep][:ref.t.size], ref.measured)


@pytest.mark.realtime
def test_real_time_loss_and_delay_keep_the_loop_running_and_show_in_the_metrics(tmp_path, domain_id):
    rate, drop, delay = 200.0, 0.3, 5
    sc = tmp_path / 'lossy_rt.yaml'
    sc.write_text(yaml.safe_dump({
        'name': 'lossy_rt', 'controller': 'small', 'mode': 'realtime', 'rate': rate, 'duration': 2.0,
        'watchdog_timeout': 0.1, 'setpoint': {'type': 'step', 'time': 0.1, 'value': 0.01},
        'relay': {'drop_fraction': drop, 'delay': delay, 'seed': 2}, 'runs': [{'name': 'a'}]}))
    proc = _sil(sc, tmp_path / 'o', domain_id)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    status = json.loads((tmp_path / 'o' / 'a' / 'plant_status.json').read_text())
    m = json.loads((tmp_path / 'o' / 'a' / 'metrics.json').read_text())['metrics']
    # the plant ran its whole 2 s on the commands that got through
    assert status['finished'] and status['steps'] == 400
    assert m['counts'][c.JOINT_STATE] == status['published'][c.JOINT_STATE]
    # the loss shows: about 30 % of the periods without a command (seeded draws; a late answer
    # adds a little: 0.32-0.34 measured in 3 runs, 0.426 once in a full suite), and the delay: no
    # command arrives sooner than 5 periods after its stamp
    assert 0.22 <= m['command_missing_fraction'] <= 0.45, (m['command_missing_fraction'], machine_note())
    assert m['command_age_p50_s'] >= delay / rate, m['command_age_p50_s']
    assert -0.025 <= m['position_min_m'] and m['position_max_m'] <= 0.025
    assert len(m['steps']) == 1 and m['steps'][0]['to'] == pytest.approx(0.01)
    # a degraded run says so: the plant's WARN at stop with its figures, and the bag's verdict
    plant_log = (tmp_path / 'o' / 'a' / 'logs' / 'plant.log').read_text()
    warned = [ln for ln in plant_log.splitlines() if 'degraded run: a new valve command in' in ln]
    assert len(warned) == 1 and 'WARN' in warned[0], plant_log[-3000:]
    assert m['degraded'] and any(n.startswith('WARNING: degraded run') for n in m['notes']), m['notes']


def test_recorder_killed_at_random_moments_keeps_everything_flushed(spawn, probe, tmp_path):
    from pneuservo_sim.analysis.reader import open_bag, read_topics
    node, ex = probe
    plant = spawn(exe('plant'), *ros_args('mode:=realtime', 'rate:=500.0', 'watchdog_timeout:=10.0'))
    rng = random.Random(11)
    for i in range(5):
        status = tmp_path / f'rec{i}.json'
        rec = spawn(exe('recorder'), *ros_args(f'output:={tmp_path / f"bag{i}"}', 'flush_interval:=0.2',
                                               f'status_file:={status}', f'topics:=["{NS}/{c.JOINT_STATE}"]'))

        def flushed() -> int:
            try:
                return json.loads(status.read_text())['counts'].get(f'{NS}/{c.JOINT_STATE}', 0)
            except (OSError, ValueError, KeyError):
                return 0
        assert spin_until(ex, lambda: flushed() > 0, 60.0), rec.output()
        end = time.monotonic() + rng.uniform(0.3, 1.5)
        while time.monotonic() < end:                          # a random moment, spinning meanwhile
            ex.spin_once(timeout_sec=0.02)
        at_last_flush = flushed()
        os.killpg(rec.proc.pid, signal.SIGKILL)
        rec.proc.wait(10)
        sig, _ = read_topics(open_bag(tmp_path / f'bag{i}'), [f'{NS}/{c.JOINT_STATE}'])
        n = sig[f'{NS}/{c.JOINT_STATE}']['log_time'].size
        assert n >= at_last_flush, (i, n, at_last_flush)      # lost at most the unflushed tail
        assert np.all(np.diff(sig[f'{NS}/{c.JOINT_STATE}']['stamp']) > 0)
    assert plant.stop() == 0
    assert Path(tmp_path / 'bag0').is_dir()
