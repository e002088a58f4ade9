"""What every pneuservo node shares: QoS profiles, parameter declaration and validation, diagnostics,
the lockstep period index, and the ``main()`` of the Jazzy demos.

Nodes stay thin: they declare parameters here, build a library object (plant, control law,
profile) and convert messages to ``step()`` calls and back.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Callable, Mapping

import rclpy
from builtin_interfaces.msg import Time as TimeMsg
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

__all__ = ['SIGNAL_QOS', 'LATEST_QOS', 'input_qos', 'CLOCK_QOS', 'ParamSpec', 'declare_params', 'Diagnostics',
           'period_index', 'stamp_of', 'run_node', 'running', 'make_executor', 'mapping_param', 'write_status',
           'message_class', 'MODES']

MODES = ('lockstep', 'realtime')

# Logged signals: reliable, and the last SIGNAL_DEPTH samples kept for late-joining readers
# (transient local), so a recorder that starts or falls behind by less than that loses nothing.
SIGNAL_DEPTH = 20000
SIGNAL_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=SIGNAL_DEPTH, reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Readers that only need the newest sample (controller feedback, plant inputs).
LATEST_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100, reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)
def input_qos(mode: str, depth: int) -> QoSProfile:
    """QoS of a node's input subscriptions.

    Lockstep: transient local, so samples published before the subscription matched (the
    setpoint lead, the state a restarted controller must answer) still arrive. Real time:
    volatile, which matches any reliable publisher, e.g. ``ros2 topic pub`` with default QoS
    (a transient-local subscription would be incompatible with it and receive nothing).
    """
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if mode == 'lockstep' else DurabilityPolicy.VOLATILE)
# /clock: kept like the logged signals, so a lagging recorder loses no tick (with a depth of 1 one
# test run's bag lacked 1 of 301). rclpy's TimeSource subscribes best effort and volatile, so the
# nodes' clocks only ever see the newest ticks, never the history.
CLOCK_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=SIGNAL_DEPTH, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL)


@dataclass(frozen=True)
class ParamSpec:
    """One ROS parameter: default, description, range (numbers) or choices (strings).

    ``check`` (optional) validates a new value beyond type and range and returns an error text or
    ``None``; ``read_only`` parameters are fixed at start-up.
    """

    name: str
    default: Any
    description: str
    lo: float | None = None
    hi: float | None = None
    choices: tuple[str, ...] = ()
    read_only: bool = False
    check: Callable[[Any], str | None] | None = None

    def descriptor(self) -> ParameterDescriptor:
        d = ParameterDescriptor(description=self.description, read_only=self.read_only)
        if self.choices:
            d.additional_constraints = f'one of {", ".join(self.choices)}'
        if self.lo is not None and isinstance(self.default, float):
            d.floating_point_range = [FloatingPointRange(from_value=float(self.lo), to_value=float(self.hi))]
        elif self.lo is not None and isinstance(self.default, int) and not isinstance(self.default, bool):
            d.integer_range = [IntegerRange(from_value=int(self.lo), to_value=int(self.hi), step=1)]
        return d

    def validate(self, value: Any) -> str | None:
        """Error text for ``value`` or ``None``: type, NaN/inf, range, choices, custom check."""
        want = type(self.default)
        if want is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if type(value) is not want:
            return f'{self.name}: expected a {want.__name__}, got {value!r} ({type(value).__name__})'
        if want is float and not math.isfinite(value):
            return f'{self.name}: expected a finite number, got {value!r}'
        if self.lo is not None and not self.lo <= value <= self.hi:
            return f'{self.name}: {value!r} is outside [{self.lo:g}, {self.hi:g}]'
        if self.choices and value not in self.choices:
            return f'{self.name}: {value!r} is not one of {", ".join(self.choices)}'
        return self.check(value) if self.check else None


def declare_params(node: Node, specs: list[ParamSpec],
                   on_change: Callable[[dict[str, Any]], str | None] | None = None) -> dict[str, Any]:
    """Declare ``specs`` on ``node`` and install the validating set-parameters callback.

    Start-up values (defaults, ``--params-file``, ``-p``) are validated like updates; an invalid one
    raises ``ValueError`` naming it, so the node does not start on a bad value. At run time an
    update that fails validation, touches a read-only parameter or is refused by ``on_change``
    (which receives ``{name: value}`` and returns an error text or ``None``) is rejected with
    that reason and every parameter keeps its old value.

    Returns
    -------
    dict
        The current values, kept up to date on every accepted change.
    """
    by_name = {s.name: s for s in specs}
    values: dict[str, Any] = {}
    for s in specs:
        node.declare_parameter(s.name, s.default, s.descriptor())
        v = node.get_parameter(s.name).value
        err = s.validate(v)
        if err:
            raise ValueError(f'parameter {err}')
        values[s.name] = float(v) if isinstance(s.default, float) else v

    def _callback(params: list[Parameter]) -> SetParametersResult:
        new: dict[str, Any] = {}
        for p in params:
            spec = by_name.get(p.name)
            if spec is None:
                continue  # use_sim_time and other rclpy-owned parameters
            if spec.read_only:
                return SetParametersResult(successful=False, reason=f'{p.name} is read-only (fixed at start-up)')
            if p.type_ == Parameter.Type.NOT_SET:
                return SetParametersResult(successful=False, reason=f'{p.name} cannot be undeclared')
            err = spec.validate(p.value)
            if err:
                return SetParametersResult(successful=False, reason=err)
            new[p.name] = float(p.value) if isinstance(spec.default, float) else p.value
        if new and on_change is not None:
            err = on_change(new)
            if err:
                return SetParametersResult(successful=False, reason=err)
        values.update(new)
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(_callback)
    return values


def stamp_of(ns: int) -> TimeMsg:
    """``builtin_interfaces/Time`` for integer nanoseconds."""
    return TimeMsg(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def period_index(stamp: TimeMsg, period_ns: int) -> int:
    """Lockstep period ``k`` of a stamp ``k * period_ns`` (nearest, so stamps need not be exact)."""
    ns = stamp.sec * 1_000_000_000 + stamp.nanosec
    return (ns + period_ns // 2) // period_ns


class Diagnostics:
    """A node's ``/diagnostics`` entry: level, message and counters, published at most every
    ``interval`` s of wall time unless forced (level changes are always published)."""

    def __init__(self, node: Node, name: str, interval: float = 1.0) -> None:
        self._node = node
        self._pub = node.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.name = f'pneuservo: {node.get_namespace().rstrip("/")}/{name}'.replace('//', '/')
        self.hardware_id = node.get_fully_qualified_name()
        self.interval = interval
        self.level = DiagnosticStatus.OK
        self.message = 'starting'
        self.values: dict[str, Any] = {}
        self._last = -math.inf

    def set(self, level: bytes, message: str) -> None:
        changed = level != self.level or message != self.message
        self.level, self.message = level, message
        if changed:
            self.publish(force=True)

    def due(self) -> bool:
        """Whether the next :meth:`publish` without ``force`` would publish."""
        return time.monotonic() - self._last >= self.interval

    def publish(self, force: bool = False, stamp: TimeMsg | None = None,
                fill: Callable[[], Mapping[str, Any]] | None = None) -> None:
        """Publish the status now if forced or due; ``fill`` (called only then) updates the values."""
        now = time.monotonic()
        if not force and now - self._last < self.interval:
            return
        self._last = now
        if fill is not None:
            self.values.update(fill())
        st = DiagnosticStatus(level=self.level, name=self.name, message=self.message, hardware_id=self.hardware_id,
                              values=[KeyValue(key=k, value=str(v)) for k, v in self.values.items()])
        msg = DiagnosticArray(status=[st])
        msg.header.stamp = stamp if stamp is not None else self._node.get_clock().now().to_msg()
        self._pub.publish(msg)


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


def run_node(factory: Callable[[], Node], args: list[str] | None = None,
             loop: Callable[[Node, SingleThreadedExecutor], None] | None = None) -> int:
    """``main()`` of every node, as in the Jazzy demos: init, build, spin, clean shutdown.

    ``loop`` replaces ``executor.spin()`` for nodes that pace themselves; it runs while
    :func:`running`. A node that cannot start (bad parameter, bad file) logs the reason and
    returns exit code 2.
    """
    import signal
    from rclpy.signals import SignalHandlerOptions
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _StopRequest.handle)
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    code = 0
    try:
        node = factory()
        executor = make_executor()
        executor.add_node(node)
        if loop is None:
            while running(node):
                executor.spin_once(timeout_sec=0.1)
        else:
            loop(node, executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ValueError, OSError) as exc:
        import sys
        print(f'[pneuservo] error: {exc}', file=sys.stderr, flush=True)
        code = 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return code


def mapping_param(text: str, where: str) -> Mapping[str, Any]:
    """Parse a YAML/JSON mapping given as a string parameter (profiles, plant overrides)."""
    import yaml
    try:
        v = yaml.safe_load(text) if text.strip() else {}
    except yaml.YAMLError as exc:
        raise ValueError(f'{where}: not valid YAML: {exc}') from None
    if not isinstance(v, Mapping):
        raise ValueError(f'{where}: expected a mapping, got {v!r}')
    return v



def write_status(path: str, doc: Mapping[str, Any]) -> None:
    """Atomically replace the JSON status file ``path`` (no-op for an empty path)."""
    if not path:
        return
    import json
    import os
    tmp = f'{path}.tmp'
    with open(tmp, 'w') as fh:
        json.dump(doc, fh)
    os.replace(tmp, path)


def message_class(msgtype: str) -> type:
    """The Python message class of ``pkg/msg/Name`` (what rosidl_runtime_py's get_message does)."""
    import importlib
    pkg, kind, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{pkg}.{kind}'), name)
