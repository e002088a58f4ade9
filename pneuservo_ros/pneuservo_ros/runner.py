"""The ``main()`` every node shares, as in the Jazzy demos: init, build, spin, clean shutdown;
the executor, stop signals, real-time scheduling and the JSON status file."""
from __future__ import annotations

import gc
from collections.abc import Callable, Mapping
from typing import Any

import rclpy
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

__all__ = ['run_node', 'running', 'make_executor', 'set_fifo_priority', 'write_status', 'log_events']


def make_executor() -> Executor:
    """The executor every node spins, one ``spin_once`` at a time.

    rclpy 7.1.6's ``EventsExecutor`` runs callbacks with about a quarter less overhead per
    message than ``SingleThreadedExecutor`` (measured: 3.0k vs 2.2k round trips/s between two
    processes), but its ``spin()`` busy-spins without running callbacks, so nodes call
    ``spin_once`` in a loop. ``PNEUSERVO_EXECUTOR=single`` selects the SingleThreadedExecutor.
    """
    import os
    if os.environ.get('PNEUSERVO_EXECUTOR', 'events') == 'single':
        return SingleThreadedExecutor()
    from rclpy.experimental import EventsExecutor
    return EventsExecutor()


class _StopRequest:
    """SIGINT/SIGTERM, seen by the spin loops between two ``spin_once`` calls.

    rclpy's own handlers shut the context down from inside the signal, which with rclpy 7.1.6's
    EventsExecutor races the wait in ``spin_once``: measured here, about 1 stop in 25 raised
    ``RuntimeError: Unable to convert call argument '0' to Python object`` out of ``spin_once``
    (the node then exits 1 with a traceback). So the nodes install a
    Python handler that only sets a flag; the loop ends within one ``spin_once`` timeout and
    the node is destroyed and the context shut down in order. A second signal raises
    ``KeyboardInterrupt`` at once, for a node stuck in a callback.
    """

    requested = 0

    @classmethod
    def handle(cls, signum: int, frame: object) -> None:
        cls.requested += 1
        if cls.requested > 1:
            raise KeyboardInterrupt


def running(node: Node) -> bool:
    """True until the node is asked to stop (SIGINT/SIGTERM) or its context is shut down."""
    return not _StopRequest.requested and node.context.ok()


def _user_args(args: list[str] | None) -> list[str]:
    """The command-line words that are not ROS arguments (``--ros-args ... [--]``)."""
    import sys

    from rclpy.utilities import remove_ros_args
    return remove_ros_args(list(sys.argv if args is None else args))[1:]


