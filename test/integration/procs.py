"""Spawning node executables for integration tests: own process group, bounded waits, cleanup."""
from __future__ import annotations

import os
import signal
import subprocess
import threading
import time
from pathlib import Path

from pneuservo_sim.loop import contract as c

ROOT = Path(__file__).resolve().parents[2]
ENV_SH = ROOT / 'env.sh'


NS = c.NAMESPACE


def machine_note() -> str:
    """How fast this machine is now, for the failure message of a test that depends on the wall
    clock: a plant step (10 RK4 sub-steps, the work of one 1 kHz period) timed here, and the load
    average. A loaded machine (steps far slower than usual, load above the cores) is then told
    apart from a defect; the test's threshold does not change with it."""
    from pneuservo_sim.plant import Plant
    from pneuservo_sim.plant_config import load_plant_config
    plant = Plant(load_plant_config().nominal)
    plant.step(0.1, 0.0, 1e-3)
    n = 2000
    t0 = time.perf_counter()
    for _ in range(n):
        plant.step(0.1, 0.0, 1e-3)
    per = (time.perf_counter() - t0) / n
    load = os.getloadavg()
    return (f'[machine at the failure: {1e6 * per:.1f} us per plant step ({n} steps timed; a 1 kHz period is '
            f'1000 us), load average {load[0]:.2f}/{load[1]:.2f} (1/5 min) on {os.cpu_count()} cores'
            f'{_pressure()}]')


def _pressure() -> str:
    """The kernel's pressure stall figures (PSI: the share of the last 10 s in which some task
    waited for a CPU, for I/O), where the kernel has them."""
    out = []
    for what in ('cpu', 'io'):
        try:
            line = Path(f'/proc/pressure/{what}').read_text().splitlines()[0]
        except (OSError, IndexError):
            continue
        out.append(f'{what} {line.split()[1].split("=")[1]} %')
    return f', waited 10 s avg: {", ".join(out)}' if out else ''


def exe(name: str) -> str:
    """``<prefix>/lib/pneuservo_ros/<name>`` of the colcon install (what ``ros2 run`` starts)."""
    from ament_index_python.packages import get_package_prefix
    return str(Path(get_package_prefix('pneuservo_ros')) / 'lib' / 'pneuservo_ros' / name)


def ros_args(*params: str) -> list[str]:
    """``--ros-args`` in the /pneuservo namespace with ``-p`` for each ``name:=value``."""
    out = ['--ros-args', '-r', f'__ns:={NS}']
    for p in params:
        out += ['-p', p]
    return out


def run_sil(scenario: Path, out: Path, domain_id: int) -> subprocess.CompletedProcess:
    """Run the ``sil`` executable on a scenario (bounded) and return the finished process."""
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    return subprocess.run([str(ENV_SH), exe('sil'), '--scenario', str(scenario), '--out', str(out),
                           '--timeout', '120'], env=env, capture_output=True, text=True, timeout=240)


class NodeProcess:
    """A node started through ``env.sh`` in its own process group; :meth:`stop` always reaps it."""

    def __init__(self, argv: list[str], domain_id: int, log: Path) -> None:
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
        self.log = log
        self._fh = open(log, 'wb')
        self.proc = subprocess.Popen([str(ENV_SH), *argv], env=env, stdout=self._fh, stderr=subprocess.STDOUT,
                                     start_new_session=True)
        check_environment(self.proc.pid, argv[0])

    def stop(self, grace: float = 10.0, sig: int = signal.SIGINT) -> int:
        """``sig`` (SIGINT), wait up to ``grace`` s, then SIGKILL the group; returns the exit code."""
        from pneuservo_ros.sil import stop_group
        code = stop_group(self.proc, grace, sig)
        self._fh.close()
        return code

    def output(self) -> str:
        if not self._fh.closed:
            self._fh.flush()
        return self.log.read_text(errors='replace')


ENV_VIOLATIONS: list[str] = []     # processes seen without ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
ENV_CHECKED: list[int] = []


def process_environment(pid: int) -> dict[str, str] | None:
    """The environment of a running process (None if it is gone)."""
    try:
        raw = Path(f'/proc/{pid}/environ').read_bytes()
    except OSError:
        return None
    return dict(kv.split('=', 1) for kv in raw.decode(errors='replace').split('\0') if '=' in kv)


def wait_until(predicate, timeout: float, interval: float = 0.02) -> bool:
    """Poll ``predicate()`` every ``interval`` s until it holds or ``timeout`` s pass (for
    conditions outside ROS: files, processes); returns whether it held."""
    deadline = time.monotonic() + timeout
    pause = threading.Event()
    while not predicate():
        if time.monotonic() >= deadline:
            return bool(predicate())
        pause.wait(interval)
    return True


def check_environment(pid: int, what: str, timeout: float = 5.0) -> None:
    """Record ``pid`` as checked, or as a violation if its environment (once env.sh has exec'd into
    the node) lacks ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST."""
    seen: list[dict[str, str] | None] = [None]

    def exec_done() -> bool:               # gone, or the node's environment (not mid-exec: empty)
        seen[0] = process_environment(pid)
        return seen[0] is None or '_ROS_WHEELS_BOOTSTRAP_COMPLETE' in seen[0]
    wait_until(exec_done, timeout, 0.01)
    env = seen[0]
    if env is None:
        return
    ENV_CHECKED.append(pid)
    if env.get('ROS_AUTOMATIC_DISCOVERY_RANGE') != 'LOCALHOST':
        ENV_VIOLATIONS.append(f'{what} (pid {pid}): ROS_AUTOMATIC_DISCOVERY_RANGE='
                              f'{env.get("ROS_AUTOMATIC_DISCOVERY_RANGE")!r}')


def descendants(pid: int) -> list[int]:
    """PIDs of all running descendants of ``pid``."""
    children: dict[int, list[int]] = {}
    for st in Path('/proc').glob('[0-9]*/stat'):
        try:
            parts = st.read_text().rsplit(')', 1)[1].split()
        except OSError:
            continue
        children.setdefault(int(parts[1]), []).append(int(st.parent.name))
    out, todo = [], [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            out.append(child)
            todo.append(child)
    return out


def spin_until(executor, predicate, timeout: float) -> bool:
    """Spin ``executor`` with 50 ms ``spin_once`` deadlines until ``predicate()`` or ``timeout`` s pass."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        executor.spin_once(timeout_sec=0.05)
    return bool(predicate())


def call_service(node, ex, srv_type, service: str, request):
    """Call a service, re-sending after 5 s without a reply (up to 6 tries). service_is_ready()
    only says the server's request reader matched; a reply sent before the server's writer has
    matched this client's reader is dropped (Fast DDS), so one call can wait for ever."""
    cli = node.create_client(srv_type, service)
    try:
        assert spin_until(ex, cli.service_is_ready, 30.0), service
        for _ in range(6):
            fut = cli.call_async(request)
            if spin_until(ex, fut.done, 5.0):
                return fut.result()
            cli.remove_pending_request(fut)
        raise AssertionError(f'{service}: no reply to 6 requests in 30 s')
    finally:
        node.destroy_client(cli)
