"""``python -m pneuservo_ros.param_files [--check | --write] [--root DIR]`` (``make params``): the
files generated from the parameter schemas (:mod:`.params`): ``config/<node>_node.yaml`` for each
node and the tables of ``docs/nodes.md`` between ``<!-- params:begin -->`` and ``<!-- params:end -->``.

``--check`` (the default) exits 1 naming each file that differs; ``--write`` rewrites them.
"""
from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

from pneuservo_sim import cli_support

from .params import NODES, node_file_text, readme_table

__all__ = ['expected_files', 'main', 'BEGIN', 'END']

BEGIN, END = '<!-- params:begin -->', '<!-- params:end -->'


def _readme(text: str) -> str:
    if BEGIN not in text or END not in text:
        raise ValueError(f'docs/nodes.md: no {BEGIN} ... {END} section')
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    body = '\n\n'.join(f'**{n}** (`ros2 run pneuservo_ros {n} --help`)\n\n{readme_table(n)}' for n in NODES)
    return f'{head}{BEGIN}\n<!-- generated from pneuservo_ros/schema by `make params` -->\n\n{body}\n\n{END}{tail}'


def expected_files(root: Path) -> dict[Path, str]:
    """Every generated file under ``root`` with the text it must hold."""
    out = {root / 'config' / f'{n}_node.yaml': node_file_text(n) for n in NODES}
    page = root / 'docs' / 'nodes.md'
    out[page] = _readme(page.read_text())
    return out


def main(argv: Sequence[str] | None = None) -> int:
    ap = cli_support.parser('python -m pneuservo_ros.param_files', __doc__)
    ap.add_argument('--write', action='store_true', help='rewrite the files (default: check them)')
    ap.add_argument('--check', action='store_true', help='exit 1 if a file differs (the default)')
    ap.add_argument('--root', default='.', help='the repository (default: .)')
    a = ap.parse_args(argv)
    try:
        files = expected_files(Path(a.root))
    except (OSError, ValueError) as exc:
        print(f'param_files: error: {exc}', file=sys.stderr)
        return 2
    stale = [p for p, text in files.items() if not p.is_file() or p.read_text() != text]
    if a.write:
        for p in stale:
            p.write_text(files[p])
            print(f'wrote {p}')
        return 0
    for p in stale:
        print(f'{p}: differs from the parameter schemas (run make params)', file=sys.stderr)
    return 1 if stale else 0


if __name__ == '__main__':
    raise SystemExit(main())
