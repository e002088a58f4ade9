"""What every pneuservo node shares: parameter declaration and validation, ``--help``, diagnostics,
the lockstep period index, and the ``main()`` of the Jazzy demos (topics and QoS: :mod:`.contract`).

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

__all__ = ['ParamSpec', 'declare_params', 'Diagnostics', 'period_index', 'stamp_of', 'run_node', 'running',
           'make_executor', 'mapping_param', 'write_status', 'message_class', 'help_text', 'StartupError',
           'set_fifo_priority']

class StartupError(ValueError):
    """A node cannot start: an invalid start-up parameter or file (exit code 2, one line)."""


_TYPE_NAMES = {float: 'double', int: 'integer', bool: 'bool', str: 'string', list: 'string array'}


def _type_name(value: Any) -> str:
    return _TYPE_NAMES.get(type(value), type(value).__name__)


@dataclass(frozen=True)
class ParamSpec:
    """One ROS parameter: default, description, range (numbers) or choices (strings).

    ``check`` (optional) validates a new value beyond type and range and returns an error text or
    ``None``; ``read_only`` parameters are fixed at start-up. An integer given for a double
    parameter is taken as that double (``-p rate:=200`` means 200.0), at start-up and at run time.
    """

    name: str
    default: Any
    description: str
    lo: float | None = None
    hi: float | None = None
    choices: tuple[str, ...] = ()
    read_only: bool = False
    check: Callable[[Any], str | None] | None = None

    @property
    def type_name(self) -> str:
        """The ROS parameter type: double, integer, bool, string, string array."""
        return _type_name(self.default)

    def expected(self) -> str:
        """What a valid value is, in words (for messages and ``--help``)."""
        article = 'an' if self.type_name == 'integer' else 'a'
        if self.choices:
            return f'one of {", ".join(self.choices)}'
        if self.lo is not None:
            return f'{article} {self.type_name} in [{self.lo:g}, {self.hi:g}]'
        return f'{article} {self.type_name}'

    def descriptor(self) -> ParameterDescriptor:
        d = ParameterDescriptor(description=self.description, read_only=self.read_only)
        if self.choices:
            d.additional_constraints = f'one of {", ".join(self.choices)}'
        if self.lo is not None and isinstance(self.default, float):
            d.floating_point_range = [FloatingPointRange(from_value=float(self.lo), to_value=float(self.hi))]
        elif self.lo is not None and isinstance(self.default, int) and not isinstance(self.default, bool):
            d.integer_range = [IntegerRange(from_value=int(self.lo), to_value=int(self.hi), step=1)]
        return d

    def coerce(self, value: Any) -> Any:
        """``value`` as this parameter's type where ROS users expect it (int -> double)."""
        if isinstance(self.default, float) and isinstance(value, int) and not isinstance(value, bool):
            return float(value)
        return value

    def validate(self, value: Any) -> str | None:
        """Error text for ``value`` or ``None``: type, NaN/inf, range, choices, custom check."""
        value = self.coerce(value)
        want = type(self.default)
        if type(value) is not want or (want is list and not all(isinstance(v, str) for v in value)):
            return f'{self.name}: expected {self.expected()}, got {value!r} ({_type_name(value)})'
        if want is float and not math.isfinite(value):
            return f'{self.name}: expected a finite number ({self.expected()}), got {value!r}'
        if self.lo is not None and not self.lo <= value <= self.hi:
            return f'{self.name}: {value!r} is outside [{self.lo:g}, {self.hi:g}]'
        if self.choices and value not in self.choices:
            return f'{self.name}: {value!r} is not one of {", ".join(self.choices)}'
        return self.check(value) if self.check else None


def help_text(executable: str, summary: str, specs: list[ParamSpec]) -> str:
    """What ``-h``/``--help`` prints: usage and every parameter (type, default, range, description)."""
    lines = [f'usage: ros2 run pneuservo_ros {executable} [-h] [--ros-args [-r __ns:=NS] [-p NAME:=VALUE ...] '
             '[--params-file FILE]]', '', summary.replace('``', ''), '',
             'parameters (set with -p NAME:=VALUE or in config/<node>_node.yaml; integers are accepted for doubles):']
    rows = [(s.name, s.type_name, repr(s.default) if isinstance(s.default, str) else str(s.default),
             s.expected() + (', read-only' if s.read_only else ''), s.description) for s in specs]
    widths = [max(len(r[i]) for r in rows) for i in range(3)]
    for r in rows:
        lines.append(f'  {r[0]:<{widths[0]}}  {r[1]:<{widths[1]}}  {r[2]:<{widths[2]}}  {r[3]}')
        lines.append(f'      {r[4]}')
    lines.append('')
    lines.append('Invalid start-up values exit with code 2 and a message; invalid updates are refused with a reason.')
    return '\n'.join(lines)


