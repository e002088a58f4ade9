"""A node's ``/diagnostics`` entry (diagnostic_msgs/DiagnosticArray), rate-limited."""
from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from typing import Any

from builtin_interfaces.msg import Time as TimeMsg
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from pneuservo_sim.loop import contract as c
from rclpy.node import Node

from .messages import stamp_of

__all__ = ['Diagnostics', 'LEVELS']

# the cores' status levels (pneuservo_sim.loop.plant_core) as DiagnosticStatus levels
LEVELS = {'ok': DiagnosticStatus.OK, 'warn': DiagnosticStatus.WARN, 'error': DiagnosticStatus.ERROR}


class Diagnostics:
    """A node's ``/diagnostics`` entry: level, message and counters, published at most every
    ``interval`` s of wall time unless forced (level changes are always published)."""

    def __init__(self, node: Node, name: str, interval: float = 1.0) -> None:
        self._node = node
        self._pub = node.create_publisher(DiagnosticArray, c.DIAGNOSTICS, 10)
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

    def publish(self, force: bool = False, stamp: TimeMsg | int | None = None,
                fill: Callable[[], Mapping[str, Any]] | None = None) -> None:
        """Publish the status now if forced or due; ``fill`` (called only then) updates the values.
        ``stamp``: a message stamp or integer nanoseconds (default: the node's clock now)."""
        now = time.monotonic()
        if not force and now - self._last < self.interval:
            return
        self._last = now
        if fill is not None:
            self.values.update(fill())
        st = DiagnosticStatus(level=self.level, name=self.name, message=self.message, hardware_id=self.hardware_id,
                              values=[KeyValue(key=k, value=str(v)) for k, v in self.values.items()])
        msg = DiagnosticArray(status=[st])
        if isinstance(stamp, int):
            stamp = stamp_of(stamp)
        msg.header.stamp = stamp if stamp is not None else self._node.get_clock().now().to_msg()
        self._pub.publish(msg)

    def show(self, status: tuple[str, str]) -> None:
        """Set a core's ``(level, message)`` status (published at once if it changed)."""
        self.set(LEVELS[status[0]], status[1])
