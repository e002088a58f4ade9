"""rclpy forms of the contract (:mod:`pneuservo_sim.loop.contract`): QoS profiles, stamps, classes."""
from __future__ import annotations

import importlib

from builtin_interfaces.msg import Time as TimeMsg
from pneuservo_sim.loop.contract import QosSpec
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .wire import WireError, read_fluid_pressure, read_joint_state

__all__ = ['qos', 'stamp_of', 'ns_of', 'message_class', 'joint_state_of', 'fluid_pressure_of']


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


def joint_state_of(data: bytes) -> tuple[int, tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    """``(stamp_ns, position, velocity, effort)`` of a raw ``sensor_msgs/JointState`` sample:
    :func:`~.wire.read_joint_state`, or rclpy's deserializer for an encapsulation it does not read."""
    try:
        return read_joint_state(data)
    except WireError:
        from rclpy.serialization import deserialize_message
        from sensor_msgs.msg import JointState
        m = deserialize_message(data, JointState)
        return ns_of(m.header.stamp), tuple(m.position), tuple(m.velocity), tuple(m.effort)


def fluid_pressure_of(data: bytes) -> tuple[int, float]:
    """``(stamp_ns, fluid_pressure)`` of a raw ``sensor_msgs/FluidPressure`` sample (as :func:`joint_state_of`)."""
    try:
        return read_fluid_pressure(data)
    except WireError:
        from rclpy.serialization import deserialize_message
        from sensor_msgs.msg import FluidPressure
        m = deserialize_message(data, FluidPressure)
        return ns_of(m.header.stamp), m.fluid_pressure
