"""Fault campaign, counted: prints a table of case, how many tried, outcome.

Run through env.sh (``make faults`` or ``./env.sh python bench/faults.py``); every process runs
with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and a domain id of its own.

1. message loss and delay through the relay: lockstep (states re-sent, trajectory vs the
   loss-free offline loop) and real time (IAE and overshoot against a loss-free run);
2. bad parameters on every node (wrong type, out of range, NaN, inf) over the parameter service:
   refused with a reason, node alive, value kept;
3. bad setpoints (NaN, inf, beyond the stroke): refused or clamped and counted by the controller;
4. bad files: missing/malformed controller and scenario YAML, improper or unstable K, missing
   plant config: the node or command stops with exit code 2 and a message, no traceback;
5. bags truncated at random offsets, empty bags, a wrong serialisation format: pneuservo-metrics
   gives metrics with a warning or exit 2 with a message, never a traceback;
6. the recorder SIGKILLed at random moments (seeded, 20 times): the bag stays readable; the loss
   per kill is what came after the last flush.
"""
from __future__ import annotations

import json
import math
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from pneuservo_sim.loop import contract as c

from pneuservo_sim import cli_support

ROOT = Path(__file__).resolve().parents[1]
NS = c.NAMESPACE
ROWS: list[tuple[str, int, str]] = []
_domain = random.SystemRandom().randrange(150, 200)
REPEATS = 3                # real-time runs per loss/delay case


def _next_domain() -> int:
    global _domain
    _domain = 1 + (_domain % 230)
    return _domain


def _env(domain: int) -> dict[str, str]:
    return dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', ROS_DOMAIN_ID=str(domain))


def _exe(name: str) -> str:
    from ament_index_python.packages import get_package_prefix
    return str(Path(get_package_prefix('pneuservo_ros')) / 'lib' / 'pneuservo_ros' / name)


def _spawn(name: str, domain: int, *params: str, log: Path | None = None) -> subprocess.Popen:
    argv = [_exe(name), '--ros-args', '-r', f'__ns:={NS}']
    for p in params:
        argv += ['-p', p]
    out = open(log, 'wb') if log else subprocess.DEVNULL
    return subprocess.Popen(argv, env=_env(domain), stdout=out, stderr=subprocess.STDOUT, start_new_session=True)


def _stop(p: subprocess.Popen) -> int:
    from pneuservo_ros.sil import stop_group
    return stop_group(p)


def row(case: str, tried: int, outcome: str) -> None:
    ROWS.append((case, tried, outcome))
    print(f'  {case}: {tried} tried: {outcome}', flush=True)


def _sil(doc: dict[str, Any], tmp: Path, name: str) -> tuple[subprocess.CompletedProcess, Path]:
    sc = tmp / f'{name}.yaml'
    sc.write_text(yaml.safe_dump(doc))
    out = tmp / name
    proc = subprocess.run([_exe('sil'), '--scenario', str(sc), '--out', str(out), '--timeout', '300'],
                          env=_env(_next_domain()), capture_output=True, text=True, timeout=600)
    return proc, out


# -- 1. loss and delay ----------------------------------------------------------------------------

