"""pneuservo-metrics on synthetic bags with known responses, on the real rosbag2 bags of
../shared/data/bags, and the bulk decoder against rosbags' deserialiser."""
from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml
from pneuservo_sim.loop import contract as c

NS = c.NAMESPACE
_REPO = Path(__file__).resolve().parents[3]
# ../shared next to the checkout (the workspace layout), else the machine's /work/shared
SHARED_BAGS = next((p for p in (_REPO.parent / 'shared' / 'data' / 'bags', Path('/work/shared/data/bags'))
                    if p.is_dir()), _REPO.parent / 'shared' / 'data' / 'bags')


def _ser(msgtype: str, **kw) -> bytes:
    from pneuservo_sim.analysis.writer import TYPESTORE
    return bytes(TYPESTORE.serialize_cdr(TYPESTORE.types[msgtype](**kw), msgtype))


def _header(t: float):
    from rosbags.typesys.stores.ros2_jazzy import builtin_interfaces__msg__Time as T
    from rosbags.typesys.stores.ros2_jazzy import std_msgs__msg__Header as H
    ns = int(round(t * 1e9))
    return H(stamp=T(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000), frame_id='')


def _js(t: float, pos: float, name: str = 'piston', effort: float = 0.0) -> bytes:
    return _ser('sensor_msgs/msg/JointState', header=_header(t), name=[name], position=np.array([pos]),
                velocity=np.array([0.0]), effort=np.array([effort]))


def _force(t: float, f: float) -> bytes:
    from rosbags.typesys.stores.ros2_jazzy import geometry_msgs__msg__Vector3 as V
    from rosbags.typesys.stores.ros2_jazzy import geometry_msgs__msg__Wrench as W
    return _ser('geometry_msgs/msg/WrenchStamped', header=_header(t),
                wrench=W(force=V(x=f, y=0.0, z=0.0), torque=V(x=0.0, y=0.0, z=0.0)))

def _envelope(case: str):
    from pneuservo_design.design_config import load_design_config
    return load_design_config().case(case).bounds.envelope(case)


def analyse(bag: Path, case: str | None = None) -> dict:
    """What pneuservo-metrics computes, through the library alone: decode, then measure."""
    from pneuservo_sim.analysis.run_metrics import run_metrics
    from pneuservo_sim.analysis.signals import read_run
    return {'metrics': run_metrics(read_run(bag), envelope=_envelope(case) if case else None)}



