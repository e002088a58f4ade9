"""Compile the package's numba kernels into numba's on-disk cache, by group, on every core.

The kernels are ``cache=True``: the first process that calls one compiles it (a second for the
scalar kernels, up to a minute for a Monte Carlo lane kernel) and every later process loads it
from the cache. Each *group* below calls its kernels through their public API with the types
their users pass, so one group can be compiled without the others:

========================  =====================================================================
group                     kernels, and who runs them
========================  =====================================================================
``plant``                 the single plant (:func:`~.model.advance`, the orifice flow): the
                          plant node, ``sil``, the offline loop
``linear``                the right-hand side alone (:func:`~.model.derivative`): the
                          linearisation of the design tools
``loop``                  the scalar 2-DOF law, the potentiometer, the pressure transducers,
                          the step and load metrics: the controller node, ``sil``, the metrics
``batch-linear``,         the batch plant's SIMD lane kernel of each valve model, then its
``batch-orifice``,        dispatcher over chunks and rows, the batch law and transducers: the
``batch``                 design's nonlinear verification
``mc-linear``, ...        the four Monte Carlo lane kernels (valve model x friction) and
``mc-rows``               the reference row kernel: ``pneuservo-mc`` and its tests
========================  =====================================================================

:data:`DEMO` is what ``make demo`` runs (``plant`` and ``loop``); ``make test`` compiles them all.
Groups run in parallel processes (default: one per core; the order of :data:`GROUPS`), since numba
compiles on one core; two groups that share a cached callee both compile it, and numba's cache
writes are atomic, so they do not clash.

Where the cache is: numba's own rule. ``NUMBA_CACHE_DIR`` if set (``make test-portable`` sets
one of its own), else the ``__pycache__`` folder beside each installed module, so the cache that
``make`` fills serves every later process of that install, started through ``env.sh`` or after
``source install/setup.bash``; a read-only install falls back to the user's cache folder.

**A stale cache.** numba checks a cached kernel against its own source file only: a kernel of
``model_lanes.py`` that inlined ``model.py``'s right-hand side would be loaded unchanged after
``model.py`` changed (a new parameter, a new term), and run the old arithmetic on the new
parameter layout. So the cache carries the sha256 of every kernel module of the package
(:func:`kernel_sources`, the modules that import numba) in :data:`FINGERPRINT`; when it differs,
this command drops the package's cached kernels before it compiles. ``make`` runs it after every
build.

Run as ``python -m pneuservo_sim.precompile [GROUP ...] [--jobs N]``; it prints each group's time
and the whole wall time.
"""
from __future__ import annotations

import argparse
import hashlib
import os
import re
import subprocess
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from typing import TYPE_CHECKING

from . import cli_support

if TYPE_CHECKING:
    from .loop.controller_file import ControllerSpec
    from .params import PlantParams

__all__ = ['GROUPS', 'DEMO', 'compile_group', 'precompile', 'montecarlo_kernels', 'cache_dir', 'kernel_sources',
           'drop_stale_cache', 'FINGERPRINT', 'main']

#: the file, in :func:`cache_dir`, that holds the sha256 of the kernel sources the cache was built from
FINGERPRINT = 'pneuservo_kernels.sha256'
_PACKAGE = os.path.dirname(os.path.abspath(__file__))


def _variants() -> list[PlantParams]:
    """The nominal plant with each valve model, without and with Coulomb/Stribeck friction."""
    from .plant_config import load_plant_config
    nominal = load_plant_config().nominal
    return [nominal.replace(valve_model=v, coulomb_friction=5.0 * f, static_friction=8.0 * f)
            for v in ('linear', 'orifice') for f in (0, 1)]


def _plant() -> None:
    from . import model
    from .plant import Plant
    for p in _variants():                        # one kernel: valve model and friction are run-time flags here
        Plant(p).step(0.1, 0.0, 1e-3)
    model.orifice_flow(1e-8, 6e5, 3e5, 0.3, 0.999)


