"""``pneuservo-mc replay DIR --sample I``: one sample of a run again, alone, with its time series.

The sample's plant comes from the run's job (``DIR/summary.json``) and its index alone. It runs
twice: through the Monte Carlo kernel (its metrics must equal line ``I`` of ``DIR/samples.csv``),
and through the offline lockstep cores (:func:`pneuservo_sim.loop.closed_loop.simulate`), whose
time series is written (``series.csv``, ``response.png``) and checked against the kernel where
the two compute the same sums (overshoot, load peak, IAE: bit for bit). Over ROS 2 the same
sample is ``sil --mc-run DIR --sample I`` (:mod:`pneuservo_ros.mc_sample`, which uses
:func:`sil_scenario` and :func:`offline_run` from here).
"""
from __future__ import annotations

import dataclasses
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
from pneuservo_sim.errors import ConfigError
from pneuservo_sim.loop.closed_loop import ClosedLoopResult, simulate
from pneuservo_sim.montecarlo.chunk import run_params, substeps_for
from pneuservo_sim.montecarlo.job import METRICS, Job
from pneuservo_sim.params import PlantParams
from pneuservo_sim.profiles import Steps

from pneuservo_sim import cli_support

from .job import job_from_document
from .summary import read_samples_csv

__all__ = ['replay', 'offline_run', 'load_run', 'sample_plant', 'sil_scenario']


def load_run(run_dir: Path) -> tuple[dict[str, Any], Job]:
    """A run folder's summary and job (errors name the folder)."""
    path = run_dir / 'summary.json'
    if not path.is_file():
        raise ConfigError(f'{run_dir}: no summary.json (not a pneuservo-mc run folder)')
    try:
        summary = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ConfigError(f'{path}: not JSON ({exc})') from None
    if 'job' not in summary:
        raise ConfigError(f'{path}: no job section (not a pneuservo-mc run summary)')
    job, _ = job_from_document(summary['job'], str(path))
    return summary, job


def _load_profile(job: Job) -> tuple[Steps, Steps]:
    sc = job.scenario
    # the load switches on at period n_load exactly: its time half a period before
    return Steps((0.0,), (sc.step_m,)), Steps(((sc.n_load - 0.5) * sc.dt,), (sc.force_n,))


def offline_run(job: Job, p: PlantParams, substeps: int) -> ClosedLoopResult:
    """Sample plant ``p`` through the offline lockstep cores."""
    sp, ld = _load_profile(job)
    return simulate(p, job.law(p.valve_limit), sp, ld, job.scenario.duration_s, substeps=substeps)


def sil_scenario(job: Job, p: PlantParams, substeps: int, name: str, summary: dict[str, Any] | None = None,
                 dest: Path | None = None) -> dict[str, Any]:
    """The ``sil`` scenario of the sample: every plant parameter as an override. A run of a project
    (``summary['job']['project']``) judges its steps by the project's design
    (:meth:`..project.Project.design_file`, written to ``dest/design.yaml`` where it is derived)
    and starts from its plant.yaml."""
    sc = job.scenario
    sp, ld = _load_profile(job)
    doc: dict[str, Any] = {'name': name, 'description': f'pneuservo-mc replay of {name}', 'controller': job.spec.path}
    where = (summary or {}).get('job', {}).get('project')
    if where:
        if dest is None:
            raise ValueError('sil_scenario: a project run needs dest, the folder of its design.yaml')
        from ..project import load_project
        project = load_project(where)
        doc |= {'plant_config': str(project.plant_path.resolve()),
                'design': str(project.design_file(dest / 'design.yaml').resolve())}
    return doc | {'mode': 'lockstep', 'rate': sc.rate_hz, 'duration': sc.duration_s, 'substeps': substeps,
                  'plant': dataclasses.asdict(p),
                  'setpoint': {'type': 'steps', 'times': list(sp.times), 'values': list(sp.values)},
                  'disturbance': {'type': 'steps', 'times': list(ld.times), 'values': list(ld.values)},
                  'runs': [{'name': 'sample'}]}


