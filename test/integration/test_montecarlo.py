"""pneuservo-mc on a real Dask cluster: ``dask scheduler`` and two ``dask worker`` processes on
127.0.0.1, the same samples as the local cluster, a worker killed mid-run, and one sample
replayed over ROS 2 (``sil --mc-run``) with the bag equal to the offline run."""
from __future__ import annotations

import json
import os
import re
import signal
import socket
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
import yaml

from ..conftest import free_port
from .procs import ENV_SH, exe, wait_until

DASK = str(Path(sys.executable).parent / 'dask')
N = 160
ARGS = ['--controller', 'small', '--samples', str(N), '--seed', '2', '--chunk', '4']


class Proc:
    """A process in its own group, output to a log; stopped by group (TERM, then KILL)."""

    def __init__(self, argv: list[str], log: Path) -> None:
        self.log = log
        self._fh = open(log, 'w')
        self.proc = subprocess.Popen(argv, stdout=self._fh, stderr=subprocess.STDOUT, start_new_session=True)

    def kill(self, sig: int = signal.SIGKILL) -> None:
        try:
            os.killpg(self.proc.pid, sig)
        except ProcessLookupError:
            pass

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.kill(signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.kill()
                self.proc.wait(10)
        self._fh.close()


def _workers(address: str) -> int:
    from distributed import Client
    with Client(address, timeout=5, set_as_default=False) as c:
        return len(c.scheduler_info()['workers'])


@pytest.fixture(scope='module')
def cluster(tmp_path_factory):
    """A scheduler and two single-thread workers, all on 127.0.0.1."""
    tmp = tmp_path_factory.mktemp('dask')
    port = free_port()
    address = f'tcp://127.0.0.1:{port}'
    procs = {'scheduler': Proc([DASK, 'scheduler', '--host', '127.0.0.1', '--port', str(port), '--no-dashboard'],
                               tmp / 'scheduler.log')}
    try:
        def up() -> bool:
            with socket.socket() as s:
                return s.connect_ex(('127.0.0.1', port)) == 0
        assert wait_until(up, 30, 0.2), 'the scheduler did not listen within 30 s'
        for name in ('w0', 'w1'):
            procs[name] = Proc([DASK, 'worker', address, '--name', name, '--nthreads', '1', '--host', '127.0.0.1',
                                '--no-dashboard'], tmp / f'{name}.log')
        assert wait_until(lambda: _workers(address) == 2, 60, 0.2), 'two workers did not join within 60 s'
        yield address, procs, tmp
    finally:
        for p in procs.values():
            p.stop()


def _mc(*args: str, progress: bool = False, **kw) -> subprocess.Popen:
    argv = [str(ENV_SH), 'pneuservo-mc', *args] + ([] if progress else ['--no-progress'])
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


@pytest.fixture(scope='module')
def scenario(tmp_path_factory) -> str:
    p = tmp_path_factory.mktemp('sc') / 'short.yaml'
    p.write_text(yaml.safe_dump({'load_time_s': 1.0, 'duration_s': 2.0}))
    return str(p)


@pytest.fixture(scope='module')
def local_run(tmp_path_factory, scenario):
    out = tmp_path_factory.mktemp('local') / 'run'
    p = _mc(*ARGS, '--scenario', scenario, '--workers', '2', '--no-report', '--out', str(out))
    stdout, stderr = p.communicate(timeout=600)
    assert p.returncode == 0, stderr
    return out


def _same_samples(a: Path, b: Path) -> None:
    assert (a / 'samples.csv').read_text() == (b / 'samples.csv').read_text()


@pytest.mark.determinism
def test_the_cluster_gives_the_local_results(cluster, local_run, scenario, tmp_path):
    """Exact equality: the workers run the same compiled kernel on the same inputs as the local run; only the process differs."""
    address, _, _ = cluster
    p = _mc(*ARGS, '--scenario', scenario, '--scheduler', address, '--no-report', '--out', str(tmp_path / 'run'))
    stdout, stderr = p.communicate(timeout=600)
    assert p.returncode == 0, stderr
    _same_samples(tmp_path / 'run', local_run)
    s = json.loads((tmp_path / 'run' / 'summary.json').read_text())
    assert s['run']['cluster'] == address and s['run']['workers'] == 2 and s['run']['chunks'] == N // 4


@pytest.mark.determinism
def test_a_worker_killed_mid_run_changes_nothing(cluster, local_run, scenario, tmp_path):
    """Exact equality: a re-run task is the same kernel on the same inputs."""
    address, procs, _ = cluster
    p = _mc(*ARGS, '--scenario', scenario, '--scheduler', address, '--no-report', '--out', str(tmp_path / 'run'),
            progress=True)
    err: list[str] = []
    reader = threading.Thread(target=lambda: err.extend(iter(lambda: p.stderr.read(64), '')), daemon=True)
    reader.start()

    def started() -> bool:
        done = [int(m) for m in re.findall(rf'(\d+)/{N}', ''.join(err))]
        return bool(done) and max(done) >= 8
    assert wait_until(started, 120, 0.2), 'no chunk finished within 120 s'
    procs['w0'].kill()                                     # nanny and worker, no restart
    stdout = p.stdout.read()
    p.wait(600)
    reader.join(10)
    assert p.returncode == 0, ''.join(err)
    done = [int(m) for m in re.findall(rf'(\d+)/{N}', ''.join(err))]
    assert min(d for d in done if d >= 8) < N               # it was killed mid-run
    _same_samples(tmp_path / 'run', local_run)
    assert procs['w0'].proc.poll() is not None and _workers(address) == 1
    assert f'{N} samples of small' in stdout


@pytest.mark.determinism
def test_replay_over_ros_equals_the_offline_run(local_run, domain_id):
    """Determinism of one code path: the ROS nodes and the offline cores call the same kernels."""
    p = _mc('replay', str(local_run), '--sample', '5', progress=True)
    stdout, stderr = p.communicate(timeout=300)
    assert p.returncode == 0, stdout + stderr
    doc = json.loads((local_run / 'replay_5' / 'replay.json').read_text())
    assert doc['equals_run']
    series = np.genfromtxt(local_run / 'replay_5' / 'series.csv', delimiter=',', names=True)
    assert np.ptp(series['measured'] - series['position']) > 0            # the sensor noise was in it
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    sil = subprocess.run([str(ENV_SH), exe('sil'), '--mc-run', str(local_run), '--sample', '5', '--timeout', '240'],
                         env=env, capture_output=True, text=True, timeout=300)
    assert sil.returncode == 0, sil.stdout + sil.stderr
    ros = json.loads((local_run / 'sil_5' / 'sil.json').read_text())
    assert ros['equal'] and max(ros['relative_differences'].values()) <= ros['tolerance']
    assert 'ROS lockstep bag equals the offline run: True' in sil.stdout
