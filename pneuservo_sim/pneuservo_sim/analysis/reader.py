"""Reading recorded bags: rosbag2 folders (MCAP or sqlite3 storage, split, compressed) and bare
``.mcap`` files, by any recorder (ours or ``ros2 bag record``). No rclpy.

:func:`open_bag` lists the topics (from ``metadata.yaml``, or the MCAP summary, or by scanning a
file without one) without parsing any message definition, so unknown types, service-event topics
and definitions that do not parse cost nothing. :func:`read_topics` decodes only the topics asked
for, fastest path first:

1. MCAP with a summary: chunks are read and decompressed one by one; the message indexes give
   each message's offset, so a topic's payloads are gathered into an ``(n, L)`` array with numpy and
   decoded by :func:`pneuservo_sim.analysis.cdr.decode_rows` (no Python object per message).
2. Anything else rosbags reads (sqlite3, file-compressed, message-compressed): raw payloads from
   ``rosbags.rosbag2.Reader``, then the same bulk decoding.
3. Messages whose layout varies, or types without a bulk decoder: rosbags' deserialiser, one
   message at a time.

A ``.mcap`` without its summary (a recorder killed mid-run) is read record by record up to where
it breaks off, with a note saying so.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Iterator

import numpy as np
import yaml

from .cdr import BULK_TYPES, decode_rows
from .errors import BagError

__all__ = ['TopicInfo', 'Bag', 'BagError', 'open_bag', 'read_topics']

_MSG_HEADER = 1 + 8 + 2 + 4 + 8 + 8     # opcode, record length, channel, sequence, log and publish time



@dataclass(frozen=True)
class TopicInfo:
    name: str
    msgtype: str
    count: int | None            # None: unknown until read (a file without summary)
    serialization: str = 'cdr'


@dataclass
class Bag:
    """What :func:`open_bag` found: topics by name, storage files, notes on anything skipped."""

    path: Path
    storage: str                 # 'mcap' | 'sqlite3'
    files: list[Path]
    topics: dict[str, TopicInfo]
    rosbag2: bool                # a folder with metadata.yaml (rosbags can read it)
    compression: str = ''
    notes: list[str] = field(default_factory=list)


def _mcap_summary(path: Path) -> Any:
    from mcap.reader import make_reader
    with open(path, 'rb') as fh:
        try:
            return make_reader(fh).get_summary()
        except Exception:      # noqa: BLE001 - mcap raises several types for a torn file
            return None


def _scan_mcap(path: Path) -> Iterator[Any]:
    """MCAP records in file order until the end or the first broken record."""
    from mcap.stream_reader import StreamReader
    with open(path, 'rb') as fh:
        try:
            yield from StreamReader(fh, skip_magic=False).records
        except Exception:      # noqa: BLE001 - the torn tail of a killed recorder
            return


def _mcap_topics(path: Path, notes: list[str]) -> dict[str, TopicInfo]:
    from mcap.records import Channel, Message, Schema
    summary = _mcap_summary(path)
    if summary is not None and summary.channels:
        counts = summary.statistics.channel_message_counts if summary.statistics else {}
        return {c.topic: TopicInfo(c.topic, summary.schemas[c.schema_id].name if c.schema_id in summary.schemas else '',
                                   counts.get(c.id), c.message_encoding)
                for c in summary.channels.values()}
    notes.append(f'{path.name}: no MCAP summary (not closed cleanly); scanned record by record')
    schemas: dict[int, str] = {}
    chans: dict[int, Channel] = {}
    counts: dict[int, int] = {}
    for r in _scan_mcap(path):
        if isinstance(r, Schema):
            schemas[r.id] = r.name
        elif isinstance(r, Channel):
            chans[r.id] = r
        elif isinstance(r, Message):
            counts[r.channel_id] = counts.get(r.channel_id, 0) + 1
    return {c.topic: TopicInfo(c.topic, schemas.get(c.schema_id, ''), counts.get(c.id, 0), c.message_encoding)
            for c in chans.values()}


def open_bag(path: str | Path) -> Bag:
    """Open a rosbag2 folder or a bare ``.mcap``; :class:`BagError` if it is neither."""
    p = Path(path)
    notes: list[str] = []
    if p.is_dir() and (p / 'metadata.yaml').is_file():
        try:
            info = yaml.safe_load((p / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
        except (yaml.YAMLError, KeyError, TypeError) as exc:
            raise BagError(f'{p / "metadata.yaml"}: not rosbag2 metadata ({exc})') from None
        storage = info.get('storage_identifier', '')
        if storage not in ('mcap', 'sqlite3'):
            raise BagError(f'{p}: storage {storage!r} is not mcap or sqlite3')
        files = [p / Path(f).name for f in info.get('relative_file_paths', [])]
        missing = [str(f) for f in files if not f.exists()]
        if missing:
            raise BagError(f'{p}: storage file(s) {missing} listed in metadata.yaml are missing')
        topics = {}
        for t in info.get('topics_with_message_count', []):
            tm = t['topic_metadata']
            topics[tm['name']] = TopicInfo(tm['name'], tm['type'], t.get('message_count'),
                                           tm.get('serialization_format', 'cdr'))
        return Bag(p, storage, files, topics, True, info.get('compression_mode', '') or '', notes)
    if p.is_dir():
        files = sorted(p.glob('*.mcap'))
        if not files:
            raise BagError(f'{p}: no metadata.yaml and no .mcap file: not a bag')
        notes.append(f'{p}: no metadata.yaml (recorder stopped without closing the bag?); reading '
                     f'{", ".join(f.name for f in files)} directly')
    elif p.is_file() and p.suffix == '.mcap':
        files = [p]
    elif p.is_file():
        raise BagError(f'{p}: expected a rosbag2 folder (metadata.yaml + storage files) or a .mcap file')
    else:
        raise BagError(f'{p}: no such file or folder')
    topics: dict[str, TopicInfo] = {}
    for f in files:
        for name, t in _mcap_topics(f, notes).items():
            old = topics.get(name)
            n = (old.count or 0) + (t.count or 0) if old else t.count
            topics[name] = TopicInfo(name, t.msgtype, n, t.serialization)
    return Bag(p, 'mcap', files, topics, False, '', notes)


# -- decoding -------------------------------------------------------------------------------------

def _per_message(msgtype: str, payloads: list[bytes]) -> dict[str, np.ndarray]:
    """rosbags' deserialiser, one message at a time: the same field names as the bulk decoder."""
    from .writer import TYPESTORE
    rows: list[dict[str, float]] = []
    for raw in payloads:
        m = TYPESTORE.deserialize_cdr(raw, msgtype)
        d: dict[str, float] = {}
        h = getattr(m, 'header', None)
        if h is not None:
            d['stamp'] = h.stamp.sec + 1e-9 * h.stamp.nanosec
        if msgtype == 'sensor_msgs/msg/JointState':
            for name in ('position', 'velocity', 'effort'):
                seq = getattr(m, name)
                d[f'{name}0'] = float(seq[0]) if len(seq) else math.nan
        elif msgtype == 'geometry_msgs/msg/WrenchStamped':
            for part in ('force', 'torque'):
                for axis in 'xyz':
                    d[f'{part}.{axis}'] = getattr(getattr(m.wrench, part), axis)
        elif msgtype == 'sensor_msgs/msg/FluidPressure':
            d['fluid_pressure'], d['variance'] = m.fluid_pressure, m.variance
        elif msgtype == 'std_msgs/msg/Float64':
            d['data'] = m.data
        rows.append(d)
    keys = rows[0].keys() if rows else ()
    return {k: np.array([r.get(k, math.nan) for r in rows]) for k in keys}


