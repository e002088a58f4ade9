"""Seeded corruption of bags, and what ``pneuservo-metrics`` makes of each (bench/faults.py runs
the campaign, test_metrics_cli.py a test-sized subset).

A corruption overwrites random bytes (16, 256 or 4096 of them), flips one bit, or truncates the
storage file, at a seeded random offset. ``pneuservo-metrics`` runs in this process, under an
alarm, and the outcome is one of:

* ``exit 2 naming the file``: refused with a message that names the bag or its file;
* ``metrics with a WARNING``: metrics of what could be read, with a WARNING note (what was skipped);
* ``metrics, nothing noticed``: a damaged value that decodes (nothing here can tell without CRCs);
* ``traceback``, ``hang`` or ``other``: failures.
"""
from __future__ import annotations

import contextlib
import io
import json
import random
import shutil
import signal
import traceback
from collections import Counter
from pathlib import Path

__all__ = ['KINDS', 'corrupt', 'outcome', 'campaign', 'to_sqlite3']

KINDS = ('overwrite', 'flip', 'truncate')
GOOD = ('exit 2 naming the file', 'metrics with a WARNING', 'metrics, nothing noticed')


def corrupt(data: bytes, rng: random.Random) -> tuple[str, bytes]:
    """One seeded corruption of ``data``: (kind, damaged bytes)."""
    kind = rng.choice(KINDS)
    out = bytearray(data)
    off = rng.randrange(len(out))
    if kind == 'overwrite':
        n = min(rng.choice((16, 256, 4096)), len(out) - off)
        out[off:off + n] = bytes(rng.randrange(256) for _ in range(n))
    elif kind == 'flip':
        out[off] ^= 1 << rng.randrange(8)
    else:
        del out[off:]
    return kind, bytes(out)


class _Hang(Exception):
    pass


def _alarm(signum: int, frame: object) -> None:
    raise _Hang


def outcome(bag: Path, timeout: int = 30) -> tuple[str, str]:
    """Run pneuservo-metrics on ``bag`` in this process: (outcome, detail)."""
    from pneuservo_ros.metrics_cli import main
    err, js = io.StringIO(), bag.parent / f'{bag.name}.json'
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(timeout)
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            rc = main([str(bag), '--json', str(js)])
    except _Hang:
        return 'hang', f'no answer within {timeout} s'
    except BaseException as exc:      # noqa: BLE001 - what the campaign looks for
        return 'traceback', ''.join(traceback.format_exception(exc))[-400:]
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    text = err.getvalue()
    if rc == 2 and ('Traceback' not in text) and str(bag.name) in text:
        return 'exit 2 naming the file', text.strip().splitlines()[-1] if text.strip() else ''
    if rc == 0:
        notes = json.loads(js.read_text())['metrics']['notes']
        warned = [n for n in notes if n.startswith('WARNING')]
        return ('metrics with a WARNING', warned[0]) if warned else ('metrics, nothing noticed', '')
    return 'other', f'exit {rc}: {text[-200:]}'


def to_sqlite3(src: Path, dst: Path) -> Path:
    """The same messages as bag ``src``, in a sqlite3 bag ``dst`` (rosbags' writer)."""
    from pneuservo_sim.analysis.writer import TYPESTORE
    from rosbags.rosbag2 import Reader, StoragePlugin, Writer
    w = Writer(dst, version=9, storage_plugin=StoragePlugin.SQLITE3)
    w.open()
    with Reader(src) as r:
        conns = {c.id: w.add_connection(c.topic, c.msgtype, typestore=TYPESTORE) for c in r.connections
                 if c.msgtype in TYPESTORE.types}
        for c, t, raw in r.messages():
            if c.id in conns:
                w.write(conns[c.id], t, raw)
    w.close()
    return dst


def campaign(bag: Path, n: int, work: Path, seed: int = 7) -> tuple[Counter, dict[str, str]]:
    """``n`` seeded corruptions of ``bag``'s storage file: counts per (kind, outcome), an example each."""
    rng = random.Random(seed)
    counts: Counter = Counter()
    examples: dict[str, str] = {}
    storage = next(p for p in bag.iterdir() if p.suffix in ('.mcap', '.db3'))
    data = storage.read_bytes()
    for i in range(n):
        d = work / f'{bag.name}_{i}'
        shutil.copytree(bag, d)
        kind, damaged = corrupt(data, rng)
        (d / storage.name).write_bytes(damaged)
        what, detail = outcome(d)
        counts[(kind, what)] += 1
        examples.setdefault(what, detail)
        shutil.rmtree(d)
        (work / f'{d.name}.json').unlink(missing_ok=True)
    return counts, examples
