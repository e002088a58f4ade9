"""The loop's signals of a recorded run: :func:`read_run` decodes the topics of the contract
(:data:`pneuservo_sim.loop.contract.SIGNALS`) into arrays on their header stamps, checking each
topic's type and serialization, and never decodes any other topic.

**The run's clock and the stamp rule.** The plant's feedback (``joint_state``) is the run's clock:
its stamps are wall-clock time in real time and simulated time in lockstep. A message of another
topic is *stamped off the run's clock* when its stamp cannot be a time of the run, and one rule
handles it, in the two forms the two clocks allow:

* **Wall-clock run** (the feedback's stamps are after 2001 and its receive times agree with them
  within :data:`OFF_CLOCK`): the recorder's receive time :math:`t^{rx}` is on the run's clock up to
  the link's latency. A message is checked against the feedback received nearest to it
  (feedback :math:`j`), :math:`d = (t^{rx} - t^{stamp}) - (t^{rx}_j - t^{stamp}_j)`; with
  :math:`|d| >` :data:`OFF_CLOCK` (1 s) it is off the clock (stamp 0, ROS's "unset", which
  ``ros2 topic pub`` sends without ``header: auto``; another clock's time; a stale stamp) and is
  timed by its receive time, :math:`t^{rx} - (t^{rx}_j - t^{stamp}_j)`.
* **Simulated-time run**: the loop runs ahead of any recorder, whose receive times lag the stamps
  by any amount (80 ms of simulated time was measured), so the stamps are the only clock. A
  message with stamp 0 received after a later-stamped message of its topic is off the clock
  (only a run's first messages carry stamp 0 legitimately), and it is not used: its time is
  unknown.

Either way a WARNING note counts such messages per topic, and
:attr:`RunSignals.stamps_off_clock` too; such a message never becomes a step at the stamp it
carries.

``t = 0`` of a run is its first message on the run's clock (:attr:`RunSignals.origin`, the earliest
time over the loop topics): the metrics and plots of lockstep and real-time runs both count from it.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..loop import contract as c
from .errors import MetricsError
from .reader import Bag, open_bag, read_topics

__all__ = ['OFF_CLOCK', 'RunSignals', 'resolve_topics', 'read_run']

WALL_CLOCK_AFTER = 1e9   # s: stamps after 2001-09-09 are wall-clock time (a real-time run)
OFF_CLOCK = 1.0     # s: a stamp this far from its receive time (on the run's clock) is not used


@dataclass
class RunSignals:
    """Arrays per topic (times in s on the run's clock: the header stamps, after the stamp rule of
    the module notes); what is missing and what was noted. ``origin`` is the run's first message
    (``t = 0`` of its metrics and plots), ``wall_clock`` whether the run's clock is wall-clock time
    (real time) rather than simulated time (lockstep), ``stamps_off_clock`` the messages per topic
    stamped off the run's clock (timed by their receive time, or not used)."""

    t: dict[str, np.ndarray] = field(default_factory=dict)
    received: dict[str, np.ndarray] = field(default_factory=dict)   # recorder's log times, s, in stamp order
    values: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    missing: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    decode: dict[str, int] = field(default_factory=dict)
    topics: dict[str, str] = field(default_factory=dict)
    bag_topics: dict[str, int | None] = field(default_factory=dict)
    origin: float = 0.0
    wall_clock: bool = False
    stamps_off_clock: dict[str, int] = field(default_factory=dict)

    def since_start(self, key: str) -> np.ndarray:
        """The times of signal ``key`` since the run's first message, s."""
        return self.t[key] - self.origin


def resolve_topics(namespace: str = c.NAMESPACE, overrides: Mapping[str, str] | None = None) -> dict[str, str]:
    """Full topic name of each loop signal: ``<namespace>/<name>`` unless overridden."""
    ns = namespace.rstrip('/')
    names = {k: f'{ns}/{k}' for k in c.SIGNALS}
    for k, v in (overrides or {}).items():
        if k not in c.SIGNALS:
            raise MetricsError(f'topic override {k!r}: not one of {sorted(c.SIGNALS)}')
        names[k] = v
    return names