def _decode(msgtype: str, payloads: list[bytes], stats: dict[str, int]) -> dict[str, np.ndarray]:
    lengths = {len(b) for b in payloads}
    if len(lengths) == 1 and msgtype in BULK_TYPES:
        rows = np.frombuffer(b''.join(payloads), np.uint8).reshape(len(payloads), -1)
        out = decode_rows(msgtype, rows)
        if out is not None:
            stats['bulk'] += len(payloads)
            return out
    stats['per_message'] += len(payloads)
    return _per_message(msgtype, payloads)


def _mcap_fast(path: Path, wanted: dict[str, str], stats: dict[str, int]) -> dict[str, list[dict[str, np.ndarray]]] | None:
    """Fast path over one MCAP file with a summary; ``None`` if it has none (or an unknown codec)."""
    summary = _mcap_summary(path)
    if summary is None or not summary.chunk_indexes:
        return None
    cids = {c.id: c.topic for c in summary.channels.values() if c.topic in wanted}
    out: dict[str, list[dict[str, np.ndarray]]] = {t: [] for t in cids.values()}
    slow: dict[str, list[tuple[np.ndarray, list[bytes]]]] = {}
    with open(path, 'rb') as fh:
        for ci in summary.chunk_indexes:
            here = [c for c in ci.message_index_offsets if c in cids]
            if not here:
                continue
            fh.seek(ci.chunk_start_offset + 9 + 8 + 8)
            usize = int.from_bytes(fh.read(8), 'little')
            fh.read(4)
            comp = fh.read(int.from_bytes(fh.read(4), 'little')).decode()
            data = fh.read(int.from_bytes(fh.read(8), 'little'))
            if comp == 'zstd':
                import zstandard
                data = zstandard.ZstdDecompressor().decompress(data, max_output_size=usize)
            elif comp == 'lz4':
                import lz4.frame
                data = lz4.frame.decompress(data)
            elif comp:
                return None
            buf = np.frombuffer(data, np.uint8)
            idx_base = ci.chunk_start_offset + ci.chunk_length
            fh.seek(idx_base)
            idx_block = fh.read(ci.message_index_length)
            for cid in here:
                o = ci.message_index_offsets[cid] - idx_base
                n_bytes = int.from_bytes(idx_block[o + 11:o + 15], 'little')
                pairs = np.frombuffer(idx_block, '<u8', count=n_bytes // 8, offset=o + 15).reshape(-1, 2)
                offs = pairs[:, 1].astype(np.intp)
                rec_len = np.lib.stride_tricks.sliding_window_view(buf, 8)[offs + 1].copy().view('<u8').reshape(-1)
                lens = (rec_len - (_MSG_HEADER - 9)).astype(np.intp)
                topic = cids[cid]
                log_t = pairs[:, 0].astype(np.int64)
                if lens.size and (lens == lens[0]).all():
                    rows = np.lib.stride_tricks.sliding_window_view(buf, int(lens[0]))[offs + _MSG_HEADER]
                    dec = decode_rows(wanted[topic], rows)
                    if dec is not None:
                        dec['log_time'] = log_t
                        out[topic].append(dec)
                        stats['bulk'] += len(offs)
                        continue
                payloads = [data[a + _MSG_HEADER:a + _MSG_HEADER + n] for a, n in zip(offs, lens)]
                slow.setdefault(topic, []).append((log_t, payloads))
    for topic, parts in slow.items():
        dec = _decode(wanted[topic], [b for _, pl in parts for b in pl], stats)
        dec['log_time'] = np.concatenate([t for t, _ in parts])
        out[topic].append(dec)
    return out


def _raw_messages(bag: Bag, wanted: dict[str, str], notes: list[str]) -> Iterable[tuple[str, int, bytes]]:
    """(topic, log time ns, CDR bytes) of the wanted topics, for the paths that are not MCAP-fast."""
    if bag.rosbag2:
        from rosbags.rosbag2 import Reader, ReaderError
        try:
            with Reader(bag.path) as reader:
                conns = [c for c in reader.connections if c.topic in wanted]
                for conn, t, raw in reader.messages(connections=conns):
                    yield conn.topic, t, bytes(raw)
        except ReaderError as exc:
            raise BagError(f'{bag.path}: rosbags cannot read it: {exc}') from None
        return
    from mcap.records import Channel, Message
    for f in bag.files:
        chans: dict[int, str] = {}
        n = 0
        broke = True
        for r in _scan_mcap(f):
            if isinstance(r, Channel):
                chans[r.id] = r.topic
            elif isinstance(r, Message):
                n += 1
                topic = chans.get(r.channel_id)
                if topic in wanted:
                    yield topic, r.log_time, r.data
            elif type(r).__name__ == 'Footer':
                broke = False
        if broke:
            notes.append(f'WARNING: {f.name} ends without a footer: read the {n} messages before the break')


def read_topics(bag: Bag, topics: Iterable[str]) -> tuple[dict[str, dict[str, np.ndarray]], dict[str, int]]:
    """Decode the listed topics of ``bag`` (only those); returns ``(signals, stats)``.

    ``signals[topic]`` maps field names to arrays sorted by log time (``log_time`` in ns, ``stamp``
    in s for stamped types). ``stats`` counts messages decoded in bulk and one by one. Topics
    absent from the bag are absent from ``signals``.
    """
    wanted = {t: bag.topics[t].msgtype for t in topics if t in bag.topics}
    stats = {'bulk': 0, 'per_message': 0}
    if not wanted:
        return {}, stats
    parts: dict[str, list[dict[str, np.ndarray]]] = {t: [] for t in wanted}
    fast_done = False
    if bag.storage == 'mcap' and bag.compression != 'file':
        results = [_mcap_fast(f, wanted, stats) for f in bag.files]
        if all(r is not None for r in results):
            for r in results:
                for t, lst in r.items():
                    parts[t].extend(lst)
            fast_done = True
    if not fast_done:
        stats = {'bulk': 0, 'per_message': 0}
        raw: dict[str, tuple[list[int], list[bytes]]] = {t: ([], []) for t in wanted}
        for topic, t_ns, data in _raw_messages(bag, wanted, bag.notes):
            raw[topic][0].append(t_ns)
            raw[topic][1].append(data)
        for topic, (times, payloads) in raw.items():
            if payloads:
                dec = _decode(wanted[topic], payloads, stats)
                dec['log_time'] = np.asarray(times, dtype=np.int64)
                parts[topic].append(dec)
    signals: dict[str, dict[str, np.ndarray]] = {}
    for topic, lst in parts.items():
        if not lst:
            continue
        keys = set(lst[0]).intersection(*(set(d) for d in lst[1:]))
        merged = {k: np.concatenate([d[k] for d in lst]) for k in keys}
        order = np.argsort(merged['log_time'], kind='stable')
        signals[topic] = {k: v[order] for k, v in merged.items()}
    return signals, stats
