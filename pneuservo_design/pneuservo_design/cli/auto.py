"""``pneuservo-design auto --project DIR``: from a cylinder's plant.yaml and specs.yaml to a qualified
controller, in one command.

The stages, each in the progress bar: the floors the cylinder puts under the specs
(:mod:`..judge.floors`: valve flow against the rise time, the load recovery any certified
single-loop controller leaves); the H-infinity/QFT design (:func:`..hinf.pipeline.design_case`) of
the case derived from the specs (:mod:`..specs.derive`); its qualification on the grid, a seeded
random sample and the nonlinear plant with both valve models (:func:`..judge.qualify.qualify`);
the Monte Carlo yield of every row on the project's cylinders (``montecarlo.yaml`` of the project,
else config/montecarlo.yaml); and the files: ``<case>.yaml`` (the controller), ``design.yaml``
(what was derived, explicit), ``scenario.yaml`` (for ``sil`` and ``ros2 launch``), ``report.md``
with its plots, ``summary.json``. They go to a new folder ``DIR/out/auto-NNN``: nothing is
overwritten.

Exit codes: 0 every spec met and robust stability certified; 1 a spec not met (the binding spec is
printed with the number behind it, and the best design found is written all the same); 2 bad
input (a spec or a cylinder that cannot be: the message names the value, and nothing is written).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import os
import time
from pathlib import Path
from typing import Any

from pneuservo_sim.loop.controller_file import load_controller

from pneuservo_sim import cli_support

from ..controller_doc import controller_document, design_score, write_controller
from ..design_config import DesignCase
from ..errors import DesignConfigError
from ..project import Project, load_project
from ..specs.rows import ROWS, beats_rows, row_goal
from ..verify.floors import Floor, cylinder_floors
from .output import fmt, text_table

__all__ = ['add_parsers', 'COMMANDS', 'next_run_dir', 'DEFAULT_MC_SAMPLES']

DEFAULT_MC_SAMPLES = 500


def next_run_dir(root: Path, prefix: str = 'auto') -> Path:
    """``root/<prefix>-NNN`` with the next free number (001 first), created empty: a second run
    never touches the first one's files."""
    root.mkdir(parents=True, exist_ok=True)
    used = [int(p.name.rsplit('-', 1)[1]) for p in root.glob(f'{prefix}-[0-9][0-9][0-9]') if p.is_dir()]
    n = max(used, default=0) + 1
    while True:
        out = root / f'{prefix}-{n:03d}'
        try:
            out.mkdir()
            return out
        except FileExistsError:       # another run took it meanwhile
            n += 1


def _yaml(doc: Any) -> str:
    import yaml
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=110)


def _design_overrides(project: Project, args: argparse.Namespace) -> Project:
    pso = dict(project.design.pso)
    for key in ('swarm', 'iterations', 'seed'):
        if getattr(args, key) is not None:
            pso[key] = getattr(args, key)
    return dataclasses.replace(project, design=dataclasses.replace(project.design, pso=pso))


def _scenario(case: str, controller: Path, design: Path, plant: Path, specs: Any, half_stroke: float) -> dict[str, Any]:
    """A lockstep scenario of the case at both ends of its mass range: a step of the spec's size and
    back, the spec's load step while holding."""
    step = min(specs.step_m, 0.8 * half_stroke)
    move = max(1.5 * specs.settling_time_s, 0.5)
    hold = max(1.5 * specs.load.recovery_s, 0.5)
    t1 = 0.1
    t_load = t1 + move
    t2 = t_load + hold
    lo, hi = specs.mass
    return {'name': case, 'description': f'{case}: a {1e3 * step:g} mm step and back, a {specs.load.force_n:g} N '
            'load step while holding, at the ends of the mass range (pneuservo-design auto)',
            'controller': str(controller), 'plant_config': str(plant), 'design': str(design), 'mode': 'lockstep',
            'rate': 1000.0, 'duration': round(t2 + move, 3),
            'setpoint': {'type': 'steps', 'times': [t1, round(t2, 3)], 'values': [step, 0.0]},
            'disturbance': {'type': 'step', 'time': round(t_load, 3), 'value': specs.load.force_n},
            'runs': [{'name': 'light', 'plant': {'load_mass': lo}}, {'name': 'heavy', 'plant': {'load_mass': hi}}]}


