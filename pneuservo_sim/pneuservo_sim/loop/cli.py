"""``pneuservo-sim``: the offline closed loop from the command line.

``pneuservo-sim closed-loop --controller FILE [--load-mass KG] [--step M] [--duration S] [--json OUT] [--csv OUT]``
``pneuservo-sim closed-loop --scenario FILE [--run NAME] [--json OUT] [--csv OUT]``: one run of a scenario
(the offline reference of the ROS lockstep run).
``pneuservo-sim demo [--out DIR]``: the paper's and the synthesised controllers over their load ranges, as a table.
"""
from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pneuservo_sim import cli_support, numfmt
from pneuservo_sim.plant_config import load_plant_config
from pneuservo_sim.profiles import Steps

from ..analysis.metrics import control_effort, step_segments, tracking_errors
from .closed_loop import simulate, step_summary
from .controller_file import load_controller
from .law import TwoDofLaw
from .scenario import load_scenario, run_offline

__all__ = ['main', 'run_closed_loop']


def run_closed_loop(controller: str, *, plant_config: str | None = None, load_mass: float | None = None,
                    step: float = 0.01, duration: float = 3.0, rate: float = 1000.0, substeps: int = 10,
                    valve_model: str | None = None, csv_path: str | None = None) -> dict[str, Any]:
    """Run one step response and return its metrics (plus what was run)."""
    overrides: dict[str, Any] = {}
    if load_mass is not None:
        overrides['load_mass'] = load_mass
    if valve_model is not None:
        overrides['valve_model'] = valve_model
    cfg = load_plant_config(plant_config, overrides)
    params = cfg.nominal
    half = params.half_stroke
    if not (math.isfinite(step) and 0 < abs(step) <= half):
        raise ValueError(f'--step: {step!r} m must be non-zero and within the half stroke +/-{half} m')
    spec = load_controller(controller)
    law = TwoDofLaw(spec, rate=rate, valve_limit=params.valve_limit)
    res = simulate(params, law, Steps((0.0,), (step,)), Steps((), ()), duration, substeps=substeps)
    if csv_path:
        res.write_csv(csv_path)
    return {'controller': spec.path, 'case': spec.case, 'load_mass_kg': params.load_mass, 'step_m': step,
            'duration_s': duration, 'rate_hz': rate, 'valve_model': params.valve_model,
            'metrics': step_summary(res, params.valve_limit)}


def run_scenario_offline(scenario: str, run: str | None = None, csv_path: str | None = None) -> dict[str, Any]:
    """One run of a scenario file through the offline closed loop; metrics per setpoint step."""
    sc = load_scenario(scenario)
    spec = sc.run(run)
    res = run_offline(sc, spec)
    if csv_path:
        res.write_csv(csv_path)
    params = sc.plant_params(spec)
    load_changes = res.t[np.flatnonzero(np.abs(np.diff(res.load_force)) > 1.0) + 1]
    metrics: dict[str, Any] = {'steps': step_segments(res.t, res.setpoint, res.measured, breaks=load_changes)}
    metrics.update(tracking_errors(res.t, res.setpoint, res.measured))
    metrics.update(control_effort(res.u, params.valve_limit))
    return {'scenario': sc.name, 'run': spec.name, 'controller': sc.controller_of(spec), 'load_mass_kg': params.load_mass,
            'duration_s': sc.duration, 'rate_hz': sc.rate, 'valve_model': params.valve_model,
            'metrics': numfmt.json_safe(metrics)}


def _fmt(v: float, spec: str) -> str:
    return format(v, spec) if math.isfinite(v) else numfmt.fixed(v, 0)


