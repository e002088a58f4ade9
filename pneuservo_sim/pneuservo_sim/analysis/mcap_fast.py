"""The MCAP paths of the bag reader: summaries, a record scan for files without one, and the fast
path that gathers a topic's payloads per chunk through the message indexes into an ``(n, L)``
array decoded with numpy (:mod:`.cdr`), with no Python object per message.
"""
from __future__ import annotations

import zlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from .cdr import decode_payloads, decode_rows
from .metadata import TopicInfo

__all__ = ['MCAP_MAGIC', 'VERIFY_CRC', 'mcap_summary', 'scan_mcap', 'mcap_topics', 'read_mcap_fast',
           'data_section_damage']

MCAP_MAGIC = b'\x89MCAP0\r\n'
VERIFY_CRC = True      # check each chunk's CRC32 (where the writer computed one) before decoding it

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


def data_section_damage(path: Path) -> str | None:
    """Check the CRC32 of the data section (everything before the DataEnd record, where the writer
    computed one) and of the summary section: a text saying what is wrong, or ``None``. These cover
    what the chunk CRCs do not (the message indexes between the chunks, the summary)."""
    with open(path, 'rb') as fh:
        size = fh.seek(0, 2)
        if size < 8 + 29 + 13:
            return None
        fh.seek(size - 8 - 29)
        footer = fh.read(29)
        summary_start = int.from_bytes(footer[9:17], 'little')
        if footer[0] != 0x02 or not 13 <= summary_start <= size:
            return None
        end = summary_start - 13
        fh.seek(end)
        rec = fh.read(13)
        stored = int.from_bytes(rec[9:13], 'little')
        if rec[0] != 0x0F or stored == 0:
            return None                        # no DataEnd CRC written: nothing to check
        fh.seek(0)
        crc, left = 0, end
        while left:
            block = fh.read(min(left, 8 << 20))
            if not block:
                break
            crc = zlib.crc32(block, crc)
            left -= len(block)
        fh.seek(summary_start)
        summary = fh.read(size - 8 - 4 - summary_start)
    stored_summary = int.from_bytes(footer[25:29], 'little')
    if stored_summary and zlib.crc32(summary) != stored_summary:
        return (f'WARNING: {path.name}: summary section CRC mismatch: the chunk and message indexes may be '
                'damaged; chunks whose own CRC holds are used')
    if crc != stored:
        return (f'WARNING: {path.name}: data section CRC mismatch (stored {stored:#010x}, computed {crc:#010x}): '
                'the file is damaged; chunks whose own CRC holds are used')
    return None


def read_mcap_fast(path: Path, wanted: dict[str, str], stats: dict[str, int],
                   notes: list[str] | None = None) -> dict[str, list[dict[str, np.ndarray]]] | None:
    """Fast path over one MCAP file with a summary; ``None`` if it has none (or an unknown codec).

    A chunk that cannot be read (a damaged file: bad lengths, offsets beyond the chunk, a codec
    error) is skipped with a WARNING in ``notes`` naming its offset and the messages lost per topic."""
    summary = mcap_summary(path)
    if summary is None or not summary.chunk_indexes:
        return None
    damage = data_section_damage(path) if VERIFY_CRC else None
    if damage and notes is not None:
        notes.append(damage)
    cids = {c.id: c.topic for c in summary.channels.values() if c.topic in wanted}
    out: dict[str, list[dict[str, np.ndarray]]] = {t: [] for t in cids.values()}
    slow: dict[str, list[tuple[np.ndarray, list[bytes]]]] = {}
    with open(path, 'rb') as fh:
        for ci in summary.chunk_indexes:
            here = [c for c in ci.message_index_offsets if c in cids]
            if not here:
                continue
            try:
                if _read_chunk(fh, ci, here, cids, wanted, out, slow, stats) is None:
                    return None
            except Exception as exc:      # noqa: BLE001 - numpy, zstandard, lz4 and struct each raise their own
                lost = {cids[c]: n for c, n in _index_counts(fh, ci, here).items()}
                if notes is not None:
                    notes.append(f'WARNING: {path.name}: chunk at offset {ci.chunk_start_offset} unreadable '
                                 f'({type(exc).__name__}: {str(exc)[:80]}); skipped, messages lost: {lost}')
                stats['skipped'] = stats.get('skipped', 0) + sum(n for n in lost.values() if n > 0)
    for topic, parts in slow.items():
        dec = decode_payloads(wanted[topic], [b for _, pl in parts for b in pl], stats,
                              np.concatenate([t for t, _ in parts]))
        out[topic].append(dec)
    return out


