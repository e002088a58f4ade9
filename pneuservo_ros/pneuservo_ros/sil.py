"""``sil``: one scenario over ROS 2 topics, recorded and measured.

``sil --scenario config/scenarios/<name>.yaml --out DIR [--run NAME] [--timeout S]``

For each run of the scenario it writes ``DIR/<run>/params.yaml`` (one ``ros__parameters``
section per node), starts the node executables of this install as processes in their own
process groups (recorder, controller, setpoint, disturbance, then the plant, all in namespace
``/pneuservo``), waits until the plant has finished and the recorder holds every state the plant
published, stops the nodes with SIGINT (SIGKILL after a grace period) and checks their exit
codes, then runs the metrics step of ``pneuservo-metrics`` on the recorded bag: ``DIR/<run>/bag``,
``metrics.json``, ``report.md``, ``plots/``, ``logs/``. ``DIR/summary.json`` and ``DIR/report.md``
cover all runs; a table is printed.

Every child gets ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` whatever the caller's environment.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml
from pneuservo_sim.analysis.result import disturbance_table, fmt, step_table
from pneuservo_sim.loop import contract as c
from pneuservo_sim.loop.controller_file import ControllerSpec, load_controller
from pneuservo_sim.loop.lockstep import run_counts
from pneuservo_sim.loop.scenario import RunSpec, Scenario, load_scenario

from pneuservo_sim import cli_support

from .metrics_cli import analyse

__all__ = ['main', 'run_scenario', 'executable', 'stop_group', 'child_env', 'NAMESPACE']

NAMESPACE = c.NAMESPACE
NODES = ('recorder', 'controller', 'setpoint', 'disturbance', 'plant')
# Lockstep: /clock every CLOCK_EVERY periods (100 Hz at 1 kHz, like `ros2 bag play --clock 100`);
# the messages keep their exact stamps. Every node with use_sim_time subscribes /clock, so at one
# tick per period /clock was 7 of the loop's 17 deliveries per step. The setpoint and disturbance
# nodes publish LEAD samples ahead, which must cover a clock interval.
CLOCK_EVERY = 10
LEAD = 2 * CLOCK_EVERY
# The recorder runs at least this nice: off the loop's critical path, it takes the CPU the plant
# and the controller leave (in lockstep they wait for each other, so there is some), instead of
# preempting them when a message wakes it. It keeps up on average; sil checks the bag holds all.
RECORDER_NICE = 10


def executable(name: str) -> Path:
    """``<prefix>/lib/pneuservo_ros/<name>`` of the install that provides pneuservo_ros (as ``ros2 run``)."""
    from ament_index_python.packages import get_package_prefix
    exe = Path(get_package_prefix('pneuservo_ros')) / 'lib' / 'pneuservo_ros' / name
    if not os.access(exe, os.X_OK):
        raise FileNotFoundError(f'{exe}: no such executable; build with colcon first')
    return exe


def child_env() -> dict[str, str]:
    """The caller's environment with DDS discovery forced to this machine."""
    return dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST', PYTHONUNBUFFERED='1')


