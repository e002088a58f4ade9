"""The bag writer: rosbag2 v9 metadata, schemas, QoS, readable by rosbags and mcap-ros2-support."""
from __future__ import annotations

import numpy as np
import pytest
import yaml
from pneuservo_sim.loop import contract as c


def _joint_state(k: int):
    from pneuservo_sim.analysis.writer import TYPESTORE
    from rosbags.typesys.stores.ros2_jazzy import builtin_interfaces__msg__Time as T
    from rosbags.typesys.stores.ros2_jazzy import std_msgs__msg__Header as H
    JS = TYPESTORE.types['sensor_msgs/msg/JointState']
    msg = JS(header=H(stamp=T(sec=k // 1000, nanosec=(k % 1000) * 1_000_000), frame_id=''), name=['piston'],
             position=np.array([1e-4 * k]), velocity=np.array([0.5]), effort=np.array([-k * 1.0]))
    return bytes(TYPESTORE.serialize_cdr(msg, 'sensor_msgs/msg/JointState'))


def test_written_bag_reads_back_identically_with_both_readers(tmp_path):
    from mcap_ros2.reader import read_ros2_messages
    from pneuservo_sim.analysis.signals import read_run
    from pneuservo_sim.analysis.writer import BagWriter, qos_from_rclpy
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    bag = tmp_path / 'bag'
    w = BagWriter(bag, flush_interval=0.0)                  # a chunk per write
    q = qos_from_rclpy(QoSProfile(depth=7, reliability=ReliabilityPolicy.RELIABLE,
                                  durability=DurabilityPolicy.TRANSIENT_LOCAL))
    w.add_topic('/pneuservo/joint_state', 'sensor_msgs/msg/JointState', [q])
    for k in range(50):
        w.write('/pneuservo/joint_state', k * 1_000_000, _joint_state(k))
    w.close()
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['version'] == 9 and meta['storage_identifier'] == 'mcap' and meta['message_count'] == 50
    topic = meta['topics_with_message_count'][0]['topic_metadata']
    assert topic['offered_qos_profiles'][0]['depth'] == 7
    assert topic['offered_qos_profiles'][0]['durability'] == 'transient_local'
    sig = read_run(bag)
    mc = [m.ros_msg for m in read_ros2_messages(str(next(bag.glob('*.mcap'))))]
    assert len(mc) == 50 and sig.counts[c.JOINT_STATE] == 50
    assert np.array_equal(sig.values[c.JOINT_STATE]['position'], [m.position[0] for m in mc])
    assert np.array_equal(sig.values[c.JOINT_STATE]['effort'], [m.effort[0] for m in mc])
    assert sig.missing == ['/pneuservo/setpoint', '/pneuservo/valve_command', '/pneuservo/load_force',
                           '/pneuservo/chamber_a/pressure', '/pneuservo/chamber_b/pressure']


def test_unknown_types_and_existing_bags_are_refused_by_name(tmp_path):
    from pneuservo_sim.analysis.writer import BagWriter
    w = BagWriter(tmp_path / 'b')
    with pytest.raises(KeyError, match='my_msgs/msg/Thing'):
        w.add_topic('/x', 'my_msgs/msg/Thing')
    w.close()
    with pytest.raises(FileExistsError, match='exists already'):
        BagWriter(tmp_path / 'b')
    with pytest.raises(OSError, match='nonexistent'):
        BagWriter('/proc/nonexistent/bag')


def test_fast_write_path_writes_the_same_bytes_as_rosbags(tmp_path):
    """BagWriter.write packs the MCAP Message record itself; the file and metadata.yaml must equal
    what rosbags' own Writer.write makes of the same messages (chunks, indexes, counts, times)."""
    from pneuservo_sim.analysis.writer import METADATA_VERSION, TYPESTORE, BagWriter
    from rosbags.rosbag2 import StoragePlugin, Writer
    msgs = [('/a', 1000 + 7 * k, _joint_state(k)) for k in range(3000)]
    msgs += [('/b', 500 + 11 * k, _joint_state(k)[:40]) for k in range(2000)]      # other sizes, out of order
    msgs.sort(key=lambda m: (m[1] % 977, m[0]))
    fast = BagWriter(tmp_path / 'f' / 'bag', flush_interval=1e9)      # same names: the metadata holds them
    ref = Writer(tmp_path / 'r' / 'bag', version=METADATA_VERSION, storage_plugin=StoragePlugin.MCAP)
    ref.open()
    conns = {}
    for topic in ('/a', '/b'):
        fast.add_topic(topic, 'sensor_msgs/msg/JointState')
        conns[topic] = ref.add_connection(topic, 'sensor_msgs/msg/JointState', typestore=TYPESTORE,
                                          offered_qos_profiles=[])
    for topic, t, data in msgs:                     # 5000 messages of ~100 bytes: more than one chunk
        fast.write(topic, t, data)
        ref.write(conns[topic], t, data)
    fast.close()
    ref.close()
    a, b = (tmp_path / 'f' / 'bag' / 'bag.mcap').read_bytes(), (tmp_path / 'r' / 'bag' / 'bag.mcap').read_bytes()
    assert len(a) > 2**19 and a == b
    assert (tmp_path / 'f' / 'bag' / 'metadata.yaml').read_text() == (tmp_path / 'r' / 'bag' / 'metadata.yaml').read_text()
    assert fast.counts == {'/a': 3000, '/b': 2000}
