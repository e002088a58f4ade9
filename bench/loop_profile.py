"""Where one step of the ROS loop goes: a profile of the lockstep pair and of the recorded loop.

``./env.sh python bench/loop_profile.py [--steps N]`` (``make profile``) prints, from one run:

1. **The floor**: bare rclpy ping-pongs between two processes with the loop's QoS and executor,
   once with typed ``sensor_msgs/JointState`` messages (what rclpy's message objects cost) and
   once with the same samples as CDR bytes (``raw=True`` and ``publish(bytes)``: rclpy and the DDS
   alone). Round trips counted.
2. **The pieces, in one process** (N calls each): the plant core's step, the controller core's
   step, packing and publishing a state as bytes (:mod:`pneuservo_ros.wire`) against filling and
   publishing the typed message, reading a sample against rclpy's deserializer.
3. **One lockstep step, live**: the installed plant and controller nodes in two processes, each
   instrumented from outside (its callbacks and the publish of its hot message wrapped with
   ``time.perf_counter_ns``, CLOCK_MONOTONIC, one clock for both processes). Per step: the plant's
   callback from command in to state published, the state's way to the controller's callback
   (DDS, the executor's wake-up and take), the controller's callback to command published, and the
   command's way back. p50 of the steps after the first 500; the legs add up to the step period.
   The CPU time of each process and of each of its threads over the run (``/proc``), per step.
4. **The recorded loop** (``sil``, the demo's light run: plant, controller, setpoint,
   disturbance and recorder): each process's CPU time per step over the plant's run, from
   ``/proc`` sampled every 0.1 s; the sum against the machine's cores says whether the loop is
   CPU-bound.

Every process gets ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and a domain id of its own.
"""
from __future__ import annotations

import json
import os
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from pneuservo_sim import cli_support

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / 'bench'))
import sil_bench  # noqa: E402 - the same ping-pong and environment as the SIL bench

TICK = os.sysconf('SC_CLK_TCK')
SKIP = 500                     # steps of warm-up left out of the live figures


# -- 2. the pieces, in one process ----------------------------------------------------------------------
def _per_call(fn, n: int) -> float:
    t = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t) / n


def pieces(n: int, domain: int) -> list[tuple[str, float]]:
    """Per-call wall time (s) of each piece of a step, as the nodes call them."""
    os.environ.update(sil_bench._env(domain))
    import rclpy
    from builtin_interfaces.msg import Time
    from pneuservo_ros.wire import JointStateWriter, read_joint_state
    from pneuservo_sim.loop.controller_core import ControllerCore
    from pneuservo_sim.loop.controller_file import load_controller
    from pneuservo_sim.loop.law import TwoDofLaw
    from pneuservo_sim.loop.plant_core import PlantCore
    from pneuservo_sim.plant_config import load_plant_config
    from rclpy.serialization import deserialize_message, serialize_message
    from sensor_msgs.msg import JointState
    plant = PlantCore(load_plant_config(None, {}).nominal, mode='lockstep', load_force=False)
    plant.start(0)
    k = iter(range(1, 10 * n))
    ctl = ControllerCore(TwoDofLaw(load_controller('small'), rate=1000.0, valve_limit=10.0), mode='lockstep',
                         setpoints=False)
    j = iter(range(10 * n))
    rclpy.init()
    node = rclpy.create_node('pieces')
    pub = node.create_publisher(JointState, 'pieces', 10)
    writer = JointStateWriter('piston')
    js = JointState(name=['piston'], position=[0.0], velocity=[0.0], effort=[0.0])

    def typed() -> None:
        js.header.stamp = Time(sec=1, nanosec=2)
        js.position[0], js.velocity[0], js.effort[0] = 0.1, 0.2, 0.3
        pub.publish(js)
    data = serialize_message(js)
    from pneuservo_ros.runner import make_executor
    from pneuservo_sim.analysis.writer import BagWriter
    ex = make_executor()
    ex.add_node(node)
    handle = node.get_clock().handle
    folder = tempfile.TemporaryDirectory()
    bag = BagWriter(Path(folder.name) / 'bag', flush_interval=0.5)
    bag.add_topic('/pieces', 'sensor_msgs/msg/JointState')

    def record() -> None:                 # what the recorder does per message
        with handle:
            t = handle.get_now().nanoseconds
        bag.write('/pieces', t, data)
    rows = [('plant core: one lockstep step (command in, sample out)',
             _per_call(lambda: plant.command(0.1, (next(k) - 1) * 1_000_000), n)),
            ('controller core: one lockstep step (small)', _per_call(lambda: ctl.feedback(0.001,
                                                                                          next(j) * 1_000_000), n)),
            ('state as bytes: pack + publish', _per_call(lambda: pub.publish(writer.pack(1, 0.1, 0.2, 0.3)), n)),
            ('state as a typed message: fill + publish', _per_call(typed, n)),
            ('read a state from bytes (wire)', _per_call(lambda: read_joint_state(data), n)),
            ('read a state with rclpy\'s deserializer', _per_call(lambda: deserialize_message(data, JointState), n)),
            ('recorder: one message into the bag (receive time, MCAP record)', _per_call(record, n)),
            ('executor: spin_once(timeout 0) with nothing ready', _per_call(lambda: ex.spin_once(timeout_sec=0.0), n))]
    bag.close()
    folder.cleanup()
    node.destroy_node()
    rclpy.try_shutdown()
    return rows