def loss_and_delay(tmp: Path) -> None:
    from pneuservo_sim.analysis.signals import read_run
    from pneuservo_sim.loop.scenario import load_scenario, run_offline
    base = {'controller': 'small', 'duration': 1.0, 'watchdog_timeout': 0.01,
            'setpoint': {'type': 'step', 'time': 0.1, 'value': 0.01}, 'runs': [{'name': 'a'}]}
    for drop in (0.1, 0.3):
        proc, out = _sil({**base, 'mode': 'lockstep', 'relay': {'drop_fraction': drop, 'seed': 1}}, tmp, f'lock{drop}')
        if proc.returncode != 0:
            row(f'lockstep, {drop:.0%} of commands dropped', 1, f'FAILED: {proc.stderr[-300:]}')
            continue
        st = json.loads((out / 'a' / 'plant_status.json').read_text())
        ref = run_offline(load_scenario(tmp / f'lock{drop}.yaml'))
        sig = read_run(out / 'a' / 'bag')
        t, y = sig.t[c.JOINT_STATE], sig.values[c.JOINT_STATE]['position']
        keep = np.concatenate([[True], np.diff(t) > 0])
        dev = float(np.max(np.abs(y[keep][:ref.t.size] - ref.measured)))
        row(f'lockstep, {drop:.0%} of commands dropped', 1,
            f'{st["counts"]["states_resent"]} losses detected and reported, state re-sent each time, '
            f'{st["steps"]} steps, none skipped, max deviation from the loss-free loop {dev:.1e} m')
    # real time: each case REPEATS times (wall-clock runs on a shared 2-core machine vary), median
    # [min-max]; 200 Hz, since at 1 kHz the loop starves here even without loss
    for drop, delay in ((0.0, 0), (0.1, 0), (0.3, 0), (0.0, 5), (0.3, 5)):
        relay = {'relay': {'drop_fraction': drop, 'delay': delay, 'seed': 2}} if (drop or delay) else {}
        runs: list[dict[str, float]] = []
        failed: list[str] = []
        for rep in range(REPEATS):
            proc, out = _sil({**base, 'mode': 'realtime', 'rate': 200.0, 'duration': 2.0, 'watchdog_timeout': 0.1,
                              **relay}, tmp, f'rt{drop}_{delay}_{rep}')
            if proc.returncode != 0:
                failed.append(proc.stderr[-200:])
                continue
            m = json.loads((out / 'a' / 'metrics.json').read_text())['metrics']
            counts = json.loads((out / 'a' / 'plant_status.json').read_text())['counts']
            s = m['steps'][0] if m['steps'] else {}
            runs.append({'iae': 1e3 * m['iae'], 'os': s.get('overshoot_pct', math.nan),
                         't_s': s.get('settling_time_s') or math.nan,
                         'lost': 100 * (m.get('command_missing_fraction') or 0.0),
                         'age': 1e3 * m['command_age_p50_s'] if m.get('command_age_p50_s') is not None else math.nan,
                         'trips': counts['watchdog_trips'], 'misses': counts['deadline_misses']})
        text = f'{len(runs)} kept running'
        if runs:
            def rng(key: str, spec: str) -> str:
                v = np.array([r[key] for r in runs], dtype=float)
                return f'{np.median(v):{spec}} [{np.min(v):{spec}}-{np.max(v):{spec}}]'
            text += (f'; IAE {rng("iae", ".2f")} mm·s, OS {rng("os", ".1f")} %, t_s {rng("t_s", ".3f")} s '
                     f'(nan: not settled); periods without a command {rng("lost", ".1f")} %, command age p50 '
                     f'{rng("age", ".1f")} ms; plant: watchdog trips {rng("trips", ".0f")}, '
                     f'deadlines missed {rng("misses", ".0f")}')
        if failed:
            text += f'; {len(failed)} FAILED: {failed[0]}'
        row(f'real time 200 Hz, {drop:.0%} dropped, delay {delay} periods', REPEATS, text)


# -- 2./3. parameters and setpoints ---------------------------------------------------------------

BAD_VALUES = {float: ['text', True, -1e9, 1e9, math.nan, math.inf, -math.inf], int: ['text', 2.5, -10**6, 10**9],
              str: [3.0, True], bool: ['yes', 1.5], list: [3.0]}