def _plot(res: ClosedLoopResult, job: Job, out: Path, title: str) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    lo, hi = job.envelope
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax.plot(res.t, 1e3 * res.position, label='position')
    ax.plot(res.t, 1e3 * res.setpoint, 'k:', lw=0.8, label='setpoint')
    if len(lo):
        t = np.arange(len(lo)) * job.scenario.dt
        ax.fill_between(t, 1e3 * lo, 1e3 * hi, color='tab:green', alpha=0.2, label='T_L/T_U envelope')
    ax.axvline(job.scenario.load_time_s, color='tab:red', lw=0.8, label=f'{job.scenario.force_n:g} N load')
    ax.set_ylabel('mm')
    ax.legend(fontsize=8)
    ax.set_title(title)
    bx.plot(res.t, res.u, lw=0.8)
    bx.set_ylabel('valve command (V)')
    bx.set_xlabel('t (s)')
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def _series_checks(res: ClosedLoopResult, job: Job, kernel: dict[str, float]) -> dict[str, bool]:
    """The kernel's overshoot, load peak and IAE recomputed from the offline series, in the kernel's order."""
    sc = job.scenario
    y = res.position
    z_max = -math.inf
    for v in y[:sc.n_load]:
        z_max = max(z_max, v / sc.step_m)
    peak = 0.0
    for v in y[sc.n_load:]:
        peak = max(peak, abs(v - sc.step_m))
    iae = 0.0
    for v in y:
        iae += abs(v - sc.step_m) * sc.dt
    mine = {'overshoot_pct': 100.0 * max(0.0, z_max - 1.0), 'load_peak_m': peak, 'iae_m_s': iae}
    return {k: bool(mine[k] == kernel[k]) for k in mine}


def sample_plant(run_dir: str | Path, index: int) -> tuple[dict[str, Any], Job, PlantParams, int]:
    """Sample ``index`` of the run in ``run_dir``: the run's summary, its job, the sample's plant and
    its RK4 sub-steps (a :class:`~pneuservo_sim.errors.ConfigError` names a bad folder or index)."""
    summary, job = load_run(Path(run_dir))
    n = int(summary.get('samples', 0))
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < n:
        raise ConfigError(f'--sample {index!r}: expected an index in 0..{n - 1} (the run has {n} samples)')
    p = job.sampler().params(index, 1)[0]
    return summary, job, p, substeps_for(p, job.scenario.dt, job.scenario.substeps)


def replay(run_dir: str | Path, index: int, *, out: str | Path | None = None, force: bool = False) -> dict[str, Any]:
    """Replay sample ``index`` of the run in ``run_dir`` (module notes); returns what was found. An
    earlier replay in the output folder is refused unless ``force``."""
    run_dir = Path(run_dir)
    cli_support.refuse_existing(Path(out) if out else run_dir / f'replay_{index}', force, 'an earlier replay')
    _, job, p, nsub = sample_plant(run_dir, index)
    _, m = run_params(job, [p])
    kernel = dict(zip(METRICS, (float(v) for v in m[0])))
    doc: dict[str, Any] = {'run': str(run_dir), 'sample': index, 'substeps': nsub, 'plant': dataclasses.asdict(p),
                           'metrics': kernel}
    csv_path = run_dir / 'samples.csv'
    if csv_path.is_file():
        head, rows = read_samples_csv(csv_path)
        row = rows[rows[:, 0] == index]
        if len(row):
            rec = dict(zip(head, row[0]))
            doc['equals_run'] = bool(all((rec[k] == v) or (math.isnan(rec[k]) and math.isnan(v))
                                         for k, v in kernel.items()))
    res = offline_run(job, p, nsub)
    dest = Path(out) if out else run_dir / f'replay_{index}'
    dest.mkdir(parents=True, exist_ok=True)
    res.write_csv(dest / 'series.csv')
    _plot(res, job, dest / 'response.png', f'{Path(job.spec.path).stem}: sample {index} ({p.valve_model} valve, '
                                            f'M = {p.load_mass:.3g} kg)')
    doc['offline_equals_kernel'] = _series_checks(res, job, kernel)
    doc['series'] = str(dest / 'series.csv')
    doc['plot'] = str(dest / 'response.png')
    cli_support.write_json(dest / 'replay.json', doc, default=str)
    return doc


def main_replay(args: Any) -> int:
    """The ``replay`` subcommand (see :mod:`pneuservo_design.cli.mc`)."""
    doc = replay(args.run_dir, args.sample, out=args.out, force=args.force)
    print(f'sample {doc["sample"]}: {doc["plant"]["valve_model"]} valve, M = {doc["plant"]["load_mass"]:.4g} kg, '
          f'{doc["substeps"]} sub-steps')
    for k, v in doc['metrics'].items():
        print(f'  {k:22s} {v:.6g}')
    ok = True
    if 'equals_run' in doc:
        print(f'  metrics equal the run\'s samples.csv line: {doc["equals_run"]}')
        ok &= doc['equals_run']
    print(f'  offline lockstep loop equals the kernel (overshoot, load peak, IAE): '
          f'{all(doc["offline_equals_kernel"].values())}')
    ok &= all(doc['offline_equals_kernel'].values())
    print(f'series: {doc["series"]}; plot: {doc["plot"]}')
    sys.stdout.flush()
    return 0 if ok else 1