def node_parameters(sc: Scenario, run: RunSpec, run_dir: Path) -> dict[str, Any]:
    """The ``params.yaml`` document for one run."""
    params = sc.plant_params(run)
    lock = sc.mode == 'lockstep'
    common = {'use_sim_time': lock}
    mode = {'mode': sc.mode, 'rate': sc.rate}
    overrides = {**sc.plant, **run.plant}
    doc = {
        '/**/plant': {'ros__parameters': {
            **common, **mode, 'substeps': sc.substeps, 'duration': sc.duration, 'clock_every': CLOCK_EVERY,
            'plant_config': sc.plant_config or '', 'plant': json.dumps(overrides),
            'watchdog_timeout': sc.watchdog_timeout,
            # who reads joint_state before the plant starts: controller and recorder; in real time
            # also the setpoint and disturbance nodes, which start their profiles on the first state
            'min_subscribers': 2 if lock else 4, 'wait_for_loop': True,
            'status_file': str(run_dir / 'plant_status.json')}},
        '/**/controller': {'ros__parameters': {
            **common, **mode, 'controller': sc.controller_of(run), 'valve_limit': params.valve_limit,
            'setpoint_limit': params.half_stroke, 'duration': sc.duration}},
        '/**/setpoint': {'ros__parameters': {
            **common, **mode, 'profile': json.dumps(dict(sc.setpoint)), 'duration': sc.duration, 'lead': LEAD,
            'setpoint_limit': params.half_stroke, 'start_on': 'now' if lock else 'joint_state',
            'status_file': str(run_dir / 'setpoint_status.json')}},
        '/**/disturbance': {'ros__parameters': {
            **common, **mode, 'profile': json.dumps(dict(sc.disturbance)), 'duration': sc.duration, 'lead': LEAD,
            'start_on': 'now' if lock else 'joint_state', 'status_file': str(run_dir / 'disturbance_status.json')}},
        '/**/recorder': {'ros__parameters': {
            **common, 'output': str(run_dir / 'bag'), 'status_file': str(run_dir / 'recorder_status.json'),
            'topics': [f'{NAMESPACE}/{t}' for t in c.LOOP_TOPICS]
            + [c.CLOCK, c.DIAGNOSTICS, c.ROSOUT, f'{NAMESPACE}/{c.VALVE_COMMAND_RAW}']}},
    }
    if sc.relay:
        doc['/**/relay'] = {'ros__parameters': {**common, 'mode': sc.mode, **dict(sc.relay)}}
    return doc


def expected_counts(sc: Scenario, plant_status: dict[str, Any],
                    signal_status: dict[str, dict[str, Any]] | None = None) -> dict[str, int] | None:
    """Messages the recorder must hold before the nodes are stopped (``None``: not known yet).

    Lockstep: the plant published states ``t_0 .. t_n`` (and ``/clock`` with every
    :data:`CLOCK_EVERY`-th); the controller answered each; the setpoint and disturbance nodes
    (held streams: a sample per change and per ``/clock`` tick) published what their status files
    count once they have covered ``t_n``.
    Real time: the plant's own count of each of its topics, and at least one message from each of
    the others, which run free (a run whose bag lacks commands or setpoints is not a result).
    """
    published = plant_status['published']
    out = {f'{NAMESPACE}/{t}': n for t, n in published.items()}
    if sc.mode != 'lockstep':
        out.update({f'{NAMESPACE}/{t}': 1 for t in (c.SETPOINT, c.LOAD_FORCE, c.VALVE_COMMAND)})
    if sc.mode == 'lockstep':
        n = run_counts(plant_status['steps'], CLOCK_EVERY)
        for node, topic in (('setpoint', c.SETPOINT), ('disturbance', c.LOAD_FORCE)):
            st = (signal_status or {}).get(node, {})
            if not st.get('finished'):
                return None
            out[f'{NAMESPACE}/{topic}'] = st['published']
        out[c.CLOCK] = n['clock']
        if not sc.relay:                     # through a lossy relay the command count varies
            out[f'{NAMESPACE}/{c.VALVE_COMMAND}'] = n['commands']
    return out


class Child:
    """A node process in its own process group, output to a log file."""

    def __init__(self, name: str, argv: list[str], log: Path, nice: int = 0) -> None:
        self.name = name
        self.log = log
        self._fh = open(log, 'wb')
        self.proc = subprocess.Popen(argv, env=child_env(), stdout=self._fh, stderr=subprocess.STDOUT,
                                     start_new_session=True)
        if nice:
            # before the child's interpreter has started its DDS threads, which inherit the value
            try:
                os.setpriority(os.PRIO_PROCESS, self.proc.pid, max(nice, os.getpriority(os.PRIO_PROCESS, 0)))
            except OSError:
                pass                                  # a priority is a speed matter, not a result

    def alive(self) -> bool:
        return self.proc.poll() is None

    def stop(self, grace: float = 10.0) -> int:
        """SIGINT, then SIGKILL after ``grace`` s; returns the exit code."""
        code = stop_group(self.proc, grace)
        self._fh.close()
        return code


