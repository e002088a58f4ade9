from __future__ import annotations

import pytest


@pytest.fixture
def ros_context(domain_id):
    """An rclpy context on this test's domain, shut down afterwards."""
    import rclpy
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=domain_id)
    yield ctx
    ctx.try_shutdown()


@pytest.fixture
def spawn(domain_id, tmp_path):
    """Start node executables; every one started is stopped (SIGINT, then SIGKILL) at teardown."""
    from .procs import NodeProcess
    started = []

    def _spawn(*argv: str) -> NodeProcess:
        p = NodeProcess(list(argv), domain_id, tmp_path / f'node{len(started)}.log')
        started.append(p)
        return p

    yield _spawn
    for p in started:
        p.stop()