def run_node(factory: Callable[[], Node], args: list[str] | None = None,
             loop: Callable[[Node, Executor], None] | None = None, *,
             name: str = 'node', help: Callable[[], str] | None = None) -> int:
    """``main()`` of every node, as in the Jazzy demos: init, build, spin, clean shutdown.

    ``-h``/``--help`` prints ``help()`` (the parameters) and returns 0 without creating a node; any
    other word outside ``--ros-args`` is refused with exit code 2. ``loop`` replaces
    ``executor.spin()`` for nodes that pace themselves; it runs while :func:`running`. The objects
    made at start-up are frozen out of the garbage collector's generations (``gc.freeze``). A node that
    cannot start (bad parameter, bad file: :class:`ValueError`, :class:`OSError`) logs one ERROR
    line through the logger named ``name`` and returns exit code 2. The node logs INFO when it
    stops, with its ``stop_summary()`` if it has one, and a WARN with ``run_warning()`` if that
    gives a text (a degraded real-time run).
    """
    import signal
    import sys

    from rclpy.signals import SignalHandlerOptions
    argv = list(sys.argv if args is None else args)
    if any(a in ('-h', '--help') for a in argv[1:]):
        print(help() if help is not None else f'{name}: no help')
        return 0
    try:
        extra = _user_args(argv)
    except Exception as exc:  # noqa: BLE001 - rclpy's UnknownROSArgsError: a traceback otherwise
        print(f'[ERROR] [{name}]: unknown ROS argument(s) {exc}: after --ros-args, use -r FROM:=TO, '
              '-p NAME:=VALUE, --params-file FILE, --log-level LEVEL (see --help)', file=sys.stderr, flush=True)
        return 2
    if extra:
        print(f'[ERROR] [{name}]: unexpected argument {extra[0]!r}: parameters are set with '
              f'--ros-args -p NAME:=VALUE (see --help)', file=sys.stderr, flush=True)
        return 2
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _StopRequest.handle)
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    code = 0
    try:
        node = factory()
        executor = make_executor()
        executor.add_node(node)
        # what start-up made (rclpy, numpy, numba, the law: ~10^5 objects) leaves the collector's
        # sight, so that a collection in the loop scans only what the loop made
        gc.freeze()
        if loop is None:
            while running(node):
                executor.spin_once(timeout_sec=0.1)
        else:
            loop(node, executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ValueError, OSError) as exc:
        # one line, no traceback; the node (if any) logs it so that it also reaches /rosout
        logger = node.get_logger() if node is not None else rclpy.logging.get_logger(name)
        logger.error(f'cannot start: {exc}' if node is None else str(exc))
        code = 2
    finally:
        if node is not None:
            if code == 0:
                summary = getattr(node, 'stop_summary', None)
                node.get_logger().info('stopping' + (f': {summary()}' if summary is not None else ''))
                warning = getattr(node, 'run_warning', None)
                text = warning() if warning is not None else None
                if text:
                    node.get_logger().warning(text)
            node.destroy_node()
        rclpy.try_shutdown()
    return code


def set_fifo_priority(priority: int) -> str | None:
    """Run every thread of this process (the executor's and the DDS threads) under SCHED_FIFO at
    ``priority``, like ros2_control's controller manager (``thread_priority: 50``); returns why
    not, or ``None``. Needs CAP_SYS_NICE or an rtprio limit (``/etc/security/limits.conf``).

    A thread that sleeps between callbacks is then woken ahead of every normal process, so a
    feedback sample is answered at once even on a loaded machine (measured at 1 kHz, back to back
    with one plant loop: 99.2-99.6 % of the periods with a command instead of 98.9-99.2 %; see the
    README). Not for a thread that busy-waits: the
    kernel's RT throttling then stalls it (tried for the plant: 50 ms stalls).
    """
    import os
    from pathlib import Path
    if priority <= 0:
        return None
    try:
        lo, hi = os.sched_get_priority_min(os.SCHED_FIFO), os.sched_get_priority_max(os.SCHED_FIFO)
        param = os.sched_param(min(max(priority, lo), hi))
        for task in Path('/proc/self/task').iterdir():
            os.sched_setscheduler(int(task.name), os.SCHED_FIFO, param)
    except (OSError, AttributeError, ValueError) as exc:
        return f'cannot use SCHED_FIFO priority {priority}: {getattr(exc, "strerror", None) or exc}'
    return None


def write_status(path: str, doc: Mapping[str, Any]) -> None:
    """Atomically replace the JSON status file ``path`` (no-op for an empty path)."""
    if not path:
        return
    import json

    from pneuservo_sim.files import write_atomic

    from pneuservo_sim import numfmt
    write_atomic(path, json.dumps(numfmt.json_safe(doc)))


def log_events(node: Node, events: list[tuple[str, str]], throttle: float = 2.0) -> None:
    """Log a core's events through the node's logger (WARN throttled, ERROR, INFO) and clear them."""
    log = node.get_logger()
    for level, text in events:
        if level == 'warn':
            log.warning(text, throttle_duration_sec=throttle)
        elif level == 'error':
            log.error(text, throttle_duration_sec=throttle)
        else:
            log.info(text)
    events.clear()
