"""Spawning node executables for integration tests: own process group, bounded waits, cleanup."""
from __future__ import annotations

import os
import subprocess
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ENV_SH = ROOT / 'env.sh'


class NodeProcess:
    """A node started through ``env.sh`` in its own process group; :meth:`stop` always reaps it."""

    def __init__(self, argv: list[str], domain_id: int, log: Path) -> None:
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
        self.log = log
        self._fh = open(log, 'wb')
        self.proc = subprocess.Popen([str(ENV_SH), *argv], env=env, stdout=self._fh, stderr=subprocess.STDOUT,
                                     start_new_session=True)

    def stop(self, grace: float = 10.0) -> int:
        """SIGINT, wait up to ``grace`` s, then SIGKILL the group; returns the exit code."""
        from pneuservo_ros.sil import stop_group
        code = stop_group(self.proc, grace)
        self._fh.close()
        return code

    def output(self) -> str:
        if not self._fh.closed:
            self._fh.flush()
        return self.log.read_text(errors='replace')


def spin_until(executor, predicate, timeout: float) -> bool:
    """Spin ``executor`` with 50 ms ``spin_once`` deadlines until ``predicate()`` or ``timeout`` s pass."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        executor.spin_once(timeout_sec=0.05)
    return bool(predicate())