def stop_group(proc: subprocess.Popen, grace: float = 10.0, sig: int = signal.SIGINT) -> int:
    """Stop a child started with ``start_new_session=True``: ``sig`` (SIGINT) to its process group,
    SIGKILL after ``grace`` s if it is still running; returns the exit code."""
    if proc.poll() is None:
        os.killpg(proc.pid, sig)
        try:
            proc.wait(grace)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(5)
    return proc.returncode


def _signal_status(run_dir: Path) -> dict[str, dict[str, Any]]:
    return {n: _read_json(run_dir / f'{n}_status.json') for n in ('setpoint', 'disturbance')}


def _read_json(path: Path) -> dict[str, Any]:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return {}


def run_scenario_run(sc: Scenario, run: RunSpec, out: Path, timeout: float) -> dict[str, Any]:
    """One run: spawn, wait, stop, measure. Raises RuntimeError with the reason if it fails."""
    run_dir = out / run.name
    if (run_dir / 'bag').exists():
        shutil.rmtree(run_dir / 'bag')      # an earlier run's bag, replacing it asked for (--force)
    (run_dir / 'logs').mkdir(parents=True, exist_ok=True)
    for f in ('plant_status.json', 'recorder_status.json', 'setpoint_status.json', 'disturbance_status.json'):
        (run_dir / f).unlink(missing_ok=True)
    params_file = run_dir / 'params.yaml'
    params_file.write_text(yaml.safe_dump(node_parameters(sc, run, run_dir), sort_keys=False))
    children: dict[str, Child] = {}
    t0 = time.monotonic()
    try:
        for name in NODES[:1] + (('relay',) if sc.relay else ()) + NODES[1:]:
            argv = [str(executable(name)), '--ros-args', '-r', f'__ns:={NAMESPACE}', '--params-file', str(params_file)]
            if name == 'controller' and sc.relay:
                argv += ['-r', f'{c.VALVE_COMMAND}:={c.VALVE_COMMAND_RAW}']      # through the lossy relay
            children[name] = Child(name, argv, run_dir / 'logs' / f'{name}.log',
                                   nice=RECORDER_NICE if name == 'recorder' else 0)
        deadline = t0 + timeout
        while time.monotonic() < deadline:
            for child in children.values():
                if not child.alive():
                    raise RuntimeError(f'{child.name} exited early with code {child.proc.returncode}; see {child.log}')
            plant = _read_json(run_dir / 'plant_status.json')
            if plant.get('finished'):
                rec = _read_json(run_dir / 'recorder_status.json').get('counts', {})
                want = expected_counts(sc, plant, _signal_status(run_dir))
                if want is not None and all(rec.get(t, 0) >= n for t, n in want.items()):
                    recorded_after = time.time() - plant.get('start_time_unix', time.time())
                    break
            time.sleep(0.05)
        else:
            plant = _read_json(run_dir / 'plant_status.json')
            rec = _read_json(run_dir / 'recorder_status.json').get('counts', {})
            want = expected_counts(sc, plant, _signal_status(run_dir)) if plant.get('published') else None
            short = ({t: f'{rec.get(t, 0)}/{n}' for t, n in want.items() if rec.get(t, 0) < n} if want is not None
                     else 'no plant status' if not plant.get('published') else 'setpoint/disturbance not finished')
            raise RuntimeError(f'run {run.name!r} did not finish within {timeout:g} s (plant finished: '
                               f'{bool(plant.get("finished"))}; recorded/expected short: {short}); '
                               f'see {run_dir / "logs"}')
    finally:
        codes = {}
        for name in ('plant', 'controller', 'relay', 'setpoint', 'disturbance', 'recorder'):  # recorder last
            if name in children:
                codes[name] = children[name].stop()
    bad = {n: code for n, code in codes.items() if code != 0}
    if bad:
        raise RuntimeError(f'run {run.name!r}: nodes exited with {bad}; see {run_dir / "logs"}')
    wall = time.monotonic() - t0
    params = sc.plant_params(run)
    analysed = analyse(run_dir / 'bag', case=sc.controller_spec(run).case, namespace=NAMESPACE,
                       valve_limit=params.valve_limit, half_stroke=params.half_stroke, plots=run_dir / 'plots',
                       report=run_dir / 'report.md', title=f'{sc.name} / {run.name}', design=sc.design)
    metrics = analysed['metrics']
    plant = _read_json(run_dir / 'plant_status.json')
    doc = {'scenario': sc.name, 'run': run.name, 'mode': sc.mode, 'controller': sc.controller_of(run),
           'load_mass_kg': params.load_mass, 'plant_overrides': {**sc.plant, **run.plant}, 'relay': dict(sc.relay),
           'steps_simulated': plant.get('steps'), 'wall_time_s': wall, 'plant_counts': plant.get('counts'),
           'loop_wall_s': plant.get('run_wall_s'), 'recorded_wall_s': recorded_after,
           'timing': plant.get('timing'), 'bag': str(run_dir / 'bag'), 'report': analysed['report'],
           'plots': analysed['plots'], 'metrics': metrics}
    cli_support.write_json(run_dir / 'metrics.json', doc)
    return doc