def write_bag(path: Path, t: np.ndarray, y: np.ndarray, r: np.ndarray, f: np.ndarray | None = None,
              storage: str = 'mcap', compression: str = '', setpoints: list[tuple[float, float]] | None = None) -> Path:
    """A bag of joint_state y(t), setpoint r(t) (and load_force f(t)) in one of rosbag2's storages;
    ``setpoints`` (time, value) replaces r(t) by setpoint messages at their own stamps."""
    from pneuservo_sim.analysis.writer import TYPESTORE
    from rosbags.rosbag2 import StoragePlugin, Writer
    w = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP if storage == 'mcap' else StoragePlugin.SQLITE3)
    if compression:
        from rosbags.rosbag2.enums import CompressionFormat, CompressionMode
        mode = 'storage' if compression.startswith('chunk') else compression      # chunk-zstd / chunk-lz4
        w.set_compression(CompressionMode[mode.upper()], CompressionFormat.ZSTD)
    w.open()
    if compression == 'chunk-lz4':                  # rosbags writes zstd chunks; lz4 ones like rosbag2's preset
        import lz4.frame
        w.storage.compression, w.storage.compressor = 'lz4', lz4.frame.compress
    cj = w.add_connection(f'{NS}/{c.JOINT_STATE}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    cs = w.add_connection(f'{NS}/{c.SETPOINT}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    cf = w.add_connection(f'{NS}/{c.LOAD_FORCE}', 'geometry_msgs/msg/WrenchStamped', typestore=TYPESTORE) \
        if f is not None else None
    sp = iter(sorted(setpoints or []))
    nxt = next(sp, None)
    for k, tk in enumerate(t):
        ns = int(round(tk * 1e9))
        while nxt is not None and nxt[0] <= tk:
            w.write(cs, int(round(nxt[0] * 1e9)), _js(nxt[0], nxt[1]))
            nxt = next(sp, None)
        w.write(cj, ns, _js(tk, y[k]))
        if setpoints is None:
            w.write(cs, ns, _js(tk, r[k]))
        if cf is not None:
            w.write(cf, ns, _force(tk, f[k]))
    w.close()
    return path


def first_order(t0=0.5, tau=0.1, amp=0.01, n=3000, dt=1e-3):
    t = np.arange(n) * dt
    r = np.where(t >= t0, amp, 0.0)
    y = np.where(t >= t0, amp * (1 - np.exp(-(t - t0) / tau)), 0.0)
    return t, y, r


@pytest.mark.parametrize('storage, compression', [('mcap', ''), ('sqlite3', ''), ('sqlite3', 'message'),
                                                  ('mcap', 'file'), ('mcap', 'message'), ('sqlite3', 'file')])
def test_first_order_step_has_the_analytic_metrics(tmp_path, storage, compression):
    t, y, r = first_order()
    bag = write_bag(tmp_path / 'bag', t, y, r, storage=storage, compression=compression)
    m = analyse(bag)['metrics']
    (s,) = m['steps']
    tau = 0.1
    assert s['rise_time_s'] == pytest.approx(tau * math.log(10), abs=1.5e-3)
    assert s['rise_time_10_90_s'] == pytest.approx(tau * math.log(9), abs=1.5e-3)
    assert s['settling_time_s'] == pytest.approx(tau * math.log(50), abs=1.5e-3)
    assert s['overshoot_pct'] == 0.0 and s['t_start_s'] == pytest.approx(0.5)
    # trapezoidal IAE: the analytic integral plus half a sample at the jump of e
    assert m['iae'] == pytest.approx(0.01 * tau * (1 - math.exp(-2.499 / tau)) + 0.5e-3 * 0.01, rel=1e-3)
    assert m['counts'] == {c.JOINT_STATE: 3000, 'setpoint': 3000}
    bulk = m['decoded']['bulk']
    assert bulk + m['decoded']['per_message'] == 6000 and (bulk == 6000 or compression)


def test_second_order_step_overshoot_and_peak_time(tmp_path):
    zeta, wn, t0, amp = 0.5, 20.0, 0.2, -0.008
    t = np.arange(2000) * 1e-3
    tau = np.clip(t - t0, 0, None)
    wd = wn * math.sqrt(1 - zeta ** 2)
    unit = 1 - np.exp(-zeta * wn * tau) * (np.cos(wd * tau) + zeta / math.sqrt(1 - zeta ** 2) * np.sin(wd * tau))
    y, r = amp * unit, np.where(t >= t0, amp, 0.0)
    s = analyse(write_bag(tmp_path / 'bag', t, y, r))['metrics']['steps'][0]
    assert s['overshoot_pct'] == pytest.approx(100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta ** 2)), abs=0.05)
    assert s['peak_time_s'] == pytest.approx(math.pi / wd, abs=1.5e-3)
    assert s['from'] == 0.0 and s['to'] == amp


def test_load_event_peak_deviation_and_recovery(tmp_path):
    t, y, r = first_order(t0=0.2, tau=0.05, amp=0.01, n=3000)
    te, d, tau_d = 1.5, 0.002, 0.1
    y = y - np.where(t >= te, d * np.exp(-(t - te) / tau_d), 0.0)
    f = np.where(t >= te, 80.0, 0.0)
    m = analyse(write_bag(tmp_path / 'bag', t, y, r, f))['metrics']
    (ev,) = m['disturbances']
    assert ev['t_s'] == pytest.approx(te) and ev['to_n'] == 80.0
    assert ev['peak_deviation_m'] == pytest.approx(-d, rel=1e-3) and ev['peak_at_s'] == pytest.approx(0.0, abs=1e-9)
    band = 0.02 * 0.01
    assert ev['band_m'] == pytest.approx(band)
    assert ev['recovery_time_s'] == pytest.approx(tau_d * math.log(d / band), abs=1.5e-3)


