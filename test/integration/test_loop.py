"""The nodes in the loop, as processes: start/stop, parameters, lockstep = offline, watchdog,
recorder completeness, player timing, a whole ``sil`` scenario."""
from __future__ import annotations

import json
import math
import os
import signal
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from pneuservo_sim.loop import contract as c

from .procs import NS, call_service, exe, machine_note, ros_args, spin_until
from .procs import run_sil as _sil


def _scenario(tmp_path: Path, **over) -> Path:
    doc = {
        'name': 'itest', 'controller': 'small', 'mode': 'lockstep', 'rate': 1000.0, 'duration': 0.6,
        'plant': {'sensor_noise_std': 0.002, 'sensor_seed': 7},
        'setpoint': {'type': 'sequence', 'segments': [
            {'at': 0.0, 'profile': {'type': 'constant', 'value': 0.0}},
            {'at': 0.05, 'profile': {'type': 'sine', 'amplitude': 0.005, 'frequency': 2.0, 'start': 0.05}}]},
        'disturbance': {'type': 'random', 'std': 30.0, 'hold': 0.02, 'duration': 0.6, 'seed': 3},
        'runs': [{'name': 'a', 'plant': {'load_mass': 2.0}}],
    }
    doc.update(over)
    p = tmp_path / 'itest.yaml'
    p.write_text(yaml.safe_dump(doc))
    return p


@pytest.fixture(scope='module')
def sil_run(tmp_path_factory):
    """One lockstep sil run of a short scenario (noise, sine setpoint, random load), shared."""
    from ..conftest import new_domain_id
    tmp = tmp_path_factory.mktemp('sil')
    sc = _scenario(tmp)
    out = tmp / 'out'
    proc = _sil(sc, out, new_domain_id())
    return sc, out, proc


def test_sil_scenario_runs_and_writes_bag_metrics_report(sil_run):
    sc, out, proc = sil_run
    assert proc.returncode == 0, proc.stdout + proc.stderr
    run = out / 'a'
    doc = json.loads((run / 'metrics.json').read_text())
    assert doc['steps_simulated'] == 600 and doc['mode'] == 'lockstep'
    assert (run / 'bag' / 'metadata.yaml').is_file()
    assert (out / 'report.md').read_text().startswith('# itest')
    assert '| a | 2 |' in proc.stdout                       # the summary table
    assert doc['metrics']['iae'] > 0 and doc['metrics']['u_peak'] <= 10.0


@pytest.mark.determinism
def test_lockstep_samples_equal_the_offline_closed_loop(sil_run):
    """Determinism of one code path: the nodes and the offline loop call the same kernels in the same binary."""
    from pneuservo_sim.analysis.offline_match import TOLERANCE, offline_differences
    from pneuservo_sim.analysis.signals import read_run
    from pneuservo_sim.loop.scenario import load_scenario, run_offline
    sc_path, out, proc = sil_run
    assert proc.returncode == 0, proc.stderr
    sc = load_scenario(sc_path)
    ref = run_offline(sc, sc.run('a'))
    diffs = offline_differences(read_run(out / 'a' / 'bag', NS), ref)
    assert set(diffs) >= {'measured position', 'command', 'load force', 'setpoint'}
    for name, d in diffs.items():
        assert d <= TOLERANCE, name
    assert np.ptp(ref.load_force) > 10 and np.ptp(ref.measured) > 1e-3    # the run did something