def summary_table(docs: list[dict[str, Any]]) -> str:
    """Markdown: one line per step of every run, then one per load event (with a controller column
    when the runs use more than one)."""
    mixed = len({d['controller'] for d in docs}) > 1
    names: tuple[str, ...] = ('run', 'controller', 'M kg') if mixed else ('run', 'M kg')
    lead = [(d['run'], Path(d['controller']).stem, f'{d["load_mass_kg"]:g}') if mixed
            else (d['run'], f'{d["load_mass_kg"]:g}') for d in docs]
    lines = step_table([(cells, d['metrics']['steps']) for cells, d in zip(lead, docs)], names)
    if any(d['metrics']['disturbances'] for d in docs):
        lines += [''] + disturbance_table([(cells, d['metrics']['disturbances']) for cells, d in zip(lead, docs)],
                                          names)
    return '\n'.join(lines)


def design_note(sc: Scenario) -> str:
    """What each controller's own design verification says about the envelope and the load step
    (its YAML's ``design.verification``, or a pressure law's ``design.certificate``), so that a
    step outside the envelope has its reason."""
    notes = [_design_note(load_controller(path)) for path in sc.controllers]
    if len(notes) == 1:
        return notes[0]
    return ' '.join(f'`{Path(path).stem}`: {n}' for path, n in zip(sc.controllers, notes))


def _recovery_text(value: Any) -> str:
    try:
        rec = float(value)          # YAML holds a non-finite value as a string
    except (TypeError, ValueError):
        rec = math.nan
    return (f'load step back within 0.2 mm after {rec:.2f} s at worst' if math.isfinite(rec)
            else 'load step not back within 0.2 mm within the design horizon for every plant')


def _design_note(spec: ControllerSpec) -> str:
    cert = spec.design.certificate
    if cert is not None and 'worst' in cert:
        return (f'Two-loop certificate of this controller (linear, worst case over {cert.get("plants")} plants and '
                f'the transducer gain errors): {"certified" if cert.get("certified") else "NOT certified"}; '
                f'{_recovery_text(cert["worst"].get("load_recovery_s"))}.')
    ver = spec.design.verification
    if ver is None or 'bounds' not in ver:
        return 'The controller file records no design verification.'
    b, w = ver['bounds'], ver.get('worst', {})
    time_ok = 'inside' if b.get('time_ok') else f'outside by up to {100 * b.get("time_worst", math.nan):.2f} % of the step'
    text = (f'Design verification of this controller (linear, worst case over its grid): step responses {time_ok} '
            f'the time-domain envelope; frequency-domain bounds {"met" if b.get("freq_ok") else "not met"}')
    if 'load_recovery_s' in w:
        text += '; ' + _recovery_text(w['load_recovery_s'])
    return text + '. The steps above are the nonlinear plant at one load mass each, discretised at the scenario rate.'