# -- 3. one lockstep step, live ------------------------------------------------------------------------
class _Marks:
    """Timestamps (``perf_counter_ns``, CLOCK_MONOTONIC) in preallocated rows, saved at exit."""

    def __init__(self, n: int, out: str) -> None:
        import atexit
        self.rows = np.zeros((6, n), dtype=np.int64)
        self.count = [0] * 6
        self._now = time.perf_counter_ns
        atexit.register(lambda: np.save(out, self.rows[:, :max(self.count)]))

    def __call__(self, row: int) -> None:
        i = self.count[row]
        if i < self.rows.shape[1]:
            self.rows[row, i] = self._now()
            self.count[row] = i + 1


def role(which: str, out: str, steps: int, ros_args: list[str]) -> int:
    """Run the plant or controller node with its hot path timed (a child process)."""
    mark = _Marks(steps + 100, out)
    if which == 'plant':
        from pneuservo_ros import plant_node as mod
        cls, cb = mod.PlantNode, '_on_command'
    else:
        from pneuservo_ros import controller_node as mod
        cls, cb = mod.ControllerNode, '_on_feedback'
    inner = getattr(cls, cb)

    def timed(self, data):  # noqa: ANN001, ANN202 - a subscription callback
        mark(0)
        inner(self, data)
        mark(2)
    setattr(cls, cb, timed)
    core_cls, core_cb = (mod.PlantCore, 'command') if which == 'plant' else (mod.ControllerCore, 'feedback')
    core_inner = getattr(core_cls, core_cb)

    def core_timed(self, value, stamp_ns):  # noqa: ANN001, ANN202
        mark(4)
        out = core_inner(self, value, stamp_ns)
        mark(5)
        return out
    setattr(core_cls, core_cb, core_timed)
    init = cls.__init__

    def patched_init(self) -> None:  # noqa: ANN001
        init(self)
        pub = self._pubs[0] if which == 'plant' else self._pub
        publish = pub.publish

        def published(msg) -> None:  # noqa: ANN001
            mark(3)
            publish(msg)
            mark(1)
        pub.publish = published
    cls.__init__ = patched_init
    return mod.main([which, '--ros-args', *ros_args])


def pingpong_role(which: str, out: str, steps: int) -> int:
    """One side of a bare ping-pong of CDR bytes, timed like :func:`role` (a child process): ``ping``
    plays the plant (it sends first), ``pong`` the controller."""

    import rclpy
    from pneuservo_ros.messages import qos
    from pneuservo_ros.runner import make_executor
    from pneuservo_sim.loop.contract import input_qos, signal_qos
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState
    mark = _Marks(steps + 100, out)
    rclpy.init()
    node = rclpy.create_node(which)
    ex = make_executor()
    ex.add_node(node)
    mine, theirs = ('a', 'b') if which == 'ping' else ('b', 'a')
    pub = node.create_publisher(JointState, mine, qos(signal_qos('lockstep')))
    sample = serialize_message(JointState(name=['piston'], position=[0.0], velocity=[0.0], effort=[0.0]) if
                               which == 'ping' else JointState(name=['valve'], effort=[1.0]))

    def send() -> None:
        mark(3)
        pub.publish(sample)
        mark(1)

    def on_message(_: bytes) -> None:
        mark(0)
        if which == 'pong' or mark.count[0] < steps:
            send()
        mark(2)
    node.create_subscription(JointState, theirs, on_message, qos(input_qos('lockstep', 1)), raw=True)
    while node.count_subscribers(mine) < 1 or node.count_publishers(theirs) < 1:
        ex.spin_once(timeout_sec=0.02)
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        ex.spin_once(timeout_sec=0.02)
    if which == 'ping':
        send()
        while mark.count[0] < steps:
            ex.spin_once(timeout_sec=0.1)
    else:
        import signal

        from pneuservo_ros.runner import _StopRequest
        signal.signal(signal.SIGINT, _StopRequest.handle)
        while not _StopRequest.requested:
            ex.spin_once(timeout_sec=0.1)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