def test_recorder_holds_every_published_message(sil_run):
    from mcap.reader import make_reader
    _, out, proc = sil_run
    assert proc.returncode == 0, proc.stderr
    run = out / 'a'
    plant = json.loads((run / 'plant_status.json').read_text())
    meta = yaml.safe_load((run / 'bag' / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['version'] == 9 and meta['storage_identifier'] == 'mcap'
    counts = {t['topic_metadata']['name']: t['message_count'] for t in meta['topics_with_message_count']}
    n = plant['steps']
    resent = plant['counts']['states_resent']      # states sent again while the plant waited
    assert counts[f'{NS}/{c.JOINT_STATE}'] == plant['published'][c.JOINT_STATE] == n + 1 + resent
    for topic in (c.PRESSURE_A, c.PRESSURE_B):
        assert counts[f'{NS}/{topic}'] == plant['published'][topic] == n + 1
    # the controller answers every state (n + 1, plus at most one repeat per re-sent state);
    # setpoint and disturbance publish held streams: every sample they count, at most one per period
    assert n + 1 <= counts[f'{NS}/{c.VALVE_COMMAND}'] <= n + 1 + resent
    for node, topic in (('setpoint', 'setpoint'), ('disturbance', c.LOAD_FORCE)):
        published = json.loads((run / f'{node}_status.json').read_text())['published']
        assert counts[f'{NS}/{topic}'] == published <= n + 1, topic
    from pneuservo_ros.sil import CLOCK_EVERY
    assert counts[c.CLOCK] == n // CLOCK_EVERY + 1          # /clock every CLOCK_EVERY periods
    qos = [t['topic_metadata']['offered_qos_profiles'] for t in meta['topics_with_message_count']]
    assert all(q for q in qos)
    # an independent reader (mcap-ros2-support) sees the same messages and the stored schemas
    mcap_file = next((run / 'bag').glob('*.mcap'))
    with open(mcap_file, 'rb') as fh:
        reader = make_reader(fh)
        summary = reader.get_summary()
        schemas = {s.name: s.encoding for s in summary.schemas.values()}
        per_topic: dict[str, int] = {}
        for _, channel, _ in reader.iter_messages():
            per_topic[channel.topic] = per_topic.get(channel.topic, 0) + 1
    assert schemas['sensor_msgs/msg/JointState'] == 'ros2msg'
    assert per_topic == counts


def test_every_node_starts_and_stops_cleanly(spawn, probe, tmp_path):
    from diagnostic_msgs.msg import DiagnosticArray
    node, ex = probe
    seen: set[str] = set()
    node.create_subscription(DiagnosticArray, c.DIAGNOSTICS, lambda m: seen.update(s.name for s in m.status), 50)
    procs = {
        'plant': spawn(exe('plant'), *ros_args('mode:=realtime', 'rate:=200.0')),
        'controller': spawn(exe('controller'), *ros_args('mode:=realtime', 'rate:=200.0', 'controller:=paper_small')),
        'setpoint': spawn(exe('setpoint'), *ros_args('mode:=realtime', 'rate:=100.0')),
        'disturbance': spawn(exe('disturbance'), *ros_args('mode:=realtime', 'rate:=100.0')),
        'recorder': spawn(exe('recorder'), *ros_args(f'output:={tmp_path / "bag"}')),
    }
    want = {f'pneuservo: {NS}/{n}' for n in ('plant', 'controller', 'setpoint', 'disturbance')}
    assert spin_until(ex, lambda: want <= seen, 60.0), (seen, {n: p.output() for n, p in procs.items()})
    for name, p in procs.items():
        assert p.proc.poll() is None, (name, p.output())
        # SIGINT (Ctrl-C) for most, SIGTERM (what systemd and docker send) for the setpoint node
        assert p.stop(sig=signal.SIGTERM if name == 'setpoint' else signal.SIGINT) == 0, (name, p.output())
        assert 'Traceback' not in p.output(), (name, p.output())
    assert (tmp_path / 'bag' / 'metadata.yaml').is_file()       # SIGINT closed the bag


def _get(node, ex, target: str, name: str):
    from rcl_interfaces.srv import GetParameters
    from rclpy.parameter import parameter_value_to_python
    res = call_service(node, ex, GetParameters, f'{NS}/{target}/get_parameters', GetParameters.Request(names=[name]))
    return parameter_value_to_python(res.values[0])


def _set(node, ex, target: str, name: str, value):
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import Parameter
    req = SetParameters.Request(parameters=[Parameter(name, value=value).to_parameter_msg()])
    return call_service(node, ex, SetParameters, f'{NS}/{target}/set_parameters', req).results[0]


@pytest.mark.parametrize('target, name, bad, good', [
    ('controller', 'setpoint_limit', [-1.0, math.nan, math.inf, 'wide', 5], 0.02),
    ('controller', 'rate', [500.0], None),                                  # read-only
    ('plant', 'load_mass', [-1.0, 5000.0, math.nan, 'heavy'], 2.5),
    ('plant', 'watchdog_timeout', [0.0, math.inf], 0.2),
    ('setpoint', 'profile', ['{type: warp}', '[1, 2]', '{type: step, value: 0.5}', '{type: step'],
     '{type: step, time: 0.1, value: 0.004}'),
    ('disturbance', 'profile', ['{type: sine, amplitude: 1.0}', 'not: [valid'], '{type: constant, value: 3.0}'),
])
def test_invalid_parameter_updates_are_refused_with_a_reason_and_a_warn(spawn, probe, target, name, bad, good):
    node, ex = probe
    extra = ('controller:=paper_small',) if target == 'controller' else ()
    proc = spawn(exe(target), *ros_args('mode:=realtime', 'rate:=100.0', *extra))
    before = _get(node, ex, target, name)
    for v in bad:
        res = _set(node, ex, target, name, v)
        assert not res.successful and res.reason, (name, v)
        assert proc.proc.poll() is None, proc.output()
        assert _get(node, ex, target, name) == before, (name, v)
    if good is not None:
        res = _set(node, ex, target, name, good)
        assert res.successful, res.reason
        assert _get(node, ex, target, name) == good
    assert proc.stop() == 0, proc.output()
    # one WARN per refusal, naming the parameter and the value, also those rclpy refuses by its
    # descriptor (read-only, wrong type, out of range) before any callback of the node runs
    warned = [ln for ln in proc.output().splitlines() if f'refused parameter update {name}=' in ln]
    assert len(warned) == len(bad) and all('WARN' in ln for ln in warned), proc.output()
    assert all(repr(v) in ln or str(v) in ln for v, ln in zip(bad, warned)), warned


def test_invalid_start_up_parameters_stop_the_node_with_a_message(spawn):
    p = spawn(exe('controller'), *ros_args('controller:=no_such_controller'))
    assert p.proc.wait(60) == 2
    assert 'no_such_controller' in p.output()
    p = spawn(exe('setpoint'), *ros_args('profile:="{type: step, time: 0.1, value: 0.2}"'))   # beyond the stroke
    assert p.proc.wait(60) == 2
    assert 'outside the stroke' in p.output()


@pytest.mark.realtime
def test_plant_watchdog_puts_the_valve_to_neutral(spawn, probe):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from sensor_msgs.msg import JointState
    node, ex = probe
    diags: list[tuple[float, DiagnosticStatus]] = []
    states: list[JointState] = []
    node.create_subscription(DiagnosticArray, c.DIAGNOSTICS, lambda m: diags.extend(
        (time.monotonic(), s) for s in m.status if s.name.endswith('/plant')), 50)
    node.create_subscription(JointState, c.JOINT_STATE, states.append, 100)
    cmd = node.create_publisher(JointState, c.VALVE_COMMAND, 10)
    proc = spawn(exe('plant'), *ros_args('mode:=realtime', 'rate:=500.0', 'watchdog_timeout:=0.05'))
    assert spin_until(ex, lambda: len(states) > 10, 60.0), proc.output()
    # commands keep it running: the piston moves, no error
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        cmd.publish(JointState(name=['valve'], effort=[0.5]))
        ex.spin_once(timeout_sec=0.005)
    assert states[-1].position[0] > 1e-3
    n_err = sum(s.level == DiagnosticStatus.ERROR for _, s in diags)
    t_stop = time.monotonic()
    assert spin_until(ex, lambda: sum(s.level == DiagnosticStatus.ERROR for _, s in diags) > n_err, 5.0)
    t_err, err = next((t, s) for t, s in diags[::-1] if s.level == DiagnosticStatus.ERROR)
    assert 'valve neutral' in err.message
    assert t_err - t_stop < 0.05 + 0.5, machine_note()   # timeout plus delivery slack of this test process
    # valve neutral: the piston slows down and stays inside the stroke
    n0 = len(states)
    assert spin_until(ex, lambda: len(states) > n0 + 200, 10.0)
    assert abs(states[-1].velocity[0]) < abs(max(s.velocity[0] for s in states[:n0])) and abs(states[-1].position[0]) <= 0.025
    assert proc.stop() == 0


@pytest.mark.realtime
def test_player_replays_with_the_original_timing(spawn, probe, tmp_path):
    from pneuservo_sim.analysis.writer import TYPESTORE, BagWriter
    from sensor_msgs.msg import JointState
    node, ex = probe
    bag = tmp_path / 'bag'
    w = BagWriter(bag)
    w.add_topic(f'{NS}/{c.JOINT_STATE}', 'sensor_msgs/msg/JointState')
    JS = TYPESTORE.types['sensor_msgs/msg/JointState']
    from rosbags.typesys.stores.ros2_jazzy import builtin_interfaces__msg__Time as T
    from rosbags.typesys.stores.ros2_jazzy import std_msgs__msg__Header as H
    for k in range(40):                                  # 40 messages, 20 ms apart
        msg = JS(header=H(stamp=T(sec=0, nanosec=k * 20_000_000), frame_id=''), name=['piston'],
                 position=np.array([float(k)]), velocity=np.array([]), effort=np.array([]))
        w.write(f'{NS}/{c.JOINT_STATE}', k * 20_000_000, bytes(TYPESTORE.serialize_cdr(msg, JS.__msgtype__)))
    w.close()
    got: list[tuple[float, float]] = []
    node.create_subscription(JointState, c.JOINT_STATE, lambda m: got.append((time.monotonic(), m.position[0])), 100)
    proc = spawn(exe('player'), *ros_args(f'bag:={bag}', 'rate:=2.0', 'start_delay:=1.5'))
    assert spin_until(ex, lambda: len(got) == 40, 60.0), proc.output()
    assert [v for _, v in got] == [float(k) for k in range(40)]
    gaps = np.diff([t for t, _ in got])
    assert abs(float(np.median(gaps)) - 0.010) < 0.003, machine_note()      # 20 ms / rate 2
    assert abs((got[-1][0] - got[0][0]) - 39 * 0.010) < 0.1, machine_note()
    assert proc.proc.wait(30) == 0, proc.output()


def test_recorder_killed_leaves_a_bag_readable_to_its_last_chunk(spawn, probe, tmp_path):
    from mcap.exceptions import McapError
    from mcap.records import Message
    from mcap.stream_reader import StreamReader
    node, ex = probe
    plant = spawn(exe('plant'), *ros_args('mode:=realtime', 'rate:=500.0'))
    rec = spawn(exe('recorder'), *ros_args(f'output:={tmp_path / "bag"}', 'flush_interval:=0.1',
                                           f'status_file:={tmp_path / "rec.json"}'))

    def recorded() -> int:
        try:
            return json.loads((tmp_path / 'rec.json').read_text())['counts'].get(f'{NS}/{c.JOINT_STATE}', 0)
        except (OSError, ValueError, KeyError):
            return 0
    assert spin_until(ex, lambda: recorded() > 300, 60.0), rec.output()
    os.killpg(rec.proc.pid, signal.SIGKILL)
    rec.proc.wait(10)
    n = 0
    with open(next((tmp_path / 'bag').glob('*.mcap')), 'rb') as fh:
        try:
            for r in StreamReader(fh, skip_magic=False).records:
                n += isinstance(r, Message)
        except (McapError, EOFError, ValueError):
            pass                                             # the torn tail
    assert n >= 300
    assert plant.stop() == 0


@pytest.mark.realtime
def test_controller_refuses_nan_clamps_over_stroke_and_goes_neutral_on_stale_feedback(spawn, probe):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from sensor_msgs.msg import JointState
    node, ex = probe
    diags: list[DiagnosticStatus] = []
    cmds: list[float] = []
    node.create_subscription(DiagnosticArray, c.DIAGNOSTICS, lambda m: diags.extend(
        s for s in m.status if s.name.endswith('/controller')), 50)
    node.create_subscription(JointState, c.VALVE_COMMAND, lambda m: cmds.append(m.effort[0]), 100)
    fb = node.create_publisher(JointState, c.JOINT_STATE, 10)
    sp = node.create_publisher(JointState, 'setpoint', 10)
    proc = spawn(exe('controller'), *ros_args('mode:=realtime', 'rate:=200.0', 'controller:=paper_small',
                                              'feedback_timeout:=0.1'))

    def feed(seconds: float, setpoints=()) -> None:
        end = time.monotonic() + seconds
        for r in setpoints:
            sp.publish(JointState(name=['piston'], position=[r]))
        while time.monotonic() < end:
            fb.publish(JointState(name=['piston'], position=[0.0], velocity=[0.0], effort=[0.0]))
            ex.spin_once(timeout_sec=0.005)

    assert spin_until(ex, lambda: node.count_subscribers(c.JOINT_STATE) >= 1, 30.0)
    feed(1.0)
    assert cmds and all(u == 0.0 for u in cmds[-20:])           # at rest at the setpoint
    feed(0.5, [math.nan, math.inf, 0.3])                       # refused, refused, clamped to 0.025

    def counted() -> bool:
        last = {kv.key: kv.value for kv in diags[-1].values} if diags else {}
        return last.get('setpoints_refused') == '2' and last.get('setpoints_clamped') == '1'
    end = time.monotonic() + 5.0                                 # diagnostics come at 1 Hz
    while not counted() and time.monotonic() < end:
        feed(0.1)
    assert counted(), [(kv.key, kv.value) for kv in diags[-1].values]
    assert all(math.isfinite(u) for u in cmds) and cmds[-1] > 0.0    # drives towards +25 mm
    assert spin_until(ex, lambda: any(s.level == DiagnosticStatus.WARN for s in diags), 5.0)  # feedback stopped
    n = len(cmds)
    assert spin_until(ex, lambda: len(cmds) > n + 10, 5.0)
    assert cmds[-5:] == [0.0] * 5                                 # valve neutral
    assert 'stale' in next(s.message for s in diags if s.level == DiagnosticStatus.WARN)
    assert proc.stop() == 0, proc.output()


@pytest.mark.realtime
def test_realtime_plant_is_paced_by_the_wall_clock_and_reports_its_timing(spawn, probe):
    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import JointState
    node, ex = probe
    stamps: list[float] = []
    diag: dict[str, str] = {}
    node.create_subscription(JointState, c.JOINT_STATE, lambda m: stamps.append(
        m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec), 500)
    node.create_subscription(DiagnosticArray, c.DIAGNOSTICS, lambda m: [diag.update(
        {kv.key: kv.value for kv in s.values}) for s in m.status if s.name.endswith('/plant')], 50)
    proc = spawn(exe('plant'), *ros_args('mode:=realtime', 'rate:=200.0', 'watchdog_timeout:=10.0'))
    assert spin_until(ex, lambda: len(stamps) > 300 and 'period_error_p99_s' in diag, 60.0), proc.output()
    gaps = np.diff(stamps[50:])
    assert abs(float(np.median(gaps)) - 0.005) < 5e-4, machine_note()   # wall-clock stamps one period apart
    assert 'deadline_misses' in diag and float(diag['period_error_p50_s']) < 0.005, (diag, machine_note())
    assert proc.stop() == 0, proc.output()


@pytest.mark.determinism
def test_recorder_bag_bulk_decoding_equals_mcap_ros2_sample_by_sample(sil_run):
    """Exact equality: both decoders reinterpret the same CDR bytes as float64, no arithmetic."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from pneuservo_sim.analysis.reader import open_bag, read_topics
    _, out, proc = sil_run
    assert proc.returncode == 0, proc.stderr
    bag = open_bag(out / 'a' / 'bag')
    topics = [f'{NS}/{t}' for t in (c.JOINT_STATE, c.VALVE_COMMAND, c.LOAD_FORCE, c.PRESSURE_A)]
    sig, stats = read_topics(bag, topics)
    assert stats == {'bulk': sum(bag.topics[t].count for t in topics), 'per_message': 0}
    assert all(bag.topics[t].count >= 601 for t in topics if c.LOAD_FORCE not in t)
    assert bag.topics[f'{NS}/{c.LOAD_FORCE}'].count >= 60              # a held stream: per change and /clock tick
    ref: dict[str, list] = {t: [] for t in topics}
    with open(bag.files[0], 'rb') as fh:
        for _, channel, message, msg in make_reader(fh, decoder_factories=[DecoderFactory()]).iter_decoded_messages(
                topics=topics):
            ref[channel.topic].append((message.log_time, msg))
    for t in topics:
        ref[t].sort(key=lambda x: x[0])
    js = [m for _, m in ref[f'{NS}/{c.JOINT_STATE}']]
    assert np.array_equal(sig[f'{NS}/{c.JOINT_STATE}']['position0'], [m.position[0] for m in js])
    assert np.array_equal(sig[f'{NS}/{c.JOINT_STATE}']['effort0'], [m.effort[0] for m in js])
    assert np.array_equal(sig[f'{NS}/{c.JOINT_STATE}']['stamp'], [m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
                                                             for m in js])
    assert np.array_equal(sig[f'{NS}/{c.VALVE_COMMAND}']['effort0'], [m.effort[0] for _, m in ref[f'{NS}/{c.VALVE_COMMAND}']])
    assert np.array_equal(sig[f'{NS}/{c.LOAD_FORCE}']['force.x'], [m.wrench.force.x for _, m in ref[f'{NS}/{c.LOAD_FORCE}']])
    assert np.array_equal(sig[f'{NS}/{c.PRESSURE_A}']['fluid_pressure'],
                          [m.fluid_pressure for _, m in ref[f'{NS}/{c.PRESSURE_A}']])
    assert np.array_equal(sig[f'{NS}/{c.JOINT_STATE}']['log_time'], [t for t, _ in ref[f'{NS}/{c.JOINT_STATE}']])


def test_sil_metrics_come_from_the_metrics_step(sil_run):
    _, out, proc = sil_run
    doc = json.loads((out / 'a' / 'metrics.json').read_text())
    assert doc['metrics']['decoded']['bulk'] > 0 and doc['metrics']['envelope_case'] == 'small'
    assert (out / 'a' / 'report.md').read_text().startswith('# itest / a')
    assert {Path(p).name for p in doc['plots']} >= {'overview.png'}
    assert all((out / 'a' / 'plots' / Path(p).name).is_file() for p in doc['plots'])


def test_sil_bag_holds_the_nodes_start_messages_on_rosout(sil_run):
    """Nodes log through their logger, so the start lines reach /rosout and the recorder's bag."""
    from rosbags.highlevel import AnyReader
    _, out, proc = sil_run
    assert proc.returncode == 0, proc.stderr
    logs: dict[str, list[tuple[int, str]]] = {}
    with AnyReader([out / 'a' / 'bag']) as reader:
        conns = [conn for conn in reader.connections if conn.topic == c.ROSOUT]
        assert conns and conns[0].msgtype == 'rcl_interfaces/msg/Log'
        for conn, _, raw in reader.messages(connections=conns):
            m = reader.deserialize(raw, conn.msgtype)
            logs.setdefault(m.name, []).append((m.level, m.msg))
    info = 20
    expect = {'pneuservo.plant': 'lockstep at 1000 Hz in /pneuservo', 'pneuservo.controller': 'controller small',
              'pneuservo.setpoint': 'setpoint profile', 'pneuservo.disturbance': 'load_force profile',
              'pneuservo.recorder': 'recording'}
    for name, text in expect.items():
        assert any(level == info and text in msg for level, msg in logs.get(name, [])), (name, logs.get(name))
    assert any('finished: 600 steps' in msg for _, msg in logs['pneuservo.plant'])


def test_a_volatile_setpoint_from_topic_pub_steers_a_lockstep_loop_with_setpoint_source_latest(spawn, probe):
    """What `ros2 topic pub` does (a volatile, reliable writer; header stamp 0) against a lockstep
    plant and controller: with ``setpoint_source:=latest`` the controller's reader matches it and
    the piston goes to the setpoint."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState
    node, ex = probe
    states: list[JointState] = []
    node.create_subscription(JointState, c.JOINT_STATE, states.append, 1000)
    pub = node.create_publisher(JointState, c.SETPOINT, QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                                                                  durability=DurabilityPolicy.VOLATILE))
    spawn(exe('controller'), *ros_args('mode:=lockstep', 'use_sim_time:=true', 'controller:=small',
                                       'setpoint_source:=latest'))
    plant = spawn(exe('plant'), *ros_args('mode:=lockstep', 'use_sim_time:=true', 'load_force_source:=none',
                                          'min_subscribers:=2'))
    assert spin_until(ex, lambda: len(states) > 100, 60.0), plant.output()
    assert spin_until(ex, lambda: pub.get_subscription_count() >= 1, 10.0)
    assert abs(states[-1].position[0]) < 1e-4                   # holding its first position
    pub.publish(JointState(name=[c.PISTON], position=[0.005]))
    assert spin_until(ex, lambda: states[-1].position[0] > 0.0045, 60.0), (states[-1].position, plant.output())


@pytest.fixture(scope='module')
def pressure_sil_run(tmp_path_factory):
    """A lockstep sil run of the pressure-feedback controller (noisy, quantised transducers)."""
    from ..conftest import new_domain_id
    tmp = tmp_path_factory.mktemp('sil_pressure')
    sc = _scenario(tmp, controller='wide_pressure', plant={'sensor_seed': 7},
                   runs=[{'name': 'a', 'plant': {'load_mass': 30.0}}])
    out = tmp / 'out'
    return sc, out, _sil(sc, out, new_domain_id())


@pytest.mark.determinism
def test_a_pressure_feedback_controller_over_ros_equals_its_offline_run(pressure_sil_run):
    """The controller subscribes to both chamber pressures for a version-2 file and pairs each
    state with its pressures by stamp: the bag equals the offline loop as for a position-only law."""
    from pneuservo_sim.analysis.offline_match import TOLERANCE, offline_differences
    from pneuservo_sim.analysis.signals import read_run
    from pneuservo_sim.loop.scenario import load_scenario, run_offline
    sc_path, out, proc = pressure_sil_run
    assert proc.returncode == 0, proc.stdout + proc.stderr
    sc = load_scenario(sc_path)
    ref = run_offline(sc, sc.run('a'))
    diffs = offline_differences(read_run(out / 'a' / 'bag', NS), ref)
    assert all(d <= TOLERANCE for d in diffs.values()), diffs
    assert np.ptp(ref.pressure_a) > 1e3                     # the pressures moved (and were read)


@pytest.fixture(scope='module')
def friction_sil_run(tmp_path_factory):
    """The demo's frictional scenario (config/scenarios/friction.yaml) over ROS, both runs."""
    from ..conftest import new_domain_id
    tmp = tmp_path_factory.mktemp('sil_friction')
    sc = Path(__file__).resolve().parents[2] / 'config' / 'scenarios' / 'friction.yaml'
    out = tmp / 'out'
    return sc, out, _sil(sc, out, new_domain_id())


@pytest.mark.determinism
def test_the_demos_frictional_run_comes_to_rest_and_equals_its_offline_run(friction_sil_run):
    """make demo's cylinder with static friction: with the rest band the piston rests after each
    move (its measured position does not change over the last second), without it the piston
    hunts; both bags equal the offline loop, and so do the step metrics of the bags."""
    from pneuservo_sim.analysis.offline_match import TOLERANCE, offline_differences
    from pneuservo_sim.analysis.signals import read_run
    from pneuservo_sim.loop.cli import run_scenario_offline
    from pneuservo_sim.loop.scenario import load_scenario, run_offline
    sc_path, out, proc = friction_sil_run
    assert proc.returncode == 0, proc.stdout + proc.stderr
    sc = load_scenario(sc_path)
    span = {}
    for name in ('rest_band', 'no_band'):
        ref = run_offline(sc, sc.run(name))
        diffs = offline_differences(read_run(out / name / 'bag', NS), ref)
        assert set(diffs) >= {'measured position', 'command'} and all(d <= TOLERANCE for d in diffs.values()), diffs
        bag_steps = json.loads((out / name / 'metrics.json').read_text())['metrics']['steps']
        off_steps = run_scenario_offline(str(sc_path), name)['metrics']['steps']
        assert len(bag_steps) == len(off_steps) == 2
        for b, o in zip(bag_steps, off_steps):      # the same samples; times differ by rounding only
            for key in ('rise_time_s', 'settling_time_s', 'overshoot_pct', 'steady_state_error'):
                assert b[key] == pytest.approx(o[key], rel=1e-9, abs=1e-12), (name, key)
        tail = ref.t > sc.duration - 1.0
        span[name] = float(np.ptp(ref.measured[tail]))
    assert span['rest_band'] == 0.0 and span['no_band'] > 1e-4, span