def _rows_table(specs_rows: dict[str, float], q: Any, mc: dict[str, float] | None) -> list[list[str]]:
    beats = q.beats
    table = [['row', 'spec', 'nominal', 'worst (grid + sample)', 'met'] + (['Monte Carlo yield'] if mc else [])]
    for key, label, _ in ROWS:
        goal = row_goal(key, specs_rows[key])
        spec = ('<= ' if key not in ('gm_db', 'pm_deg') else '>= ') + fmt(goal)
        row = [label, spec, fmt(q.grid['nominal'].get(key)), fmt(q.worst.get(key)), fmt(beats.get(key))]
        if mc:
            row.append(f'{100 * mc[key]:.1f} %' if key in mc else '')
        table.append(row)
    load = ['load recovery (s)', '<= ' + fmt(q.grid['load_step']['recovery_goal_s']),
            fmt(q.grid['nominal'].get('load_recovery_s')), fmt(q.worst.get('load_recovery_s')), fmt(q.load_ok)]
    table.append(load + ([f'{100 * mc["load_recovery_s"]:.1f} %' if 'load_recovery_s' in mc else ''] if mc else []))
    if mc and 'stable' in mc:
        table.append(['at rest at the end', 'yes', '', '', '', f'{100 * mc["stable"]:.1f} %'])
    return table


def _monte_carlo(project: Project, controller: Path, out: Path, samples: int, seed: int, threads: int
                 ) -> dict[str, Any]:
    """Yield of every goal row (and of all together) on ``samples`` cylinders of the project."""
    import numpy as np
    from pneuservo_sim.montecarlo.chunk import run_params

    from ..montecarlo.job import build_job, case_rows
    from ..montecarlo.summary import goal_rows, meets_rows
    mc_cfg = project.root / 'montecarlo.yaml'
    sc_file = out / 'mc_scenario.yaml'
    sc_file.write_text(_yaml({'step_m': project.specs.step_m}))
    job, design = build_job(str(controller), seed=seed, config=str(mc_cfg) if mc_cfg.is_file() else None,
                            scenario=str(sc_file), design=project.design)
    rows = goal_rows(case_rows(design, job))
    t0 = time.perf_counter()
    m = run_params(job, job.sampler().params(0, samples), threads)[1]
    seconds = time.perf_counter() - t0
    per = {r.metric: float(meets_rows(m, [r]).mean()) for r in rows}
    return {'samples': samples, 'seed': seed, 'seconds': seconds, 'source': job.config.source,
            'yield_goal': float(meets_rows(m, rows).mean()), 'rows': per,
            'at_rest': per.get('stable', math.nan), 'nan_samples': int(np.isnan(m).any(axis=1).sum())}


