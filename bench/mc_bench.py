"""pneuservo-mc speed, as ratios measured in one run.

* Throughput, closed-loop plant-seconds per wall-second at 1 kHz (small case, the committed
  ``small`` controller, 10 mm step then 100 N for 3 s + 3 s), on a LocalCluster of 2 workers:
  the case's box with the linear valve, with the orifice valve, and with every nonlinearity of
  ``config/montecarlo.yaml`` (friction, valve lag, supply pressure, sensor noise and counts), with
  its sticking friction model and with the smooth one on the same samples. Goals: >= 5000 plant-s/s
  with the linear valve; the sticking model within 2x of the smooth one.
* Against the batch plant alone (``BatchPlant.step`` on the same plants, a fixed command, no law,
  numba on both cores). Goal: within 20 %.
* Scaling 1 -> 2 workers on the same chunks. Goal: >= 1.7x.
* Cluster overhead: one worker against the plain in-process loop on the same chunks. Goal: <= 10 %.
* Peak RSS per worker after N = 1e3 and N = 1e5 samples (0.2 s each, so the large run is short):
  flat.
* Default options, as a user runs it (``run_mc`` on this process's threads: job, run, files; no
  report): 600 samples on 1 and 2 workers with chunks of 256 and with the default
  (:func:`~pneuservo_sim.montecarlo.cluster.local_chunk`), in this one run. Goal: 2 workers
  >= 1.6x one. And the fixed cost of a run: N = 8 samples, one worker (goal <= 3 s).
* The command in a new process, as a user meets it: 8 samples (goal <= 3 s); 600 samples on 1
  and 2 workers (goal: 2 workers >= 1.6x one), and the one-worker command's chunks against the
  same chunks in this process (goal: within 5 %).

Every figure is printed with the work it stands for: samples completed with finite metrics.
``--command`` prints only the new-process figures, ``--throughput`` only the throughput rows.
"""
from __future__ import annotations

import dataclasses
import resource
import time
from pathlib import Path

import numpy as np
from pneuservo_design.montecarlo.job import build_job
from pneuservo_sim.montecarlo.chunk import run_in_process
from pneuservo_sim.montecarlo.cluster import connect, run_on_cluster
from pneuservo_sim.montecarlo.job import McScenario
from pneuservo_sim.montecarlo.sampling import MonteCarloConfig, load_montecarlo_config
from pneuservo_sim.plant import BatchPlant

from pneuservo_sim import cli_support


def _job(config: MonteCarloConfig, scenario: McScenario | None = None):
    job, _ = build_job('small', seed=0)
    return job.__class__(job.spec, job.nominal, job.bounds, config, 0, scenario or job.scenario, job.envelope,
                         job.case)


def _cluster_run(job, n: int, chunk: int, workers: int):
    client, cluster = connect(None, workers)
    try:
        run_on_cluster(client, job, job.sampler().indices(2 * workers, 1), progress=False)   # warm the JIT caches
        res = run_on_cluster(client, job, job.sampler().indices(n, chunk), progress=False)
        rss = client.run(lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)
    finally:
        client.close()
        cluster.close()
    return res, max(rss.values())


def _done(res) -> int:
    return int(np.isfinite(res.metric('iae_m_s')).sum())


def _batch_alone(job, n: int) -> float:
    """plant-s/s of BatchPlant.step on the job's first n plants (numba threads: all cores)."""
    plant = BatchPlant(job.sampler().params(0, n), substeps=job.scenario.substeps)
    plant.step(0.1, 0.0, 1e-3)
    steps = 1000
    t0 = time.perf_counter()
    for k in range(steps):
        plant.step(0.5 * np.sin(k * 1e-2), 0.0, 1e-3)
    return n * steps * 1e-3 / (time.perf_counter() - t0)


