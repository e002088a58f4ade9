"""``pneuservo-design auto --project DIR``: from a cylinder's plant.yaml and specs.yaml to a qualified
controller, in one command.

The stages, each in the progress bar: the floors the cylinder puts under the specs
(:mod:`..verify.floors`: valve flow against the rise time, the load recovery any certified
single-loop controller leaves); the H-infinity/QFT design (:func:`..hinf.pipeline.design_case`,
then the fixed-order refinements of :mod:`..hinf.refine_passes`) of the case derived from the
specs (:mod:`..specs.derive`); its qualification on the grid, a seeded random sample and the
nonlinear plant with both valve models (:func:`..judge.qualify.qualify`), with chamber-pressure
feedback where the position law misses the load goal; the Monte Carlo yield of every row on the
project's cylinders (its ``montecarlo.yaml``, else config/montecarlo.yaml with the friction scaled
to the cylinder), with a rest band where the pistons do not all come to rest; and the files:
``<case>.yaml`` (the controller, and ``<case>_pressure.yaml``, ``<case>_rest.yaml`` where those
go on), ``design.yaml`` (what was derived, explicit), ``scenario.yaml`` (for ``sil`` and ``ros2
launch``), ``report.md`` with its plots, ``summary.json``. They go to a new folder
``DIR/out/auto-NNN``: nothing is overwritten.

Exit codes: 0 every spec met and robust stability certified; 1 a spec not met (the binding spec is
printed with the number behind it, a margin with the masses it holds on
(:func:`..judge.qualify.margins_against_mass`), and the best design found is written all the same); 2 bad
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

from ..controller_doc import controller_document, write_controller
from ..design_config import DesignCase
from ..errors import DesignConfigError
from ..project import Project, load_project
from ..specs.rows import ROWS, beats_rows, row_goal
from ..verify.floors import Floor, cylinder_floors
from ..verify.mass_range import MarginsOverMass
from .output import fmt, text_table

__all__ = ['add_parsers', 'COMMANDS', 'next_run_dir', 'DEFAULT_MC_SAMPLES']

DEFAULT_MC_SAMPLES = 500
#: ||W_m T0|| from which the certificate, not the search, is named as what holds a missed row back
AT_THE_CERTIFICATE = 0.95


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


def _nominal(q: Any) -> dict[str, float]:
    """The design nominal's figures (a law with pressure feedback is judged worst case only)."""
    return q.grid['nominal'] if hasattr(q, 'grid') else {}


def _robustness(q: Any) -> str:
    """How robust stability is certified, in words with the number."""
    if hasattr(q, 'grid'):
        return f'||W_m T0|| = {q.grid["robust_stability"]["wm_t_inf"]:.3f}'
    return 'both loops closed, margins at both loop-breaking points'


def _rows_table(specs_rows: dict[str, float], q: Any, mc: dict[str, float] | None, recovery_s: float
                ) -> list[list[str]]:
    beats = q.beats
    table = [['row', 'spec', 'nominal', 'worst (grid + sample)', 'met'] + (['Monte Carlo yield'] if mc else [])]
    for key, label, _ in ROWS:
        goal = row_goal(key, specs_rows[key])
        spec = ('<= ' if key not in ('gm_db', 'pm_deg') else '>= ') + fmt(goal)
        row = [label, spec, fmt(_nominal(q).get(key)), fmt(q.worst.get(key)), fmt(beats.get(key))]
        if mc:
            row.append(f'{100 * mc[key]:.1f} %' if key in mc else '')
        table.append(row)
    load = ['load recovery (s)', '<= ' + fmt(recovery_s), fmt(_nominal(q).get('load_recovery_s')),
            fmt(q.worst.get('load_recovery_s')), fmt(q.load_ok)]
    table.append(load + ([f'{100 * mc["load_recovery_s"]:.1f} %' if 'load_recovery_s' in mc else ''] if mc else []))
    if mc and 'stable' in mc:
        table.append(['at rest at the end', 'yes', '', '', '', f'{100 * mc["stable"]:.1f} %'])
    return table


