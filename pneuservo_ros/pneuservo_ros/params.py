"""Node parameters from one source: a schema per node, in generate_parameter_library's form.

``schema/<node>.yaml`` (package data, read at start-up) gives each parameter its ``type``
(double, integer, bool, string, string_array), ``default_value``, ``description``, ``read_only``
and ``validation`` (``bounds<>: [lo, hi]``, ``one_of<>: [[...]]``, ``not_empty<>: []``). The node
declares exactly those (:func:`declare_params`), ``--help`` lists them (:func:`help_text`), and
``python -m pneuservo_ros.params --write`` (``make params``) generates ``config/<node>_node.yaml``
and the README's parameter tables from them; a test checks that both match.

Values are checked before rclpy sees them, so a bad start-up value exits 2 with one line; an
integer given for a double is that double (``-p rate:=200``), at start-up and in ``param set``.
"""
from __future__ import annotations

import math
import textwrap
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from importlib import resources
from typing import Any

from pneuservo_sim import cli_support

__all__ = ['ParamSpec', 'NODES', 'NODE_EXIT_CODES', 'load_schema', 'declare_params', 'help_text', 'mapping_param', 'StartupError',
           'node_file_text', 'readme_table']

NODES = ('plant', 'controller', 'setpoint', 'disturbance', 'recorder', 'player', 'relay')
_SCHEMA_FILE = {'setpoint': 'signal', 'disturbance': 'signal'}
_TYPES: dict[str, type] = {'double': float, 'integer': int, 'bool': bool, 'string': str, 'string_array': list}
_TYPE_NAMES = {float: 'double', int: 'integer', bool: 'bool', str: 'string', list: 'string array'}


NODE_EXIT_CODES = ('exit codes: 0 stopped (Ctrl-C or SIGTERM, or the end of a run with exit_after_duration), 2 an '
                   'invalid start-up parameter or file (the message names it). An invalid update while running is '
                   'refused with a reason and a WARN; the node keeps running.')


class StartupError(ValueError):
    """A node cannot start: an invalid start-up parameter or file (exit code 2, one line)."""


def _type_name(value: Any) -> str:
    return _TYPE_NAMES.get(type(value), type(value).__name__)


@dataclass(frozen=True)
class ParamSpec:
    """One ROS parameter: default, description, range (numbers) or choices (strings).

    ``check`` (optional, set by the node in code) validates a new value beyond type and range
    and returns an error text or ``None``; ``read_only`` parameters are fixed at start-up.
    """

    name: str
    default: Any
    description: str
    lo: float | None = None
    hi: float | None = None
    choices: tuple[str, ...] = ()
    read_only: bool = False
    not_empty: bool = False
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
        return f'{article} non-empty {self.type_name}' if self.not_empty else f'{article} {self.type_name}'

    def descriptor(self) -> Any:
        """The rcl_interfaces ParameterDescriptor (description, read-only, range, choices)."""
        from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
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
        """Error text for ``value`` or ``None``: type, NaN/inf, range, choices, emptiness, check."""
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
        if self.not_empty and not value:
            return f'{self.name}: a value is required (expected {self.expected()})'
        return self.check(value) if self.check else None


def _spec(node: str, name: str, d: Mapping[str, Any]) -> ParamSpec:
    where = f'schema of {node}: {name}'
    unknown = set(d) - {'type', 'default_value', 'description', 'read_only', 'validation'}
    if unknown or d.get('type') not in _TYPES:
        raise ValueError(f'{where}: unknown keys {sorted(unknown)} or type {d.get("type")!r}')
    default = d['default_value']
    if isinstance(default, int) and not isinstance(default, bool) and d['type'] == 'double':
        default = float(default)
    if type(default) is not _TYPES[d['type']]:
        raise ValueError(f'{where}: default {default!r} is not a {d["type"]}')
    v = dict(d.get('validation') or {})
    lo, hi = v.pop('bounds<>', (None, None))
    choices = tuple(v.pop('one_of<>', [()])[0])
    not_empty = v.pop('not_empty<>', None) is not None
    if v:
        raise ValueError(f'{where}: unknown validation {sorted(v)}')
    return ParamSpec(name, default, d['description'], lo, hi, choices, bool(d.get('read_only', False)), not_empty)