def _default_options() -> None:
    import tempfile
    from pathlib import Path

    from pneuservo_design.cli.mc import run_mc
    with tempfile.TemporaryDirectory() as tmp:
        def wall(n: int, workers: int, chunk: int | None) -> tuple[float, float, int, int]:
            out = Path(tmp) / f'{n}_{workers}_{chunk}'
            t0 = time.perf_counter()
            s = run_mc('small', n, 0, out, workers=workers, chunk=chunk, progress=False, report=False)
            written = sum(1 for _ in open(out / 'samples.csv')) - 1
            return time.perf_counter() - t0, s['run']['wall_s'], s['run']['chunks'], written
        for label, chunk in (('chunk 256', 256), ('default chunk', None)):
            (t1, r1, c1, n1), (t2, r2, c2, n2) = wall(600, 1, chunk), wall(600, 2, chunk)
            print(f'Default options, 600 samples, {label}: the chunks 1 worker {r1:.1f} s '
                  f'({c1} tasks, {n1} samples written), 2 workers {r2:.1f} s ({c2} tasks, {n2} written): '
                  f'{r1 / r2:.2f}x (goal >= 1.6x); the whole call (job, run, files) {t1:.1f} s and '
                  f'{t2:.1f} s: {t1 / t2:.2f}x')
        t, r, c, n = wall(8, 1, None)
        print(f'Fixed cost of a local run: {n} samples, 1 worker, no report: {t:.2f} s, of it the chunks {r:.2f} s '
              f'(goal <= 3 s)')


def _throughput(n: int = 4096, chunk: int = 256) -> dict[str, MonteCarloConfig]:
    rows = []
    box = {m: _job(MonteCarloConfig(valve_models=(m,))) for m in ('linear', 'orifice')}
    cfg = load_montecarlo_config()
    stick, smooth = (_job(dataclasses.replace(cfg, friction_model=m)) for m in ('stick', 'smooth'))
    for label, job, nn in (('box, linear valve', box['linear'], n), ('box, orifice valve', box['orifice'], n),
                           ('montecarlo.yaml, sticking friction', stick, 1024),
                           ('montecarlo.yaml, smooth friction', smooth, 1024)):
        res, _ = _cluster_run(job, nn, chunk if nn == n else 128, 2)
        rate = nn * job.scenario.duration_s / res.wall_s
        alone = _batch_alone(job, 1024)
        rows.append((label, rate, alone, _done(res), nn, float(res.substeps.mean())))
    print('Closed-loop throughput, 2 workers (small case, 6 s per sample at 1 kHz):')
    for label, rate, alone, done, nn, ns in rows:
        goal = ' (goal >= 5000)' if label.endswith('linear valve') else ''
        per = f' (per sub-step {rate * ns / 10 / alone:.2f})' if ns > 10 else ''
        print(f'  {label:38s} {rate:7.0f} plant-s/s{goal}; batch plant alone (10 sub-steps) {alone:7.0f} plant-s/s '
              f'-> {rate / alone:5.2f} of it{per} (goal >= 0.80); {done}/{nn} samples finite, {ns:.1f} sub-steps mean')
    print(f'  sticking against smooth friction on the same {rows[2][4]} samples: {rows[2][1] / rows[3][1]:.2f}x the '
          'throughput (goal >= 0.5)')
    return box


def main() -> None:
    _default_options()
    n, chunk = 4096, 256
    box = _throughput(n, chunk)
    job = box['linear']
    one, _ = _cluster_run(job, n, chunk, 1)
    two, _ = _cluster_run(job, n, chunk, 2)
    print(f'Scaling 1 -> 2 workers ({n} samples, box, linear): {one.wall_s:.2f} s -> {two.wall_s:.2f} s = '
          f'{one.wall_s / two.wall_s:.2f}x (goal >= 1.7x); {_done(one)} + {_done(two)} samples finite')
    chunks = job.sampler().indices(n, chunk)
    run_in_process(job, chunks[:1])                                                    # JIT warm-up
    t0 = time.perf_counter()
    ref = run_in_process(job, chunks)
    plain = time.perf_counter() - t0
    print(f'Cluster overhead (1 worker against the in-process loop on the same {len(chunks)} chunks): '
          f'{one.wall_s:.2f} s against {plain:.2f} s: {100 * (one.wall_s / plain - 1):+.1f} % (goal <= 10 %); '
          f'{sum(int(np.isfinite(r.metrics[:, 7]).sum()) for r in ref)} samples finite in-process')
    short = _job(MonteCarloConfig(valve_models=('linear',)), McScenario(load_time_s=0.1, duration_s=0.2))
    for nn in (1000, 100_000):
        res, rss = _cluster_run(short, nn, 2048 if nn > 1000 else 256, 2)
        print(f'Peak RSS per worker after N = {nn:>6}: {rss:6.0f} MiB ({_done(res)} samples finite, '
              f'{res.wall_s:.1f} s)')
    _command_cost()


