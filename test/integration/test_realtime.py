"""Real time as a ROS user runs it: the loop at 1 kHz applies a command every period and answers its
parameter services; a late recorder or echo sees live data, not history."""
from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
from pneuservo_sim.loop import contract as c

from .procs import NS, call_service, exe, machine_note, ros_args, spin_until, wait_until

pytestmark = pytest.mark.realtime


def _finished(status: Path) -> bool:
    """Whether the plant's status file says its run finished (not yet written, or mid-write: no)."""
    try:
        return json.loads(status.read_text()).get('finished', False)
    except (OSError, ValueError):
        return False


def _get_parameter(node, ex, fqn: str, name: str):
    from rcl_interfaces.srv import GetParameters
    reply = call_service(node, ex, GetParameters, f'{fqn}/get_parameters', GetParameters.Request(names=[name]))
    return reply.values[0]


def test_realtime_loop_at_1khz_applies_commands_reaches_the_setpoint_and_answers_parameters(spawn, probe, tmp_path):
    """Plant and controller at 1 kHz for 5 s of wall time (the README's recipe). The plant counts
    the periods in which it applied a new valve command; before the fix it never handled a
    callback at 1 kHz (no command, no parameter service)."""
    node, ex = probe
    status = tmp_path / 'plant.json'
    rt = ('mode:=realtime', 'rate:=1000.0')
    ctl = spawn(exe('controller'), *ros_args(*rt, 'controller:=small'))
    sp = spawn(exe('setpoint'), *ros_args('mode:=realtime', 'rate:=100.0', 'start_on:=joint_state',
                                          'profile:="{type: step, time: 0.5, value: 0.005}"'))
    plant = spawn(exe('plant'), *ros_args(*rt, 'duration:=5.0', 'load_force_source:=none', 'wait_for_loop:=true',
                                          'min_subscribers:=2', f'status_file:={status}'))
    # the parameter services answer while the loop runs (the old loop starved them)
    rate = _get_parameter(node, ex, f'{NS}/plant', 'rate')
    assert rate.double_value == 1000.0
    assert _get_parameter(node, ex, f'{NS}/controller', 'controller').string_value == 'small'

    # a light poll (no spinning, no forks) so the test itself does not load the 2 cores
    assert wait_until(lambda: _finished(status), 90.0, interval=0.5), plant.output() + machine_note()
    doc = json.loads(status.read_text())
    t, counts = doc['timing'], doc['counts']
    assert doc['steps'] == 5000
    # that the loop does its work: a new command applied in most periods (the old loop: none).
    # How many is a timing figure: the goal, >= 99 %, is measured by bench/sil_bench.py (make bench),
    # not here. On this 2-core VM a loaded minute (a fresh-clone CI on 2026-12-17) took a correct
    # loop to 86-93 %, so this bound only separates a closed loop from a dead one.
    assert t['command_fraction'] >= 0.75, (t, counts, machine_note())
    assert t['first_command_step'] < 1000, (t, machine_note())   # connected within 1 s (discovery)
    assert counts['periods_with_command'] >= 0.75 * (5000 - t['first_command_step']), (counts, machine_note())
    assert abs(doc['position_m'] - 0.005) < 2e-4, (doc['position_m'], machine_note())   # 4.5 s after the step
    for p in (plant, ctl, sp):
        assert p.stop() == 0, p.output()
        assert 'Traceback' not in p.output()
    assert 'realtime at 1000 Hz in /pneuservo' in plant.output()
    assert 'latency compute p50/p99' in ctl.output()


