"""The loop's topics and the QoS each timing mode gives them.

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

No other module spells a topic name or a QoS.
"""
from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

__all__ = ['MODES', 'REALTIME_DEPTH', 'LOCKSTEP_DEPTH', 'JOINT_STATE', 'SETPOINT', 'VALVE_COMMAND', 'LOAD_FORCE',
           'PRESSURE_A', 'PRESSURE_B', 'CLOCK', 'DIAGNOSTICS', 'ROSOUT', 'LOOP_TOPICS', 'signal_qos', 'input_qos',
           'clock_qos', 'RECORDER_DEPTH']

MODES = ('lockstep', 'realtime')

# relative names (the nodes run in a namespace, /pneuservo by default)
JOINT_STATE = 'joint_state'
SETPOINT = 'setpoint'
VALVE_COMMAND = 'valve_command'
LOAD_FORCE = 'load_force'
PRESSURE_A = 'chamber_a/pressure'
PRESSURE_B = 'chamber_b/pressure'
LOOP_TOPICS = (JOINT_STATE, SETPOINT, VALVE_COMMAND, LOAD_FORCE, PRESSURE_A, PRESSURE_B)
# global names
CLOCK = '/clock'
DIAGNOSTICS = '/diagnostics'
ROSOUT = '/rosout'

REALTIME_DEPTH = 100        # 0.1 s at 1 kHz
LOCKSTEP_DEPTH = 5000       # 5 s of simulated time at 1 kHz
# The recorder's reader queue. It does not change what a late joiner is sent (the writer's depth
# and durability decide that), only how far the recorder's own executor may fall behind its
# reader before that queue drops samples.
RECORDER_DEPTH = 20000


def _check(mode: str) -> None:
    if mode not in MODES:
        raise ValueError(f'mode: expected one of {", ".join(MODES)}, got {mode!r}')


def signal_qos(mode: str) -> QoSProfile:
    """QoS of the writers of the logged signals (and of the readers that need no history)."""
    _check(mode)
    if mode == 'realtime':
        return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=REALTIME_DEPTH,
                          reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=LOCKSTEP_DEPTH, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def input_qos(mode: str, depth: int) -> QoSProfile:
    """QoS of a node's input readers.

    Lockstep: transient local, so samples published before the reader matched (the setpoint
    lead, the state a restarted controller must answer) still arrive. Real time: volatile, which
    matches any reliable writer, e.g. ``ros2 topic pub`` with default QoS (a transient-local reader
    would be incompatible with it and receive nothing).
    """
    _check(mode)
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if mode == 'lockstep' else DurabilityPolicy.VOLATILE)


def clock_qos() -> QoSProfile:
    """``/clock`` as the plant (lockstep) and the player publish it."""
    return signal_qos('lockstep')
