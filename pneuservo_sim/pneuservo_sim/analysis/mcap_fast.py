"""The MCAP paths of the bag reader: summaries, a record scan for files without one, and the fast
path that gathers a topic's payloads per chunk through the message indexes into an ``(n, L)``
array decoded with numpy (:mod:`.cdr`), with no Python object per message.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Iterator

import numpy as np

from .cdr import decode_payloads, decode_rows
from .metadata import TopicInfo

__all__ = ['MCAP_MAGIC', 'mcap_summary', 'scan_mcap', 'mcap_topics', 'read_mcap_fast']

MCAP_MAGIC = b'\x89MCAP0\r\n'

_MSG_HEADER = 1 + 8 + 2 + 4 + 8 + 8     # opcode, record length, channel, sequence, log and publish time


def mcap_summary(path: Path) -> Any:
    from mcap.reader import make_reader
    with open(path, 'rb') as fh:
        try:
            return make_reader(fh).get_summary()
        except Exception:      # noqa: BLE001 - mcap raises several types for a torn file
            return None


def scan_mcap(path: Path) -> Iterator[Any]:
    """MCAP records in file order until the end or the first broken record."""
    from mcap.stream_reader import StreamReader
    with open(path, 'rb') as fh:
        try:
            yield from StreamReader(fh, skip_magic=False).records
        except Exception:      # noqa: BLE001 - the torn tail of a killed recorder
            return


def mcap_topics(path: Path, notes: list[str]) -> dict[str, TopicInfo]:
    from mcap.records import Channel, Message, Schema
    summary = mcap_summary(path)
    if summary is not None and summary.channels:
        counts = summary.statistics.channel_message_counts if summary.statistics else {}
        return {c.topic: TopicInfo(c.topic, summary.schemas[c.schema_id].name if c.schema_id in summary.schemas else '',
                                   counts.get(c.id), c.message_encoding)
                for c in summary.channels.values()}
    notes.append(f'{path.name}: no MCAP summary (not closed cleanly); scanned record by record')
    schemas: dict[int, str] = {}
    chans: dict[int, Channel] = {}
    counts: dict[int, int] = {}
    for r in scan_mcap(path):
        if isinstance(r, Schema):
            schemas[r.id] = r.name
        elif isinstance(r, Channel):
            chans[r.id] = r
        elif isinstance(r, Message):
            counts[r.channel_id] = counts.get(r.channel_id, 0) + 1
    return {c.topic: TopicInfo(c.topic, schemas.get(c.schema_id, ''), counts.get(c.id, 0), c.message_encoding)
            for c in chans.values()}


def read_mcap_fast(path: Path, wanted: dict[str, str], stats: dict[str, int]) -> dict[str, list[dict[str, np.ndarray]]] | None:
    """Fast path over one MCAP file with a summary; ``None`` if it has none (or an unknown codec)."""
    summary = mcap_summary(path)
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
        dec = decode_payloads(wanted[topic], [b for _, pl in parts for b in pl], stats)
        dec['log_time'] = np.concatenate([t for t, _ in parts])
        out[topic].append(dec)
    return out
