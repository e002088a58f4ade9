"""SIL speed, measured in one run (goals from the ROS issues; printed, never asserted).

Every timing comes with the count that proves the work happened (a benchmark of a loop that
applied no command measured nothing):

1. A bare rclpy ping-pong between two processes (same QoS, message type and executor pattern),
   with typed messages (the anchor of the lockstep goal) and with the same samples as CDR bytes
   (``raw=True``, ``publish(bytes)``: what rclpy and the DDS cost without message objects, the
   way the plant and controller nodes exchange their hot messages).
2. Lockstep steps/s with plant and controller as separate processes (installed executables, no
   recorder/setpoint/disturbance), and the ratio to the ping-pong; the plant's count of periods
   stepped with their own command.
3. The full recorded loop (``sil`` on the demo's light run: plant, controller, setpoint,
   disturbance and recorder as processes): steps/s of the loop, and until the bag held every
   message (sil waits for that, so nothing is lost). Goal: >= 2x real time.
4. Real time at 1 kHz (plant, controller, a 100 Hz setpoint node): periods in which the plant
   applied a new command (goal >= 99 %), period error p50/p99/max and missed deadlines (the
   plant's measurement), and the controller's latency: callback entry to command published, and
   the feedback's stamp to command published (the DDS transport included; goal p99 <= 200 us).

Run through env.sh (``make bench``): every process gets ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
and a domain id of its own.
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

from pneuservo_sim.loop.contract import NAMESPACE

from pneuservo_sim import cli_support

ROOT = Path(__file__).resolve().parents[1]
N_PINGS = 5000


def _env(domain: int) -> dict[str, str]:
    return dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', ROS_DOMAIN_ID=str(domain))


def _exe(name: str) -> str:
    from ament_index_python.packages import get_package_prefix
    return str(Path(get_package_prefix('pneuservo_ros')) / 'lib' / 'pneuservo_ros' / name)


def _stop(p: subprocess.Popen) -> None:
    from pneuservo_ros.sil import stop_group
    stop_group(p)


def pingpong_role(role: str, n: int, raw: bool = False) -> None:
    """One side of the ping-pong (run as a child process); ``raw``: CDR bytes, not message objects."""
    import rclpy
    from pneuservo_ros.messages import qos
    from pneuservo_ros.runner import make_executor, run_node
    from pneuservo_sim.loop.contract import input_qos, signal_qos
    feedback_qos = qos(input_qos('lockstep', 1))    # what the controller subscribes with in lockstep
    signal = qos(signal_qos('lockstep'))
    from rclpy.node import Node
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState

    def state() -> JointState:
        return JointState(name=['piston'], position=[0.0], velocity=[0.0], effort=[0.0])
    if role == 'pong':               # like the controller: answer every state, until SIGINT
        def pong() -> Node:
            node = Node('pong')
            pub = node.create_publisher(JointState, 'b', signal)
            answer = serialize_message(JointState(name=['valve'], effort=[1.0]))
            node.create_subscription(JointState, 'a', (lambda m: pub.publish(answer)) if raw else lambda m: pub.publish(
                JointState(name=['valve'], effort=[1.0])), feedback_qos, raw=raw)
            return node
        run_node(pong, args=[sys.argv[0]], name='pong')
        return
    rclpy.init()
    node = Node(role)
    ex = make_executor()
    ex.add_node(node)
    pub = node.create_publisher(JointState, 'a', signal)
    count = {'k': 0, 't0': 0.0}

    sample = serialize_message(state())

    def on_reply(_: JointState | bytes) -> None:
        count['k'] += 1
        if count['k'] == 1:
            count['t0'] = time.perf_counter()
        pub.publish(sample if raw else state())

    node.create_subscription(JointState, 'b', on_reply, feedback_qos, raw=raw)
    while node.count_subscribers('a') < 1 or node.count_publishers('b') < 1:
        ex.spin_once(timeout_sec=0.02)
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        ex.spin_once(timeout_sec=0.02)
    pub.publish(state())
    while count['k'] < n:
        ex.spin_once(timeout_sec=0.1)
    print(json.dumps({'round_trips_per_s': (n - 1) / (time.perf_counter() - count['t0']), 'round_trips': n - 1}),
          flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


def pingpong(domain: int, raw: bool = False) -> float:
    """Round trips/s of :data:`N_PINGS` - 1 round trips between two processes."""
    kind = ['raw'] if raw else []
    pong = subprocess.Popen([sys.executable, __file__, '--role', 'pong', *kind], env=_env(domain),
                            start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        out = subprocess.run([sys.executable, __file__, '--role', 'ping', *kind], env=_env(domain),
                             capture_output=True, text=True, timeout=300, check=True).stdout
    finally:
        _stop(pong)
    return json.loads(out.strip().splitlines()[-1])['round_trips_per_s']


def loop(domain: int, mode: str, duration: float, tmp: Path, rate: float = 1000.0) -> tuple[dict, dict]:
    """Plant + controller (+ a 100 Hz setpoint node in real time); the plant's and the
    controller's status documents."""
    status, ctl_status = tmp / f'{mode}_{domain}_status.json', tmp / f'{mode}_{domain}_ctl.json'
    common = ['--ros-args', '-r', f'__ns:={NAMESPACE}', '-p', f'mode:={mode}', '-p', f'rate:={rate}',
              '-p', f'use_sim_time:={"true" if mode == "lockstep" else "false"}']
    procs = []
    src = 'hold' if mode == 'lockstep' else 'topic'
    procs.append(subprocess.Popen([_exe('controller'), *common, '-p', 'controller:=small', '-p',
                                   f'setpoint_source:={src}', '-p', f'status_file:={ctl_status}'],
                                  env=_env(domain), start_new_session=True, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL))
    if mode == 'realtime':
        procs.append(subprocess.Popen([_exe('setpoint'), '--ros-args', '-r', f'__ns:={NAMESPACE}', '-p', 'mode:=realtime',
                                       '-p', 'rate:=100.0', '-p', 'start_on:=joint_state', '-p',
                                       'profile:="{type: step, time: 0.5, value: 0.005}"'],
                                      env=_env(domain), start_new_session=True, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL))
    plant = subprocess.Popen([_exe('plant'), *common, '-p', 'load_force_source:=none', '-p', f'duration:={duration}',
                              '-p', f'status_file:={status}', '-p', 'watchdog_timeout:=1.0', '-p', 'wait_for_loop:=true',
                              '-p', f'min_subscribers:={2 if mode == "realtime" else 1}'],
                             env=_env(domain), start_new_session=True, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120 + 10 * duration
        while time.monotonic() < deadline:
            time.sleep(0.5)                     # a light poll: the bench must not load the loop it times
            try:
                doc = json.loads(status.read_text())
            except (OSError, ValueError):
                continue
            if doc.get('finished'):
                break
        else:
            raise RuntimeError(f'{mode} run did not finish')
    finally:
        _stop(plant)
        for p in procs:
            _stop(p)
    return json.loads(status.read_text()), json.loads(ctl_status.read_text())


def full_loop(domain: int, tmp: Path) -> dict:
    """The demo's light run through sil (5 processes, recorded); sil's metrics document."""
    env = _env(domain)
    out = tmp / 'sil'
    subprocess.run([_exe('sil'), '--scenario', str(ROOT / 'config' / 'scenarios' / 'demo.yaml'), '--out', str(out),
                    '--run', 'light'], env=env, check=True, capture_output=True, timeout=600)
    return json.loads((out / 'light' / 'metrics.json').read_text())


def main(rt_rate: float = 1000.0) -> None:
    base = random.SystemRandom().randrange(120, 200)
    with tempfile.TemporaryDirectory() as tmp:
        rt_pp = pingpong(base)
        raw_pp = pingpong(base + 4, raw=True)
        lock, _ = loop(base + 1, 'lockstep', 5.0, Path(tmp))
        full = full_loop(base + 3, Path(tmp))
        rt, rt_ctl = loop(base + 2, 'realtime', 5.0, Path(tmp), rt_rate)
    sps = lock['steps_per_s']
    print(f'bare rclpy ping-pong, same QoS/type/executor: {rt_pp:7.0f} round trips/s typed, {raw_pp:7.0f} as CDR bytes '
          f'({N_PINGS - 1} round trips each)')
    print(f'lockstep, plant + controller processes: {sps:7.0f} steps/s = {sps / 1000:4.2f}x real time at 1 kHz, '
          f'{lock["counts"]["periods_with_command"]}/{lock["steps"]} periods stepped on their command; '
          f'ratio to the typed ping-pong {sps / rt_pp:4.2f} (goal >= 0.85), to the bytes ping-pong {sps / raw_pp:4.2f}')
    n = full['steps_simulated']
    counts = full['metrics']['counts']
    print(f'full recorded loop (sil, 5 processes, demo light run): {n / full["loop_wall_s"]:7.0f} steps/s in the loop, '
          f'{n / full["recorded_wall_s"]:7.0f} steps/s until the bag held every message '
          f'({n / full["recorded_wall_s"] / 1000:4.2f}x real time, goal >= 2x); bag: {counts.get("joint_state")} states, '
          f'{counts.get("valve_command")} commands for {n} steps; {full["wall_time_s"]:.1f} s with start-up and stop')
    t, c = rt['timing'], rt['counts']
    lat = rt_ctl['latency']
    print(f'real time at {rt_rate:g} Hz, plant + controller + setpoint, {rt["steps"]} ticks: a new command applied in '
          f'{100 * t["command_fraction"]:.1f} % of the periods from the first one (goal >= 99 %; '
          f'{c["periods_with_command"]} periods, {c["commands_received"]} commands received)')
    print(f'    period error p50 {1e6 * t["period_error_p50_s"]:6.1f} us, p99 {1e6 * t["period_error_p99_s"]:6.1f} us, '
          f'max {1e6 * t["period_error_max_s"]:7.1f} us, missed deadlines {c["deadline_misses"]}')
    print(f'    controller latency at {rt_rate:g} Hz, callback entry -> command published: '
          f'p50 {1e6 * lat["compute_latency_p50_s"]:5.0f} us, '
          f'p99 {1e6 * lat["compute_latency_p99_s"]:5.0f} us; feedback stamp -> command published: p50 '
          f'{1e6 * lat["feedback_latency_p50_s"]:5.0f} us, p99 {1e6 * lat["feedback_latency_p99_s"]:5.0f} us '
          f'(goal p99 <= 200 us; {lat["compute_latency_n"]} commands)')
    # one line for bench/ab.py's medians: every figure next to the count that proves it
    print('figures ' + json.dumps({
        'lockstep/ping-pong': [round(sps / rt_pp, 3), lock['counts']['periods_with_command']],
        'full loop x real time': [round(n / full['recorded_wall_s'] / 1000, 3), counts.get('valve_command')],
        'controller p99 us': [round(1e6 * lat['compute_latency_p99_s'], 1), lat['compute_latency_n']],
        'feedback->command p99 us': [round(1e6 * lat['feedback_latency_p99_s'], 1), lat['compute_latency_n']],
        'commanded %': [round(100 * t['command_fraction'], 2), c['periods_with_command']]}))


if __name__ == '__main__':
    if len(sys.argv) in (3, 4) and sys.argv[1] == '--role':
        pingpong_role(sys.argv[2], N_PINGS, raw=sys.argv[3:] == ['raw'])
    else:
        ap = cli_support.parser('bench/sil_bench.py', __doc__)
        ap.add_argument('--realtime-rate', type=float, default=1000.0, help='rate of the real-time row, Hz')
        main(ap.parse_args().realtime_rate)
