"""rosbag2 bags with MCAP storage, written with rosbags (no rclpy here).

:class:`BagWriter` writes what Jazzy's ``ros2 bag record -s mcap`` writes: a bag folder with
``metadata.yaml`` (rosbag2 metadata version 9) and one ``.mcap`` file whose channels carry the
offered QoS profiles and whose schemas are the ``ros2msg`` definitions. Chunks are closed and
flushed to the OS at least every ``flush_interval`` seconds, so a recorder killed with SIGKILL
leaves a file that MCAP readers read up to its last complete chunk (``ros2 bag reindex`` rebuilds
``metadata.yaml`` for it). Every chunk carries the CRC32 of its uncompressed records, as
rosbag2's libmcap writer writes it by default (rosbags' writer leaves it 0, "not computed"), so a
reader can tell a damaged chunk from data.
"""
from __future__ import annotations

import struct
import time
import zlib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
from rosbags.rosbag2 import StoragePlugin, Writer, WriterError
from rosbags.typesys import Stores, get_typestore

__all__ = ['BagWriter', 'qos_from_rclpy', 'TYPESTORE', 'METADATA_VERSION']

METADATA_VERSION = 9          # what rosbag2 in Jazzy writes
TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
# MCAP Message record header: opcode 0x05, record length, channel id, sequence, log and publish time
_MESSAGE = struct.Struct('<BQHIQQ')
_MESSAGE_BODY = _MESSAGE.size - 9
# the uncompressed CRC in a Chunk record: opcode, record length, start time, end time, size
_CHUNK_CRC = 1 + 8 + 8 + 8 + 8
_FOOTER = 1 + 8 + 8 + 8 + 4            # Footer record: summary start, summary offset start, summary CRC
_DATA_END = 1 + 8 + 4                  # DataEnd record: its data section CRC