def _linear() -> None:
    import numpy as np

    from . import model
    nominal = _variants()[0]
    x = np.array([0.0, 0.0, nominal.chamber_pressure, nominal.chamber_pressure, 0.0])
    model.derivative(x, 0.0, 0.0, model.pack_params(nominal))          # the linearisation's Jacobian


def _loop() -> None:
    import numpy as np

    from .analysis.metrics import load_figures, step_metrics
    from .loop.controller_file import load_controller
    from .loop.law import TwoDofLaw
    from .sensor import Potentiometer, PressureSensors
    nominal = _variants()[0]
    Potentiometer(nominal.sensor_gain, 1e-3, 1e-4, seed=0).measure(0.001)
    PressureSensors(nominal.replace(pressure_noise_std=1e3, pressure_quantisation=244.0), 1000.0).measure(3e5, 3e5)
    law = TwoDofLaw(load_controller('small'), 1000.0)
    law.step(0.01, 0.0)
    t = np.arange(5) * 1e-3
    step_metrics(t, np.array([0.0, 0.5, 0.95, 1.01, 1.0]), 1.0, 0.0)
    load_figures(t, np.zeros((2, 5)), 1e-3, tail=2)


def _batch_lanes(orifice: bool) -> Callable[[], None]:
    def run() -> None:                           # the batch plant's lane kernel of one valve model
        import numpy as np

        from . import model_lanes
        from .model import pack_params
        p = [q for q in _variants() if (q.valve_model == 'orifice') == orifice and q.coulomb_friction == 0.0][0]
        xl = model_lanes.to_lanes(np.stack([np.array([0.0, 0.0, p.chamber_pressure, p.chamber_pressure, 0.0])]), 1)
        cl = model_lanes.lane_table(pack_params(p)[None, :], 1)
        kernel = model_lanes._lanes_orifice if orifice else model_lanes._lanes_linear
        kernel(xl[0, 0], xl[0, 1], xl[0, 2], xl[0, 3], xl[0, 4], np.zeros(1), np.zeros(1), 1e-3, 10, cl[0])
    return run


def _batch() -> None:
    import numpy as np

    from .loop.controller_file import load_controller
    from .loop.law import TwoDofLaw
    from .plant import BatchPlant
    from .sensor import BatchPressureSensors
    for p in _variants():                        # lanes (linear, orifice) without friction, rows with it
        BatchPlant([p, p.replace(load_mass=2.0)]).step(np.array([0.1, 0.1]), np.zeros(2), 1e-3)
    nominal = _variants()[0]
    BatchPressureSensors([nominal, nominal], 1000.0).measure(np.full(2, 3e5), np.full(2, 3e5))
    law = TwoDofLaw(load_controller('small'), 1000.0)
    law.step_batch(law.batch(2), np.array([0.01, 0.01]), np.zeros(2))


def _mc(orifice: bool | None, friction: bool = False) -> Callable[[], None]:
    def run() -> None:                           # one Monte Carlo lane kernel, or (None) the row kernel
        plants = [p for p in _variants() if orifice is None
                  or ((p.valve_model == 'orifice') == orifice and (p.coulomb_friction > 0.0) == friction)]
        montecarlo_kernels(plants=plants[:1] if orifice is None else plants,
                           rows=orifice is None, lanes=orifice is not None)
    return run


#: the groups; :func:`precompile` starts them in this order: the demo's first, then the longest first,
#: the batch plant's dispatcher last, since it loads the two lane kernels compiled before it
GROUPS: dict[str, Callable[[], None]] = {
    'plant': _plant,
    'loop': _loop,
    'mc-orifice-friction': _mc(True, True),
    'batch-orifice': _batch_lanes(True),
    'batch-linear': _batch_lanes(False),
    'mc-orifice': _mc(True),
    'mc-linear-friction': _mc(False, True),
    'mc-linear': _mc(False),
    'mc-rows': _mc(None),
    'linear': _linear,
    'batch': _batch,
}
#: what ``make demo`` runs: the nodes, the offline loop and the metrics
DEMO = ('plant', 'loop')