def _demo(out: Path) -> list[dict[str, Any]]:
    rows = []
    small, wide = (0.1, 1.0, 5.0), (0.1, 1.0, 10.0, 100.0)
    # the paper's controllers, then the ones pneuservo-design synthesised (config/controllers/{small,wide}.yaml)
    cases = (('paper_small', small), ('small', small), ('paper_wide', wide), ('wide', wide))
    for name, masses in cases:
        for valve in ('linear', 'orifice'):
            for m in (masses if valve == 'linear' else (1.0,)):
                r = run_closed_loop(name, load_mass=m, duration=4.0, valve_model=valve)
                r['name'] = name
                rows.append(r)
    out.mkdir(parents=True, exist_ok=True)
    cli_support.write_json(out / 'closed_loop.json', rows)
    print('Offline closed loop, nonlinear plant, 10 mm step from mid-stroke, 1 kHz Tustin law')
    print(f'{"controller":<12} {"valve":<8} {"M kg":>6} {"t_r0-90 s":>10} {"t_r10-90 s":>10} {"t_s2% s":>8} '
          f'{"OS %":>6} {"e_ss mm":>8} {"|u|max V":>9} {"sat %":>6}')
    for r in rows:
        m = r['metrics']
        print(f'{r["name"]:<12} {r["valve_model"]:<8} {r["load_mass_kg"]:>6g} {_fmt(m["rise_time_s"], ".3f"):>10} '
              f'{_fmt(m["rise_time_10_90_s"], ".3f"):>10} {_fmt(m["settling_time_s"], ".3f"):>8} '
              f'{m["overshoot_pct"]:>6.2f} {1e3 * m["steady_state_error"]:>8.4f} {m["u_peak"]:>9.3f} '
              f'{100 * m["saturated_fraction"]:>6.1f}')
    print(f'(written to {out / "closed_loop.json"})')
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    ap = cli_support.parser('pneuservo-sim', __doc__.splitlines()[0])
    sub = ap.add_subparsers(dest='cmd', required=True)
    cl = sub.add_parser('closed-loop', help='step response of the nonlinear plant under a controller file')
    src = cl.add_mutually_exclusive_group(required=True)
    src.add_argument('--controller', help='controller YAML (or a name in config/controllers)')
    src.add_argument('--scenario', help='scenario YAML (or a name in config/scenarios): its setpoint, '
                     'disturbance, plant overrides and duration')
    cl.add_argument('--run', help='with --scenario: the run to simulate (default: the first)')
    cl.add_argument('--plant-config', help='plant YAML (default config/plant.yaml)')
    cl.add_argument('--load-mass', type=float, help='load mass override, kg')
    cl.add_argument('--step', type=float, default=0.01, help='setpoint step from mid-stroke, m (default 0.01)')
    cl.add_argument('--duration', type=float, default=3.0, help='simulated time, s (default 3)')
    cl.add_argument('--rate', type=float, default=1000.0, help='control rate, Hz (default 1000)')
    cl.add_argument('--substeps', type=int, default=10, help='RK4 sub-steps per period (default 10)')
    cl.add_argument('--valve-model', choices=('linear', 'orifice'), help='override the plant valve model')
    cl.add_argument('--json', help='write the metrics as JSON here')
    cl.add_argument('--csv', help='write the time series as CSV here')
    dm = sub.add_parser('demo', help='both paper controllers over their load ranges, as a table')
    dm.add_argument('--out', default='out/demo', metavar='DIR', help='output folder (default out/demo)')
    cli_support.add_force(dm, 'DIR/closed_loop.json')
    args = ap.parse_args(argv)
    return cli_support.run('pneuservo-sim', lambda: _command(args))


def _command(args: argparse.Namespace) -> int:
    if args.cmd == 'demo':
        cli_support.refuse_existing(Path(args.out) / 'closed_loop.json', args.force, 'an earlier demo table')
        _demo(Path(args.out))
        return cli_support.OK
    if args.scenario:
        r = run_scenario_offline(args.scenario, args.run, args.csv)
    else:
        r = run_closed_loop(args.controller, plant_config=args.plant_config, load_mass=args.load_mass,
                            step=args.step, duration=args.duration, rate=args.rate, substeps=args.substeps,
                            valve_model=args.valve_model, csv_path=args.csv)
    if args.json:
        cli_support.write_json(args.json, r)
    print(cli_support.json_text(r), end='')
    return cli_support.OK


if __name__ == '__main__':
    sys.exit(main())