def cmd_auto(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from ..hinf.pipeline import design_case
    from ..hinf.refine_passes import refined_candidates
    from ..judge.qualify import qualify
    from ..judge.report import write_report
    t0 = time.monotonic()
    project = _design_overrides(load_project(args.project), args)     # bad input: exit 2, nothing written
    if project.specs is None:
        raise DesignConfigError(f'project {args.project}: auto designs from specs.yaml, and this project has a '
                                'design.yaml instead (the paper: make design)')
    specs, design, case = project.specs, project.design, project.specs.case
    ctx = DesignCase(design, design.case(case))
    floors = cylinder_floors(ctx, specs)
    out = next_run_dir(project.out)
    stages = ['floors', 'design', 'qualify', 'monte carlo', 'files']
    bar = tqdm(total=len(stages), desc='auto', unit='stage', disable=args.no_progress, leave=True)
    bar.set_postfix_str('design (PSO)')
    bar.update(1)
    res = design_case(design, case, workers=args.workers, progress=not args.no_progress)
    adopted = None
    if not args.no_refine:
        bar.set_postfix_str('design (refine)')
        refined = refined_candidates(design, case, res, workers=args.workers, progress=not args.no_progress)
        first = {'robust_stability': res.verification['robust_stability'], 'verification': res.verification,
                 'worst': res.verification['worst'], 'bounds': res.verification['bounds'],
                 'beats': beats_rows(dict(specs.rows), res.verification['worst'])}
        best = max(refined, key=design_score)
        if design_score(best) > design_score(first):
            adopted = best
    doc = controller_document(res, ctx.plant_config.nominal.sensor_gain, adopted)
    controller = write_controller(out / f'{case}.yaml', doc,
                                  header=f'# {case}: designed by pneuservo-design auto --project {args.project} from '
                                         f'{specs.source} (the derived case: design.yaml beside this file)\n')
    bar.update(1)
    bar.set_postfix_str('qualify (grid, sample, nonlinear)')
    spec = load_controller(controller)
    q = qualify(design, spec, samples=args.samples, seed=0, nonlinear=True)
    bar.update(1)
    mc = None
    if args.mc:
        bar.set_postfix_str(f'monte carlo ({args.mc} cylinders)')
        mc = _monte_carlo(project, controller, out, args.mc, 0, args.workers or os.cpu_count() or 1)
    bar.update(1)
    bar.set_postfix_str('report')
    design_file = out / 'design.yaml'
    from ..specs.derive import design_document
    design_file.write_text('# derived from ' + str(specs.source) + ' by pneuservo_design.specs.derive '
                           '(the formulas: docs/your-cylinder.md); give it back as input with --design\n'
                           + _yaml(design_document(specs) | {'pso': dict(design.pso)}))
    scenario = out / 'scenario.yaml'
    scenario.write_text(_yaml(_scenario(case, controller.resolve(), design_file.resolve(),
                                            project.plant_path.resolve(), specs, ctx.plant_config.nominal.half_stroke)))
    write_report(spec, design, out / 'report')
    nl_worst = {m: r.worst for m, r in q.nonlinear.items()}
    nl_beats = {m: beats_rows(dict(specs.rows), w) for m, w in nl_worst.items()}
    met = all(q.beats.values()) and q.robust
    load_ok = q.load_ok
    binding = _binding(specs, q, floors)
    seconds = time.monotonic() - t0
    summary = {'project': str(project.root), 'case': case, 'controller': str(controller), 'specs': dict(specs.rows),
               'load': dataclasses.asdict(specs.load), 'met': met, 'load_met': load_ok,
               'robust_stability_certified': q.robust, 'worst': q.worst, 'beats': q.beats,
               'nonlinear': {m: {'worst': nl_worst[m], 'beats': nl_beats[m]} for m in nl_worst},
               'floors': [dataclasses.asdict(f) for f in floors], 'binding': binding, 'monte_carlo': mc,
               'plants': q.plants, 'seconds': seconds, 'evaluations': res.pso.evaluations}
    cli_support.write_json(out / 'summary.json', summary)
    (out / 'report.md').write_text(_report_md(project, q, mc, floors, binding, met, load_ok, seconds, controller,
                                              scenario, res.pso.evaluations))
    bar.update(1)
    bar.close()
    table = _rows_table(dict(specs.rows), q, mc['rows'] if mc else None)
    print(f'\n{case}: {q.plants} plants (grid {q.grid["plants"]} + sample {q.samples}); robust stability '
          f'{"certified" if q.robust else "NOT certified"} (||W_m T0|| = {q.grid["robust_stability"]["wm_t_inf"]:.3f})')
    print(text_table(table))
    lr = q.worst['load_recovery_s']
    print(f'load step {specs.load.force_n:g} N: back within {1e3 * specs.load.band_m:g} mm after {fmt(lr)} s worst '
          f'case (spec {specs.load.recovery_s:g} s): {"met" if load_ok else "NOT met"}')
    for m, w in nl_worst.items():
        print(f'nonlinear plant, {m} valve: rise {fmt(w.get("rise_time_s"))} s, settling '
              f'{fmt(w.get("settling_time_s"))} s, overshoot {fmt(w.get("overshoot_pct"))} %')
    if mc:
        print(f'Monte Carlo: {100 * mc["yield_goal"]:.1f} % of {mc["samples"]} cylinders meet every goal row '
              f'({mc["source"]}), at rest {100 * mc["at_rest"]:.1f} %')
    for f in floors:
        print(f'floor: {f.spec} {f.text}')
    if binding:
        print(f'binding spec: {binding["spec"]}: {binding["text"]}')
    print(f'written {out} ({seconds:.0f} s)')
    return cli_support.OK if met and load_ok else cli_support.NOT_MET


def _binding(specs: Any, q: Any, floors: list[Floor]) -> dict[str, Any] | None:
    """The spec that binds: a floor the spec lies beyond, else the row the design missed by the
    most (relative to its spec), else the load goal; None when every spec is met."""
    for f in floors:
        if not f.reachable:
            return {'spec': f.spec, 'text': f.text, 'source': 'floor'}
    misses = []
    for key, ok in q.beats.items():
        if ok:
            continue
        goal, worst = row_goal(key, specs.rows[key]), q.worst[key]
        rel = (goal - worst) / max(abs(goal), 1e-9) if key in ('gm_db', 'pm_deg') else (worst - goal) / max(goal, 1e-9)
        misses.append((rel if math.isfinite(rel) else math.inf, key, goal, worst))
    if misses:
        rel, key, goal, worst = max(misses)
        label = {k: lab for k, lab, _ in ROWS}[key]
        return {'spec': key, 'source': 'design', 'text': f'{label}: the best design found reaches {fmt(worst)} worst '
                f'case against the spec {fmt(goal)} ({100 * rel:+.0f} %)'}
    if not q.robust:
        return {'spec': 'robust stability', 'source': 'design',
                'text': f'||W_m T0|| = {q.grid["robust_stability"]["wm_t_inf"]:.3f}, expected < 1'}
    if not q.load_ok:
        return {'spec': 'load.recovery_s', 'source': 'design', 'text': f'recovery {fmt(q.worst["load_recovery_s"])} s '
                f'worst case against the spec {specs.load.recovery_s:g} s'}
    return None


def _report_md(project: Project, q: Any, mc: dict[str, Any] | None, floors: list[Floor], binding: Any, met: bool,
               load_ok: bool, seconds: float, controller: Path, scenario: Path, evaluations: int) -> str:
    specs = project.specs
    lines = [f'# {specs.case}: pneuservo-design auto', '',
             f'Project `{project.root}`, specs `{specs.source}`; {evaluations} PSO evaluations, {seconds:.0f} s. '
             f'Verdict: **{"every spec met" if met and load_ok else "a spec NOT met"}**, robust stability '
             f'{"certified" if q.robust else "NOT certified"}.', '',
             '## Rows (worst case over the grid and the sample; Monte Carlo: share of the cylinders)', '']
    table = _rows_table(dict(specs.rows), q, mc['rows'] if mc else None)
    lines += ['| ' + ' | '.join(table[0]) + ' |', '|' + '---|' * len(table[0])]
    lines += ['| ' + ' | '.join(r) + ' |' for r in table[1:]]
    lines += ['', f'Load step {specs.load.force_n:g} N, band {1e3 * specs.load.band_m:g} mm: recovery '
              f'{fmt(q.worst["load_recovery_s"])} s worst case (spec {specs.load.recovery_s:g} s).', '']
    for f in floors:
        lines.append(f'- floor, {f.spec}: {f.text}')
    if binding:
        lines += ['', f'**Binding spec** `{binding["spec"]}`: {binding["text"]}']
    if mc:
        lines += ['', f'Monte Carlo: {100 * mc["yield_goal"]:.1f} % of {mc["samples"]} cylinders (seed {mc["seed"]}, '
                  f'{mc["source"]}) meet every goal row; at rest {100 * mc["at_rest"]:.1f} %.']
    lines += ['', f'Files: controller `{controller.name}`, scenario `{scenario.name}` (`ros2 run pneuservo_ros sil '
              f'{scenario}`), derived case `design.yaml`, plots and the design report in `report/`.', '',
              '![steps](report/steps.png)', '', '![load](report/load.png)', '']
    return '\n'.join(lines)


def add_parsers(sub: Any, add_samples: Any) -> None:
    a = sub.add_parser('auto', help='from a project (plant.yaml + specs.yaml) to a qualified controller in one command')
    a.add_argument('--project', required=True, metavar='DIR', help='the cylinder project folder')
    add_samples(a)
    a.add_argument('--mc', type=cli_support.integer(0), default=DEFAULT_MC_SAMPLES, metavar='N',
                   help=f'Monte Carlo cylinders for the yields (default {DEFAULT_MC_SAMPLES}; 0: none)')
    a.add_argument('--swarm', type=cli_support.integer(1), default=None, help="PSO swarm (default: the specs' search)")
    a.add_argument('--iterations', type=cli_support.integer(1), default=None, help='PSO iterations')
    a.add_argument('--seed', type=cli_support.integer(0), default=None, help='PSO seed')
    a.add_argument('--workers', type=cli_support.integer(1), default=None, help='parallel processes (default: all cores)')
    a.add_argument('--no-refine', action='store_true',
                   help='leave out the fixed-order refinements of the H-infinity design (synthesize --refine)')
    a.add_argument('--no-progress', action='store_true', help='no progress bar')


COMMANDS = {'auto': cmd_auto}