def montecarlo_kernels(spec: ControllerSpec | None = None, plants: Iterable[PlantParams] | None = None,
                       rows: bool = True, lanes: bool = True) -> None:
    """Run the Monte Carlo kernels once for each (valve model, friction) variant of ``plants``
    (default: :func:`_variants`): the lane kernels if ``lanes``, the reference row kernel if
    ``rows``, on two periods of ``spec`` (default: the committed small controller)."""
    from .loop.controller_file import load_controller
    from .montecarlo import chunk
    from .montecarlo.job import Job, McScenario
    from .montecarlo.sampling import load_montecarlo_config
    from .plant_config import load_plant_config
    from .uncertainty import uncertainty_set

    spec = spec or load_controller('small')
    cfg = load_plant_config()
    plants = _variants() if plants is None else list(plants)
    us = uncertainty_set(cfg, spec.case)
    sc = McScenario(step_m=0.01, force_n=100.0, load_time_s=0.001, duration_s=0.002, band_m=2e-4)
    job = Job(spec, us.nominal, dict(us.bounds), load_montecarlo_config(), 0, sc, case=spec.case)
    plist = [p.replace(sensor_noise_std=1e-3, sensor_seed=1) for p in plants]
    kinds = (True,) * lanes + (False,) * rows
    saved = chunk.LANES
    try:
        for chunk.LANES in kinds:
            for p in plist:                  # one plant a call: each (valve, friction) kernel is run
                chunk.run_params(job, [p])
    finally:
        chunk.LANES = saved


def compile_group(name: str) -> float:
    """Compile (or load) the kernels of group ``name`` in this process; returns the seconds taken."""
    if name not in GROUPS:
        raise ValueError(f'precompile group {name!r}: expected one of {", ".join(GROUPS)}')
    t0 = time.perf_counter()
    GROUPS[name]()
    return time.perf_counter() - t0


def precompile(groups: Sequence[str] = tuple(GROUPS), jobs: int | None = None,
               env: dict[str, str] | None = None) -> dict[str, float]:
    """Compile ``groups``, each in a process of its own, ``jobs`` at a time (default: one per
    core); returns each group's seconds (its process's whole life, the imports included).

    Raises
    ------
    RuntimeError
        If a group's process fails (its output is in the message).
    """
    for g in groups:
        if g not in GROUPS:
            raise ValueError(f'precompile group {g!r}: expected one of {", ".join(GROUPS)}')
    jobs = max(1, jobs or os.cpu_count() or 1)
    order = [g for g in GROUPS if g in set(groups)]             # GROUPS' order (module notes)

    def run(g: str) -> tuple[str, float, subprocess.CompletedProcess]:
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, '-m', 'pneuservo_sim.precompile', '--in-process', g], env=env,
                           capture_output=True, text=True)
        return g, time.perf_counter() - t0, r
    took: dict[str, float] = {}
    with ThreadPoolExecutor(max_workers=jobs) as pool:      # a thread waits on each group's process
        futures = [pool.submit(run, g) for g in order]
        for fut in as_completed(futures):
            g, seconds, r = fut.result()
            if r.returncode != 0:
                for f in futures:
                    f.cancel()
                raise RuntimeError(f'precompile group {g!r} exited {r.returncode}:\n{(r.stdout + r.stderr)[-4000:]}')
            took[g] = seconds
    return {g: took[g] for g in groups if g in took}


def cache_dir() -> str:
    """Where numba keeps this package's cache (module notes)."""
    env = os.environ.get('NUMBA_CACHE_DIR')
    return env or os.path.join(_PACKAGE, '__pycache__')


