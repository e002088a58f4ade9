"""The loop's hot messages as CDR bytes, without rclpy's message objects.

A typed rclpy subscription converts every sample from CDR to a C struct to a Python object, and a
typed publish the other way; for ``sensor_msgs/JointState`` that costs about 16 us to take and 6 us
to publish, per message, in the 1 kHz loop's critical path (measured: a bare ping-pong of raw
JointState bytes makes 6.5k round trips/s between two processes where typed messages make 3.6k).
So the plant and the controller take their inputs with ``raw=True`` and read the fields they use
here, and publish bytes packed into a preallocated template (``Publisher.publish`` accepts the
serialized bytes). The bytes are standard CDR (XCDR1 little-endian, what rmw_fastrtps writes
for these types): ``ros2 topic echo``, rosbag2 and any typed reader read them as the messages
they are.

Layout (OMG CDR: each primitive aligned to its size, counted from the end of the 4-byte
encapsulation header; strings are a uint32 length with the NUL included, then the bytes)::

    JointState    header{stamp{int32 sec, uint32 nanosec}, string frame_id}, string[] name,
                  float64[] position, float64[] velocity, float64[] effort
    FluidPressure header, float64 fluid_pressure, float64 variance

Padding is written as zeros. A sample in another encapsulation (big-endian CDR is read too) or
one cut short raises :class:`WireError`; the nodes then deserialize it with rclpy (the reader of
last resort, which accepts what the rmw accepts).
"""
from __future__ import annotations

import struct
from collections.abc import Sequence

__all__ = ['WireError', 'JointStateWriter', 'FluidPressureWriter', 'read_joint_state', 'read_fluid_pressure',
           'LITTLE_ENDIAN_CDR']

LITTLE_ENDIAN_CDR = b'\x00\x01\x00\x00'     # the encapsulation header of CDR_LE (XCDR1)
_ORIGIN = 4                                # alignment is counted from the end of that header


class WireError(ValueError):
    """Bytes that are not a CDR sample of the expected type."""


def _pad(at: int, size: int) -> int:
    """The offset ``at`` moved up to the next multiple of ``size`` from :data:`_ORIGIN`."""
    return at + (-(at - _ORIGIN) % size)


class _Template:
    """Build a fixed CDR layout once; remember where the variable fields sit."""

    def __init__(self) -> None:
        self.buf = bytearray(LITTLE_ENDIAN_CDR)

    def put(self, fmt: str, *values: float | int) -> int:
        """Append ``values`` aligned to the size of the first field; returns where they start."""
        at = _pad(len(self.buf), struct.calcsize('<' + fmt[0]))
        self.buf.extend(bytes(at - len(self.buf)) + struct.pack('<' + fmt, *values))
        return at

    def string(self, text: str) -> None:
        raw = text.encode() + b'\x00'
        self.put('I', len(raw))
        self.buf.extend(raw)

    def header(self, frame_id: str) -> int:
        at = self.put('iI', 0, 0)
        self.string(frame_id)
        return at


_STAMP = struct.Struct('<iI')
_F64 = struct.Struct('<d')


class JointStateWriter:
    """``sensor_msgs/JointState`` of one joint, as CDR bytes.

    Parameters
    ----------
    name
        The joint's name.
    fields
        Which of ``position``, ``velocity``, ``effort`` carry the joint's value (the others are
        empty sequences), e.g. ``('effort',)`` for a valve command.
    frame_id
        The header's frame.
    """

    FIELDS = ('position', 'velocity', 'effort')

    def __init__(self, name: str, fields: Sequence[str] = FIELDS, frame_id: str = '') -> None:
        bad = [f for f in fields if f not in self.FIELDS]
        if bad or not fields:
            raise ValueError(f'fields: expected some of {self.FIELDS}, got {tuple(fields)!r}')
        t = _Template()
        self._stamp = t.header(frame_id)
        t.put('I', 1)
        t.string(name)
        self._slots = []
        for f in self.FIELDS:
            t.put('I', 1 if f in fields else 0)
            if f in fields:
                self._slots.append(t.put('d', 0.0))
        self._buf = t.buf
        self.fields = tuple(f for f in self.FIELDS if f in fields)

    def pack(self, stamp_ns: int, *values: float) -> bytes:
        """The sample stamped ``stamp_ns`` (integer ns) with ``values`` in the order of :attr:`fields`."""
        buf = self._buf
        _STAMP.pack_into(buf, self._stamp, *divmod(stamp_ns, 1_000_000_000))
        for at, v in zip(self._slots, values, strict=True):
            _F64.pack_into(buf, at, v)
        return bytes(buf)


