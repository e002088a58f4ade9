"""The loop's wire contract, once: topic names, message types, the fields each signal is read
from, and the QoS each timing mode gives them (as data: :mod:`pneuservo_ros.messages` makes rclpy
profiles of it, rosbag2 metadata stores it). No ROS here, so the bag reader and the metrics use it
too.

QoS fits the mode:

* **realtime**: every signal is *reliable, volatile, depth* :data:`REALTIME_DEPTH`. A late
  ``ros2 topic echo``, a late recorder or ``ros2 bag record`` sees live data only. A reader that
  lags by more than the depth loses samples, as it would on a real bus; the recorder's counts
  show it.
* **lockstep**: *reliable, transient local, depth* :data:`LOCKSTEP_DEPTH`. Transient local
  covers the start-up race: the setpoint and disturbance nodes publish ``lead`` samples ahead of
  ``/clock`` as soon as the plant's first tick arrives, and the controller's or the recorder's
  reader may match their writers a moment later. That race needs ``lead`` plus the ``/clock``
  interval, a few dozen samples. The depth also bounds how far a reader may lag, because a
  reliable writer can only resend what is still in its history: at 1000 the lagging recorder
  lost commands in 3 of 9 demo runs, at 5000 in none of 20. A late joiner replays at most 5 s of
  simulated time at 1 kHz, never tens of thousands of samples. ``sil`` checks that the bag holds
  every published message, so a loss fails the run instead of passing unseen.
* ``/clock`` (lockstep only): like a lockstep signal. The nodes' own clocks (rclpy's
  TimeSource) subscribe volatile and best effort, so they only see new ticks.

No other module spells a topic name, a message type or a QoS.
"""
from __future__ import annotations

from dataclasses import dataclass

__all__ = ['MODES', 'NAMESPACE', 'JOINT_STATE', 'SETPOINT', 'VALVE_COMMAND', 'VALVE_COMMAND_RAW', 'LOAD_FORCE',
           'PRESSURE_A', 'PRESSURE_B', 'CLOCK', 'DIAGNOSTICS', 'ROSOUT', 'LOOP_TOPICS', 'Signal', 'SIGNALS', 'REQUIRED',
           'JOINT_STATE_TYPE', 'WRENCH_TYPE', 'PRESSURE_TYPE', 'CLOCK_TYPE', 'DIAGNOSTICS_TYPE', 'LOG_TYPE',
           'QosSpec', 'signal_qos', 'input_qos', 'clock_qos', 'REALTIME_DEPTH', 'LOCKSTEP_DEPTH', 'RECORDER_DEPTH',
           'PISTON', 'VALVE', 'check_mode']

MODES = ('lockstep', 'realtime')
NAMESPACE = '/pneuservo'        # the nodes' default namespace (sil, launch, metrics)

# relative names (the nodes run in a namespace)
JOINT_STATE = 'joint_state'
SETPOINT = 'setpoint'
VALVE_COMMAND = 'valve_command'
VALVE_COMMAND_RAW = 'valve_command_raw'     # the controller's output when a relay sits in between
LOAD_FORCE = 'load_force'
PRESSURE_A = 'chamber_a/pressure'
PRESSURE_B = 'chamber_b/pressure'
LOOP_TOPICS = (JOINT_STATE, SETPOINT, VALVE_COMMAND, LOAD_FORCE, PRESSURE_A, PRESSURE_B)
# global names
CLOCK = '/clock'
DIAGNOSTICS = '/diagnostics'
ROSOUT = '/rosout'

JOINT_STATE_TYPE = 'sensor_msgs/msg/JointState'
WRENCH_TYPE = 'geometry_msgs/msg/WrenchStamped'
PRESSURE_TYPE = 'sensor_msgs/msg/FluidPressure'
CLOCK_TYPE = 'rosgraph_msgs/msg/Clock'
DIAGNOSTICS_TYPE = 'diagnostic_msgs/msg/DiagnosticArray'
LOG_TYPE = 'rcl_interfaces/msg/Log'

PISTON = 'piston'               # joint name of the states and setpoints, frame of the load force
VALVE = 'valve'                 # joint name of the commands


@dataclass(frozen=True)
class Signal:
    """One loop signal: topic (relative), message type, and ``fields`` (field in the message,
    as the bag reader flattens it -> name of the signal; SI units)."""

    topic: str
    msgtype: str
    fields: dict[str, str]


SIGNALS: dict[str, Signal] = {s.topic: s for s in (
    Signal(JOINT_STATE, JOINT_STATE_TYPE, {'position0': 'position', 'velocity0': 'velocity', 'effort0': 'effort'}),
    Signal(SETPOINT, JOINT_STATE_TYPE, {'position0': 'position'}),
    Signal(VALVE_COMMAND, JOINT_STATE_TYPE, {'effort0': 'u'}),
    Signal(LOAD_FORCE, WRENCH_TYPE, {'force.x': 'force'}),
    Signal(PRESSURE_A, PRESSURE_TYPE, {'fluid_pressure': 'pressure'}),
    Signal(PRESSURE_B, PRESSURE_TYPE, {'fluid_pressure': 'pressure'}),
)}
REQUIRED = (JOINT_STATE, SETPOINT)       # a run's metrics need at least these

REALTIME_DEPTH = 100        # 0.1 s at 1 kHz
LOCKSTEP_DEPTH = 5000       # 5 s of simulated time at 1 kHz
# The recorder's reader queue. It does not change what a late joiner is sent (the writer's depth
# and durability decide that), only how far the recorder's own executor may fall behind its
# reader before that queue drops samples.
RECORDER_DEPTH = 20000


@dataclass(frozen=True)
class QosSpec:
    """A QoS profile as data: keep-last ``depth``, reliable or best effort, transient local or volatile."""

    depth: int
    transient_local: bool
    reliable: bool = True


def check_mode(mode: str) -> None:
    """Raise :class:`ValueError` unless ``mode`` is one of :data:`MODES`."""
    if mode not in MODES:
        raise ValueError(f'mode: expected one of {", ".join(MODES)}, got {mode!r}')


def signal_qos(mode: str) -> QosSpec:
    """QoS of the writers of the logged signals (and of the readers that need no history)."""
    check_mode(mode)
    return QosSpec(REALTIME_DEPTH, False) if mode == 'realtime' else QosSpec(LOCKSTEP_DEPTH, True)


def input_qos(mode: str, depth: int) -> QosSpec:
    """QoS of a node's input readers.

    Lockstep: transient local, so samples published before the reader matched (the setpoint
    lead, the state a restarted controller must answer) still arrive. Real time: volatile, which
    matches any reliable writer, e.g. ``ros2 topic pub`` with default QoS (a transient-local reader
    would be incompatible with it and receive nothing).
    """
    check_mode(mode)
    return QosSpec(depth, mode == 'lockstep')


def clock_qos() -> QosSpec:
    """``/clock`` as the plant (lockstep) and the player publish it."""
    return signal_qos('lockstep')
