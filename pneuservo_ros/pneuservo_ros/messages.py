"""rclpy forms of the contract (:mod:`pneuservo_sim.loop.contract`): QoS profiles, stamps, classes."""
from __future__ import annotations

import importlib

from builtin_interfaces.msg import Time as TimeMsg
from pneuservo_sim.loop.contract import QosSpec
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

__all__ = ['qos', 'stamp_of', 'ns_of', 'message_class']


def qos(spec: QosSpec) -> QoSProfile:
    """The rclpy profile of a contract QoS."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=spec.depth,
                      reliability=ReliabilityPolicy.RELIABLE if spec.reliable else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if spec.transient_local
                      else DurabilityPolicy.VOLATILE)


def stamp_of(ns: int) -> TimeMsg:
    """``builtin_interfaces/Time`` for integer nanoseconds."""
    return TimeMsg(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def ns_of(stamp: TimeMsg) -> int:
    """Integer nanoseconds of a ``builtin_interfaces/Time``."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def message_class(msgtype: str) -> type:
    """The Python message class of ``pkg/msg/Name`` (what rosidl_runtime_py's get_message does)."""
    pkg, kind, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{pkg}.{kind}'), name)
