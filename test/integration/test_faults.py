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

from .procs import NS, exe, ros_args, run_sil as _sil, spin_until


def test_controller_killed_watchdog_neutral_then_bumpless_restart(spawn, probe, tmp_path):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from sensor_msgs.msg import JointState
    node, ex = probe
    rate, timeout = 200.0, 0.05
    cmds: list[tuple[float, float]] = []
    states: list[JointState] = []
    errors: list[tuple[float, str]] = []
    node.create_subscription(JointState, 'valve_command', lambda m: cmds.append(
        (m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec, m.effort[0])), 1000)
    node.create_subscription(JointState, 'joint_state', states.append, 1000)
    node.create_subscription(DiagnosticArray, '/diagnostics', lambda m: errors.extend(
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
    assert spin_until(ex, lambda: len(cmds) > 200 and states and abs(states[-1].position[0] - 0.008) < 5e-4
                      and recorded('valve_command') > 100, 60.0), (ctl.output(), plant.output(), rec.output())
    os.killpg(ctl.proc.pid, signal.SIGKILL)
    ctl.proc.wait(10)
    n_err = len(errors)
    assert spin_until(ex, lambda: len(errors) > n_err, 5.0), plant.output()
    t_last_cmd = max(t for t, _ in cmds)
    t_trip, msg = errors[-1]
    assert 'valve neutral' in msg
    # the plant's own measure: the command it last received was this old when the valve went to
    # neutral, at most the timeout plus two control periods
    import re
    silent = float(re.search(r'no valve command for ([0-9.]+) s', msg).group(1))
    assert timeout <= silent <= timeout + 2 / rate, msg
    # and on the shared clock, from the last command's stamp (its delivery adds a little)
    assert t_trip - t_last_cmd <= timeout + 2 / rate + 0.05, (t_trip - t_last_cmd)
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        ex.spin_once(timeout_sec=0.02)
    assert max(abs(s.position[0]) for s in states) <= 0.025
    # restart: bumpless, the first command is ~0 V and the loop holds the setpoint again
    n_cmd = len(cmds)
    y_before = states[-1].position[0]
    ctl2 = spawn(exe('controller'), *ros_args(*args))
    assert spin_until(ex, lambda: len(cmds) > n_cmd + 200, 60.0), ctl2.output()
    first = cmds[n_cmd][1]
    assert abs(first) < 0.05, first
    assert abs(states[-1].position[0] - 0.008) < 1e-3 and abs(states[-1].position[0] - y_before) < 2e-3
    for p in (ctl2, sp, plant, rec):
        assert p.stop() == 0, p.output()
    # the bag holds it: the gap in the commands and the plant's ERROR diagnostic
    from pneuservo_ros.bagio import TYPESTORE
    from pneuservo_ros.bagread import open_bag, read_topics
    from rosbags.rosbag2 import Reader
    with Reader(tmp_path / 'bag') as reader:
        diag = [c for c in reader.connections if c.topic == '/diagnostics']
        texts = [s.message for _, _, raw in reader.messages(connections=diag)
                 for s in TYPESTORE.deserialize_cdr(raw, 'diagnostic_msgs/msg/DiagnosticArray').status]
    assert any('watchdog' in t and 'valve neutral' in t for t in texts)
    # header stamps (log times are when the recorder took them, late on a loaded machine)
    sig, _ = read_topics(open_bag(tmp_path / 'bag'), [f'{NS}/valve_command'])
    t_cmd = np.sort(sig[f'{NS}/valve_command']['stamp'])
    gap = np.diff(t_cmd)
    assert gap.max() > 0.5 and t_cmd[np.argmax(gap)] == pytest.approx(t_last_cmd, abs=1e-6)   # the absence