@pytest.mark.parametrize('t_base', [0.0, 1.8e9])     # simulated time (lockstep) / wall clock (real time)
def test_command_link_counts_lost_periods_and_the_age_of_late_commands(tmp_path, t_base):
    from pneuservo_sim.analysis.writer import TYPESTORE
    from rosbags.rosbag2 import Writer
    dt, n, age = 5e-3, 400, 0.025                       # 200 Hz, commands arrive 5 periods late
    t = t_base + np.arange(n) * dt
    lost = set(range(7, n, 10)) | {200, 201, 202, 203}  # every tenth, and a burst of four more
    w = Writer(tmp_path / 'bag', version=9)
    w.open()
    cj = w.add_connection(f'{NS}/{c.JOINT_STATE}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    cs = w.add_connection(f'{NS}/{c.SETPOINT}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    cu = w.add_connection(f'{NS}/{c.VALVE_COMMAND}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    for k, tk in enumerate(t):
        ns = int(round(tk * 1e9))
        w.write(cj, ns, _js(tk, 0.0))
        w.write(cs, ns, _js(tk, 0.0))
        if k not in lost:
            w.write(cu, ns + int(age * 1e9), _js(tk, 0.0, name='valve', effort=1.0))
    w.close()
    m = analyse(tmp_path / 'bag')['metrics']
    assert m['commands'] == n - len(lost) and m['command_periods_expected'] == n
    assert m['command_periods_missing'] == len(lost)
    assert m['command_missing_fraction'] == pytest.approx(len(lost) / n)
    assert m['command_gap_max_s'] == pytest.approx(5 * dt, abs=1e-6)          # 199 -> 204
    assert m['state_periods_missing'] == 0 and m['degraded']                   # 11 % without a command
    warned = [x for x in m['notes'] if x.startswith('WARNING: degraded run: a new valve command in 89.0 % of 400')]
    assert len(warned) == 1, m['notes']
    if t_base:
        assert m['command_age_p50_s'] == pytest.approx(age, abs=1e-6) == m['command_age_max_s']
    else:
        assert m['command_age_p50_s'] is None                                  # sim time: no age


def test_qft_envelope_check_inside_and_leaving(tmp_path):
    env = _envelope('small')
    t = np.arange(3000) * 1e-3
    t0, amp = 0.1, 0.01
    r = np.where(t >= t0, amp, 0.0)
    tau = np.clip(t - t0, 0, None)
    mid = amp * 0.5 * (np.interp(tau, env.t, env.lower) + np.interp(tau, env.t, env.upper))
    inside = analyse(write_bag(tmp_path / 'a', t, np.where(t >= t0, mid, 0.0), r), case='small')['metrics']
    assert inside['all_steps_inside_envelope'] and inside['steps'][0]['envelope']['inside']
    jump = analyse(write_bag(tmp_path / 'b', t, r.copy(), r), case='small')['metrics']   # instant jump: too fast
    e = jump['steps'][0]['envelope']
    assert not e['inside'] and e['first_exit_side'] == 'above' and e['first_exit_s'] == pytest.approx(0.0, abs=2e-3)
    assert e['max_violation_pct'] > 50 and not jump['all_steps_inside_envelope']


def test_bulk_decoder_equals_rosbags_and_falls_back_on_other_layouts():
    from pneuservo_sim.analysis.cdr import _per_message
    from pneuservo_sim.analysis.cdr import decode_payloads as _decode
    msgs = [_js(0.001 * k, 1e-4 * k, effort=-float(k)) for k in range(50)]
    stats = {'bulk': 0, 'per_message': 0}
    bulk = _decode('sensor_msgs/msg/JointState', msgs, stats)
    ref = _per_message('sensor_msgs/msg/JointState', msgs)
    assert stats == {'bulk': 50, 'per_message': 0}
    for k in ('stamp', 'position0', 'velocity0', 'effort0'):
        assert np.array_equal(bulk[k], ref[k]), k
    # one message with another joint name (same length): structural bytes differ -> per message
    odd = msgs[:10] + [_js(0.5, 0.3, name='pistoN')] + msgs[10:]
    stats = {'bulk': 0, 'per_message': 0}
    out = _decode('sensor_msgs/msg/JointState', odd, stats)
    assert stats['per_message'] == 51 and out['position0'][10] == 0.3
    f = [_force(0.1 * k, 3.0 * k) for k in range(5)]
    stats = {'bulk': 0, 'per_message': 0}
    assert np.array_equal(_decode('geometry_msgs/msg/WrenchStamped', f, stats)['force.x'], [0, 3, 6, 9, 12])
    assert stats['bulk'] == 5


def test_truncated_mcap_still_gives_metrics_for_what_it_holds(tmp_path):
    from pneuservo_sim.analysis.writer import BagWriter
    t, y, r = first_order(n=3000)
    w = BagWriter(tmp_path / 'full', flush_interval=0.0)
    w.add_topic(f'{NS}/{c.JOINT_STATE}', 'sensor_msgs/msg/JointState')
    w.add_topic(f'{NS}/{c.SETPOINT}', 'sensor_msgs/msg/JointState')
    for k, tk in enumerate(t):
        w.write(f'{NS}/{c.JOINT_STATE}', int(tk * 1e9), _js(tk, y[k]))
        w.write(f'{NS}/{c.SETPOINT}', int(tk * 1e9), _js(tk, r[k]))
        if k % 100 == 99:
            w.flush()
    w.close()
    src = next((tmp_path / 'full').glob('*.mcap'))
    cut = tmp_path / 'cut'
    cut.mkdir()
    data = src.read_bytes()
    (cut / src.name).write_bytes(data[:int(0.6 * len(data))])     # no summary, no footer, torn chunk
    doc = analyse(cut)
    m = doc['metrics']
    assert 1000 < m['counts'][c.JOINT_STATE] < 3000
    assert any('no metadata.yaml' in n for n in m['notes'])
    assert any(n.startswith('WARNING') and 'footer' in n for n in m['notes'])
    assert m['steps'][0]['rise_time_s'] == pytest.approx(0.1 * math.log(10), abs=1.5e-3)


def test_paths_that_are_not_bags_are_refused_by_name(tmp_path):
    from pneuservo_sim.analysis.errors import BagError
    from pneuservo_sim.analysis.reader import open_bag
    (tmp_path / 'x.txt').write_text('hi')
    for p, word in ((tmp_path / 'x.txt', 'expected a rosbag2 folder'), (tmp_path, 'not a bag'),
                    (tmp_path / 'nope', 'no such file')):
        with pytest.raises(BagError, match=word):
            open_bag(p)
    bad = tmp_path / 'b'
    bad.mkdir()
    (bad / 'metadata.yaml').write_text('rosbag2_bagfile_information: {storage_identifier: bogus}')
    with pytest.raises(BagError, match='bogus'):
        open_bag(bad)
    shutil.rmtree(bad)


def test_foreign_topics_are_skipped_with_a_note_never_parsed(tmp_path):
    """A service-event topic with .srv text as its schema, and a type nobody knows, next to ours."""
    from pneuservo_sim.analysis.writer import TYPESTORE
    from rosbags.rosbag2 import StoragePlugin, Writer
    t, y, r = first_order(n=800)
    w = Writer(tmp_path / 'bag', version=9, storage_plugin=StoragePlugin.MCAP)
    w.open()
    cj = w.add_connection(f'{NS}/{c.JOINT_STATE}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    cs = w.add_connection(f'{NS}/{c.SETPOINT}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    srv = w.add_connection('/adder/_service_event', 'example_interfaces/srv/AddTwoInts_Event',
                           msgdef='int64 a\nint64 b\n---\nint64 sum\n', rihs01='RIHS01_' + '0' * 64)
    odd = w.add_connection('/odd', 'nobody_msgs/msg/Thing', msgdef='this is not a message definition {{',
                           rihs01='RIHS01_' + '1' * 64)
    w.add_connection('/empty', 'std_msgs/msg/Float64', typestore=TYPESTORE)
    for k, tk in enumerate(t):
        ns = int(tk * 1e9)
        w.write(cj, ns, _js(tk, y[k]))
        w.write(cs, ns, _js(tk, r[k]))
        if k % 100 == 0:
            w.write(srv, ns, b'\x00\x01\x00\x00not cdr at all')
            w.write(odd, ns, b'\xff' * 7)
    w.close()
    m = analyse(tmp_path / 'bag')['metrics']
    assert m['steps'] and m['counts'][c.JOINT_STATE] == 800
    note = next(n for n in m['notes'] if n.startswith('not needed'))
    assert '/adder/_service_event' in note and '/odd' in note and '/empty' in note


def test_command_link_counts_only_the_plant_run_not_the_stale_keepalives_after_it():
    """After the plant's last state the controller sends 0 V every half feedback_timeout; those
    gaps are not lost commands (they made a loss-free 200 Hz run show 14 % missing)."""
    from pneuservo_sim.analysis.run_metrics import command_link
    dt, n = 5e-3, 400
    t_states = 1.8e9 + np.arange(n) * dt
    t_cmd = np.concatenate([t_states + 3e-4, t_states[-1] + 0.025 * np.arange(1, 21)])
    whole = command_link(t_cmd, None, dt)
    run = command_link(t_cmd, t_cmd + 1e-3, dt, window=(float(t_states[0]), float(t_states[-1])))
    assert whole['command_periods_missing'] == 20 * 4                    # the artefact, without a window
    assert run['commands'] == n and run['command_periods_missing'] == 0 and run['command_periods_expected'] == n
    assert run['command_age_p50_s'] == pytest.approx(1e-3, abs=1e-6)              # float64 at 1.8e9 s


def test_every_storage_and_compression_mode_gives_the_same_metrics(tmp_path):
    """The same run written by rosbags' Writer into MCAP (uncompressed, per-message zstd, file zstd,
    zstd and lz4 chunks) and sqlite3 (uncompressed, per-message and file zstd): identical metrics
    (only how the messages were decoded differs)."""
    t, y, r = first_order()
    f = np.where(t >= 1.5, 50.0, 0.0)
    docs = {}
    for storage, compression in [('mcap', m) for m in ('', 'message', 'file', 'chunk-zstd', 'chunk-lz4')] + \
                                [('sqlite3', m) for m in ('', 'message', 'file')]:
        m = analyse(write_bag(tmp_path / f'{storage}_{compression or "none"}', t, y, r, f, storage=storage,
                              compression=compression))['metrics']
        m.pop('decoded')
        m['notes'] = [n for n in m['notes'] if 'not decoded' not in n]
        docs[(storage, compression)] = m
    ref = docs[('mcap', '')]
    for key, m in docs.items():
        assert m == ref, key



@pytest.mark.parametrize('dt', [1e-2, 1e-3])
def test_step_times_are_exact_from_the_commanded_stamp_at_100_hz_and_1_khz(tmp_path, dt):
    """A first- and a second-order response to a step commanded between two samples: rise,
    settling and peak times match the analytic values to the error of linear interpolation,
    about dt^2/8 |y''/y'| at the crossing, far below one sample (they used to be a sample long)."""
    t0, amp = 0.5 + 0.37 * dt, 0.01                   # the setpoint's stamp, off the sample grid
    t = np.arange(int(round(4.0 / dt))) * dt
    tau = 0.1
    y1 = np.where(t >= t0, amp * (1 - np.exp(-(t - t0) / tau)), 0.0)
    s1, = analyse(write_bag(tmp_path / 'first', t, y1, None, setpoints=[(0.0, 0.0), (t0, amp)]))['metrics']['steps']
    tol1 = 2 * dt ** 2 / (8 * tau) + 1e-9
    assert s1['t_start_s'] == pytest.approx(t0, abs=1e-9) and s1['complete']
    assert s1['rise_time_s'] == pytest.approx(tau * math.log(10), abs=tol1)
    assert s1['rise_time_10_90_s'] == pytest.approx(tau * math.log(9), abs=2 * tol1)
    assert s1['settling_time_s'] == pytest.approx(tau * math.log(50), abs=tol1)
    zeta, wn = 0.3, 8.0
    wd = wn * math.sqrt(1 - zeta ** 2)
    tau_ = np.clip(t - t0, 0.0, None)
    y2 = np.where(t >= t0, amp * (1 - np.exp(-zeta * wn * tau_) * (np.cos(wd * tau_) + zeta / math.sqrt(1 - zeta ** 2)
                                                                     * np.sin(wd * tau_))), 0.0)
    s2, = analyse(write_bag(tmp_path / 'second', t, y2, None, setpoints=[(0.0, 0.0), (t0, amp)]))['metrics']['steps']
    os_exact = 100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta ** 2))
    assert s2['peak_time_s'] == pytest.approx(math.pi / wd, abs=(wn * dt) ** 2 * dt + 1e-6)
    assert s2['overshoot_pct'] == pytest.approx(os_exact, rel=(wn * dt) ** 2)
    from scipy.optimize import brentq
    z = lambda x: 1 - math.exp(-zeta * wn * x) * (math.cos(wd * x) + zeta / math.sqrt(1 - zeta ** 2) * math.sin(wd * x))  # noqa: E731
    t90 = brentq(lambda x: z(x) - 0.9, 1e-6, math.pi / wd)
    assert s2['rise_time_s'] == pytest.approx(t90, abs=dt ** 2 * wn ** 2 / 8 * 3 + 1e-9)


def test_later_steps_are_relative_to_the_commanded_step_and_report_the_measured_baseline(tmp_path):
    """A second step taken before the first settled: its normalised quantities use the commanded
    `from` (the previous setpoint), and `from_measured` is where the piston was."""
    dt = 1e-3
    t = np.arange(3000) * dt
    tau = 0.3
    y = np.where(t >= 0.5, 0.01 * (1 - np.exp(-(t - 0.5) / tau)), 0.0)
    y1 = float(np.interp(1.0, t, y))                 # 0.01 (1 - e^{-5/3}) when the second step comes
    y = np.where(t >= 1.0, y1 + (0.02 - y1) * (1 - np.exp(-(t - 1.0) / tau)), y)
    steps = analyse(write_bag(tmp_path / 'b', t, y, None, setpoints=[(0.0, 0.0), (0.5, 0.01), (1.0, 0.02)]))['metrics']['steps']
    s = steps[1]
    assert (s['from'], s['to']) == (0.01, 0.02) and s['from_measured'] == pytest.approx(y1, abs=1e-12)
    # 90 % of the commanded step 0.01 -> 0.02: y = 0.019 = 0.02 - (0.02 - y1) e^{-x/tau}
    assert s['rise_time_s'] == pytest.approx(tau * math.log((0.02 - y1) / 0.001), abs=1e-5)


def test_a_step_cut_short_by_the_end_of_the_bag_is_marked_incomplete(tmp_path):
    zeta, wn, dt = 0.2, 10.0, 1e-3
    wd = wn * math.sqrt(1 - zeta ** 2)

    def response(t: np.ndarray) -> np.ndarray:
        x = np.clip(t - 0.5, 0.0, None)
        z = 1 - np.exp(-zeta * wn * x) * (np.cos(wd * x) + zeta / math.sqrt(1 - zeta ** 2) * np.sin(wd * x))
        return np.where(t >= 0.5, 0.01 * z, 0.0)
    steps = {}
    for name, n in (('cut', 700), ('full', 3000)):            # 0.2 s after the step (not settled), 2.5 s
        t = np.arange(n) * dt
        steps[name], = analyse(write_bag(tmp_path / name, t, response(t), None,
                                         setpoints=[(0.0, 0.0), (0.5, 0.01)]))['metrics']['steps']
    cut, full = steps['cut'], steps['full']
    assert cut['complete'] is False and cut['settling_time_s'] is None and cut['overshoot_lower_bound'] is True
    assert cut['overshoot_pct'] <= full['overshoot_pct']
    assert full['complete'] and full['settling_time_s'] > 0 and 'overshoot_lower_bound' not in full


def test_a_split_bag_gives_the_metrics_of_the_whole_run(tmp_path):
    """rosbag2 splits a long recording into several storage files; the metrics of the split bag
    equal those of the same run in one file."""
    t, y, r = first_order(n=3000)
    whole = analyse(write_bag(tmp_path / 'whole', t, y, r))['metrics']
    halves = [write_bag(tmp_path / f'h{i}', t[sl], y[sl], r[sl]) for i, sl in enumerate((slice(0, 1700), slice(1700, None)))]
    split = tmp_path / 'split'
    split.mkdir()
    docs = [yaml.safe_load((h / 'metadata.yaml').read_text())['rosbag2_bagfile_information'] for h in halves]
    meta = docs[0]
    meta['relative_file_paths'] = [f'split_{i}.mcap' for i in range(2)]
    for i, h in enumerate(halves):
        shutil.copy(h / f'{h.name}.mcap', split / f'split_{i}.mcap')
    meta['message_count'] = sum(d['message_count'] for d in docs)
    for k, tm in enumerate(meta['topics_with_message_count']):
        tm['message_count'] = sum(d['topics_with_message_count'][k]['message_count'] for d in docs)
    meta['files'] = [dict(d['files'][0], path=f'split_{i}.mcap') for i, d in enumerate(docs)]
    meta['duration']['nanoseconds'] = (docs[1]['starting_time']['nanoseconds_since_epoch'] + docs[1]['duration']
                                       ['nanoseconds'] - meta['starting_time']['nanoseconds_since_epoch'])
    (split / 'metadata.yaml').write_text(yaml.safe_dump({'rosbag2_bagfile_information': meta}))
    got = analyse(split)['metrics']
    for m in (whole, got):
        m.pop('decoded')
        m['notes'] = [n for n in m['notes'] if 'not decoded' not in n]
    assert got == whole


@pytest.mark.parametrize('t_base', [0.0, 1.79790957e9])   # lockstep (simulated time) / real time (wall clock)
def test_a_setpoint_stamped_0_is_timed_by_its_receive_time_or_dropped_never_a_step_at_0(tmp_path, t_base):
    """What ``ros2 topic pub --once .../setpoint "{position: [0.01]}"`` records: a message with stamp
    0 ("unset"), received 0.8 s into the run. In real time it becomes one step at its receive time
    (never a step at 0 that the next setpoint undoes); in simulated time, where the receive time
    is no clock, it is not used. A WARNING counts it, and every time counts from the run's first
    message. A lockstep run's legitimate stamp 0 (its first messages) is kept."""
    from pneuservo_sim.analysis.writer import TYPESTORE
    from rosbags.rosbag2 import Writer
    dt, n, t_pub, amp, tau, latency = 1e-3, 3000, 0.8, 0.01, 0.1, 2e-4
    w = Writer(tmp_path / 'bag', version=9)
    w.open()
    cj = w.add_connection(f'{NS}/{c.JOINT_STATE}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    cs = w.add_connection(f'{NS}/{c.SETPOINT}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    ns = lambda x: int(round(x * 1e9))      # noqa: E731
    first = t_base if not t_base else t_base + 0.0005 - latency          # lockstep: the run's own stamp 0
    w.write(cs, ns(t_base + 0.0005), _js(first, 0.0))                     # the first message: t = 0
    for k in range(n):
        tk = k * dt
        if k == 500:                                                        # the loop's own, held
            w.write(cs, ns(t_base + tk + latency), _js(t_base + tk, 0.0))
        if tk <= t_pub < tk + dt:
            w.write(cs, ns(t_base + t_pub), _js(0.0, amp))                  # stamp 0, sent at t_pub
        y = amp * (1 - math.exp(-(tk - t_pub) / tau)) if tk >= t_pub and t_base else 0.0
        w.write(cj, ns(t_base + tk + latency), _js(t_base + tk + 0.001, y))
    w.close()
    m = analyse(tmp_path / 'bag')['metrics']
    assert m['time_origin_s'] == pytest.approx(first, abs=1e-6)
    assert m['clock'] == ('wall' if t_base else 'simulated')
    assert m['stamps_off_clock'] == {c.SETPOINT: 1}
    warned = [x for x in m['notes'] if x.startswith('WARNING') and 'stamp 0' in x]
    assert len(warned) == 1 and f'{NS}/{c.SETPOINT}: 1 message(s)' in warned[0], m['notes']
    if not t_base:
        assert m['steps'] == [] and 'not used' in warned[0]                # no phantom step
        return
    assert m['t_start_s'] == pytest.approx(0.001 - 0.0005 + latency, abs=1e-6)
    step, = m['steps']                                    # one step, 0 -> 10 mm, where it was received
    assert (step['from'], step['to']) == (0.0, amp) and 'timed by when the recorder received' in warned[0]
    expected = t_pub - (latency - 0.001) - (0.0005 - latency)         # receive time on the feedback's clock
    assert step['t_start_s'] == pytest.approx(expected, abs=1e-6)
    assert step['rise_time_s'] > 0 and step['complete']


def test_lockstep_stamps_are_kept_however_late_the_recorder_receives_them(tmp_path):
    """In lockstep the recorder lags the loop (its clock read 0.08 s at commands stamped 0): the
    stamps are kept, stamp 0 included, when nothing later was received before them."""
    from pneuservo_sim.analysis.writer import TYPESTORE
    from rosbags.rosbag2 import Writer
    w = Writer(tmp_path / 'bag', version=9)
    w.open()
    cj = w.add_connection(f'{NS}/{c.JOINT_STATE}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    cs = w.add_connection(f'{NS}/{c.SETPOINT}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    cu = w.add_connection(f'{NS}/{c.VALVE_COMMAND}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
    w.write(cs, 0, _js(0.0, 0.0))
    for k in range(2000):
        tk = k * 1e-3
        w.write(cj, int(round(max(tk - 0.05, 0.0) * 1e9)), _js(tk, 0.0))           # received late, or early
        w.write(cu, int(round((tk + 0.08) * 1e9)), _js(tk, 0.0, name='valve', effort=0.0))
    w.close()
    m = analyse(tmp_path / 'bag')['metrics']
    assert m['stamps_off_clock'] == {} and m['clock'] == 'simulated' and m['time_origin_s'] == 0.0
    assert m['commands'] == 2000 and m['command_periods_missing'] == 0


def test_stamps_on_the_run_clock_are_kept_however_late_the_recorder_gets_them(tmp_path):
    """Lockstep stamps start at 0 and real-time setpoints lag the feedback by up to a few periods:
    no message is re-timed and the times are the stamps, less the first one."""
    t, y, r = first_order()
    m = analyse(write_bag(tmp_path / 'sim', t, y, r))['metrics']
    assert m['stamps_off_clock'] == {} and m['time_origin_s'] == 0.0 and m['t_start_s'] == 0.0
    assert m['steps'][0]['t_start_s'] == pytest.approx(0.5)
    assert not [x for x in m['notes'] if 'off the run' in x]


def test_a_bag_whose_plant_states_skip_periods_is_degraded_and_one_that_does_not_is_not(tmp_path):
    """The plant's missed deadlines show in the bag as skipped state stamps: 2 % of them make the
    run degraded (the nodes' threshold, 1 %), with every command there."""
    from pneuservo_sim.analysis.writer import TYPESTORE
    from rosbags.rosbag2 import Writer
    dt, n = 1e-3, 1000
    for name, skip in (('clean', set()), ('late', set(range(50, n, 50)))):
        w = Writer(tmp_path / name, version=9)
        w.open()
        cj = w.add_connection(f'{NS}/{c.JOINT_STATE}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
        cs = w.add_connection(f'{NS}/{c.SETPOINT}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
        cu = w.add_connection(f'{NS}/{c.VALVE_COMMAND}', 'sensor_msgs/msg/JointState', typestore=TYPESTORE)
        for k in range(n):
            tk = 1.8e9 + k * dt
            ns = int(round(tk * 1e9))
            if k not in skip:
                w.write(cj, ns, _js(tk, 0.0))
            w.write(cs, ns, _js(tk, 0.0))
            w.write(cu, ns + 100_000, _js(tk, 0.0, name='valve', effort=0.0))
        w.close()
        m = analyse(tmp_path / name)['metrics']
        assert m['state_periods_missing'] == len(skip) and m['degraded'] is bool(skip)
        assert any('degraded run' in x for x in m['notes']) is bool(skip)