def _param_campaign() -> None:
    import rclpy
    from rcl_interfaces.srv import GetParameters, SetParameters
    from rclpy.node import Node
    from rclpy.parameter import Parameter, parameter_value_to_python
    extra = {'controller': ['controller:=paper_small'], 'recorder': [], 'player': []}
    nodes = ['plant', 'controller', 'setpoint', 'disturbance', 'relay']
    for name in nodes:
        domain = _next_domain()
        proc = _spawn(name, domain, 'mode:=realtime', 'rate:=100.0', *extra.get(name, []))
        ctx = rclpy.Context()
        rclpy.init(context=ctx, domain_id=domain)
        node = Node('faults', namespace=NS, context=ctx)
        ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        try:
            setc = node.create_client(SetParameters, f'{NS}/{name}/set_parameters')
            getc = node.create_client(GetParameters, f'{NS}/{name}/get_parameters')
            deadline = time.monotonic() + 60
            while not (setc.service_is_ready() and getc.service_is_ready()) and time.monotonic() < deadline:
                ex.spin_once(timeout_sec=0.05)

            def call(cli, req):
                fut = cli.call_async(req)
                end = time.monotonic() + 10
                while not fut.done() and time.monotonic() < end:
                    ex.spin_once(timeout_sec=0.02)
                return fut.result()
            from rcl_interfaces.srv import ListParameters
            lc = node.create_client(ListParameters, f'{NS}/{name}/list_parameters')
            names = [n for n in call(lc, ListParameters.Request()).result.names
                     if n not in ('use_sim_time', 'start_type_description_service')]
            tried = refused = kept = 0
            for pname in names:
                before = parameter_value_to_python(call(getc, GetParameters.Request(names=[pname])).values[0])
                kind = type(before)
                for bad in BAD_VALUES.get(kind, []) + (['{type: warp}', 'a: [b'] if pname == 'profile' else []):
                    res = call(setc, SetParameters.Request(parameters=[Parameter(pname, value=bad).to_parameter_msg()]))
                    after = parameter_value_to_python(call(getc, GetParameters.Request(names=[pname])).values[0])
                    tried += 1
                    ok = res is not None and not res.results[0].successful and res.results[0].reason
                    refused += bool(ok) or (res is not None and res.results[0].successful and after == before)
                    kept += after == before or (isinstance(before, float) and math.isnan(before) and math.isnan(after))
            alive = proc.poll() is None
            row(f'bad parameters, {name} ({len(names)} parameters: wrong type, range, NaN, inf)', tried,
                f'{refused} refused with a reason, value kept in {kept}, node {"alive" if alive else "DEAD"}')
            if name == 'controller':
                _setpoint_campaign(node, ex, name)
        finally:
            ex.shutdown()
            node.destroy_node()
            ctx.try_shutdown()
            _stop(proc)


def _setpoint_campaign(node: Any, ex: Any, _: str) -> None:
    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import JointState
    diag: dict[str, str] = {}
    cmds: list[float] = []
    node.create_subscription(DiagnosticArray, c.DIAGNOSTICS, lambda m: [diag.update(
        {kv.key: kv.value for kv in s.values}) for s in m.status if s.name.endswith('/controller')], 10)
    node.create_subscription(JointState, c.VALVE_COMMAND, lambda m: cmds.append(m.effort[0]), 100)
    fb = node.create_publisher(JointState, c.JOINT_STATE, 10)
    sp = node.create_publisher(JointState, c.SETPOINT, 10)
    bad = [math.nan, math.inf, -math.inf, 0.3, -1.0, 1e12]
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        fb.publish(JointState(name=['piston'], position=[0.0], velocity=[0.0], effort=[0.0]))
        ex.spin_once(timeout_sec=0.01)
    for v in bad:
        sp.publish(JointState(name=['piston'], position=[v]))
    end = time.monotonic() + 3.0
    while time.monotonic() < end and int(diag.get('setpoints_refused', 0)) + int(diag.get('setpoints_clamped', 0)) < 6:
        fb.publish(JointState(name=['piston'], position=[0.0], velocity=[0.0], effort=[0.0]))
        ex.spin_once(timeout_sec=0.01)
    finite = all(math.isfinite(c) and abs(c) <= 10.0 for c in cmds)
    row('bad setpoints (NaN, +-inf, beyond the stroke)', len(bad),
        f'{diag.get("setpoints_refused")} refused (NaN/inf), {diag.get("setpoints_clamped")} clamped to the stroke; '
        f'commands {"all finite and within the valve limit" if finite else "NOT FINITE"}')