def kernel_sources() -> list[str]:
    """The package's modules that define numba kernels (they import numba), sorted."""
    out = []
    for root, dirs, files in os.walk(_PACKAGE):
        dirs[:] = sorted(d for d in dirs if d != '__pycache__')
        for f in sorted(files):
            path = os.path.join(root, f)
            if f.endswith('.py'):
                with open(path, encoding='utf-8') as fh:
                    text = fh.read()
                if re.search(r'^(import|from) numba\b', text, re.M):
                    out.append(path)
    return out


def _fingerprint() -> str:
    h = hashlib.sha256()
    for path in kernel_sources():
        h.update(os.path.relpath(path, _PACKAGE).encode())
        with open(path, 'rb') as fh:
            h.update(fh.read())
    return h.hexdigest()


def _cached_kernels() -> list[str]:
    """This package's numba cache files: in its ``__pycache__`` folders, or under ``NUMBA_CACHE_DIR``
    in the folders numba names after this package's path."""
    env = os.environ.get('NUMBA_CACHE_DIR')
    root = env or _PACKAGE
    out = []
    for d, _, files in os.walk(root):
        if (env and 'pneuservo_sim' not in os.path.relpath(d, root)) or (not env and '__pycache__' not in d):
            continue
        out += [os.path.join(d, f) for f in files if f.endswith(('.nbi', '.nbc'))]
    return out


def drop_stale_cache() -> int:
    """Drop the package's cached kernels if the kernel sources changed since the cache was built
    (module notes) and record the sources' fingerprint; returns how many files were dropped."""
    mark = os.path.join(cache_dir(), FINGERPRINT)
    now = _fingerprint()
    try:
        with open(mark, encoding='ascii') as fh:
            before = fh.read().strip()
    except OSError:
        before = None
    dropped = 0
    if before != now:
        for path in _cached_kernels():
            try:
                os.remove(path)
                dropped += 1
            except OSError:
                pass
        try:
            os.makedirs(os.path.dirname(mark), exist_ok=True)
            with open(mark, 'w', encoding='ascii') as fh:
                fh.write(now + '\n')
        except OSError:            # a read-only install: numba falls back to the user's cache
            pass
    return dropped


def main(argv: list[str] | None = None) -> int:
    ap = cli_support.parser('python -m pneuservo_sim.precompile',
                            'Compile numba kernel groups into the cache, in parallel processes.',
                            epilog='groups: ' + ', '.join(GROUPS) + f'; demo = {" ".join(DEMO)}. A group that '
                                   'fails to compile exits 1.')
    ap.add_argument('groups', nargs='*', metavar='GROUP', help='groups to compile, "demo" or "all" (default all)')
    ap.add_argument('--jobs', type=int, default=None, help='processes at once (default: one per core)')
    ap.add_argument('--in-process', action='store_true', help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    names: list[str] = []
    for g in a.groups or ['all']:
        names += list(GROUPS) if g == 'all' else list(DEMO) if g == 'demo' else [g]
    bad = [g for g in names if g not in GROUPS]
    if bad:
        ap.error(f'group {bad[0]!r}: expected one of {", ".join(GROUPS)}, demo or all')
    if a.jobs is not None and a.jobs < 1:
        ap.error(f'--jobs {a.jobs}: expected an integer >= 1')
    if a.in_process:
        for g in names:
            compile_group(g)
        return 0
    t0 = time.perf_counter()
    dropped = drop_stale_cache()
    if dropped:
        print(f'pneuservo_sim.precompile: the kernel sources changed since the cache was built: dropped '
              f'{dropped} cached files')
    try:
        took = precompile(names, a.jobs)
    except RuntimeError as exc:
        print(f'pneuservo_sim.precompile: {exc}', file=sys.stderr)
        return 1
    print(f'pneuservo_sim.precompile: {len(took)} groups compiled or loaded in {time.perf_counter() - t0:.1f} s '
          f'on {min(len(took), a.jobs or os.cpu_count() or 1)} processes ('
          + ', '.join(f'{g} {s:.1f} s' for g, s in took.items()) + f'); cache: {cache_dir()}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