def _index_counts(fh: Any, ci: Any, here: list[int]) -> dict[int, int]:
    """Messages per channel the chunk's message indexes list (-1 where they cannot be read)."""
    out = {}
    idx_base = ci.chunk_start_offset + ci.chunk_length
    try:
        fh.seek(idx_base)
        block = fh.read(ci.message_index_length)
    except (OSError, ValueError):
        return {c: -1 for c in here}
    for c in here:
        o = ci.message_index_offsets[c] - idx_base
        n = int.from_bytes(block[o + 11:o + 15], 'little') // 16 if 0 <= o < len(block) else -1
        out[c] = n
    return out


def _read_chunk(fh: Any, ci: Any, here: list[int], cids: dict[int, str], wanted: dict[str, str],
                out: dict[str, list[dict[str, np.ndarray]]], slow: dict[str, list[tuple[np.ndarray, list[bytes]]]],
                stats: dict[str, int]) -> bool | None:
    """One chunk of the fast path; ``None`` for a codec it does not know."""
    fh.seek(ci.chunk_start_offset + 9 + 8 + 8)
    usize = int.from_bytes(fh.read(8), 'little')
    crc = int.from_bytes(fh.read(4), 'little')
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
    if len(data) != usize:
        raise ValueError(f'chunk holds {len(data)} bytes, its header says {usize}')
    if crc and VERIFY_CRC and zlib.crc32(data) != crc:     # 0: "not computed" (rosbags' own writer)
        raise ValueError(f'chunk CRC mismatch (stored {crc:#010x}, computed {zlib.crc32(data):#010x})')
    buf = np.frombuffer(data, np.uint8)
    idx_base = ci.chunk_start_offset + ci.chunk_length
    fh.seek(idx_base)
    idx_block = fh.read(ci.message_index_length)
    got: list[tuple[str, dict[str, np.ndarray]]] = []
    slow_here: list[tuple[str, np.ndarray, list[bytes]]] = []
    for cid in here:
        o = ci.message_index_offsets[cid] - idx_base
        n_bytes = int.from_bytes(idx_block[o + 11:o + 15], 'little')
        pairs = np.frombuffer(idx_block, '<u8', count=n_bytes // 8, offset=o + 15).reshape(-1, 2)
        offs = pairs[:, 1].astype(np.intp)
        if offs.size and (offs.min() < 0 or offs.max() + _MSG_HEADER > buf.size):
            raise ValueError(f'message offsets beyond the chunk ({buf.size} bytes)')
        rec_len = np.lib.stride_tricks.sliding_window_view(buf, 8)[offs + 1].copy().view('<u8').reshape(-1)
        lens = (rec_len - (_MSG_HEADER - 9)).astype(np.intp)
        if lens.size and (lens.min() < 0 or (offs + _MSG_HEADER + lens).max() > buf.size):
            raise ValueError('message records run beyond the chunk')
        topic = cids[cid]
        log_t = pairs[:, 0].astype(np.int64)
        if lens.size and (lens == lens[0]).all():
            rows = np.lib.stride_tricks.sliding_window_view(buf, int(lens[0]))[offs + _MSG_HEADER]
            dec = decode_rows(wanted[topic], rows)
            if dec is not None:
                dec['log_time'] = log_t
                got.append((topic, dec))
                continue
        slow_here.append((topic, log_t, [data[a + _MSG_HEADER:a + _MSG_HEADER + n] for a, n in zip(offs, lens)]))
    for topic, dec in got:                 # the whole chunk read: keep it
        out[topic].append(dec)
        stats['bulk'] += dec['log_time'].size
    for topic, log_t, payloads in slow_here:
        slow.setdefault(topic, []).append((log_t, payloads))
    return True