def _legs(p: np.ndarray, c: np.ndarray, first: str, second: str, what: tuple[str, str]) -> tuple[dict, np.ndarray]:
    """Per-step legs (ns) of a chain: ``first`` sends sample i (row 3/1: its publish called and
    returned; sample 0 outside a callback), ``second``'s callback of it (row 0) answers (its publish,
    rows 3/1), ``first``'s callback of the answer (row 0) sends sample i + 1; and the period."""
    n = min(p.shape[1] - 1, c.shape[1]) - 1
    i = np.arange(SKIP, n)
    legs = {
        f"{what[0]} -> {second}'s callback (the reader's wake-up, the take)": c[0, i] - p[1, i],
        f"{second}: {what[0]} in -> publish called (read, core step, pack)": c[3, i] - c[0, i],
        f"{second}: the {what[1]}'s publish (the DDS write to the waiting {first})": c[1, i] - c[3, i],
        f"{what[1]} -> {first}'s callback (the reader's wake-up, the take)": p[0, i] - c[1, i],
        f"{first}: {what[1]} in -> publish called (read, core step, pack)": p[3, i + 1] - p[0, i],
        f"{first}: the {what[0]}'s publish (the DDS write to the waiting {second})": p[1, i + 1] - p[3, i + 1],
    }
    return legs, p[1, i + 1] - p[1, i], i