def _montecarlo_config(project: Project, out: Path) -> Path:
    """The project's ``montecarlo.yaml``, else config/montecarlo.yaml with its friction ranges scaled
    to the cylinder (:func:`pneuservo_design.montecarlo.job.scaled_friction`: times its full force
    :math:`A_P (P_s - P_{atm})` over that of config/plant.yaml's cylinder, 2493 N), written to
    ``out/montecarlo.yaml``, the record of what the yields were measured on."""
    from pneuservo_sim.files import find_config
    from pneuservo_sim.plant_config import load_plant_config
    from pneuservo_sim.yamlio import load_yaml

    from ..montecarlo.job import scaled_friction
    own = project.root / 'montecarlo.yaml'
    if own.is_file():
        return own
    src = find_config('montecarlo.yaml')
    reference = load_plant_config(find_config('plant.yaml')).nominal
    ratio = project.plant().nominal.holding_force / reference.holding_force
    path = out / 'montecarlo.yaml'
    path.write_text(f'# {src} with the friction ranges times {ratio:.4g}, the full force of this cylinder over that '
                    "of config/plant.yaml's (pneuservo-design auto)\n" + _yaml(scaled_friction(load_yaml(src), ratio)))
    return path


def _mc_job(project: Project, controller: Path, out: Path, seed: int) -> tuple[Any, list[Any]]:
    """The Monte Carlo job of ``controller`` on the project's cylinders, and its goal rows."""
    from ..montecarlo.job import build_job, case_rows
    from ..montecarlo.summary import goal_rows
    sc_file = out / 'mc_scenario.yaml'
    sc_file.write_text(_yaml({'step_m': project.specs.step_m}))
    job, design = build_job(str(controller), seed=seed, config=str(_montecarlo_config(project, out)),
                            scenario=str(sc_file), design=project.design)
    return job, goal_rows(case_rows(design, job))


def _yields(job: Any, rows: list[Any], start: int, samples: int, threads: int) -> dict[str, Any]:
    """Yield of every goal row, and of all together, on cylinders ``start .. start + samples - 1``
    (:func:`pneuservo_design.montecarlo.rest_band.yields`), with what the run was."""
    import numpy as np

    from ..montecarlo.rest_band import yields
    t0 = time.perf_counter()
    all_rows, by_name, m = yields(job, rows, start, samples, threads)
    per = {r.metric: by_name[r.name] for r in rows}
    return {'law': Path(job.spec.path).name, 'samples': samples, 'first': start, 'seed': job.seed,
            'seconds': time.perf_counter() - t0, 'source': job.config.source, 'yield_goal': all_rows, 'rows': per,
            'at_rest': per.get('stable', math.nan), 'nan_samples': int(np.isnan(m).any(axis=1).sum())}


def _yield_words(mc: dict[str, Any]) -> str:
    """A law's Monte Carlo yields in one line: every goal row, then each row and at rest."""
    rows = ', '.join(f'{k} {100 * v:.1f} %' for k, v in mc['rows'].items() if k != 'stable')
    return (f'{100 * mc["yield_goal"]:.1f} % of {mc["samples"]} cylinders meet every goal row ({rows}), at rest '
            f'{100 * mc["at_rest"]:.1f} %')


