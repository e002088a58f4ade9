"""What every command-line tool of the project shares: exit codes, argument types, the mapping
of errors to exit codes, and machine-readable output files.

Exit codes, the same for ``pneuservo-design``, ``pneuservo-mc``, ``pneuservo-sim``,
``pneuservo-metrics`` and ``sil`` (:data:`EXIT_CODES` prints them in every ``--help``):

* 0 (:data:`OK`): done, and where the command judges specs, every spec met;
* 1 (:data:`NOT_MET`): done, and a spec the command judges is not met, or a computation did not
  reach its result (a synthesis or a fit that failed, a run whose samples failed);
* 2 (:data:`BAD_INPUT`): bad input, refused before anything was written; the message names the
  value and what was expected (argparse's own errors exit 2 too).

Bad input is every ``ValueError`` (the project's ``ConfigError``, ``ParameterError``,
``BagError``, ... subclass it), ``OSError`` (a missing or unreadable file) and ``LookupError``;
a failed computation is an ``ArithmeticError`` or ``RuntimeError``. Only the standard library is
used, so a ROS-side tool may import it.
"""
from __future__ import annotations

import argparse
import json
import math
import re
import sys
import textwrap
from collections.abc import Callable
from pathlib import Path
from typing import Any

from . import numfmt
from .files import write_atomic

__all__ = ['OK', 'NOT_MET', 'BAD_INPUT', 'EXIT_CODES', 'parser', 'run', 'integer', 'number', 'write_json',
           'json_text', 'add_force', 'refuse_existing', 'plain_summary']

OK, NOT_MET, BAD_INPUT = 0, 1, 2
EXIT_CODES = ('exit codes: 0 done (every spec met, where the command judges specs), 1 a spec not met or a '
              'computation that failed, 2 bad input (the message names the value and what was expected)')


class _Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose ``--help`` ends with :data:`EXIT_CODES`; its sub-commands'
    parsers are of this class too (argparse makes them of the parent's class), so
    ``pneuservo-sim closed-loop --help`` states them as ``pneuservo-sim --help`` does."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        epilog = kwargs.pop('epilog', None) or ''
        kwargs['epilog'] = epilog if EXIT_CODES in epilog else f'{epilog}\n\n{EXIT_CODES}'.lstrip()
        kwargs.setdefault('formatter_class', argparse.RawDescriptionHelpFormatter)
        super().__init__(*args, **kwargs)


def parser(prog: str, description: str, **kwargs: Any) -> argparse.ArgumentParser:
    """An ``ArgumentParser`` whose ``--help`` starts with the first paragraph of ``description`` (a
    module docstring will do: :func:`plain_summary`) and ends with :data:`EXIT_CODES`, as does
    the ``--help`` of each of its sub-commands."""
    return _Parser(prog=prog, description=textwrap.fill(plain_summary(description), 100), **kwargs)


def plain_summary(doc: str) -> str:
    """The first paragraph of a module docstring as plain text for ``--help``: whole sentences, the
    reST markup gone (````x```` -> x, ``:role:`~a.b```` -> b, ``:role:`text <target>``` -> text)."""
    para = ' '.join(doc.strip().split('\n\n', 1)[0].split())
    para = re.sub(r':[a-z]+:`~?([^`<]*?)\s*<[^>]*>`', r'\1', para)            # :role:`text <target>`
    para = re.sub(r':[a-z]+:`~([^`]*)`', lambda m: m.group(1).split('.')[-1], para)
    para = re.sub(r':[a-z]+:`\.?([^`]*)`', r'\1', para)
    return para.replace('``', '')


def run(prog: str, command: Callable[[], int | None]) -> int:
    """Call ``command`` and map what it raises to the exit codes (module notes); an error is one
    line on stderr, ``prog: error: ...``, never a traceback."""
    try:
        code = command()
    except (ValueError, OSError, LookupError) as exc:
        print(f'{prog}: error: {exc}', file=sys.stderr)
        return BAD_INPUT
    except (ArithmeticError, RuntimeError) as exc:
        print(f'{prog}: failed: {exc}', file=sys.stderr)
        return NOT_MET
    except KeyboardInterrupt:
        print(f'{prog}: interrupted', file=sys.stderr)
        return 130
    return OK if code is None else int(code)


def integer(lo: int | None = None, hi: int | None = None) -> Callable[[str], int]:
    """An argparse type: an integer in ``[lo, hi]``; the error names the text and the range."""
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            v = None
        if v is None or (lo is not None and v < lo) or (hi is not None and v > hi):
            raise argparse.ArgumentTypeError(f'{text!r}: expected an integer{_range(lo, hi)}')
        return v
    parse.__name__ = 'integer'
    return parse


def number(lo: float | None = None, hi: float | None = None, *, lo_open: bool = False) -> Callable[[str], float]:
    """An argparse type: a finite number in ``[lo, hi]`` (``(lo, hi]`` with ``lo_open``)."""
    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            v = math.nan
        bad = not math.isfinite(v) or (lo is not None and (v < lo or (lo_open and v == lo))) \
            or (hi is not None and v > hi)
        if bad:
            raise argparse.ArgumentTypeError(f'{text!r}: expected a finite number{_range(lo, hi, lo_open)}')
        return v
    parse.__name__ = 'number'
    return parse


def _range(lo: float | None, hi: float | None, lo_open: bool = False) -> str:
    if lo is not None and hi is not None:
        return f' in {"(" if lo_open else "["}{lo:g}, {hi:g}]'
    if lo is not None:
        return f' {">" if lo_open else ">="} {lo:g}'
    return f' <= {hi:g}' if hi is not None else ''


def json_text(doc: Any, default: Callable[[Any], Any] | None = None) -> str:
    """``doc`` as indented JSON with numfmt's spellings of non-finite values (:func:`~.numfmt.json_safe`)
    and numpy values as plain numbers."""
    return json.dumps(numfmt.json_safe(doc), indent=2, default=default or _plain) + '\n'


def _plain(o: Any) -> Any:
    if hasattr(o, 'tolist'):                    # numpy scalars and arrays
        return numfmt.json_safe(o.tolist())
    raise TypeError(f'not JSON serialisable: {type(o).__name__}')


def write_json(path: str | Path, doc: Any, default: Callable[[Any], Any] | None = None) -> Path:
    """Write ``doc`` to ``path`` as :func:`json_text`, atomically (a reader never sees half a file;
    :func:`~.files.write_atomic` creates the folder)."""
    return write_atomic(path, json_text(doc, default))


def add_force(p: argparse.ArgumentParser, what: str) -> None:
    """The ``--force`` flag: replace ``what`` if it exists (without it, :func:`refuse_existing`)."""
    p.add_argument('--force', action='store_true', help=f'replace {what} if it exists (default: refuse, exit 2)')


def refuse_existing(path: str | Path, force: bool, what: str) -> Path:
    """``path``, unless it exists (a file, or a folder that is not empty) and ``force`` is not set:
    then a ``FileExistsError`` naming it, before anything is written, so that no command replaces
    what it did not create (a committed controller, an earlier run) unless asked to."""
    p = Path(path)
    taken = p.is_file() or (p.is_dir() and any(p.iterdir()))
    if taken and not force:
        raise FileExistsError(f'{p}: {what} exists; give --force to replace it, or another --out')
    return p