def read_run(bag: str | Path | Bag, namespace: str = c.NAMESPACE,
             overrides: Mapping[str, str] | None = None) -> RunSignals:
    """Decode the loop topics of ``bag`` (path or :class:`Bag`); other topics are never decoded."""
    b = bag if isinstance(bag, Bag) else open_bag(bag)
    names = resolve_topics(namespace, overrides)
    out = RunSignals(topics=names, bag_topics={t: b.topics[t].count for t in sorted(b.topics)})
    usable = {}
    for key, topic in names.items():
        info = b.topics.get(topic)
        if info is None:
            out.missing.append(topic)
        elif info.serialization != 'cdr':
            out.missing.append(topic)
            out.notes.append(f'{topic}: serialization format {info.serialization!r}, expected cdr; not used')
        elif info.msgtype != c.SIGNALS[key].msgtype:
            out.missing.append(topic)
            out.notes.append(f'{topic}: type {info.msgtype}, expected {c.SIGNALS[key].msgtype}; not used')
        else:
            usable[key] = topic
    sig, out.decode = read_topics(b, usable.values())
    out.notes = list(b.notes) + out.notes
    others = sorted(set(b.topics) - set(usable.values()))
    if others:
        out.notes.append(f'not needed, not decoded: {", ".join(others)}')
    for key, topic in usable.items():
        d = sig.get(topic)
        if d is None or d['log_time'].size == 0:
            out.missing.append(topic)
            continue
        listed = b.topics[topic].count
        if b.rosbag2 and listed is not None and listed != d['log_time'].size:
            out.notes.append(f'WARNING: {topic}: metadata.yaml lists {listed} messages, the storage holds '
                             f'{d["log_time"].size}; the storage is used')
        t = d['stamp'] if 'stamp' in d else d['log_time'] * 1e-9
        order = np.argsort(t, kind='stable')
        out.t[key] = t[order]
        out.received[key] = d['log_time'][order] * 1e-9
        out.values[key] = {name: d[f][order] for f, name in c.SIGNALS[key].fields.items() if f in d}
        out.counts[key] = int(t.size)
    _apply_stamp_rule(out)
    return out


def _apply_stamp_rule(out: RunSignals) -> None:
    """Handle the messages stamped off the run's clock (module notes), re-sort what is kept, and
    set ``origin`` and ``wall_clock``."""
    ref = c.JOINT_STATE
    if ref in out.t and out.t[ref].size:
        offset_ref = out.received[ref] - out.t[ref]
        out.wall_clock = bool(np.median(out.t[ref]) > WALL_CLOCK_AFTER
                              and abs(float(np.median(offset_ref))) < OFF_CLOCK)
        by_rx = np.argsort(out.received[ref], kind='stable')
        rx_ref, offset_ref = out.received[ref][by_rx], offset_ref[by_rx]
        for key in [k for k in out.t if k != ref]:
            stamps, rx = out.t[key], out.received[key]
            if out.wall_clock:
                i = np.searchsorted(rx_ref, rx)
                lo, hi = np.clip(i - 1, 0, rx_ref.size - 1), np.clip(i, 0, rx_ref.size - 1)
                j = np.where(np.abs(rx - rx_ref[lo]) <= np.abs(rx_ref[hi] - rx), lo, hi)   # the nearest feedback
                expected = rx - offset_ref[j]
                off = np.abs(stamps - expected) > OFF_CLOCK
            else:
                order = np.argsort(rx, kind='stable')                # receive order
                later_before = np.zeros(stamps.size, dtype=bool)
                later_before[order] = np.concatenate([[0.0], np.maximum.accumulate(stamps[order])[:-1]]) > 0
                off = (stamps == 0) & later_before
            if off.any():
                _off_clock(out, key, off, expected if out.wall_clock else None)
    firsts = [float(t[0]) for t in out.t.values() if t.size]
    out.origin = min(firsts) if firsts else 0.0


def _off_clock(out: RunSignals, key: str, off: np.ndarray, expected: np.ndarray | None) -> None:
    """Time the messages ``off`` of ``key`` at ``expected`` (a wall-clock run) or drop them, with a note."""
    n, zero = int(off.sum()), int((out.t[key][off] == 0).sum())
    out.stamps_off_clock[key] = n
    parts = ([f'{zero} with stamp 0, which ROS reads as unset'] if zero else []) + \
        ([f'{n - zero} stamped more than {OFF_CLOCK:g} s from their receive time'] if n - zero else [])
    if expected is not None:
        done = 'timed by when the recorder received them'
        t = np.where(off, expected, out.t[key])
        keep = np.ones(t.size, dtype=bool)
    else:
        done = 'not used (in simulated time the receive time is no clock)'
        t, keep = out.t[key], ~off
    out.notes.append(f'WARNING: {out.topics[key]}: {n} message(s) stamped off the run\'s clock: '
                     f'{"; ".join(parts)}; {done}')
    order = np.flatnonzero(keep)[np.argsort(t[keep], kind='stable')]
    out.t[key] = t[order]
    out.received[key] = out.received[key][order]
    out.values[key] = {name: v[order] for name, v in out.values[key].items()}
    out.counts[key] = int(order.size)