class FluidPressureWriter:
    """``sensor_msgs/FluidPressure`` (Pa) in frame ``frame_id`` with a fixed ``variance`` (Pa^2), as CDR bytes."""

    def __init__(self, frame_id: str, variance: float = 0.0) -> None:
        t = _Template()
        self._stamp = t.header(frame_id)
        self._value = t.put('d', 0.0)
        t.put('d', variance)
        self._buf = t.buf

    def pack(self, stamp_ns: int, pressure: float) -> bytes:
        buf = self._buf
        _STAMP.pack_into(buf, self._stamp, *divmod(stamp_ns, 1_000_000_000))
        _F64.pack_into(buf, self._value, pressure)
        return bytes(buf)


class _Order:
    """The compiled structs of one byte order."""

    def __init__(self, order: str) -> None:
        self.head = struct.Struct(order + 'iII')          # stamp sec, nanosec, frame_id length
        self.u32 = struct.Struct(order + 'I')
        self.f64 = struct.Struct(order + 'd')
        self.order = order
        self._doubles: dict[int, struct.Struct] = {}

    def doubles(self, n: int) -> struct.Struct:
        s = self._doubles.get(n)
        if s is None:
            s = self._doubles[n] = struct.Struct(f'{self.order}{n}d')
        return s


_ORDERS = {0: _Order('>'), 1: _Order('<')}


def _order_of(data: bytes) -> _Order:
    if len(data) < 4 or data[0] != 0 or data[1] not in _ORDERS:
        raise WireError(f'not a CDR sample: encapsulation {bytes(data[:4]).hex() or "missing"} (expected '
                        '0000 or 0001: plain big- or little-endian CDR)')
    return _ORDERS[data[1]]


def _header(o: _Order, data: bytes) -> tuple[int, int]:
    """The stamp (ns) and the offset after the header's frame_id."""
    try:
        sec, nsec, n = o.head.unpack_from(data, 4)
    except struct.error:
        raise WireError(f'a CDR sample cut short: {len(data)} bytes') from None
    at = 16 + n
    if at > len(data):
        raise WireError(f'a CDR string of {n} bytes runs past the sample\'s {len(data)}')
    return sec * 1_000_000_000 + nsec, at


def _u32(o: _Order, data: bytes, at: int) -> tuple[int, int]:
    at = _pad(at, 4)
    try:
        return o.u32.unpack_from(data, at)[0], at + 4
    except struct.error:
        raise WireError(f'a CDR sample cut short at byte {at} of {len(data)}') from None


def _doubles(o: _Order, data: bytes, at: int) -> tuple[tuple[float, ...], int]:
    n, at = _u32(o, data, at)
    if n == 0:
        return (), at
    if 8 * n > len(data):                                  # a count no sample this size can hold
        raise WireError(f'a CDR sequence of {n} doubles runs past the sample\'s {len(data)} bytes')
    at = _pad(at, 8)
    try:
        return o.doubles(n).unpack_from(data, at), at + 8 * n
    except struct.error:
        raise WireError(f'a CDR sample cut short at byte {at} of {len(data)}') from None


def read_joint_state(data: bytes) -> tuple[int, tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    """``(stamp_ns, position, velocity, effort)`` of a ``sensor_msgs/JointState`` sample (names skipped)."""
    o = _order_of(data)
    stamp, at = _header(o, data)
    names, at = _u32(o, data, at)
    if names > len(data):
        raise WireError(f'a CDR sequence of {names} names runs past the sample\'s {len(data)} bytes')
    for _ in range(names):
        n, at = _u32(o, data, at)
        at += n
    position, at = _doubles(o, data, at)
    velocity, at = _doubles(o, data, at)
    effort, _ = _doubles(o, data, at)
    return stamp, position, velocity, effort


def read_fluid_pressure(data: bytes) -> tuple[int, float]:
    """``(stamp_ns, fluid_pressure)`` of a ``sensor_msgs/FluidPressure`` sample (Pa)."""
    o = _order_of(data)
    stamp, at = _header(o, data)
    at = _pad(at, 8)
    try:
        return stamp, o.f64.unpack_from(data, at)[0]
    except struct.error:
        raise WireError(f'a CDR sample cut short at byte {at} of {len(data)}') from None