def test_late_recorder_and_echo_see_live_data_only(spawn, probe, tmp_path):
    """Volatile signals in real time: a recorder started 3 s into a running loop records every loop
    topic, only samples stamped after it started, and loses none that a live subscriber got; a
    late subscriber's first sample is fresh (with the old transient-local depth of 20000 it was
    26 s old)."""
    from rosbags.highlevel import AnyReader
    from sensor_msgs.msg import JointState
    node, ex = probe
    rate = 500.0
    rt = ('mode:=realtime', f'rate:={rate}')
    spawn(exe('controller'), *ros_args(*rt, 'controller:=small'))
    spawn(exe('setpoint'), *ros_args('mode:=realtime', 'rate:=50.0',
                                     'profile:="{type: sine, amplitude: 0.004, frequency: 1.0}"'))
    plant = spawn(exe('plant'), *ros_args(*rt, 'load_force_source:=none', 'wait_for_loop:=true'))
    got: list[JointState] = []
    seen = node.create_subscription(JointState, c.JOINT_STATE, got.append, 10)
    assert spin_until(ex, lambda: len(got) > 50, 60.0), plant.output()    # the loop runs
    node.destroy_subscription(seen)
    spin_until(ex, lambda: False, 3.0)
    t_start = time.time()
    late: list[JointState] = []
    node.create_subscription(JointState, c.JOINT_STATE, late.append, 10)   # like `ros2 topic echo --once`
    rec_status = tmp_path / 'rec.json'
    bag = tmp_path / 'bag'
    topics = [f'{NS}/{t}' for t in (c.JOINT_STATE, c.VALVE_COMMAND, 'setpoint', c.PRESSURE_A,
                                    c.PRESSURE_B)]
    rec = spawn(exe('recorder'), '--ros-args', '-p', f'output:={bag}', '-p', f'status_file:={rec_status}',
                '-p', f'topics:={json.dumps(topics)}')
    assert spin_until(ex, lambda: bool(late), 10.0)
    # `ros2 param set /pneuservo/setpoint profile '"{...}"'`: ros2cli turns its value into a
    # ParameterValue with rclpy's get_parameter_value; quoted, the profile is a string and accepted
    from rcl_interfaces.msg import Parameter as ParamMsg
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import get_parameter_value
    quoted = get_parameter_value('"{type: sine, amplitude: 0.003, frequency: 1.0}"')
    assert quoted.string_value == '{type: sine, amplitude: 0.003, frequency: 1.0}'
    assert not isinstance(get_parameter_value('{type: sine}').string_value, str)   # why the quotes are needed
    reply = call_service(node, ex, SetParameters, f'{NS}/{c.SETPOINT}/set_parameters',
                         SetParameters.Request(parameters=[ParamMsg(name='profile', value=quoted)]))
    assert reply.results[0].successful, reply.results[0].reason
    first = late[0].header.stamp.sec + 1e-9 * late[0].header.stamp.nanosec
    assert first >= t_start - 0.05, f'late subscriber got a sample {t_start - first:.3f} s old'

    def recorded() -> dict:
        try:
            return json.loads(rec_status.read_text()).get('counts', {})
        except (OSError, ValueError):
            return {}
    assert spin_until(ex, lambda: all(recorded().get(t, 0) > 1000 for t in topics[:2]), 60.0), rec.output()
    assert rec.stop() == 0, rec.output()
    with AnyReader([bag]) as reader:
        stamps: dict[str, list[float]] = {t: [] for t in topics}
        for conn, _, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            stamps[conn.topic].append(msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec)
    for topic, ts in stamps.items():
        assert ts, f'{topic}: nothing recorded'
        assert min(ts) >= t_start, f'{topic}: a sample stamped {t_start - min(ts):.3f} s before the recorder started'
    js = sorted(stamps[f'{NS}/{c.JOINT_STATE}'])
    span = js[-1] - js[0]
    # nothing lost: every sample the test's own live subscriber got within the bag's span is in the
    # bag (a period the plant skipped on a loaded VM is in neither, so this does not hang on speed)
    live = {round(m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec, 6) for m in late}
    within = {v for v in live if js[0] <= v <= js[-1]}
    lost = within - {round(v, 6) for v in js}
    assert len(within) > 0.5 * span * rate and not lost, (len(within), sorted(lost)[:5], span, machine_note())
    assert len(js) >= 0.8 * span * rate, (len(js), span, machine_note())   # and the loop ran at about its rate
    assert max(b - a for a, b in zip(js, js[1:])) < 20 / rate, machine_note()
    assert Path(plant.log).exists()


def test_the_quick_start_a_one_shot_setpoint_moves_the_piston_and_the_bag_shows_one_step(spawn, probe, tmp_path):
    """The README's quick start with ``setpoint:=external``: plant, controller and recorder as the
    launch starts them (no setpoint node, the controller's ``setpoint_source: latest``), then one
    setpoint published once with default QoS (reliable, volatile) and stamp 0, as
    ``ros2 topic pub --once`` does, once the run is going. The piston arrives and stays; the
    plant's /diagnostics leave "waiting" at the first command; ``pneuservo-metrics`` of the bag
    finds one step, at the time the setpoint was received (not at stamp 0), with times from the
    run's first message, and plots the run."""
    import subprocess

    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import JointState
    node, ex = probe
    status, bag = tmp_path / 'plant.json', tmp_path / 'run1'
    rt = ('mode:=realtime', 'rate:=1000.0')
    rec = spawn(exe('recorder'), *ros_args(f'output:={bag}'))
    ctl = spawn(exe('controller'), *ros_args(*rt, 'controller:=small', 'setpoint_source:=latest'))
    plant = spawn(exe('plant'), *ros_args(*rt, 'duration:=4.0', 'load_force_source:=none', 'wait_for_loop:=true',
                                          f'status_file:={status}'))
    diag: list[tuple[int, str]] = []
    node.create_subscription(DiagnosticArray, c.DIAGNOSTICS, lambda m: diag.extend(
        (s.level[0] if isinstance(s.level, bytes) else s.level, s.message) for s in m.status if s.name.endswith('/plant')), 50)
    states: list[float] = []
    node.create_subscription(JointState, c.JOINT_STATE, lambda m: states.append(m.position[0]), 10)
    pub = node.create_publisher(JointState, c.SETPOINT, 10)
    assert spin_until(ex, lambda: pub.get_subscription_count() >= 2 and len(states) > 500, 60.0), \
        ctl.output() + plant.output() + rec.output()
    msg = JointState()
    msg.position = [0.01]
    pub.publish(msg)

    assert spin_until(ex, lambda: _finished(status), 90.0), plant.output() + machine_note()
    doc = json.loads(status.read_text())
    assert abs(doc['position_m'] - 0.01) < 2e-4, (doc['position_m'], machine_note())
    for p in (plant, ctl, rec):
        assert p.stop() == 0, p.output()
        assert 'Traceback' not in p.output()
    texts = [t for _, t in diag]
    assert any(t.startswith('realtime: running') for t in texts), texts
    first = next(i for i, t in enumerate(texts) if not t.startswith(('realtime: waiting', 'starting')))
    assert not [t for t in texts[first:] if 'waiting for the first valve command' in t], texts

    out = tmp_path / 'metrics.json'
    r = subprocess.run([exe('pneuservo-metrics'), str(bag), '--case', 'small', '--json', str(out), '--plots',
                        str(tmp_path / 'plots')], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    m = json.loads(out.read_text())['metrics']
    step, = m['steps']
    assert (step['from'], step['to']) == (0.0, 0.01) and step['rise_time_s'] is not None, step
    assert 0.3 < step['t_start_s'] < m['duration_s'] and m['clock'] == 'wall' and m['time_origin_s'] > 1e9
    assert m['stamps_off_clock'] == {c.SETPOINT: 1} and "stamped off the run's clock" in r.stderr
    assert (tmp_path / 'plots' / 'overview.png').stat().st_size > 10_000
