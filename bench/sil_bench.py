"""SIL speed, measured in one run (goals from the ROS issue; printed, never asserted).

1. Lockstep steps/s with plant and controller as separate processes (installed executables, no
   recorder/setpoint/disturbance), against a bare rclpy ping-pong between two processes with the
   same QoS, message type and executor pattern. Goal: ratio >= 0.8, i.e. >= 5x real time at 1 kHz.
2. Real-time mode at 1 kHz (plant + controller): p50/p99/max of the period error and the missed
   ticks, from the plant's own measurement. Goal: p99 <= 100 us.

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


def pingpong_role(role: str, n: int) -> None:
    """One side of the ping-pong (run as a child process)."""
    import rclpy
    from pneuservo_ros.common import SIGNAL_QOS, input_qos, make_executor, run_node
    feedback_qos = input_qos('lockstep', 1)         # what the controller subscribes with in lockstep
    from rclpy.node import Node
    from sensor_msgs.msg import JointState
    if role == 'pong':               # like the controller: answer every state, until SIGINT
        def pong() -> Node:
            node = Node('pong')
            pub = node.create_publisher(JointState, 'b', SIGNAL_QOS)
            node.create_subscription(JointState, 'a', lambda m: pub.publish(
                JointState(name=['valve'], effort=[1.0])), feedback_qos)
            return node
        run_node(pong)
        return
    rclpy.init()
    node = Node(role)
    ex = make_executor()
    ex.add_node(node)
    pub = node.create_publisher(JointState, 'a', SIGNAL_QOS)
    state = {'k': 0, 't0': 0.0}

    def on_reply(_: JointState) -> None:
        state['k'] += 1
        if state['k'] == 1:
            state['t0'] = time.perf_counter()
        pub.publish(JointState(name=['piston'], position=[0.0], velocity=[0.0], effort=[0.0]))

    node.create_subscription(JointState, 'b', on_reply, feedback_qos)
    while node.count_subscribers('a') < 1 or node.count_publishers('b') < 1:
        ex.spin_once(timeout_sec=0.02)
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        ex.spin_once(timeout_sec=0.02)
    pub.publish(JointState(name=['piston'], position=[0.0], velocity=[0.0], effort=[0.0]))
    while state['k'] < n:
        ex.spin_once(timeout_sec=0.1)
    print(json.dumps({'round_trips_per_s': (n - 1) / (time.perf_counter() - state['t0'])}), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


def pingpong(domain: int) -> float:
    pong = subprocess.Popen([sys.executable, __file__, '--role', 'pong'], env=_env(domain), start_new_session=True)
    try:
        out = subprocess.run([sys.executable, __file__, '--role', 'ping'], env=_env(domain), capture_output=True,
                             text=True, timeout=300, check=True).stdout
    finally:
        _stop(pong)
    return json.loads(out.strip().splitlines()[-1])['round_trips_per_s']


def loop(domain: int, mode: str, duration: float, tmp: Path) -> dict:
    status = tmp / f'{mode}_{domain}_status.json'
    common = ['--ros-args', '-r', '__ns:=/pneuservo', '-p', f'mode:={mode}', '-p', 'rate:=1000.0',
              '-p', f'use_sim_time:={"true" if mode == "lockstep" else "false"}']
    ctl = subprocess.Popen([_exe('controller'), *common, '-p', 'controller:=wide', '-p', 'setpoint_source:=hold'],
                           env=_env(domain), start_new_session=True, stdout=subprocess.DEVNULL)
    plant = subprocess.Popen([_exe('plant'), *common, '-p', 'load_force_source:=none', '-p', f'duration:={duration}',
                              '-p', f'status_file:={status}', '-p', 'watchdog_timeout:=1.0'],
                             env=_env(domain), start_new_session=True, stdout=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120 + 10 * duration
        while time.monotonic() < deadline:
            try:
                doc = json.loads(status.read_text())
                if doc.get('finished'):
                    return doc
            except (OSError, ValueError):
                pass
            time.sleep(0.1)
        raise RuntimeError(f'{mode} run did not finish')
    finally:
        _stop(plant)
        _stop(ctl)


def main() -> None:
    base = random.SystemRandom().randrange(120, 200)
    with tempfile.TemporaryDirectory() as tmp:
        rt_pp = pingpong(base)
        lock = loop(base + 1, 'lockstep', 5.0, Path(tmp))
        rt = loop(base + 2, 'realtime', 5.0, Path(tmp))
    sps = lock['steps_per_s']
    print(f'lockstep, plant + controller processes: {sps:7.0f} steps/s = {sps / 1000:4.2f}x real time at 1 kHz '
          f'(goal >= 5x)')
    print(f'bare rclpy ping-pong, same QoS/type/executor: {rt_pp:7.0f} round trips/s; ratio {sps / rt_pp:4.2f} '
          f'(goal >= 0.8)')
    for r in (rt,):
        t = r['timing']
        print(f'real time at 1 kHz, plant + controller, {r["steps"]} ticks: period error p50 {1e6 * t["period_error_p50_s"]:6.1f} us,'
              f' p99 {1e6 * t["period_error_p99_s"]:6.1f} us (goal <= 100), max {1e6 * t["period_error_max_s"]:7.1f} us,'
              f' missed ticks {r["counts"]["deadline_misses"]}')


if __name__ == '__main__':
    if len(sys.argv) == 3 and sys.argv[1] == '--role':
        pingpong_role(sys.argv[2], N_PINGS)
    else:
        main()