def _rest_band(job: Any, rows: list[Any], controller: Path, out: Path, samples: int, threads: int
               ) -> tuple[Path | None, dict[str, Any] | None, str]:
    """The rest band of the law, chosen on the project's cylinders as ``pneuservo-design rest-band``
    chooses it (screen ``samples // 2``, confirm ``samples``), then the law with it and without it on
    ``samples`` cylinders the choice has not seen. The law with the band (``<name>_rest.yaml``) and
    its yields if the band is not 0 and does better there; else None."""
    from pneuservo_sim.yamlio import load_yaml

    from ..montecarlo.rest_band import choose_rest_band, rest_band_document
    screen = max(samples // 2, 1)
    choice = choose_rest_band([job], [rows], screen=screen, confirm=samples, threads=threads)
    band = choice.chosen.band_m
    if band == 0.0:
        return None, None, f'rest band: none does better on {screen} + {samples} cylinders (chose 0)'
    path = write_controller(out / f'{controller.stem}_rest.yaml',
                            rest_band_document(dict(load_yaml(controller)), controller.stem, choice, job),
                            header=f'# {controller.name} with the rest band chosen on the Monte Carlo cylinders, by '
                                   'pneuservo-design auto.\n')
    fresh = screen + samples
    with_band = _yields(dataclasses.replace(job, spec=load_controller(path)), rows, fresh, samples, threads)
    without = _yields(job, rows, fresh, samples, threads)
    note = (f'rest band {1e6 * band:.0f} um (chosen on cylinders 0-{fresh - 1}); on cylinders {fresh}-'
            f'{fresh + samples - 1}: goal yield {100 * without["yield_goal"]:.1f} % without it, '
            f'{100 * with_band["yield_goal"]:.1f} % with it')
    if with_band['yield_goal'] > without['yield_goal']:
        return path, with_band, note + f'; adopted: {path.name}'
    return None, None, note + '; kept the law without it'


def _rank(q: Any) -> tuple[int, int, int]:
    """Robust stability certified, then the rows met, then the load goal met."""
    return int(q.robust), sum(bool(v) for v in q.beats.values()), int(q.load_ok)


def _challenger(design: Any, path: Path, q: Any, samples: int) -> tuple[Any, Any, bool]:
    """The law in ``path`` qualified as the current law was (``q``): ``(law, its qualification,
    whether it ranks higher and so goes on)``."""
    from ..judge.qualify import qualify
    law = load_controller(path)
    qc = qualify(design, law, samples=samples, seed=0, nonlinear=True)
    return law, qc, _rank(qc) > _rank(q)


def _outcome(found: Path, better: bool, current: Path) -> str:
    """What a stage's note adds about its challenger ``found`` against the ``current`` law."""
    return f'; adopted: {found.name}' if better else f'; kept {current.name} ({found.name} ranks no higher)'


def _pressure_law(ctx: DesignCase, base: Any, out: Path, samples: int) -> tuple[Path | None, str]:
    """The chamber-pressure feedback of the case's derived ``pressure`` settings around ``base``, as
    ``pneuservo-design pressure`` designs it (:func:`pneuservo_design.pressure.certificate.design_pressure`,
    at most three certification attempts), written to ``out/<case>_pressure.yaml``; None and why, if
    no pair is feasible and certified."""
    from ..pressure.certificate import design_pressure, pressure_document
    from ..pressure.search import shortfalls
    s = dataclasses.replace(ctx.case.pressure, base=base.name)
    found = design_pressure(ctx, base, s, samples=samples, seed=0, attempts=3)
    cand, cert = found.chosen, found.certificate
    if cand is None:
        best = found.found[0]
        return None, (f'pressure feedback: none of the {len(found.found)} pairs is feasible and certified; the best, '
                      f'g = {best.gain:.3g} V/Pa, w_h = {best.corner:.3g} rad/s, misses: '
                      + '; '.join(shortfalls(best.evaluation.worst, dict(ctx.case.table3), s)))
    path = write_controller(out / f'{ctx.case.name}_pressure.yaml', pressure_document(base, cand.h, cert, s, found.info()),
                            header=f'# {base.name}.yaml plus chamber-pressure feedback, by pneuservo-design auto.\n')
    return path, (f'pressure feedback g = {cand.gain:.3g} V/Pa, w_h = {cand.corner:.3g} rad/s: certified, load back in '
                  f'{fmt(cert.worst["load_recovery_s"])} s worst case')


def _cascade_law(design: Any, ctx: DesignCase, out: Path, q: Any, samples: int, workers: int | None, progress: bool
                 ) -> tuple[Path, Any, Any, bool, str]:
    """The cascade of :mod:`pneuservo_design.pressure.cascade` (the position law designed around a
    pressure loop), written to ``out/<case>_cascade.yaml`` and qualified as the current law was
    (``q``; its grid-and-sample certificate is the file's): ``(path, law, its qualification,
    whether it ranks higher, a line on what it met)``."""
    from ..judge.two_loop import judged
    from ..pressure.cascade import cascade_document, design_cascade
    from ..pressure.search import shortfalls
    case = ctx.case.name
    path = out / f'{case}_cascade.yaml'
    s = dataclasses.replace(ctx.case.pressure, base=case)
    # the corner is chosen on the grid; the sample is judged once, by the qualification below
    casc = design_cascade(design, ctx, s, samples=0, workers=workers, progress=progress, path=str(path))
    header = (f'# {case}_cascade: position law designed around the pressure loop, by pneuservo-design auto '
              '(pressure/cascade.py)\n')
    write_controller(path, cascade_document(casc, s), header=header)
    note = f'cascade g = {casc.gain:.3g} V/Pa, w_h = {casc.chosen.corner:.3g} rad/s: '
    first = load_controller(path)
    on_grid = judged(ctx, first, casc.certificate, s)
    if not _rank(on_grid) > _rank(q):
        # more plants only worsen a worst case: what the grid gives is the most the sample can leave
        misses = shortfalls(casc.certificate.worst, dict(ctx.case.table3), s)
        return path, first, on_grid, False, (
            note + 'on the grid alone it ' + ('misses ' + '; '.join(misses) if misses else 'ranks no higher')
            + ', so it cannot rank higher (not judged on the sample)')
    law, qc, better = _challenger(design, path, q, samples)
    cert = qc.certificate
    write_controller(path, cascade_document(dataclasses.replace(casc, certificate=cert), s), header=header)
    misses = shortfalls(cert.worst, dict(ctx.case.table3), s)
    return path, law, qc, better, note + ('every row, both loops\' margins and the load goal met' if not misses
                                          else 'misses ' + '; '.join(misses))


def _qft_law(design: Any, case: str, out: Path, workers: int | None, progress: bool) -> Path:
    """The standard QFT design of the case's derived ``qft`` settings
    (:func:`pneuservo_design.qft.design.design_qft`, as ``pneuservo-design qft`` designs it),
    written to ``out/qft_<case>.yaml``."""
    from ..pso import default_workers
    from ..qft.design import design_qft, qft_document
    res = design_qft(design, case, seed=0, workers=workers or default_workers(), progress=progress)
    ctx = DesignCase(design, design.case(case))
    return write_controller(out / f'qft_{case}.yaml', qft_document(res, ctx.plant_config.nominal.sensor_gain),
                            header=f'# qft_{case}: standard QFT design by pneuservo-design auto (the derived case: '
                                   'design.yaml beside this file)\n')


def cmd_auto(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from ..hinf.pipeline import design_case
    from ..hinf.refine_passes import adopted_refinement, refined_candidates
    from ..judge.qualify import margins_against_mass, qualify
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
    stage_s: dict[str, float] = {}
    current = ['floors', time.monotonic()]

    def stage(label: str) -> None:
        """Show ``label`` in the bar; the time since the last label goes to that one's stage."""
        now = time.monotonic()
        stage_s[current[0]] = stage_s.get(current[0], 0.0) + now - current[1]
        current[:] = [label.split(' (')[0], now]
        bar.set_postfix_str(label)
    stage('design (PSO)')
    bar.update(1)
    res = design_case(design, case, workers=args.workers, progress=not args.no_progress)
    adopted = None
    if not args.no_refine:
        stage('design (refine)')
        refined = refined_candidates(design, case, res, workers=args.workers, progress=not args.no_progress)
        adopted = adopted_refinement(specs.rows, res, refined)
    doc = controller_document(res, ctx.plant_config.nominal.sensor_gain, adopted)
    controller = write_controller(out / f'{case}.yaml', doc,
                                  header=f'# {case}: designed by pneuservo-design auto --project {args.project} from '
                                         f'{specs.source} (the derived case: design.yaml beside this file)\n')
    bar.update(1)
    stage('qualify (grid, sample, nonlinear)')
    spec = load_controller(controller)
    first = controller
    q = qualify(design, spec, samples=args.samples, seed=0, nonlinear=True)
    cascade_note = None
    if not (all(q.beats.values()) and q.robust and q.load_ok) and not args.no_cascade:
        # where the position law misses a spec: the position law designed around a pressure loop
        stage('cascade (the pressure loop first)')
        found, law, qc, better, cascade_note = _cascade_law(design, ctx, out, q, args.samples, args.workers,
                                                           not args.no_progress)
        cascade_note += _outcome(found, better, controller)
        if better:
            controller, spec, q = found, law, qc
    qft_note = None
    if not (all(q.beats.values()) and q.robust) and not args.no_qft:
        # where the hybrid law misses a row: the standard QFT design of the same specs, kept if it ranks higher
        stage('standard QFT (a row missed)')
        found = _qft_law(design, case, out, args.workers, not args.no_progress)
        law, qq, better = _challenger(design, found, q, args.samples)
        qft_note = (f'standard QFT {found.name}: {_rank(qq)[1]} of {len(qq.beats)} rows met worst case, robust '
                    f'stability {"certified" if qq.robust else "NOT certified"}')
        qft_note += _outcome(found, better, controller)
        if better:
            controller, spec, q = found, law, qq
    pressure_note = None
    if not q.load_ok and not spec.uses_pressure and not args.no_pressure:
        if not all(q.beats.values()):
            # its search keeps K and F and takes only a pair that meets every row (pressure/search.py)
            pressure_note = ('pressure feedback around the position law: not tried, it keeps K and F and the law '
                             'misses a row (the cascade designs K and F around a pressure loop)')
        else:
            stage('pressure feedback (the load goal)')
            found, pressure_note = _pressure_law(ctx, spec, out, args.samples)
            if found is not None:
                law, qp, better = _challenger(design, found, q, args.samples)
                pressure_note += _outcome(found, better, controller)
                if better:                        # the law with pressure feedback goes on
                    controller, spec, q = found, law, qp
    bar.update(1)
    mc, rest_note, mc_first, mc_note = None, None, None, None
    chosen = controller
    if args.mc:
        stage(f'monte carlo ({args.mc} cylinders)')
        threads = args.workers or os.cpu_count() or 1
        job, goal = _mc_job(project, controller, out, 0)
        mc = _yields(job, goal, 0, args.mc, threads)
        if not args.no_rest_band and mc['at_rest'] < 1.0:
            stage('rest band (the Monte Carlo cylinders)')
            rest, rest_mc, rest_note = _rest_band(job, goal, controller, out, args.mc, threads)
            if rest is not None:
                controller, mc = rest, rest_mc
        if chosen != first:
            # the linear rows chose another law: the first one's yields on the same cylinders, beside it
            job0, goal0 = _mc_job(project, first, out, 0)
            mc_first = _yields(job0, goal0, 0, args.mc, threads)
            mc_note = f'{first.name} on the same cylinders: ' + _yield_words(mc_first)
    bar.update(1)
    stage('report')
    design_file = project.design_file(out / 'design.yaml')
    scenario = out / 'scenario.yaml'
    scenario.write_text(_yaml(_scenario(case, controller.resolve(), design_file.resolve(),
                                            project.plant_path.resolve(), specs, ctx.plant_config.nominal.half_stroke)))
    write_report(spec, design, out / 'report')      # the law chosen (a rest band is the nonlinear runs' only)
    nl_worst = {m: r.worst for m, r in q.nonlinear.items()}
    nl_beats = {m: beats_rows(dict(specs.rows), w) for m, w in nl_worst.items()}
    met = all(q.beats.values()) and q.robust
    load_ok = q.load_ok
    mass = margins_against_mass(ctx, q)
    binding = _binding(specs, q, floors, mass)
    stage('done')
    seconds = time.monotonic() - t0
    summary = {'project': str(project.root), 'case': case, 'controller': str(controller), 'specs': dict(specs.rows),
               'load': dataclasses.asdict(specs.load), 'met': met, 'load_met': load_ok,
               'robust_stability_certified': q.robust, 'worst': q.worst, 'beats': q.beats,
               'nonlinear': {m: {'worst': nl_worst[m], 'beats': nl_beats[m]} for m in nl_worst},
               'floors': [dataclasses.asdict(f) for f in floors], 'binding': binding, 'monte_carlo': mc,
               'plants': q.plants, 'seconds': seconds, 'stage_seconds': stage_s, 'evaluations': res.pso.evaluations,
               'cascade': cascade_note, 'qft': qft_note, 'pressure': pressure_note,
               'uses_pressure': spec.uses_pressure, 'rest_band': rest_note, 'monte_carlo_first_law': mc_first,
               'final_controller': str(controller), 'margins_against_mass': dataclasses.asdict(mass) | {
                   'held_everywhere': mass.held_everywhere, 'text': mass.text()}}
    cli_support.write_json(out / 'summary.json', summary)
    (out / 'report.md').write_text(_report_md(project, q, mc, floors, binding, met, load_ok, seconds, controller,
                                              scenario, res.pso.evaluations,
                                              (cascade_note, qft_note, pressure_note, rest_note, mc_note),
                                              mass.text()))
    bar.update(1)
    bar.close()
    table = _rows_table(dict(specs.rows), q, mc['rows'] if mc else None, specs.load.recovery_s)
    print(f'\n{case} ({spec.path}): {q.plants} plants (the grid and a sample of {q.samples}); robust stability '
          f'{"certified" if q.robust else "NOT certified"} ({_robustness(q)})')
    print(text_table(table))
    lr = q.worst['load_recovery_s']
    print(f'load step {specs.load.force_n:g} N: back within {1e3 * specs.load.band_m:g} mm after {fmt(lr)} s worst '
          f'case (spec {specs.load.recovery_s:g} s): {"met" if load_ok else "NOT met"}')
    for m, w in nl_worst.items():
        print(f'nonlinear plant, {m} valve: rise {fmt(w.get("rise_time_s"))} s, settling '
              f'{fmt(w.get("settling_time_s"))} s, overshoot {fmt(w.get("overshoot_pct"))} %')
    if mc:
        print(f'Monte Carlo, {mc["law"]}: {100 * mc["yield_goal"]:.1f} % of {mc["samples"]} cylinders (numbers '
              f'{mc["first"]}-{mc["first"] + mc["samples"] - 1}, {mc["source"]}) meet every goal row, at rest '
              f'{100 * mc["at_rest"]:.1f} %')
    for f in floors:
        print(f'floor: {f.spec} {f.text}')
    print(f'margins against the mass range: {mass.text()}')
    for note in (cascade_note, qft_note, pressure_note, rest_note, mc_note):
        if note:
            print(note)
    if binding:
        print(f'binding spec: {binding["spec"]}: {binding["text"]}')
    print('time by stage: ' + ', '.join(f'{k} {v:.0f} s' for k, v in stage_s.items()))
    print(f'written {out} ({seconds:.0f} s)')
    return cli_support.OK if met and load_ok else cli_support.NOT_MET


def _binding(specs: Any, q: Any, floors: list[Floor], mass: MarginsOverMass) -> dict[str, Any] | None:
    """The spec that binds: a floor the spec lies beyond, else the row the design missed by the
    most (relative to its spec; a margin with the masses it holds on, ``mass``), else the load
    goal; None when every spec is met."""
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
        text = (f'{label}: the best design found reaches {fmt(worst)} worst case against the spec {fmt(goal)} '
                f'({100 * rel:+.0f} %)')
        if key in ('gm_db', 'pm_deg'):
            text += f'; against the mass range: {mass.text()}'
        wm_t = q.grid['robust_stability']['wm_t_inf'] if hasattr(q, 'grid') else None
        if wm_t is not None and wm_t >= 1.0:
            text += f'; robust stability is not certified either, ||W_m T0|| = {wm_t:.3f}'
        elif wm_t is not None and wm_t >= AT_THE_CERTIFICATE:
            text += (f'; robust stability is at its limit there, ||W_m T0|| = {wm_t:.3f}: the uncertainty of the set '
                     '(W_m) caps the nominal loop, so a faster or flatter step costs the certificate')
        return {'spec': key, 'source': 'design', 'text': text}
    if not q.robust:
        return {'spec': 'robust stability', 'source': 'design',
                'text': f'{_robustness(q)}: not certified'}
    if not q.load_ok:
        return {'spec': 'load.recovery_s', 'source': 'design', 'text': f'recovery {fmt(q.worst["load_recovery_s"])} s '
                f'worst case against the spec {specs.load.recovery_s:g} s'}
    return None


def _report_md(project: Project, q: Any, mc: dict[str, Any] | None, floors: list[Floor], binding: Any, met: bool,
               load_ok: bool, seconds: float, controller: Path, scenario: Path, evaluations: int,
               notes: tuple[str | None, ...] = (), mass_text: str = '') -> str:
    specs = project.specs
    lines = [f'# {specs.case}: pneuservo-design auto', '',
             f'Project `{project.root}`, specs `{specs.source}`; {evaluations} PSO evaluations, {seconds:.0f} s. '
             f'Verdict: **{"every spec met" if met and load_ok else "a spec NOT met"}**, robust stability '
             f'{"certified" if q.robust else "NOT certified"}.', '',
             '## Rows (worst case over the grid and the sample; Monte Carlo: share of the cylinders)', '']
    table = _rows_table(dict(specs.rows), q, mc['rows'] if mc else None, specs.load.recovery_s)
    lines += ['| ' + ' | '.join(table[0]) + ' |', '|' + '---|' * len(table[0])]
    lines += ['| ' + ' | '.join(r) + ' |' for r in table[1:]]
    lines += ['', f'Load step {specs.load.force_n:g} N, band {1e3 * specs.load.band_m:g} mm: recovery '
              f'{fmt(q.worst["load_recovery_s"])} s worst case (spec {specs.load.recovery_s:g} s).', '']
    for f in floors:
        lines.append(f'- floor, {f.spec}: {f.text}')
    if mass_text:
        lines.append(f'- margins against the mass range: {mass_text}')
    if binding:
        lines += ['', f'**Binding spec** `{binding["spec"]}`: {binding["text"]}']
    if mc:
        lines += ['', f'Monte Carlo, `{mc["law"]}`: {100 * mc["yield_goal"]:.1f} % of {mc["samples"]} cylinders '
                  f'(numbers {mc["first"]}-{mc["first"] + mc["samples"] - 1}, seed {mc["seed"]}, `{mc["source"]}`) meet '
                  f'every goal row; at rest {100 * mc["at_rest"]:.1f} %.']
    lines += [f'- {note}' for note in notes if note]
    lines += ['', f'Files: controller `{controller.name}`, scenario `{scenario.name}` (`sil --scenario '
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
    a.add_argument('--no-rest-band', action='store_true',
                   help='no rest band, even where the Monte Carlo pistons do not all come to rest')
    a.add_argument('--no-cascade', action='store_true',
                   help='no position law designed around a pressure loop, even where the position law misses a spec')
    a.add_argument('--no-qft', action='store_true',
                   help='no standard QFT design, even where the hybrid law misses a row')
    a.add_argument('--no-pressure', action='store_true',
                   help='no chamber-pressure feedback, even where the load goal needs it')
    a.add_argument('--no-progress', action='store_true', help='no progress bar')


COMMANDS = {'auto': cmd_auto}
