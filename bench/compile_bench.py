"""Cold numba compile times: each kernel group of ``pneuservo_sim.precompile`` alone, then the whole
precompile on every core, each into an empty cache of its own.

``./env.sh python bench/compile_bench.py [--jobs N] [--groups G ...] [--serial]`` prints one line per
group (the group's process, imports included, and the compiled objects it wrote to the cache,
which proves the compile happened: a warm cache writes none), then the wall time of ``demo`` and of
``all`` with ``--jobs`` processes (default: one per core), and with ``--serial`` of ``all`` in one
process at a time as well. Nothing of the project's own cache is touched.
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from pneuservo_sim.precompile import DEMO, GROUPS

from pneuservo_sim import cli_support


def _objects(cache: Path) -> int:
    """Compiled objects in a numba cache folder (one ``.nbc`` per compiled signature)."""
    return sum(1 for _ in cache.rglob('*.nbc'))


def _run(args: list[str]) -> tuple[float, int]:
    """Seconds and compiled objects of ``python -m pneuservo_sim.precompile ARGS`` in an empty cache."""
    with tempfile.TemporaryDirectory(prefix='pneuservo-compile-') as tmp:
        env = {**os.environ, 'NUMBA_CACHE_DIR': tmp}
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, '-m', 'pneuservo_sim.precompile', *args], env=env,
                           capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if r.returncode != 0:
            raise SystemExit(f'compile_bench: precompile {" ".join(args)} exited {r.returncode}:\n{r.stderr[-3000:]}')
        return wall, _objects(Path(tmp))


def main(argv: list[str] | None = None) -> int:
    ap = cli_support.parser('bench/compile_bench.py', __doc__)
    ap.add_argument('--groups', nargs='*', default=list(GROUPS), help='groups timed alone (default: every group)')
    ap.add_argument('--jobs', type=int, default=os.cpu_count() or 1, help='processes for the whole precompile')
    ap.add_argument('--serial', action='store_true', help='also time all groups one process at a time')
    a = ap.parse_args(argv)
    print(f'cold compile, one group per process, empty cache each ({os.cpu_count()} cores)')
    total = 0.0
    for g in a.groups:
        s, n = _run(['--in-process', g])
        total += s
        print(f'  {g:<22} {s:7.1f} s  {n:3d} compiled objects')
    print(f'  sum of the groups      {total:7.1f} s')
    for what in ('demo', 'all'):
        s, n = _run([what, '--jobs', str(a.jobs)])
        print(f'precompile {what} ({" ".join(DEMO) if what == "demo" else "every group"}), --jobs {a.jobs}: '
              f'{s:.1f} s wall, {n} compiled objects')
    if a.serial:
        s, n = _run(['all', '--jobs', '1'])
        print(f'precompile all, --jobs 1: {s:.1f} s wall, {n} compiled objects')
    return 0


if __name__ == '__main__':
    sys.exit(main())
