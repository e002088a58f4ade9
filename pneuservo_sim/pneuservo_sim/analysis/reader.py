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

from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .cdr import decode_payloads
from .errors import BagError
from .mcap_fast import MCAP_MAGIC, mcap_topics, read_mcap_fast, scan_mcap
from .metadata import BagMetadata, TopicInfo, load_metadata

__all__ = ['Bag', 'open_bag', 'read_topics']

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
    metadata: BagMetadata | None = None   # the typed metadata.yaml of a rosbag2 folder


def open_bag(path: str | Path) -> Bag:
    """Open a rosbag2 folder or a bare ``.mcap``; :class:`BagError` if it is neither."""
    p = Path(path)
    notes: list[str] = []
    if p.is_dir() and (p / 'metadata.yaml').is_file():
        meta = load_metadata(p)
        files = [p / Path(f).name for f in meta.relative_file_paths]
        missing = [str(f) for f in files if not f.exists()]
        if missing:
            raise BagError(f'{p}: storage file(s) {missing} listed in metadata.yaml are missing')
        return Bag(p, meta.storage_identifier, files, dict(meta.topics), True, meta.compression_mode, notes, meta)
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
        _check_mcap(f)
        found = mcap_topics(f, notes)
        if not found:
            raise BagError(f'{f}: an MCAP file with no channel: its header or footer is invalid, or it was cut '
                           'right after its header')
        for name, t in found.items():
            old = topics.get(name)
            n = (old.count or 0) + (t.count or 0) if old else t.count
            topics[name] = TopicInfo(name, t.msgtype, n, t.serialization)
    return Bag(p, 'mcap', files, topics, False, '', notes)


def _check_mcap(f: Path) -> None:
    """:class:`BagError` naming ``f`` unless it starts with the MCAP magic."""
    try:
        with open(f, 'rb') as fh:
            head = fh.read(len(MCAP_MAGIC))
    except OSError as exc:
        raise BagError(f'{f}: cannot read it: {exc.strerror or exc}') from None
    if head != MCAP_MAGIC:
        what = 'empty' if not head else f'starts with {head[:8]!r}'
        raise BagError(f'{f}: not an MCAP file ({what}; an MCAP file starts with {MCAP_MAGIC!r})')


# -- decoding -------------------------------------------------------------------------------------

def _raw_messages(bag: Bag, wanted: dict[str, str], notes: list[str]) -> Iterable[tuple[str, int, bytes]]:
    """(topic, log time ns, CDR bytes) of the wanted topics, for the paths that are not MCAP-fast."""
    if bag.rosbag2:
        from rosbags.rosbag2 import Reader, ReaderError
        n = 0
        try:
            with Reader(bag.path) as reader:
                conns = [c for c in reader.connections if c.topic in wanted]
                for conn, t, raw in reader.messages(connections=conns):
                    n += 1
                    yield conn.topic, t, bytes(raw)
        except ReaderError as exc:
            raise BagError(f'{bag.path}: rosbags cannot read it: {exc}') from None
        except Exception as exc:     # noqa: BLE001 - sqlite3, zstandard and the mcap storage each raise their own
            if n == 0:
                raise BagError(f'{bag.path}: the storage cannot be read ({type(exc).__name__}: {exc})') from None
            notes.append(f'WARNING: {bag.path.name}: reading stopped after {n} messages '
                         f'({type(exc).__name__}: {str(exc)[:80]}); the rest is not used')
        return
    from mcap.records import Channel, Message
    for f in bag.files:
        chans: dict[int, str] = {}
        n = 0
        broke = True
        for r in scan_mcap(f):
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
    # the fast path reads the MCAP chunks itself: only where the payloads are plain CDR (per-message
    # compression compresses each payload, file compression the whole file; rosbags decompresses both)
    if bag.storage == 'mcap' and not bag.compression:
        results = [read_mcap_fast(f, wanted, stats, bag.notes) for f in bag.files]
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
                parts[topic].append(decode_payloads(wanted[topic], payloads, stats, np.asarray(times, dtype=np.int64)))
    if stats.get('undecodable'):
        bag.notes.append(f'WARNING: {stats["undecodable"]} message(s) could not be decoded (damaged?) and were skipped')
    if stats.get('skipped'):
        bag.notes.append(f'WARNING: {stats["skipped"]} message(s) in unreadable chunks were skipped')
    signals: dict[str, dict[str, np.ndarray]] = {}
    for topic, lst in parts.items():
        lst = [d for d in lst if d['log_time'].size]
        if not lst:
            continue
        keys = set(lst[0]).intersection(*(set(d) for d in lst[1:]))
        merged = {k: np.concatenate([d[k] for d in lst]) for k in keys}
        order = np.argsort(merged['log_time'], kind='stable')
        signals[topic] = {k: v[order] for k, v in merged.items()}
    return signals, stats