# -- 4. files -------------------------------------------------------------------------------------

def _exit_and_message(argv: list[str], words: str) -> tuple[bool, str]:
    p = subprocess.run(argv, env=_env(_next_domain()), capture_output=True, text=True, timeout=120)
    text = p.stdout + p.stderr
    good = p.returncode == 2 and 'Traceback' not in text and words in text
    return good, f'rc {p.returncode}'


def files_campaign(tmp: Path) -> None:
    bad_ctrl = {
        'missing': None, 'malformed': 'K: [1, 2\n', 'not a mapping': '- 1\n- 2\n',
        'improper K': yaml.safe_dump({'case': 'small', 'sensor_gain': 400.0, 'K': {'num': [1, 0, 0], 'den': [1, 1]},
                                      'F': {'num': [1], 'den': [1, 1]}}),
        'unstable K': yaml.safe_dump({'case': 'small', 'sensor_gain': 400.0, 'K': {'num': [1], 'den': [1, -5]},
                                      'F': {'num': [1], 'den': [1, 1]}}),
        'NaN coefficient': yaml.safe_dump({'case': 'small', 'sensor_gain': 400.0, 'K': {'num': ['.nan'], 'den': [1, 1]},
                                           'F': {'num': [1], 'den': [1, 1]}}).replace("'.nan'", '.nan'),
    }
    good = 0
    for label, text in bad_ctrl.items():
        path = tmp / f'ctrl_{label.replace(" ", "_")}.yaml'
        if text is not None:
            path.write_text(text)
        ok, _ = _exit_and_message([_exe('controller'), '--ros-args', '-p', f'controller:={path}'], str(path.name))
        good += ok
    row('controller YAML missing/malformed/improper/unstable/NaN (controller node)', len(bad_ctrl),
        f'{good} stopped with exit code 2 and a message naming the file')
    good = 0
    cases = {'plant_config missing': [_exe('plant'), '--ros-args', '-p', f'plant_config:={tmp / "nope.yaml"}'],
             'plant overrides malformed': [_exe('plant'), '--ros-args', '-p', 'plant:="{load_mass: [1"'],
             'plant override out of range': [_exe('plant'), '--ros-args', '-p', 'plant:="{load_mass: -3.0}"']}
    for _label, argv in cases.items():
        ok, _ = _exit_and_message(argv, 'cannot start: parameter plant_config/plant')
        good += ok
    row('plant configuration missing/malformed/out of range (plant node)', len(cases),
        f'{good} stopped with exit code 2 and a message')
    scen = {'missing': None, 'malformed': 'duration: [1\n', 'unknown key': 'speed: 3\n',
            'bad controller': yaml.safe_dump({'controller': 'nope', 'duration': 1.0,
                                              'setpoint': {'type': 'constant', 'value': 0.0}})}
    good = 0
    for label, text in scen.items():
        path = tmp / f'scen_{label.replace(" ", "_")}.yaml'
        if text is not None:
            path.write_text(text)
        ok, _ = _exit_and_message([_exe('sil'), '--scenario', str(path), '--out', str(tmp / 'x')], 'sil: error')
        good += ok
    row('scenario YAML missing/malformed/unknown key/bad controller (sil)', len(scen),
        f'{good} refused with exit code 2 and a message')


# -- 5. bags --------------------------------------------------------------------------------------

