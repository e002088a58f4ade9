"""Bulk CDR decoding of fixed-layout messages with numpy (no rclpy, no per-message objects).

A topic's messages usually share one byte layout: the same frame_id, the same joint names, the
same sequence lengths. Then the payloads, stacked as an ``(n, L)`` uint8 array, hold each numeric
field at the same column in every row. :func:`decode_rows` walks the first payload once to find
those columns, checks with a vectorised comparison that every row has the same structural bytes
(string lengths and contents, sequence counts), and reads each field as one numpy view. When the
layout differs (different lengths, a second joint, big-endian data) it returns ``None`` and the
caller falls back to rosbags' per-message deserialiser (:func:`decode_payloads` does both).

Supported: ``sensor_msgs/msg/JointState``, ``sensor_msgs/msg/FluidPressure``,
``geometry_msgs/msg/WrenchStamped``, ``std_msgs/msg/Float64``. CDR alignment is relative to the
byte after the 4-byte encapsulation header (little endian: ``00 01``).
"""
from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..loop import contract as ct

__all__ = ['decode_rows', 'decode_payloads', 'BULK_TYPES']


class _Walker:
    """Offsets of the fields of one little-endian CDR payload, and its structural columns."""

    def __init__(self, payload: bytes) -> None:
        if payload[:2] != b'\x00\x01':
            raise ValueError('not little-endian CDR')
        self.b = payload
        self.o = 4
        self.structural: list[int] = [0, 1, 2, 3]
        self.fields: dict[str, tuple[int, str]] = {}

    def _align(self, n: int) -> None:
        self.o += (-(self.o - 4)) % n

    def u32(self, structural: bool = True) -> int:
        self._align(4)
        v = int.from_bytes(self.b[self.o:self.o + 4], 'little')
        if structural:
            self.structural += range(self.o, self.o + 4)
        self.o += 4
        return v

    def num(self, name: str, dtype: str, size: int) -> None:
        self._align(size)
        self.fields[name] = (self.o, dtype)
        self.o += size

    def string(self) -> None:
        n = self.u32()
        self.structural += range(self.o, self.o + n)
        self.o += n

    def header(self) -> None:
        self.num('stamp_sec', '<i4', 4)
        self.num('stamp_nanosec', '<u4', 4)
        self.string()

    def doubles(self, name: str) -> None:
        n = self.u32()
        for i in range(n):
            self.num(f'{name}{i}', '<f8', 8)


def _joint_state(w: _Walker) -> None:
    w.header()
    for _ in range(w.u32()):
        w.string()
    for name in ('position', 'velocity', 'effort'):
        w.doubles(name)


def _fluid_pressure(w: _Walker) -> None:
    w.header()
    w.num('fluid_pressure', '<f8', 8)
    w.num('variance', '<f8', 8)


def _wrench_stamped(w: _Walker) -> None:
    w.header()
    for part in ('force', 'torque'):
        for axis in 'xyz':
            w.num(f'{part}.{axis}', '<f8', 8)


def _float64(w: _Walker) -> None:
    w.num('data', '<f8', 8)


BULK_TYPES: dict[str, Callable[[_Walker], None]] = {
    ct.JOINT_STATE_TYPE: _joint_state,
    ct.PRESSURE_TYPE: _fluid_pressure,
    ct.WRENCH_TYPE: _wrench_stamped,
    'std_msgs/msg/Float64': _float64,
}