def load_schema(node: str, checks: Mapping[str, Callable[[Any], str | None]] | None = None) -> list[ParamSpec]:
    """The parameters of ``node`` (one of :data:`NODES`) from its schema, with ``checks`` attached."""
    from dataclasses import replace

    from pneuservo_sim.yamlio import parse_yaml
    if node not in NODES:
        raise ValueError(f'node: expected one of {", ".join(NODES)}, got {node!r}')
    fname = f'{_SCHEMA_FILE.get(node, node)}.yaml'
    doc = parse_yaml(resources.files(__package__).joinpath('schema', fname).read_text(), fname)
    specs = [_spec(node, name, d) for name, d in doc[node].items()]
    checks = dict(checks or {})
    out = [replace(s, check=checks.pop(s.name)) if s.name in checks else s for s in specs]
    if checks:
        raise ValueError(f'checks for undeclared parameters of {node}: {sorted(checks)}')
    return out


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


def help_text(executable: str, summary: str, specs: list[ParamSpec]) -> str:
    """What ``-h``/``--help`` prints: usage, the node's summary (``cli_support.plain_summary`` of it) and every
    parameter (type, default, range, description)."""
    lines = [f'usage: ros2 run pneuservo_ros {executable} [-h] [--ros-args [-r __ns:=NS] [-p NAME:=VALUE ...] '
             '[--params-file FILE]]', '', textwrap.fill(cli_support.plain_summary(summary), 100), '',
             'parameters (set with -p NAME:=VALUE or in config/<node>_node.yaml; integers are accepted for doubles):']
    rows = [(s.name, s.type_name, repr(s.default) if isinstance(s.default, str) else str(s.default),
             s.expected() + (', read-only' if s.read_only else ''), s.description) for s in specs]
    widths = [max(len(r[i]) for r in rows) for i in range(3)]
    for r in rows:
        lines.append(f'  {r[0]:<{widths[0]}}  {r[1]:<{widths[1]}}  {r[2]:<{widths[2]}}  {r[3]}')
        lines.append(f'      {r[4]}')
    lines.append('')
    lines.append(NODE_EXIT_CODES)
    return '\n'.join(lines)


def _coerced(spec: ParamSpec, p: Any) -> Any:
    """Parameter ``p`` with its value coerced to ``spec``'s type (an integer for a double)."""
    from rclpy.parameter import Parameter
    value = spec.coerce(p.value)
    return p if value is p.value else Parameter(p.name, Parameter.Type.DOUBLE, value)