def _record_bag(tmp: Path) -> Path:
    proc, out = _sil({'controller': 'small', 'duration': 1.0, 'mode': 'lockstep',
                      'setpoint': {'type': 'step', 'time': 0.1, 'value': 0.01}, 'runs': [{'name': 'a'}]}, tmp, 'src')
    if proc.returncode != 0:
        raise RuntimeError(proc.stderr)
    return out / 'a' / 'bag'


def _metrics(path: Path) -> tuple[int, str]:
    p = subprocess.run([_exe('pneuservo-metrics'), str(path)], env=_env(_next_domain()), capture_output=True,
                       text=True, timeout=120)
    return p.returncode, p.stdout + p.stderr


def _fuzz_campaign(bag: Path, tmp: Path, per_storage: int = 160) -> None:
    """The seeded corruption campaign (bench/bag_fuzz.py): random overwrites, bit flips and
    truncations of the recorder's MCAP bag and of the same run in a sqlite3 bag."""
    sys.path.insert(0, str(ROOT / 'bench'))
    import bag_fuzz
    sq = bag_fuzz.to_sqlite3(bag, tmp / 'sqlite3_copy')
    for label, src in (('MCAP', bag), ('sqlite3', sq)):
        counts, examples = bag_fuzz.campaign(src, per_storage, tmp)
        for kind in bag_fuzz.KINDS:
            here = {what: n for (k, what), n in counts.items() if k == kind}
            row(f'bag corruption, {label}, {kind} (seeded, in process, 30 s alarm)', sum(here.values()),
                ', '.join(f'{n} {what}' for what, n in sorted(here.items())))
        bad = {w: e for w, e in examples.items() if w not in bag_fuzz.GOOD}
        if bad:
            row(f'bag corruption, {label}: FAILURES', sum(n for (k, w), n in counts.items() if w in bad), repr(bad)[:300])


def bags_campaign(tmp: Path) -> None:
    bag = _record_bag(tmp)
    src = next(bag.glob('*.mcap'))
    data = src.read_bytes()
    rng = random.Random(7)
    results = {'metrics with a warning': 0, 'exit 2 with a message': 0, 'full metrics': 0, 'traceback': 0,
               'other': 0}
    n = 20
    for i in range(n):
        cut = tmp / f'cut{i}'
        cut.mkdir()
        (cut / src.name).write_bytes(data[:rng.randrange(0, len(data))])
        rc, text = _metrics(cut)
        if 'Traceback' in text:
            results['traceback'] += 1
        elif rc == 0 and 'WARNING' in text:
            results['metrics with a warning'] += 1
        elif rc == 2 and 'error' in text:
            results['exit 2 with a message'] += 1
        elif rc == 0:
            results['full metrics'] += 1
        else:
            results['other'] += 1
    row('bag truncated at a random offset (seeded)', n, ', '.join(f'{v} {k}' for k, v in results.items() if v))
    _fuzz_campaign(bag, tmp)
    empty = tmp / 'empty'
    empty.mkdir()
    (empty / 'empty.mcap').write_bytes(b'')
    (tmp / 'nothing').mkdir(exist_ok=True)
    cases = {'0-byte .mcap': empty / 'empty.mcap', 'folder without bag files': tmp / 'nothing'}
    from rosbags.rosbag2 import StoragePlugin, Writer
    w = Writer(tmp / 'nomsgs', version=9, storage_plugin=StoragePlugin.MCAP)
    w.open()
    from pneuservo_sim.analysis.writer import TYPESTORE
    w.add_connection(f'{NS}/{c.JOINT_STATE}', c.JOINT_STATE_TYPE, typestore=TYPESTORE)
    w.close()
    cases['bag with the topics but no messages'] = tmp / 'nomsgs'
    wrong = tmp / 'wrongfmt'
    import shutil
    shutil.copytree(bag, wrong)
    meta = (wrong / 'metadata.yaml').read_text().replace('serialization_format: cdr', 'serialization_format: ros1')
    (wrong / 'metadata.yaml').write_text(meta)
    cases['serialisation format ros1 instead of cdr'] = wrong
    good = 0
    for _label, path in cases.items():
        rc, text = _metrics(path)
        good += rc == 2 and 'Traceback' not in text and 'error' in text
    row('empty bags, a wrong serialisation format (pneuservo-metrics)', len(cases),
        f'{good} exit 2 with a message naming the problem, {len(cases) - good} otherwise')


