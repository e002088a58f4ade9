"""Shared fixtures. Tests run inside ``env.sh`` (``make test``); this file refuses to run otherwise
so that no test process can create a DDS participant that talks beyond localhost."""
from __future__ import annotations

import itertools
import os
import random
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """``unit`` or ``integration`` from the folder a test lives in."""
    for item in items:
        parts = Path(str(item.fspath)).relative_to(ROOT / 'test').parts
        if parts[0] in ('unit', 'integration'):
            item.add_marker(parts[0])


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

# Domain IDs unique per test run (random base) and per test (counter); Fast DDS allows 0..232,
# we stay in 1..101 where port numbers are well inside the user range.
_domains = itertools.count(random.SystemRandom().randrange(1, 101))


@pytest.fixture
def domain_id() -> int:
    """A ROS_DOMAIN_ID of this test's own, also set in os.environ for the test's lifetime."""
    d = 1 + next(_domains) % 101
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