def qos_from_rclpy(profile: Any) -> Qos:
    """rosbags ``Qos`` from an ``rclpy.qos.QoSProfile`` (matching enum names)."""
    def t(d: Any) -> QosTime:
        ns = int(getattr(d, 'nanoseconds', 0))
        return QosTime(ns // 1_000_000_000, ns % 1_000_000_000)
    return Qos(history=QosHistory[profile.history.name], depth=int(profile.depth),
               reliability=QosReliability[profile.reliability.name], durability=QosDurability[profile.durability.name],
               deadline=t(profile.deadline), lifespan=t(profile.lifespan),
               liveliness=QosLiveliness[profile.liveliness.name],
               liveliness_lease_duration=t(profile.liveliness_lease_duration),
               avoid_ros_namespace_conventions=bool(profile.avoid_ros_namespace_conventions))


def _write_data_section_crc(path: Path) -> None:
    """Fill in the DataEnd record's CRC32 of the data section (the file up to that record, magic
    included) and the footer's CRC32 of the summary section, which rosbags' writer leaves 0; the
    file is read back once, at close, in 8 MiB blocks."""
    with open(path, 'r+b') as fh:
        size = fh.seek(0, 2)
        fh.seek(size - 8 - _FOOTER)
        footer = fh.read(_FOOTER)
        summary_start = struct.unpack_from('<Q', footer, 9)[0]
        if footer[0] != 0x02 or summary_start < _DATA_END:
            return                             # no footer or no summary: leave the file as it is
        end = summary_start - _DATA_END
        fh.seek(end)
        if fh.read(1) != b'\x0f':
            return
        fh.seek(0)
        crc, left = 0, end
        while left:
            block = fh.read(min(left, 8 << 20))
            crc = zlib.crc32(block, crc)
            left -= len(block)
        fh.seek(end + 9)
        fh.write(struct.pack('<I', crc))
        # the footer's summary CRC: the summary section up to and with the footer's fields before it
        foot = size - 8 - _FOOTER
        fh.seek(summary_start)
        summary = fh.read(foot + _FOOTER - 4 - summary_start)
        fh.seek(foot + _FOOTER - 4)
        fh.write(struct.pack('<I', zlib.crc32(summary)))


class BagWriter:
    """Append-only rosbag2/MCAP bag; ``write`` takes CDR bytes as received from DDS.

    Parameters
    ----------
    path
        Bag folder to create (must not exist).
    flush_interval
        Close the pending chunk and flush it to the OS when it is this old (s of wall time).
    """

    def __init__(self, path: str | Path, flush_interval: float = 0.5) -> None:
        self.path = Path(path)
        if self.path.exists():
            raise FileExistsError(f'output {str(self.path)!r} exists already: the recorder creates a new bag '
                                  'folder and never overwrites one')
        try:
            self._writer = Writer(self.path, version=METADATA_VERSION, storage_plugin=StoragePlugin.MCAP)
            self._writer.open()
        except WriterError as exc:
            raise OSError(f'output {str(self.path)!r}: {exc}') from None
        self._conns: dict[str, Any] = {}
        self.counts: dict[str, int] = {}
        self.flush_interval = flush_interval
        self._last_flush = time.monotonic()
        self.closed = False

    def has_type(self, msgtype: str) -> bool:
        return msgtype in TYPESTORE.types

    def add_topic(self, topic: str, msgtype: str, qos: Iterable[Qos] = ()) -> None:
        """Register a topic; ``msgtype`` like ``sensor_msgs/msg/JointState`` (KeyError if unknown)."""
        if not self.has_type(msgtype):
            raise KeyError(f'{topic}: message type {msgtype!r} has no definition in the Jazzy typestore')
        self._conns[topic] = self._writer.add_connection(topic, msgtype, typestore=TYPESTORE,
                                                         offered_qos_profiles=list(qos))
        self.counts[topic] = 0

    def write(self, topic: str, log_time_ns: int, data: bytes) -> None:
        """Append one message (CDR bytes) with its log time.

        The bytes go straight into the pending MCAP chunk as one packed Message record, with the
        bookkeeping rosbags' ``Writer.write`` and ``McapWriter.write`` do (chunk index, time range,
        per-connection counts), instead of through them: their per-message cost (eight small
        writes, a list search over the connections with dataclass equality) was a third of the
        recorder's CPU in the 1 kHz loop. The bytes written are the same (tested).
        """
        conn = self._conns[topic]
        t = int(log_time_ns)
        w = self._writer
        st = w.storage
        chunk = st.chunk
        cid = conn.id
        if t < st.message_start_time:
            st.message_start_time = t
        if t > st.message_end_time:
            st.message_end_time = t
        st.channel_stats[cid] += 1
        if t < chunk.message_start_time:
            chunk.message_start_time = t
        if t > chunk.message_end_time:
            chunk.message_end_time = t
        bio = chunk.bio
        chunk.msgs[cid].append((t, bio.tell()))
        bio.write(_MESSAGE.pack(0x05, _MESSAGE_BODY + len(data), cid, 0, t, t))
        bio.write(data)
        if bio.tell() > 2**20:
            self._close_chunk()
        w.counts[cid] += 1
        if t < w.min_timestamp:
            w.min_timestamp = t
        if t > w.max_timestamp:
            w.max_timestamp = t
        self.counts[topic] += 1
        if time.monotonic() - self._last_flush > self.flush_interval:
            self.flush()

    def _close_chunk(self) -> None:
        """rosbags' ``close_chunk``, then the chunk's CRC32 written into its record in place."""
        st = self._writer.storage
        crc = zlib.crc32(st.chunk.bio.getbuffer())
        st.close_chunk()
        start = struct.unpack_from('<Q', st.chunks[-1].getbuffer(), 16)[0]     # ChunkIndex.chunk_start_offset
        end = st.bio.tell()
        st.bio.seek(start + _CHUNK_CRC)
        st.bio.write(struct.pack('<I', crc))
        st.bio.seek(end)

    def flush(self) -> None:
        """Close the pending chunk (if it holds messages) and hand it to the OS."""
        storage = self._writer.storage
        # rosbags' MCAP storage keeps one pending chunk; closing it early bounds the loss on a kill.
        if storage is not None and storage.chunk.msgs:
            self._close_chunk()
        if storage is not None:
            storage.bio.flush()
        self._last_flush = time.monotonic()

    def close(self, custom_data: Mapping[str, str] | None = None) -> None:
        """Write the summary, the footer and ``metadata.yaml``."""
        if self.closed:
            return
        for k, v in (custom_data or {}).items():
            self._writer.set_custom_data(k, v)
        if self._writer.storage is not None and self._writer.storage.chunk.msgs:
            self._close_chunk()               # the last chunk with its CRC too
        mcap = self._writer.storage.path if self._writer.storage is not None else None
        self._writer.close()
        if mcap is not None:
            _write_data_section_crc(mcap)
        self.closed = True