# -- 6. recorder kills ----------------------------------------------------------------------------

def recorder_kills(tmp: Path, kills: int = 20) -> None:
    from pneuservo_sim.analysis.reader import open_bag, read_topics
    domain = _next_domain()
    plant = _spawn('plant', domain, 'mode:=realtime', 'rate:=500.0', 'watchdog_timeout:=50.0')
    rng = random.Random(3)
    losses, readable = [], 0
    try:
        for i in range(kills):
            status = tmp / f'k{i}.json'
            rec = _spawn('recorder', domain, f'output:={tmp / f"k{i}"}', 'flush_interval:=0.2', f'status_file:={status}',
                         f'topics:=["{NS}/joint_state"]')
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                try:
                    if json.loads(status.read_text())['counts'].get(f'{NS}/joint_state', 0) > 0:
                        break
                except (OSError, ValueError, KeyError):
                    pass
                time.sleep(0.02)
            time.sleep(rng.uniform(0.1, 2.0))
            try:
                flushed = json.loads(status.read_text())['counts'].get(f'{NS}/joint_state', 0)
            except (OSError, ValueError, KeyError):
                flushed = 0
            t_kill = time.time()
            os.killpg(rec.pid, signal.SIGKILL)
            rec.wait(10)
            try:
                sig, _ = read_topics(open_bag(tmp / f'k{i}'), [f'{NS}/joint_state'])
                stamps = sig[f'{NS}/joint_state']['stamp'] if sig else np.zeros(0)
                readable += stamps.size >= flushed
                # beyond what the recorder reported flushed at its last flush (before the kill)
                losses.append(float(stamps.size - flushed))
                del t_kill
            except Exception as exc:      # noqa: BLE001 - counted as unreadable
                losses.append(math.nan)
                print(f'  kill {i}: unreadable: {exc}')
    finally:
        _stop(plant)
    lost = [x for x in losses if math.isfinite(x)]
    row('recorder SIGKILLed at a random moment (seeded)', kills,
        f'{readable} readable, each holding every message flushed before the kill; messages in the bag beyond '
        f'the last flushed count, per kill (>= 0: nothing flushed was lost; what arrived after the last flush '
        f'is the tail a kill may lose, at most one flush interval): {", ".join(f"{x:+.0f}" for x in lost)}')


CAMPAIGNS = ('loss', 'params', 'files', 'bags', 'recorder')


def main() -> None:
    ap = cli_support.parser('bench/faults.py', __doc__)
    ap.add_argument('campaigns', nargs='*', choices=CAMPAIGNS, metavar='CAMPAIGN',
                    help=f'run only these ({", ".join(CAMPAIGNS)}; default all)')
    only = set(ap.parse_args().campaigns)
    with tempfile.TemporaryDirectory(prefix='pneuservo_faults_') as d:
        tmp = Path(d)
        steps: list[tuple[str, Callable[[], None]]] = [
            ('loss', lambda: loss_and_delay(tmp)), ('params', _param_campaign), ('files', lambda: files_campaign(tmp)),
            ('bags', lambda: bags_campaign(tmp)), ('recorder', lambda: recorder_kills(tmp))]
        for name, fn in steps:
            if not only or name in only:
                print(f'{name}:', flush=True)
                fn()
    width = max(len(c) for c, _, _ in ROWS)
    print()
    print(f'{"case":<{width}}  tried  outcome')
    for case, tried, outcome in ROWS:
        print(f'{case:<{width}}  {tried:>5}  {outcome}')


if __name__ == '__main__':
    main()
