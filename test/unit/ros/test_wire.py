"""The loop's CDR codec against rclpy's serializer (the reference) and rosbags' (big-endian)."""
from __future__ import annotations

import math
import random

import pytest
from builtin_interfaces.msg import Time
from pneuservo_ros.messages import fluid_pressure_of, joint_state_of
from pneuservo_ros.wire import FluidPressureWriter, JointStateWriter, WireError, read_fluid_pressure, read_joint_state
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import FluidPressure, JointState

STAMPS = [0, 1, 999_999_999, 1_000_000_000, 12_345_678_901, 1_797_940_894_453_184_847, -1_500_000_000]


def _ns(stamp: Time) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


@pytest.mark.parametrize('name', ['piston', 'p', 'abc', 'valve', 'a_long_joint_name_of_23'])
@pytest.mark.parametrize('fields', [('position', 'velocity', 'effort'), ('effort',), ('position',),
                                    ('velocity', 'effort')])
def test_written_joint_states_read_back_with_rclpy(name, fields):
    """Every name length (the string padding moves the doubles' alignment) and field choice."""
    w = JointStateWriter(name, fields)
    rng = random.Random(len(name) + len(fields))
    for stamp in STAMPS:
        values = [rng.uniform(-1e6, 1e6) for _ in fields]
        m = deserialize_message(w.pack(stamp, *values), JointState)
        assert _ns(m.header.stamp) == stamp and list(m.name) == [name] and m.header.frame_id == ''
        for f in JointStateWriter.FIELDS:
            assert list(getattr(m, f)) == ([values[fields.index(f)]] if f in fields else [])


def test_a_written_pressure_reads_back_with_rclpy():
    w = FluidPressureWriter('chamber_b', variance=25.0)
    for stamp in STAMPS:
        m = deserialize_message(w.pack(stamp, 612_345.5), FluidPressure)
        assert (_ns(m.header.stamp), m.fluid_pressure, m.variance, m.header.frame_id) == \
            (stamp, 612_345.5, 25.0, 'chamber_b')


def _random_joint_state(rng: random.Random) -> JointState:
    n = rng.randrange(0, 4)
    m = JointState(name=[''.join(rng.choice('abcdefgh') for _ in range(rng.randrange(0, 9))) for _ in range(n)])
    for f in ('position', 'velocity', 'effort'):
        setattr(m, f, [rng.uniform(-10, 10) for _ in range(rng.choice([0, n, 1]))])
    m.header.frame_id = 'f' * rng.randrange(0, 7)
    m.header.stamp = Time(sec=rng.randrange(0, 2**31), nanosec=rng.randrange(0, 10**9))
    return m


def test_the_reader_reads_what_rclpy_writes():
    """Any JointState (several joints, empty sequences, any frame and name lengths), as any
    publisher (ros2 topic pub, a C++ node) sends it."""
    rng = random.Random(7)
    for _ in range(300):
        m = _random_joint_state(rng)
        stamp, pos, vel, eff = read_joint_state(serialize_message(m))
        assert (stamp, pos, vel, eff) == (_ns(m.header.stamp), tuple(m.position), tuple(m.velocity), tuple(m.effort))
    p = FluidPressure(fluid_pressure=101_325.0, variance=4.0)
    p.header.frame_id, p.header.stamp = 'chamber_a', Time(sec=5, nanosec=7)
    assert read_fluid_pressure(serialize_message(p)) == (5_000_000_007, 101_325.0)


def test_big_endian_cdr_is_read_too():
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_JAZZY)
    JS, Header, T = (ts.types[n] for n in ('sensor_msgs/msg/JointState', 'std_msgs/msg/Header',
                                            'builtin_interfaces/msg/Time'))
    import numpy as np
    m = JS(header=Header(stamp=T(sec=3, nanosec=4), frame_id='x'), name=['piston', 'b'],
           position=np.array([1.5, -2.0]), velocity=np.array([]), effort=np.array([0.25]))
    data = bytes(ts.serialize_cdr(m, 'sensor_msgs/msg/JointState', little_endian=False))
    assert data[:2] == b'\x00\x00'
    assert read_joint_state(data) == (3_000_000_004, (1.5, -2.0), (), (0.25,))


def test_bad_bytes_are_refused_with_what_was_expected():
    good = JointStateWriter('piston').pack(1, 1.0, 2.0, 3.0)
    with pytest.raises(WireError, match='encapsulation 0007'):
        read_joint_state(b'\x00\x07' + good[2:])
    with pytest.raises(WireError, match='missing'):
        read_joint_state(b'')
    for cut in (6, 20, len(good) - 1):
        with pytest.raises(WireError, match='cut short|runs past'):
            read_joint_state(good[:cut])
    huge = bytearray(good)
    huge[20:24] = (2**31).to_bytes(4, 'little')          # the name count
    with pytest.raises(WireError, match='runs past'):
        read_joint_state(bytes(huge))
    with pytest.raises(ValueError, match='fields'):
        JointStateWriter('piston', ('torque',))


def test_the_nodes_readers_take_the_fast_path_and_agree_with_rclpy():
    m = JointState(name=['piston'], position=[0.01], velocity=[-0.2], effort=[math.pi])
    m.header.stamp = Time(sec=9, nanosec=10)
    assert joint_state_of(serialize_message(m)) == (9_000_000_010, (0.01,), (-0.2,), (math.pi,))
    assert fluid_pressure_of(FluidPressureWriter('a').pack(11, 2e5)) == (11, 2e5)
