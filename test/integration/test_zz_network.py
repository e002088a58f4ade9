"""Network isolation, checked last (file name): no DDS (RTPS) packet left this machine during the
integration tests, and every process they spawned had ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST."""
from __future__ import annotations

import os
import subprocess
import time

import pytest
import yaml

from .procs import ENV_CHECKED, ENV_VIOLATIONS, check_environment, descendants, exe


def test_sil_children_run_with_localhost_discovery(tmp_path, domain_id):
    sc = tmp_path / 's.yaml'
    sc.write_text(yaml.safe_dump({'controller': 'paper_small', 'duration': 0.3, 'mode': 'lockstep',
                                  'setpoint': {'type': 'step', 'time': 0.05, 'value': 0.005}}))
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id))
    env.pop('ROS_AUTOMATIC_DISCOVERY_RANGE')          # sil must set it for its children itself
    proc = subprocess.Popen([exe('sil'), '--scenario', str(sc), '--out', str(tmp_path / 'o')], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    seen: set[int] = set()
    deadline = time.monotonic() + 120
    while proc.poll() is None and time.monotonic() < deadline:
        for pid in descendants(proc.pid):
            try:
                cmd = open(f'/proc/{pid}/cmdline', 'rb').read().decode(errors='replace')
            except OSError:
                continue
            # the nodes (not e.g. ldconfig, nor a re-exec of sil itself, which creates no participant)
            if pid not in seen and 'lib/pneuservo_ros/' in cmd and 'lib/pneuservo_ros/sil' not in cmd:
                seen.add(pid)
                check_environment(pid, f'sil child {pid}: {cmd[:80]!r}', timeout=2.0)
        try:
            proc.wait(0.05)                            # bounded: returns as soon as sil exits
        except subprocess.TimeoutExpired:
            pass
    out = proc.communicate(timeout=60)[0].decode()
    assert proc.returncode == 0, out
    assert len(seen) >= 5, seen                        # recorder, controller, setpoint, disturbance, plant
    assert not ENV_VIOLATIONS, ENV_VIOLATIONS


@pytest.mark.network          # also after the realtime tests, which make test runs in a session of their own
def test_no_dds_packet_left_the_machine(dds_capture):
    """No RTPS packet on any interface but loopback during the integration tests; the RTPS seen on
    loopback (the tests' own DDS traffic) shows the capture could see it."""
    assert dds_capture.error is None, dds_capture.error    # a capture that cannot run fails the test
    counts = dds_capture.stop()
    control = counts.pop(dds_capture.CONTROL, 0)
    assert control > 0, f'the capture saw no RTPS packet on {dds_capture.CONTROL} either: it sees nothing ({counts})'
    assert counts and all(n == 0 for n in counts.values()), counts
    assert ENV_CHECKED and not ENV_VIOLATIONS, (len(ENV_CHECKED), ENV_VIOLATIONS)