def run_scenario(path: str, out: Path, run_name: str | None = None, timeout: float | None = None,
                 force: bool = False) -> list[dict[str, Any]]:
    """All runs (or one) of a scenario; writes ``summary.json`` and ``report.md`` into ``out``. A
    run folder that holds an earlier run is refused (``FileExistsError``, before anything starts)
    unless ``force``."""
    sc = load_scenario(path)
    runs = [sc.run(run_name)] if run_name else list(sc.runs)
    for r in runs:
        cli_support.refuse_existing(out / r.name, force, 'an earlier run')
    limit = timeout if timeout is not None else 60.0 + 30.0 * sc.duration
    out.mkdir(parents=True, exist_ok=True)
    docs = [run_scenario_run(sc, r, out, limit) for r in runs]
    cli_support.write_json(out / 'summary.json', docs)
    table = summary_table(docs)
    report = [f'# {sc.name}: {sc.description or "SIL run"}', '',
              f'Controller {", ".join(f"`{c}`" for c in sc.controllers)}, {sc.mode}, {sc.rate:g} Hz, '
              f'{sc.duration:g} s per run. '
              'Metrics computed from the recorded bags.', '', table, '', design_note(sc), '']
    for d in docs:
        report.append(f'- `{d["run"]}`: {d["steps_simulated"]} steps in {d["wall_time_s"]:.2f} s wall, bag `{d["bag"]}`, '
                      f'pressures {fmt(d["metrics"].get("pressure_min_pa"), ".0f")}–'
                      f'{fmt(d["metrics"].get("pressure_max_pa"), ".0f")} Pa, |u|max '
                      f'{fmt(d["metrics"].get("u_peak"), ".2f")} V')
    (out / 'report.md').write_text('\n'.join(report) + '\n')
    print(f'{sc.name}: {sc.mode}, controller {", ".join(Path(c).stem for c in sc.controllers)}, {len(docs)} run(s)')
    print(table)
    print(f'(bags, metrics.json and report.md in {out})')
    return docs


def main(argv: Sequence[str] | None = None) -> int:
    ap = cli_support.parser('sil', __doc__,
                            epilog='With --mc-run, exit 1 means the bag differs from the offline run; a run that '
                                   'fails (a node that exits, a timeout) exits 1.')
    what = ap.add_mutually_exclusive_group(required=True)
    what.add_argument('--scenario', help='scenario YAML or a name in config/scenarios')
    what.add_argument('--mc-run', metavar='DIR', help='a pneuservo-mc run folder: replay its --sample over ROS 2 '
                                                      'and compare the bag with the offline run')
    ap.add_argument('--sample', type=cli_support.integer(0), help='with --mc-run: the sample index')
    ap.add_argument('--out', help='output folder (required with --scenario; --mc-run: default DIR/sil_I)')
    ap.add_argument('--run', help='only this run of the scenario')
    cli_support.add_force(ap, 'the run folders OUT/<run> of an earlier run (--mc-run: the replay folder)')
    ap.add_argument('--timeout', type=cli_support.number(0.0, lo_open=True),
                    help='wall-time limit per run, s (default 60 + 30 x duration)')
    args = ap.parse_args(argv)
    if args.scenario and not args.out:
        ap.error('--scenario needs --out')
    if args.mc_run and args.sample is None:
        ap.error('--mc-run needs --sample I')
    return cli_support.run('sil', lambda: _command(args))


def _command(args: argparse.Namespace) -> int:
    if args.mc_run:
        from .mc_sample import run_sample
        doc = run_sample(args.mc_run, args.sample, args.out, args.timeout or 600.0, args.force)
        return cli_support.OK if doc['equal'] else cli_support.NOT_MET
    run_scenario(args.scenario, Path(args.out), args.run, args.timeout, args.force)
    return cli_support.OK


if __name__ == '__main__':
    sys.exit(main())
