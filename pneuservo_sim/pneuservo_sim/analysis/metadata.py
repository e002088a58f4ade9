"""rosbag2's ``metadata.yaml`` as a typed schema (what Jazzy's rosbag2 writes, version 9, and the
older versions it reads), so a bag's description is checked once, with an error naming the key.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .errors import BagError

__all__ = ['TopicInfo', 'BagMetadata', 'parse_metadata', 'load_metadata', 'STORAGES']

STORAGES = ('mcap', 'sqlite3')


@dataclass(frozen=True)
class TopicInfo:
    """One topic of a bag: name, type, message count, serialization format."""

    name: str
    msgtype: str
    count: int | None            # None: unknown until read (a file without summary)
    serialization: str = 'cdr'



@dataclass(frozen=True)
class BagMetadata:
    """``rosbag2_bagfile_information``: the fields a reader needs, typed."""

    version: int
    storage_identifier: str
    relative_file_paths: tuple[str, ...]
    topics: dict[str, TopicInfo]
    message_count: int
    duration_ns: int
    starting_time_ns: int
    compression_format: str = ''
    compression_mode: str = ''
    custom_data: dict[str, str] = field(default_factory=dict)


def _get(doc: Any, key: str, kind: type | tuple[type, ...], where: str, default: Any = None) -> Any:
    if not isinstance(doc, dict):
        raise BagError(f'{where}: expected a mapping, got {type(doc).__name__}')
    v = doc.get(key, default)
    if v is None and default is None or not isinstance(v, kind) or isinstance(v, bool) and kind is int:
        raise BagError(f'{where}: {key}: expected {getattr(kind, "__name__", kind)}, got {v!r}')
    return v


def _ns(doc: Any, key: str, where: str) -> int:
    v = _get(doc, key, dict, where, {})
    return int(v.get('nanoseconds', v.get('nanoseconds_since_epoch', 0)))


def _mode(v: Any) -> str:
    m = str(v or '').lower()
    return '' if m == 'none' else m


def parse_metadata(doc: Any, where: str = 'metadata.yaml') -> BagMetadata:
    """The typed metadata of a parsed ``metadata.yaml``; :class:`BagError` naming a bad key."""
    info = _get(doc, 'rosbag2_bagfile_information', dict, where)
    w = f'{where}: rosbag2_bagfile_information'
    storage = _get(info, 'storage_identifier', str, w)
    if storage not in STORAGES:
        raise BagError(f'{w}: storage_identifier {storage!r} is not one of {", ".join(STORAGES)}')
    topics = {}
    for i, t in enumerate(_get(info, 'topics_with_message_count', list, w, [])):
        tm = _get(t, 'topic_metadata', dict, f'{w}: topics_with_message_count[{i}]')
        wt = f'{w}: topics_with_message_count[{i}].topic_metadata'
        name = _get(tm, 'name', str, wt)
        topics[name] = TopicInfo(name, _get(tm, 'type', str, wt), t.get('message_count'),
                                 _get(tm, 'serialization_format', str, wt, 'cdr'))
    return BagMetadata(
        version=_get(info, 'version', int, w), storage_identifier=storage,
        relative_file_paths=tuple(_get(info, 'relative_file_paths', list, w, [])), topics=topics,
        message_count=_get(info, 'message_count', int, w, 0), duration_ns=_ns(info, 'duration', w),
        starting_time_ns=_ns(info, 'starting_time', w),
        # rosbag2 writes FILE / MESSAGE (and '' or NONE for none): matched case-insensitively
        compression_format=str(info.get('compression_format') or '').lower(),
        compression_mode=_mode(info.get('compression_mode')),
        custom_data={str(k): str(v) for k, v in (info.get('custom_data') or {}).items()})


def load_metadata(folder: str | Path) -> BagMetadata:
    """``<folder>/metadata.yaml``, typed; :class:`BagError` if it is unreadable or malformed."""
    p = Path(folder) / 'metadata.yaml'
    try:
        doc = yaml.safe_load(p.read_text())
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:     # a binary file: UnicodeDecodeError
        raise BagError(f'{p}: not rosbag2 metadata ({" ".join(str(exc).split())})') from None
    return parse_metadata(doc, str(p))