def decode_rows(msgtype: str, rows: np.ndarray) -> dict[str, np.ndarray] | None:
    """Decode ``rows`` (n x L uint8, one CDR payload per row) of ``msgtype``; ``None`` if not bulk-decodable.

    Returns the numeric fields by name (``position0``, ``fluid_pressure``, ``force.x``, ...) and,
    for stamped types, ``stamp`` (s, float64) from ``stamp_sec``/``stamp_nanosec``.
    """
    layout = BULK_TYPES.get(msgtype)
    if layout is None or rows.ndim != 2 or rows.shape[0] == 0:
        return None
    w = _Walker(rows[0].tobytes())
    try:
        layout(w)
    except (ValueError, IndexError):
        return None
    if not w.o <= rows.shape[1] <= w.o + 3:
        return None          # the payload is not exactly this layout (at most alignment padding after it)
    cols = np.asarray(w.structural, dtype=np.intp)
    if not (rows[:, cols] == rows[0, cols]).all():
        return None          # some message has another frame_id, joint name or sequence length
    out: dict[str, np.ndarray] = {}
    for name, (off, dtype) in w.fields.items():
        size = np.dtype(dtype).itemsize
        out[name] = np.ascontiguousarray(rows[:, off:off + size]).view(dtype).reshape(-1)
    if 'stamp_sec' in out:
        out['stamp'] = out.pop('stamp_sec').astype(np.float64) + 1e-9 * out.pop('stamp_nanosec')
    return out


def _per_message(msgtype: str, payloads: list[bytes], keep: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """rosbags' deserialiser, one message at a time: the same field names as the bulk decoder.

    A payload that does not deserialise (a damaged bag) is skipped; ``keep`` (if given) gets
    False at its index."""
    from .writer import TYPESTORE
    rows: list[dict[str, float]] = []
    for i, raw in enumerate(payloads):
        try:
            m = TYPESTORE.deserialize_cdr(raw, msgtype)
        except Exception:      # noqa: BLE001 - rosbags raises SerdeError, struct.error, IndexError, ...
            if keep is not None:
                keep[i] = False
            continue
        d: dict[str, float] = {}
        h = getattr(m, 'header', None)
        if h is not None:
            d['stamp'] = h.stamp.sec + 1e-9 * h.stamp.nanosec
        if msgtype == ct.JOINT_STATE_TYPE:
            for name in ('position', 'velocity', 'effort'):
                seq = getattr(m, name)
                d[f'{name}0'] = float(seq[0]) if len(seq) else math.nan
        elif msgtype == ct.WRENCH_TYPE:
            for part in ('force', 'torque'):
                for axis in 'xyz':
                    d[f'{part}.{axis}'] = getattr(getattr(m.wrench, part), axis)
        elif msgtype == ct.PRESSURE_TYPE:
            d['fluid_pressure'], d['variance'] = m.fluid_pressure, m.variance
        elif msgtype == 'std_msgs/msg/Float64':
            d['data'] = m.data
        rows.append(d)
    keys = rows[0].keys() if rows else ()
    return {k: np.array([r.get(k, math.nan) for r in rows]) for k in keys}


def decode_payloads(msgtype: str, payloads: list[bytes], stats: dict[str, int],
                    log_time: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Decode CDR ``payloads`` of ``msgtype``: in bulk if they share a layout, else one by one;
    ``stats`` counts ``bulk``, ``per_message`` and ``undecodable`` (skipped). ``log_time`` (one per
    payload) is returned as ``log_time`` for the messages decoded."""
    lengths = {len(b) for b in payloads}
    if len(lengths) == 1 and msgtype in BULK_TYPES:
        rows = np.frombuffer(b''.join(payloads), np.uint8).reshape(len(payloads), -1)
        out = decode_rows(msgtype, rows)
        if out is not None:
            stats['bulk'] += len(payloads)
            if log_time is not None:
                out['log_time'] = np.asarray(log_time, dtype=np.int64)
            return out
    keep = np.ones(len(payloads), dtype=bool)
    out = _per_message(msgtype, payloads, keep)
    stats['per_message'] += int(keep.sum())
    stats['undecodable'] = stats.get('undecodable', 0) + int((~keep).sum())
    if log_time is not None:
        out['log_time'] = np.asarray(log_time, dtype=np.int64)[keep]
    if not out and log_time is not None:
        out = {'log_time': np.zeros(0, dtype=np.int64)}
    return out
