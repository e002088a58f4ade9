"""Shared fixtures. Tests run inside ``env.sh`` (``make test``); this file refuses to run otherwise
so that no test process can create a DDS participant that talks beyond localhost."""
from __future__ import annotations

import itertools
import os
import random
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.hookimpl(tryfirst=True)          # before xdist's, which turns the group marks into node ids
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """``unit`` or ``integration`` from the folder a test lives in. The integration tests that are
    not ``realtime`` form one xdist group: under ``--dist loadgroup`` they run one at a time, in
    their order, on one worker (whose DDS capture, test_zz_network, spans them all) while the other
    workers run unit tests."""
    for item in items:
        parts = Path(str(item.fspath)).relative_to(ROOT / 'test').parts
        if parts[0] in ('unit', 'integration'):
            item.add_marker(parts[0])
        if parts[0] == 'integration' and not item.get_closest_marker('realtime'):
            item.add_marker(pytest.mark.xdist_group('integration'))


def pytest_runtest_setup(item: pytest.Item) -> None:
    """On an xdist worker of ``--dist loadgroup``, a test with an ``xdist_group`` mark must carry its
    group in its node id (how xdist sends a group to one worker). If it does not, the group's shared
    fixtures would be computed once per worker, and its tests fail saying why."""
    if (getattr(item.config.option, 'loadgroup', False) and item.get_closest_marker('xdist_group')
            and '@' not in item.nodeid):
        pytest.fail(f'--dist loadgroup did not group {item.nodeid}: this pytest ({pytest.__version__}) and '
                    'pytest-xdist do not work together; install requirements.txt', pytrace=False)


if os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE') != 'LOCALHOST':
    raise pytest.UsageError('run the tests through env.sh (make test): ROS_AUTOMATIC_DISCOVERY_RANGE '
                            f'is {os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE")!r}, expected LOCALHOST')

# Domain IDs unique per test run (random base), per xdist worker (a block of its own) and per test
# (counter); Fast DDS allows 0..232, we stay in 1..100 where port numbers are well inside the user range.
_WORKERS = int(os.environ.get('PYTEST_XDIST_WORKER_COUNT', '1'))
_WORKER = int(os.environ.get('PYTEST_XDIST_WORKER', 'gw0')[2:] or 0)
_BLOCK = 100 // max(_WORKERS, 1)
_domains = itertools.count(random.SystemRandom().randrange(_BLOCK))


def new_domain_id() -> int:
    """The next ROS_DOMAIN_ID of this worker's block (for a fixture wider than one test)."""
    return 1 + _WORKER * _BLOCK + next(_domains) % _BLOCK


@pytest.fixture
def domain_id() -> int:
    """A ROS_DOMAIN_ID of this test's own (and of no test on another worker), also set in os.environ
    for the test's lifetime."""
    d = new_domain_id()
    old = os.environ.get('ROS_DOMAIN_ID')
    os.environ['ROS_DOMAIN_ID'] = str(d)
    yield d
    if old is None:
        os.environ.pop('ROS_DOMAIN_ID', None)
    else:
        os.environ['ROS_DOMAIN_ID'] = old


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nobody listens on (the OS picks it)."""
    import socket
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


@pytest.fixture(scope='session')
def plant_config():
    from pneuservo_sim.plant_config import load_plant_config
    return load_plant_config(ROOT / 'config' / 'plant.yaml')


@pytest.fixture(scope='session')
def nominal(plant_config):
    return plant_config.nominal