def declare_params(node: Any, specs: list[ParamSpec],
                   on_change: Callable[[dict[str, Any]], str | None] | None = None) -> dict[str, Any]:
    """Declare ``specs`` on ``node`` and install the validating set-parameters callbacks.

    Start-up values (defaults, ``--params-file``, ``-p``) are validated before rclpy sees them
    (rclpy keeps them in ``Node._parameter_overrides``, the same attribute since Foxy; its own
    checks raise a traceback); an invalid one raises :class:`StartupError` naming it. At run
    time an update that fails validation, touches a read-only parameter or is refused by
    ``on_change`` (``{name: value}`` -> error text or ``None``) is rejected with that reason,
    and every parameter keeps its old value. Each refusal is logged once as a WARN naming the
    parameter, the value and the reason: also those rclpy refuses by descriptor before any
    set-parameters callback runs (read-only, wrong type, out of range), which the pre-set
    callback sees first.

    Returns
    -------
    dict
        The current values, kept up to date on every accepted change.
    """
    from rcl_interfaces.msg import SetParametersResult
    from rclpy.parameter import Parameter
    by_name = {s.name: s for s in specs}
    overrides = getattr(node, '_parameter_overrides', None)
    for s in specs if isinstance(overrides, dict) else ():
        ov = overrides.get(s.name)
        if ov is not None:
            err = s.validate(ov.value)
            if err:
                raise StartupError(f'parameter {err}')
            overrides[s.name] = _coerced(s, ov)
    values: dict[str, Any] = {}
    for s in specs:
        node.declare_parameter(s.name, s.default, s.descriptor())
        v = node.get_parameter(s.name).value
        err = s.validate(v)
        if err:
            raise StartupError(f'parameter {err}')
        values[s.name] = s.coerce(v)

    def _problem(p: Any) -> str | None:
        """Why an update of ``p`` is refused (None: it is not), whoever refuses it."""
        spec = by_name.get(p.name)
        if spec is None:
            return None if node.has_parameter(p.name) else f'{p.name} is not a parameter of this node'
        if spec.read_only:
            return f'{p.name} is read-only (fixed at start-up)'
        if p.type_ == Parameter.Type.NOT_SET:
            return f'{p.name} cannot be undeclared'
        return spec.validate(p.value)

    def _warn(p: Any, reason: str) -> None:
        value = p.value if p.type_ != Parameter.Type.NOT_SET else None
        node.get_logger().warning(f'refused parameter update {p.name}={value!r}: {reason}')

    def _pre_set(params: list[Any]) -> list[Any]:
        # the one place every update passes before rclpy's own checks (read-only, type, range by
        # descriptor), which refuse without a word: each refusal is logged here, once
        for p in params:
            reason = _problem(p)
            if reason:
                _warn(p, reason)
        return [_coerced(by_name[p.name], p) if p.name in by_name else p for p in params]

    def _callback(params: list[Any]) -> Any:
        new: dict[str, Any] = {}
        for p in params:
            if p.name not in by_name:
                continue  # use_sim_time and other rclpy-owned parameters
            reason = _problem(p)
            if reason:                      # logged by _pre_set
                return SetParametersResult(successful=False, reason=reason)
            new[p.name] = by_name[p.name].coerce(p.value)
        err = on_change(new) if new and on_change is not None else None
        if err:
            node.get_logger().warning('refused parameter update '
                                      + ', '.join(f'{k}={v!r}' for k, v in new.items()) + f': {err}')
            return SetParametersResult(successful=False, reason=err)
        values.update(new)
        if new:
            node.get_logger().info('parameters set: ' + ', '.join(f'{k}={v!r}' for k, v in new.items()))
        return SetParametersResult(successful=True)

    node.add_pre_set_parameters_callback(_pre_set)
    node.add_on_set_parameters_callback(_callback)
    return values


def _yaml_value(v: Any) -> str:
    import json
    if isinstance(v, bool):
        return 'true' if v else 'false'
    return json.dumps(v) if isinstance(v, (str, list)) else repr(v)


def node_file_text(node: str) -> str:
    """``config/<node>_node.yaml``: every parameter at its schema default, commented."""
    specs = load_schema(node)
    src = _SCHEMA_FILE.get(node, node)
    lines = [f'# Parameters of the `{node}` node, generated from pneuservo_ros/schema/{src}.yaml by `make params`',
             '# (do not edit: edit the schema). `/**/' + node + '` matches the node in any namespace:',
             f'#   ros2 run pneuservo_ros {node} --ros-args -r __ns:=/pneuservo --params-file config/{node}_node.yaml',
             f'/**/{node}:', '  ros__parameters:']
    width = max(len(s.name) + len(_yaml_value(s.default)) for s in specs) + 8
    for s in specs:
        entry = f'    {s.name}: {_yaml_value(s.default)}'
        note = s.expected() + (', read-only' if s.read_only else '')
        lines.append(f'{entry:<{width}}# {note}: {s.description}')
    return '\n'.join(lines) + '\n'


def readme_table(node: str) -> str:
    """The README's markdown table of ``node``'s parameters."""
    rows = ['| parameter | type | default | valid | description |', '|---|---|---|---|---|']
    for s in load_schema(node):
        valid = s.expected() + (', read-only' if s.read_only else '')
        rows.append(f'| `{s.name}` | {s.type_name} | `{_yaml_value(s.default)}` | {valid} | '
                    f'{s.description.replace("|", "/")} |')
    return '\n'.join(rows)
