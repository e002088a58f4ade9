"""The loop's signals of a recorded run: :func:`read_run` decodes the topics of the contract
(:data:`pneuservo_sim.loop.contract.SIGNALS`) into arrays on their header stamps, checking each
topic's type and serialization, and never decodes any other topic.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..loop import contract as c
from .errors import MetricsError
from .reader import Bag, open_bag, read_topics

__all__ = ['RunSignals', 'resolve_topics', 'read_run']


@dataclass
class RunSignals:
    """Arrays per topic (times in s from the header stamps); what is missing and what was noted."""

    t: dict[str, np.ndarray] = field(default_factory=dict)
    received: dict[str, np.ndarray] = field(default_factory=dict)   # recorder's log times, s, in stamp order
    values: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    missing: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    decode: dict[str, int] = field(default_factory=dict)
    topics: dict[str, str] = field(default_factory=dict)
    bag_topics: dict[str, int | None] = field(default_factory=dict)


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
    return out


