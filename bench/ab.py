"""Bench figures before and after a change, side by side, from one run.

``python bench/ab.py REV [--rounds N] [BENCH ...]`` installs revision ``REV`` (a git worktree under
``build/ab/REV``, colcon into its own ``install/``, the same venv) next to this tree, then runs each
bench script (default: plant_bench, mc_bench, sil_bench) in both trees, alternating ``REV`` and
this tree ``--rounds`` times (default 2), so that both see the same machine load. Each script is
the tree's own copy (``--same-script``: this tree's, on both installs); their output lines are printed
in pairs: ``before`` (REV) over ``after``.
A script that prints a ``figures {json}`` line (``sil_bench``: name -> [value, count]) gets, at the
end, the median of each figure over the rounds, before and after, with the counts of each run.

Run it through ``./env.sh`` (DDS stays on this machine: ``sil_bench`` starts ROS 2 nodes).
"""
from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
from itertools import zip_longest
from pathlib import Path

from pneuservo_sim import cli_support

ROOT = Path(__file__).resolve().parents[1]
PKGS = ('pneuservo_sim', 'pneuservo_design', 'pneuservo_ros')
DEFAULT = ('plant_bench', 'mc_bench', 'sil_bench')


def _sh(cmd: list[str], cwd: Path, env: dict[str, str] | None = None) -> str:
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f'ab: {" ".join(cmd)} in {cwd} exited {r.returncode}:\n{r.stdout[-2000:]}{r.stderr[-2000:]}')
    return r.stdout


def install(rev: str) -> Path:
    """A worktree of ``rev`` with its packages installed (kept for the next run)."""
    sha = _sh(['git', 'rev-parse', '--short', rev], ROOT).strip()
    tree = ROOT / 'build' / 'ab' / sha
    env = {**os.environ, 'PNEUSERVO_VENV': str(ROOT / '.venv')}
    if not (tree / 'install' / '.stamp').exists():
        if not tree.exists():
            _sh(['git', 'worktree', 'add', '--detach', str(tree), sha], ROOT)
        _sh([str(tree / 'env.sh'), 'colcon', '--log-base', 'build/colcon_log', 'build', '--base-paths', *PKGS,
             '--build-base', 'build/colcon', '--install-base', 'install', '--event-handlers', 'console_cohesion-',
             'summary-'], tree, env)
        _sh([str(tree / 'env.sh'), 'python', '-m', 'pneuservo_sim.precompile'], tree, env)
        (tree / 'install' / '.stamp').touch()
    return tree


def run(tree: Path, bench: str, script_tree: Path | None = None) -> list[str]:
    """The output lines of ``bench`` (the copy in ``script_tree``, default ``tree``) on ``tree``'s install."""
    env = {**os.environ, 'PNEUSERVO_VENV': str(ROOT / '.venv')}
    env.pop('PYTHONPATH', None)
    out = _sh([str(tree / 'env.sh'), 'python', str((script_tree or tree) / 'bench' / f'{bench}.py')], tree, env)
    return [line for line in out.splitlines() if line.strip()]


def main(argv: list[str] | None = None) -> int:
    ap = cli_support.parser('bench/ab.py', __doc__)
    ap.add_argument('rev', help='the revision before the change (e.g. HEAD~3 or a commit)')
    ap.add_argument('bench', nargs='*', default=list(DEFAULT), help=f'bench scripts (default {" ".join(DEFAULT)})')
    ap.add_argument('--rounds', type=int, default=2, help='alternations per script (default 2)')
    ap.add_argument('--same-script', action='store_true',
                    help="run this tree's copy of each script on both installs (one set of definitions, e.g. "
                         'when only the newer script prints a figures line)')
    a = ap.parse_args(argv)
    before = install(a.rev)
    head = _sh(['git', 'rev-parse', '--short', 'HEAD'], ROOT).strip()
    dirty = ' (with uncommitted changes)' if _sh(['git', 'status', '--porcelain'], ROOT).strip() else ''
    print(f'before = {before.name}, after = {head}{dirty}; {a.rounds} rounds each, alternating\n')
    for bench in a.bench:
        figures: dict[str, list[dict]] = {'before': [], 'after': []}
        for r in range(1, a.rounds + 1):
            b, h = run(before, bench, ROOT if a.same_script else None), run(ROOT, bench)
            print(f'## {bench}, round {r}')
            for lb, lh in zip_longest(b, h, fillvalue=''):
                print(f'before  {lb}\nafter   {lh}')
            print()
            for side, lines in (('before', b), ('after', h)):
                figures[side] += [json.loads(x[len('figures '):]) for x in lines if x.startswith('figures {')]
            sys.stdout.flush()
        if figures['after']:
            print(medians(bench, figures))
    return 0


def medians(bench: str, figures: dict[str, list[dict]]) -> str:
    """A table of each figure's median over the rounds, before and after, with every run's count."""
    keys = list(dict.fromkeys(k for runs in figures.values() for run in runs for k in run))
    rows = [f'## {bench}: medians of {len(figures["after"])} rounds', '',
            '| figure | before | after | counts (before; after) |', '|---|---|---|---|']
    for k in keys:
        cells = []
        for side in ('before', 'after'):
            vals = [run[k][0] for run in figures[side] if k in run]
            cells.append(f'{statistics.median(vals):g}' if vals else '-')
        counts = '; '.join(', '.join(str(run[k][1]) for run in figures[side] if k in run) or '-'
                           for side in ('before', 'after'))
        rows.append(f'| {k} | {cells[0]} | {cells[1]} | {counts} |')
    return '\n'.join(rows) + '\n'


if __name__ == '__main__':
    sys.exit(main())
