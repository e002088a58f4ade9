"""``relay`` node: a lossy, late link for fault tests (put it between controller and plant).

Forwards ``input`` (sensor_msgs/JointState, default ``valve_command_raw``) to ``output`` (default
``valve_command``), dropping each message with probability ``drop_fraction`` (seeded, so a run
repeats) and holding the others back by ``delay`` messages (with commands at the control rate:
``delay`` periods). Counts what it forwarded and dropped in ``/diagnostics``.

Remap the controller's output onto the relay's input:
``ros2 run pneuservo_ros controller --ros-args -r valve_command:=valve_command_raw``.
"""
from __future__ import annotations

from collections import deque

import numpy as np
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.node import Node
from sensor_msgs.msg import JointState

from . import contract as c
from .common import Diagnostics, ParamSpec, declare_params, help_text, run_node

__all__ = ['RelayNode', 'main', 'params']


def params() -> list[ParamSpec]:
    """The relay node's parameters."""
    return [
        ParamSpec('input', 'valve_command_raw', 'topic to read', read_only=True),
        ParamSpec('output', 'valve_command', 'topic to write', read_only=True),
        ParamSpec('drop_fraction', 0.0, 'probability of dropping each message', 0.0, 1.0),
        ParamSpec('delay', 0, 'messages held back before forwarding (periods at the control rate)', 0, 10000),
        ParamSpec('seed', 0, 'seed of the drop decisions', 0, 2**31 - 1, read_only=True),
        ParamSpec('mode', 'lockstep', 'lockstep or realtime (QoS of the input)', choices=c.MODES, read_only=True),
    ]


class RelayNode(Node):
    """Thin wrapper: input message -> drop? -> FIFO of ``delay`` -> output message."""

    def __init__(self) -> None:
        super().__init__('relay')
        self.p = declare_params(self, params())
        self._rng = np.random.default_rng(self.p['seed'])
        self._fifo: deque[JointState] = deque()
        self._pub = self.create_publisher(JointState, self.p['output'], c.signal_qos(self.p['mode']))
        self.create_subscription(JointState, self.p['input'], self._on_msg, c.input_qos(self.p['mode'], 1000))
        self.diag = Diagnostics(self, 'relay')
        self.counts = {'forwarded': 0, 'dropped': 0}
        self.diag.set(DiagnosticStatus.OK, f'drop {self.p["drop_fraction"]:g}, delay {self.p["delay"]}')
        self.get_logger().info(f'relaying {self.p["input"]} -> {self.p["output"]}: drop {self.p["drop_fraction"]:g} '
                               f'(seed {self.p["seed"]}), delay {self.p["delay"]} message(s)')

    def _on_msg(self, msg: JointState) -> None:
        if self._rng.random() < self.p['drop_fraction']:
            self.counts['dropped'] += 1
        else:
            self._fifo.append(msg)
        while len(self._fifo) > self.p['delay']:
            self._pub.publish(self._fifo.popleft())
            self.counts['forwarded'] += 1
        self.diag.publish(fill=lambda: dict(self.counts))


def main(args: list[str] | None = None) -> int:
    return run_node(RelayNode, args, name='relay', help=lambda: help_text('relay', __doc__.splitlines()[0], params()))


if __name__ == '__main__':
    raise SystemExit(main())
