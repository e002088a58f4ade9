"""The bag writer: rosbag2 v9 metadata, schemas, QoS, readable by rosbags and mcap-ros2-support."""
from __future__ import annotations

import numpy as np
import pytest
import yaml


def _joint_state(k: int):
    from pneuservo_ros.bagio import TYPESTORE
    from rosbags.typesys.stores.ros2_jazzy import builtin_interfaces__msg__Time as T
    from rosbags.typesys.stores.ros2_jazzy import std_msgs__msg__Header as H
    JS = TYPESTORE.types['sensor_msgs/msg/JointState']
    msg = JS(header=H(stamp=T(sec=k // 1000, nanosec=(k % 1000) * 1_000_000), frame_id=''), name=['piston'],
             position=np.array([1e-4 * k]), velocity=np.array([0.5]), effort=np.array([-k * 1.0]))
    return bytes(TYPESTORE.serialize_cdr(msg, 'sensor_msgs/msg/JointState'))


def test_written_bag_reads_back_identically_with_both_readers(tmp_path):
    from mcap_ros2.reader import read_ros2_messages
    from pneuservo_ros.bag_metrics import read_run
    from pneuservo_ros.bagio import BagWriter
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from pneuservo_ros.bagio import qos_from_rclpy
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
    assert len(mc) == 50 and sig.counts['joint_state'] == 50
    assert np.array_equal(sig.values['joint_state']['position'], [m.position[0] for m in mc])
    assert np.array_equal(sig.values['joint_state']['effort'], [m.effort[0] for m in mc])
    assert sig.missing == ['/pneuservo/setpoint', '/pneuservo/valve_command', '/pneuservo/load_force',
                           '/pneuservo/chamber_a/pressure', '/pneuservo/chamber_b/pressure']


def test_unknown_types_and_existing_bags_are_refused_by_name(tmp_path):
    from pneuservo_ros.bagio import BagWriter
    from rosbags.rosbag2 import WriterError
    w = BagWriter(tmp_path / 'b')
    with pytest.raises(KeyError, match='my_msgs/msg/Thing'):
        w.add_topic('/x', 'my_msgs/msg/Thing')
    w.close()
    with pytest.raises(WriterError, match='exists'):
        BagWriter(tmp_path / 'b')