def _coerced(spec: ParamSpec, p: Parameter) -> Parameter:
    """``p`` with its value coerced to ``spec``'s type (an integer for a double becomes the double)."""
    value = spec.coerce(p.value)
    return p if value is p.value else Parameter(p.name, Parameter.Type.DOUBLE, value)


def _coerce_overrides(node: Node, specs: list[ParamSpec]) -> None:
    """Validate the start-up values (``-p``, ``--params-file``) before rclpy sees them.

    rclpy raises its own exceptions (a traceback) for a value of the wrong type or outside the
    descriptor's range; here each is checked against its spec first and refused with a
    :class:`StartupError` that names parameter, value and what is expected. Integers given for
    double parameters are replaced by the double. rclpy keeps the overrides in
    ``Node._parameter_overrides`` (the same attribute since Foxy).
    """
    overrides = getattr(node, '_parameter_overrides', None)
    if not isinstance(overrides, dict):
        return
    for s in specs:
        ov = overrides.get(s.name)
        if ov is None:
            continue
        err = s.validate(ov.value)
        if err:
            raise StartupError(f'parameter {err}')
        overrides[s.name] = _coerced(s, ov)


def declare_params(node: Node, specs: list[ParamSpec],
                   on_change: Callable[[dict[str, Any]], str | None] | None = None) -> dict[str, Any]:
    """Declare ``specs`` on ``node`` and install the validating set-parameters callbacks.

    Start-up values (defaults, ``--params-file``, ``-p``) are validated like updates; an invalid one
    raises :class:`StartupError` naming it, so the node does not start on a bad value. At run time
    an integer for a double parameter is converted (pre-set callback); an update that fails
    validation, touches a read-only parameter or is refused by ``on_change`` (which receives
    ``{name: value}`` and returns an error text or ``None``) is rejected with that reason, logged
    as a WARN, and every parameter keeps its old value.

    Returns
    -------
    dict
        The current values, kept up to date on every accepted change.
    """
    by_name = {s.name: s for s in specs}
    _coerce_overrides(node, specs)
    values: dict[str, Any] = {}
    for s in specs:
        node.declare_parameter(s.name, s.default, s.descriptor())
        v = node.get_parameter(s.name).value
        err = s.validate(v)
        if err:
            raise StartupError(f'parameter {err}')
        values[s.name] = s.coerce(v)

    def _pre(params: list[Parameter]) -> list[Parameter]:
        return [_coerced(by_name[p.name], p) if p.name in by_name else p for p in params]

    def _refuse(reason: str) -> SetParametersResult:
        node.get_logger().warning(f'refused parameter update: {reason}')
        return SetParametersResult(successful=False, reason=reason)

    def _callback(params: list[Parameter]) -> SetParametersResult:
        new: dict[str, Any] = {}
        for p in params:
            spec = by_name.get(p.name)
            if spec is None:
                continue  # use_sim_time and other rclpy-owned parameters
            if spec.read_only:
                return _refuse(f'{p.name} is read-only (fixed at start-up)')
            if p.type_ == Parameter.Type.NOT_SET:
                return _refuse(f'{p.name} cannot be undeclared')
            err = spec.validate(p.value)
            if err:
                return _refuse(err)
            new[p.name] = spec.coerce(p.value)
        if new and on_change is not None:
            err = on_change(new)
            if err:
                return _refuse(err)
        values.update(new)
        if new:
            node.get_logger().info('parameters set: ' + ', '.join(f'{k}={v!r}' for k, v in new.items()))
        return SetParametersResult(successful=True)

    node.add_pre_set_parameters_callback(_pre)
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
    ``executor.spin()`` for nodes that pace themselves; it runs while :func:`running`. A node that
    cannot start (bad parameter, bad file: :class:`ValueError`, :class:`OSError`) logs one ERROR
    line through the logger named ``name`` and returns exit code 2. The node logs INFO when it
    stops, with its ``stop_summary()`` if it has one.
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
    except Exception as exc:            # rclpy's UnknownROSArgsError: a traceback otherwise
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
            node.destroy_node()
        rclpy.try_shutdown()
    return code


def mapping_param(text: str, where: str) -> Mapping[str, Any]:
    """Parse a YAML/JSON mapping given as a string parameter (profiles, plant overrides).

    Numbers are read as YAML 1.2 does (``6e5`` is a float, not the string PyYAML's YAML 1.1
    makes of it), as in every config file of the project.
    """
    from pneuservo_sim.errors import ConfigError
    from pneuservo_sim.yamlio import parse_yaml
    try:
        v = parse_yaml(text, where) if text.strip() else {}
    except ConfigError as exc:
        raise ValueError(str(exc)) from None
    if not isinstance(v, Mapping):
        raise ValueError(f'{where}: expected a mapping, got {v!r}')
    return v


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
