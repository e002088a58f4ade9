"""``recorder`` node: records topics into a rosbag2 bag with MCAP storage (see :mod:`.bagio`).

Like ``ros2 bag record -s mcap``: ``topics`` empty records every topic it discovers (re-checked
every ``discovery_interval`` s), else exactly the listed ones. Messages are taken as CDR bytes
(``raw=True``) and written unchanged with the receive time of the node's clock (sim time with
``use_sim_time``). The subscription QoS follows the publishers' (reliable only if all are,
transient local only if all are), so it matches any publisher and loses nothing from our nodes'
reliable, transient-local topics while it lags by less than their history depth. SIGINT closes the
bag cleanly; ``status_file`` gets the per-topic counts every flush. The recorder wakes every
``drain_interval`` s and takes what its readers queued meanwhile, instead of waking for each
message (a context switch per message was most of its CPU in the 1 kHz loop).
"""
from __future__ import annotations

import time

from pneuservo_sim.analysis.writer import BagWriter, qos_from_rclpy
from pneuservo_sim.loop import contract as c
from rclpy.clock import Clock, ClockType
from rclpy.executors import Executor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .messages import message_class
from .params import declare_params, help_text, load_schema
from .runner import run_node, running, write_status

__all__ = ['RecorderNode', 'main']


class RecorderNode(Node):
    """Thin wrapper: discovered topics -> raw subscriptions -> :class:`BagWriter`."""

    def __init__(self) -> None:
        super().__init__('recorder')
        self.p = declare_params(self, load_schema('recorder'))
        if not self.p['output']:                    # named like ros2 bag record's rosbag2_<date>-<time>
            self.p['output'] = time.strftime('pneuservo_%Y_%m_%d-%H_%M_%S')
        try:
            self.bag = BagWriter(self.p['output'], self.p['flush_interval'])
        except OSError as exc:
            raise ValueError(f'parameter output: cannot create the bag {self.p["output"]!r}: '
                             f'{exc.strerror or exc}') from None
        self.wanted = {t for t in self.p['topics'] if t}
        self.skipped: dict[str, str] = {}
        self._subs: dict[str, object] = {}
        self._passes = 0
        self.taken = 0
        self._now = self.get_clock().handle          # the receive time without rclpy's Time object
        # wall-clock timers: with use_sim_time a ROS-time timer would wait for a /clock that the
        # plant only publishes once everything (this recorder included) is subscribed
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(self.p['discovery_interval'], self._discover, clock=wall)
        self.create_timer(self.p['flush_interval'], self._flush, clock=wall)
        self.get_logger().info(f'recording {", ".join(sorted(self.wanted)) if self.wanted else "every topic"} '
                               f'into {self.bag.path} (MCAP, flushed every {self.p["flush_interval"]:g} s)')
        self._discover()

    def _discover(self) -> None:
        self._passes += 1
        for topic, types in self.get_topic_names_and_types():
            if topic in self._subs or topic in self.skipped or (self.wanted and topic not in self.wanted):
                continue
            if len(types) != 1:
                self.skipped[topic] = f'{len(types)} types'
                self.get_logger().warning(f'not recording {topic}: it has {len(types)} types {types}')
                continue
            mtype = types[0]
            if not self.bag.has_type(mtype):
                self.skipped[topic] = f'type {mtype} unknown'
                self.get_logger().warning(f'not recording {topic}: no definition for {mtype}')
                continue
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            offered = [i.qos_profile for i in infos]
            reliable = all(q.reliability == ReliabilityPolicy.RELIABLE for q in offered)
            latched = all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offered)
            profile = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=c.RECORDER_DEPTH,
                             reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            self.bag.add_topic(topic, mtype, [qos_from_rclpy(q) for q in offered])
            self._subs[topic] = self.create_subscription(
                message_class(mtype), topic, lambda data, t=topic: self._on_message(t, data), profile, raw=True)
            self.get_logger().info(f'recording {topic} ({mtype}, {"reliable" if reliable else "best effort"}, '
                                   f'{"transient local" if latched else "volatile"})')

    def _on_message(self, topic: str, data: bytes) -> None:
        with self._now:
            t = self._now.get_now().nanoseconds
        self.bag.write(topic, t, data)
        self.taken += 1

    def _flush(self) -> None:
        self.bag.flush()
        self._status(closed=False)

    def _status(self, closed: bool) -> None:
        write_status(self.p['status_file'], {
            'closed': closed, 'counts': self.bag.counts, 'skipped': self.skipped, 'bag': str(self.bag.path),
            'discovery_passes': self._passes,
            'not_yet_seen': sorted(self.wanted - set(self._subs) - set(self.skipped))})

    def stop_summary(self) -> str:
        return f'{sum(self.bag.counts.values())} messages on {len(self.bag.counts)} topics in {self.bag.path}'

    def destroy_node(self) -> None:
        self.bag.close()
        self._status(closed=True)
        super().destroy_node()


def _loop(node: RecorderNode, executor: Executor) -> None:
    """Sleep ``drain_interval``, then take every queued message (and due timer) without waiting."""
    interval = node.p['drain_interval']
    while running(node):
        if interval <= 0.0:
            executor.spin_once(timeout_sec=0.1)
            continue
        time.sleep(interval)
        while running(node):
            before = node.taken
            executor.spin_once(timeout_sec=0.0)
            if node.taken == before:
                break


def main(args: list[str] | None = None) -> int:
    return run_node(RecorderNode, args, _loop, name='recorder',
                    help=lambda: help_text('recorder', __doc__, load_schema('recorder')))


if __name__ == '__main__':
    raise SystemExit(main())
