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
    from mcap.reader import make_reader
    with open(tmp_path / 'f' / 'bag' / 'bag.mcap', 'rb') as fh:
        starts = [ci.chunk_start_offset for ci in make_reader(fh).get_summary().chunk_indexes]
    zeroed = bytearray(a)                           # ours carries the chunk CRCs, rosbags' writes 0 there
    for s0 in starts:
        assert zeroed[s0 + 33:s0 + 37] != bytes(4)
        zeroed[s0 + 33:s0 + 37] = bytes(4)
    import struct
    summary_start = struct.unpack_from('<Q', a, len(a) - 8 - 29 + 9)[0]
    data_end = summary_start - 13                   # the DataEnd record and its data-section CRC
    assert a[data_end] == 0x0F and a[data_end + 9:data_end + 13] != bytes(4)
    zeroed[data_end + 9:data_end + 13] = bytes(4)
    assert a[-12:-8] != bytes(4)                    # the footer's summary CRC
    zeroed[-12:-8] = bytes(4)
    assert len(a) > 2**19 and starts and bytes(zeroed) == b
    assert (tmp_path / 'f' / 'bag' / 'metadata.yaml').read_text() == (tmp_path / 'r' / 'bag' / 'metadata.yaml').read_text()
    assert fast.counts == {'/a': 3000, '/b': 2000}


def test_chunks_carry_crcs_an_independent_reader_verifies_and_ours_skips_a_damaged_chunk(tmp_path):
    """The recorder's chunks carry the CRC32 of their records and the DataEnd record that of the
    data section (rosbags' writer writes 0): mcap's own readers with validate_crcs accept them; a
    flipped byte inside one chunk's records is caught by the CRC and that chunk is skipped with a WARNING, the others decoded."""
    from mcap.reader import make_reader
    from pneuservo_sim.analysis.signals import read_run
    from pneuservo_sim.analysis.writer import BagWriter
    bag = tmp_path / 'bag'
    w = BagWriter(bag, flush_interval=1e9)
    w.add_topic(f'/pneuservo/{c.JOINT_STATE}', c.JOINT_STATE_TYPE)
    for k in range(300):
        w.write(f'/pneuservo/{c.JOINT_STATE}', k * 1_000_000, _joint_state(k))
        if k % 100 == 99:
            w.flush()                                   # three chunks of 100 messages
    w.close()
    f = next(bag.glob('*.mcap'))
    from mcap.records import DataEnd
    from mcap.stream_reader import StreamReader
    with open(f, 'rb') as fh:
        reader = make_reader(fh, validate_crcs=True)
        assert sum(1 for _ in reader.iter_messages()) == 300
        chunks = reader.get_summary().chunk_indexes
    with open(f, 'rb') as fh:                       # the data section's CRC too, checked by mcap's stream reader
        ends = [rec for rec in StreamReader(fh, validate_crcs=True).records if isinstance(rec, DataEnd)]
    assert len(ends) == 1 and ends[0].data_section_crc != 0
    import struct
    import zlib
    raw = f.read_bytes()                            # the footer's summary CRC, as mcap's own writer computes it
    _, _, s_start, s_off, s_crc = struct.unpack_from('<BQQQI', raw, len(raw) - 8 - 29)
    assert s_crc == zlib.crc32(struct.pack('<BQQQ', 0x02, 20, s_start, s_off), zlib.crc32(raw[s_start:len(raw) - 8 - 29]))
    assert len(chunks) == 3
    data = bytearray(f.read_bytes())
    crcs = [int.from_bytes(data[ci.chunk_start_offset + 33:ci.chunk_start_offset + 37], 'little') for ci in chunks]
    assert all(crcs)
    target = chunks[1].chunk_start_offset + chunks[1].chunk_length - 20      # a value byte near the chunk's end
    data[target] ^= 0x10
    f.write_bytes(bytes(data))
    sig = read_run(bag)
    assert sig.counts[c.JOINT_STATE] == 200
    assert any('CRC mismatch' in n and "'/pneuservo/joint_state': 100" in n for n in sig.notes), sig.notes


def test_a_flip_outside_the_chunks_is_caught_by_the_data_section_crc(tmp_path):
    """A flipped byte in a message index (between the chunks, which their own CRCs do not cover)
    gives metrics with a WARNING from the data-section CRC, not silently decoded data."""
    from mcap.reader import make_reader
    from pneuservo_sim.analysis.signals import read_run
    from pneuservo_sim.analysis.writer import BagWriter
    bag = tmp_path / 'bag'
    w = BagWriter(bag, flush_interval=1e9)
    w.add_topic(f'/pneuservo/{c.JOINT_STATE}', c.JOINT_STATE_TYPE)
    for k in range(100):
        w.write(f'/pneuservo/{c.JOINT_STATE}', k * 1_000_000, _joint_state(k))
    w.close()
    f = next(bag.glob('*.mcap'))
    assert not [n for n in read_run(bag).notes if 'WARNING' in n]
    with open(f, 'rb') as fh:
        ci = make_reader(fh).get_summary().chunk_indexes[0]
    data = bytearray(f.read_bytes())
    data[ci.chunk_start_offset + ci.chunk_length + 20] ^= 0x01     # inside the message index records
    f.write_bytes(bytes(data))
    notes = read_run(bag).notes
    assert any('data section CRC mismatch' in n for n in notes), notes