def _command(args: list[str], out: Path) -> tuple[float, int, dict]:
    """Wall time of ``pneuservo-mc run ARGS --out OUT`` in a new process, the samples it wrote and its
    summary's run block."""
    import json
    import subprocess
    t0 = time.perf_counter()
    subprocess.run(['pneuservo-mc', 'run', '--controller', 'small', *args, '--out', str(out), '--no-progress'],
                   check=True, capture_output=True)
    wall = time.perf_counter() - t0
    return wall, sum(1 for _ in open(out / 'samples.csv')) - 1, json.loads((out / 'summary.json').read_text())['run']


def _command_cost(runs: int = 3) -> None:
    """The fixed cost and the scaling as a user meets them: the command in a new process (its imports
    included): 8 samples with the default workers, without and with the report; 600 samples of
    montecarlo.yaml on 1 and on 2 workers, no report, alternating with the one-worker command's
    chunks run in this process, against which that command is compared. The samples each wrote
    are counted."""
    import tempfile
    job, _ = build_job('small', seed=0)
    run_in_process(job, [(0, 8)])                                                    # kernels loaded
    with tempfile.TemporaryDirectory() as tmp:
        for label, extra in (('no report', ['--no-report']), ('with the report', [])):
            walls, written = [], []
            for i in range(runs):
                w, n, _ = _command(['--samples', '8', *extra], Path(tmp) / f'8_{label[:2]}_{i}')
                walls.append(w)
                written.append(n)
            print(f'Fixed cost, the command in a new process (pneuservo-mc run --samples 8, default workers, {label}): '
                  f'{min(walls):.2f}-{max(walls):.2f} s over {runs} runs (goal <= 3 s without the report); '
                  f'samples written {written}')
        one, two, here = [], [], []
        for i in range(runs):
            one.append(_command(['--samples', '600', '--workers', '1', '--no-report'], Path(tmp) / f'1_{i}'))
            two.append(_command(['--samples', '600', '--workers', '2', '--no-report'], Path(tmp) / f'2_{i}'))
            chunks = job.sampler().indices(600, one[-1][2]['chunk'])
            t0 = time.perf_counter()
            done = run_in_process(job, chunks)
            here.append((time.perf_counter() - t0, sum(r.count for r in done)))
    m1 = float(np.median([w for w, _, _ in one]))
    m2 = float(np.median([w for w, _, _ in two]))
    print(f'600 samples (montecarlo.yaml), each a new command, median of {runs}: 1 worker {m1:.1f} s '
          f'({one[0][2]["chunks"]} tasks, {[n for _, n, _ in one]} written), 2 workers {m2:.1f} s '
          f'({two[0][2]["chunks"]} tasks, {[n for _, n, _ in two]} written): {m1 / m2:.2f}x (goal >= 1.6x)')
    c1 = float(np.median([r['wall_s'] for _, _, r in one]))
    plain = float(np.median([t for t, _ in here]))
    print(f'1 worker against in-process, 600 samples, medians of {runs} alternating: the chunks of the command '
          f'{c1:.2f} s, the same {len(chunks)} chunks in this process {plain:.2f} s: {100 * (c1 / plain - 1):+.1f} % '
          f'(goal within 5 %); {[n for _, n in here]} samples in-process')


if __name__ == '__main__':
    ap = cli_support.parser('bench/mc_bench.py', __doc__)
    ap.add_argument('--command', action='store_true', help='only the new-process figures (pneuservo-mc run as a command)')
    ap.add_argument('--throughput', action='store_true', help='only the closed-loop throughput rows')
    args = ap.parse_args()
    if args.command:
        _command_cost()
    elif args.throughput:
        _throughput()
    else:
        main()