def timed_pingpong(domain: int, steps: int, tmp: Path) -> dict:
    """The bare ping-pong of bytes, leg by leg."""
    env = sil_bench._env(domain)
    pong = subprocess.Popen([sys.executable, __file__, '--role', 'pong', str(tmp / 'pong.npy'), str(steps), '--'],
                            env=env, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        subprocess.run([sys.executable, __file__, '--role', 'ping', str(tmp / 'ping.npy'), str(steps), '--'],
                       env=env, check=True, timeout=300, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    finally:
        sil_bench._stop(pong)
    legs, period, _ = _legs(np.load(tmp / 'ping.npy'), np.load(tmp / 'pong.npy'), 'ping', 'pong', ('sample', 'answer'))
    return {'legs': {k: float(np.median(v)) * 1e-9 for k, v in legs.items()},
            'period_p50': float(np.median(period)) * 1e-9, 'steps_timed': len(period)}


def _threads(pid: int) -> dict[str, float]:
    """CPU seconds of ``pid``'s main thread (its executor and callbacks) and of its other threads
    (the DDS's and rclpy's), from ``/proc``; empty once the process is gone."""
    out = {'main thread': 0.0, 'other threads': 0.0}
    try:
        tasks = list(Path(f'/proc/{pid}/task').iterdir())
    except OSError:
        return {}
    for task in tasks:
        try:
            stat = (task / 'stat').read_text()
        except OSError:
            continue
        out['main thread' if task.name == str(pid) else 'other threads'] += _stat(stat)[1]
    return out


def _stat(text: str) -> tuple[int, float]:
    """``(parent pid, CPU s)`` of a ``/proc/.../stat`` line (user + system time)."""
    f = text[text.rfind(')') + 2:].split()
    return int(f[1]), (int(f[11]) + int(f[12])) / TICK


def _window(samples: list, t0: float, run_s: float) -> tuple[dict, float]:
    """CPU seconds of each sampled series between the first sample after ``t0`` and the last
    before ``t0 + run_s``, and the wall time between those two samples."""
    inside = [s for s in samples if t0 <= s[0] <= t0 + run_s]
    if len(inside) < 2:
        raise SystemExit('loop_profile: the run was too short to sample its CPU (use more --steps)')
    (ta, a), (tb, b) = inside[0], inside[-1]
    return ({k: {t: b[k][t] - a[k].get(t, 0.0) for t in b[k]} for k in b if k in a}, tb - ta)


def live_pair(domain: int, steps: int, tmp: Path) -> dict:
    """The plant and controller nodes in lockstep, instrumented; per-step legs and CPU."""
    from pneuservo_sim.loop.contract import NAMESPACE
    env = sil_bench._env(domain)
    common = ['-r', f'__ns:={NAMESPACE}', '-p', 'mode:=lockstep', '-p', 'rate:=1000.0', '-p', 'use_sim_time:=true']
    ctl = subprocess.Popen([sys.executable, __file__, '--role', 'controller', str(tmp / 'ctl.npy'), str(steps), '--',
                            *common, '-p', 'controller:=small', '-p', 'setpoint_source:=hold'],
                           env=env, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    status = tmp / 'plant.json'
    log = open(tmp / 'plant.log', 'wb')                 # noqa: SIM115 - closed once the plant has exited
    plant = subprocess.Popen([sys.executable, __file__, '--role', 'plant', str(tmp / 'plant.npy'), str(steps), '--',
                              *common, '-p', 'load_force_source:=none', '-p', f'duration:={steps / 1000}',
                              '-p', f'status_file:={status}', '-p', 'watchdog_timeout:=1.0', '-p',
                              'exit_after_duration:=true', '-p', 'min_subscribers:=1'],
                             env=env, stdout=subprocess.DEVNULL, stderr=log)
    samples = []
    while plant.poll() is None:
        samples.append((time.time(), {'plant': _threads(plant.pid), 'controller': _threads(ctl.pid)}))
        time.sleep(0.1)
    log.close()
    sil_bench._stop(ctl)
    if plant.returncode != 0:
        raise SystemExit(f'loop_profile: the plant exited {plant.returncode}:\n{(tmp / "plant.log").read_text()[-2000:]}')
    p, c = np.load(tmp / 'plant.npy'), np.load(tmp / 'ctl.npy')
    legs, period, i = _legs(p, c, 'plant', 'controller', ('state', 'command'))
    after = p[2, i] - p[1, i + 1]
    cores = {'plant core (PlantCore.command) inside its callback': p[5, i] - p[4, i],
             'controller core (ControllerCore.feedback) inside its callback': c[5, i] - c[4, i]}
    doc = json.loads(status.read_text())
    cpu, wall = _window(samples, doc['start_time_unix'], doc['run_wall_s'])
    return {'cores': {k: float(np.median(v)) * 1e-9 for k, v in cores.items()}, 'cpu': cpu, 'cpu_wall_s': wall,
            'legs': {k: float(np.median(v)) * 1e-9 for k, v in legs.items()},
            'legs_mean': {k: float(np.mean(v)) * 1e-9 for k, v in legs.items()},
            'period_p50': float(np.median(period)) * 1e-9, 'period_mean': float(np.mean(period)) * 1e-9,
            'after_state_p50': float(np.median(after)) * 1e-9, 'steps_timed': len(i),
            'steps': doc['steps'], 'steps_per_s': doc['steps_per_s'],
            'commands_applied': doc['counts']['periods_with_command']}


# -- 4. the recorded loop -----------------------------------------------------------------------------------
def _tree(root: int) -> dict[int, tuple[str, float]]:
    """``pid -> (executable, CPU s)`` of every descendant of ``root``."""
    parent: dict[int, int] = {}
    cpu: dict[int, float] = {}
    for d in os.listdir('/proc'):
        if not d.isdigit():
            continue
        try:
            stat = Path(f'/proc/{d}/stat').read_text()
        except OSError:
            continue
        parent[int(d)], cpu[int(d)] = _stat(stat)
    out, todo = {}, [root]
    while todo:
        x = todo.pop()
        for pid, pp in parent.items():
            if pp == x:
                try:
                    argv = Path(f'/proc/{pid}/cmdline').read_bytes().split(b'\0')
                except OSError:
                    continue
                exe = Path((argv[1] if len(argv) > 1 and b'python' in argv[0] else argv[0]).decode()).name
                out[pid] = (exe, cpu[pid])
                todo.append(pid)
    return out


def recorded_loop(domain: int, tmp: Path) -> dict:
    """``sil`` on the demo's light run with every process's CPU sampled; CPU per step in the run."""
    out = tmp / 'sil'
    proc = subprocess.Popen([sil_bench._exe('sil'), '--scenario', str(ROOT / 'config' / 'scenarios' / 'demo.yaml'),
                             '--out', str(out), '--run', 'light'], env=sil_bench._env(domain),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    samples: list[tuple[float, dict[int, tuple[str, float]]]] = []
    while proc.poll() is None:
        samples.append((time.time(), _tree(proc.pid)))
        time.sleep(0.1)
    if proc.returncode != 0:
        raise SystemExit(f'loop_profile: sil exited {proc.returncode}')
    status = json.loads((out / 'light' / 'plant_status.json').read_text())
    t0 = status['start_time_unix']
    t1 = t0 + status['run_wall_s']
    # CPU of each process at the first sample after the run started and the last before it ended
    first = next(s for s in samples if s[0] >= t0)
    last = [s for s in samples if s[0] <= t1][-1]
    per: dict[str, float] = {}
    for pid, (exe, cpu) in last[1].items():
        if pid in first[1]:
            per[exe] = per.get(exe, 0.0) + cpu - first[1][pid][1]
    metrics = json.loads((out / 'light' / 'metrics.json').read_text())
    return {'cpu_s': per, 'wall_s': last[0] - first[0], 'steps': status['steps'],
            'steps_in_window': status['steps'] * (last[0] - first[0]) / status['run_wall_s'],
            'counts': metrics['metrics']['counts'], 'recorded_wall_s': metrics['recorded_wall_s']}


def main(steps: int, n_calls: int) -> None:
    base = random.SystemRandom().randrange(120, 200)
    us = 1e6
    typed = sil_bench.pingpong(base)
    raw = sil_bench.pingpong(base + 1, raw=True)
    print(f'1. floor: bare rclpy ping-pong, {sil_bench.N_PINGS} round trips each: typed JointState {typed:6.0f}/s '
          f'({us / typed:5.1f} us), CDR bytes {raw:6.0f}/s ({us / raw:5.1f} us per round trip)')
    print(f'2. the pieces, {n_calls} calls each, in one process:')
    for name, t in pieces(n_calls, base + 2):
        print(f'    {us * t:6.1f} us  {name}')
    with tempfile.TemporaryDirectory() as tmp:
        pp = timed_pingpong(base + 5, steps, Path(tmp))
        print(f'   the bytes ping-pong leg by leg, p50 of {pp["steps_timed"]} round trips:')
        for name, t in pp['legs'].items():
            print(f'    {us * t:6.1f} us  {name}')
        print(f'    {us * sum(pp["legs"].values()):6.1f} us  the legs added; the round trip p50 {us * pp["period_p50"]:.1f} us')
        live = live_pair(base + 3, steps, Path(tmp))
        print(f'3. one lockstep step, live: {live["steps"]} steps ({live["commands_applied"]} applied commands), '
              f'{live["steps_per_s"]:.0f} steps/s; p50 of {live["steps_timed"]} steps (mean in brackets):')
        for name, t in live['legs'].items():
            print(f'    {us * t:6.1f} us ({us * live["legs_mean"][name]:6.1f})  {name}')
        print(f'    {us * sum(live["legs"].values()):6.1f} us           the legs added; the step period p50 '
              f'{us * live["period_p50"]:.1f} us (mean {us * live["period_mean"]:.1f})')
        for name, t in live['cores'].items():
            print(f'    {us * t:6.1f} us           of which the {name}')
        print(f'    {us * live["after_state_p50"]:6.1f} us           the plant after its state (pressures, /clock, '
              'diagnostics), in parallel with the state\'s way')
        steps_w = live['steps_per_s'] * live['cpu_wall_s']
        for proc, threads in live['cpu'].items():
            parts = ', '.join(f'{k} {us * v / steps_w:.0f}' for k, v in threads.items())
            print(f'    CPU {proc}: {us * sum(threads.values()) / steps_w:5.0f} us per step ({parts}) over '
                  f'{live["cpu_wall_s"]:.1f} s of the run (~{steps_w:.0f} steps)')
        rec = recorded_loop(base + 4, Path(tmp))
    steps_w = rec['steps_in_window']
    total = sum(rec['cpu_s'].values())
    print(f'4. the recorded loop (sil, demo light run, {rec["steps"]} steps; bag {rec["counts"].get("joint_state")} '
          f'states, {rec["counts"].get("valve_command")} commands): CPU per step over {rec["wall_s"]:.1f} s of the run '
          f'(~{steps_w:.0f} steps)')
    for exe, cpu in sorted(rec['cpu_s'].items(), key=lambda kv: -kv[1]):
        print(f'    {us * cpu / steps_w:6.0f} us  {exe}')
    cores = os.cpu_count() or 1
    print(f'    {us * total / steps_w:6.0f} us  all; {100 * total / (cores * rec["wall_s"]):.0f} % of {cores} cores')


if __name__ == '__main__':
    if len(sys.argv) > 2 and sys.argv[1] == '--role':
        sep = sys.argv.index('--')
        if sys.argv[2] in ('ping', 'pong'):
            raise SystemExit(pingpong_role(sys.argv[2], sys.argv[3], int(sys.argv[4])))
        raise SystemExit(role(sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[sep + 1:]))
    ap = cli_support.parser('bench/loop_profile.py', __doc__)
    ap.add_argument('--steps', type=int, default=10000, help='lockstep steps of the live profile (default 10000)')
    ap.add_argument('--calls', type=int, default=20000, help='calls per piece (default 20000)')
    a = ap.parse_args()
    main(a.steps, a.calls)
