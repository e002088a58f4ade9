"""``pneuservo-metrics``: honest metrics and plots from a recorded bag.

``pneuservo-metrics BAG [--scenario FILE | --case small|wide] [--namespace NS] [--topic NAME=TOPIC]
[--json OUT] [--plots DIR] [--report FILE]`` (also ``ros2 run pneuservo_ros metrics``).

BAG is a rosbag2 folder (MCAP or sqlite3, split, compressed) or a bare ``.mcap``, from our recorder
or from ``ros2 bag record``. Only the loop topics are decoded; anything else is listed in the
notes. Exit codes: 0 done, 2 bad input or a bag without the needed topics (the message names
them), never a traceback.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from pneuservo_sim.analysis.run_metrics import Envelope, RunSignals, case_envelope, read_run, run_metrics
from pneuservo_sim.analysis.errors import BagError

__all__ = ['main', 'analyse', 'write_plots', 'report_markdown']


def analyse(bag: str | Path, *, scenario: str | None = None, case: str | None = None, namespace: str = '/pneuservo',
            topics: dict[str, str] | None = None, valve_limit: float | None = None,
            half_stroke: float | None = None, plots: str | Path | None = None,
            report: str | Path | None = None, title: str = '') -> dict[str, Any]:
    """Read, measure, plot and report one bag; returns the metrics document (README schema)."""
    envelope: Envelope | None = None
    controller = None
    if scenario:
        from pneuservo_sim.loop.scenario import load_scenario
        sc = load_scenario(scenario)
        spec = sc.controller_spec()
        params = sc.plant_params(sc.runs[0])
        case = case or spec.case
        controller = sc.controller
        valve_limit = valve_limit if valve_limit is not None else params.valve_limit
        half_stroke = half_stroke if half_stroke is not None else params.half_stroke
    if case:
        envelope = case_envelope(case)
    sig = read_run(bag, namespace, topics)
    m = run_metrics(sig, valve_limit if valve_limit is not None else 10.0,
                    half_stroke if half_stroke is not None else 0.025, envelope)
    doc = {'bag': str(bag), 'controller': controller, 'case': case, 'metrics': m, 'plots': [], 'report': None}
    if plots:
        doc['plots'] = write_plots(sig, m, envelope, Path(plots), title)
    if report:
        Path(report).parent.mkdir(parents=True, exist_ok=True)
        Path(report).write_text(report_markdown(doc, title))
        doc['report'] = str(report)
    return doc


def _fmt(v: Any, spec: str, scale: float = 1.0) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return 'n/a'
    return format(scale * v, spec)


def report_markdown(doc: dict[str, Any], title: str = '') -> str:
    """The markdown report of one analysed bag."""
    m = doc['metrics']
    lines = [f'# {title or "Run"}: metrics from `{doc["bag"]}`', '']
    if doc.get('controller'):
        lines.append(f'Controller `{doc["controller"]}`, case `{doc["case"]}`.')
    lines += [f'{m["samples"]} feedback samples over {m["duration_s"]:.3f} s. Decoded: {m["decoded"]}.', '',
              '| step | at s | from→to mm | t_r0-90 s | t_r10-90 s | t_s2% s | OS % | e_ss mm | QFT envelope |',
              '|---|---|---|---|---|---|---|---|---|']
    for i, s in enumerate(m['steps']):
        env = s.get('envelope')
        if env is None:
            e = 'not checked'
        elif env['inside']:
            e = 'inside'
        else:
            e = (f'leaves {env["first_exit_side"]} at +{env["first_exit_s"]:.3f} s; worst '
                 f'{1e3 * env["max_violation_m"]:.3f} mm ({env["max_violation_pct"]:.1f} %) at +'
                 f'{env["max_violation_at_s"]:.3f} s; {100 * env["fraction_outside"]:.1f} % of samples outside')
        lines.append(f'| {i + 1} | {s["t_start_s"]:.3f} | {_fmt(s["from"], ".1f", 1e3)}→{_fmt(s["to"], ".1f", 1e3)} '
                     f'| {_fmt(s["rise_time_s"], ".3f")} | {_fmt(s["rise_time_10_90_s"], ".3f")} '
                     f'| {_fmt(s["settling_time_s"], ".3f")} | {_fmt(s["overshoot_pct"], ".2f")} '
                     f'| {_fmt(s["steady_state_error"], ".3f", 1e3)} | {e} |')
    if m['disturbances']:
        lines += ['', '| load event | at s | F_L N | peak deviation mm | at +s | recovery (2 % band) s |',
                  '|---|---|---|---|---|---|']
        for i, d in enumerate(m['disturbances']):
            lines.append(f'| {i + 1} | {d["t_s"]:.3f} | {d["from_n"]:.1f}→{d["to_n"]:.1f} '
                         f'| {_fmt(d["peak_deviation_m"], ".3f", 1e3)} | {d["peak_at_s"]:.3f} '
                         f'| {_fmt(d["recovery_time_s"], ".3f")} |')
    lines += ['', f'Run: IAE {_fmt(m["iae"], ".4g", 1e3)} mm·s, ISE {_fmt(m["ise"], ".4g", 1e6)} mm²·s, '
              f'ITAE {_fmt(m["itae"], ".4g", 1e3)} mm·s²; |u| peak {_fmt(m.get("u_peak"), ".3f")} V, RMS '
              f'{_fmt(m.get("u_rms"), ".3f")} V, saturated {_fmt(m.get("saturated_fraction"), ".1f", 100)} %; '
              f'pressures {_fmt(m.get("pressure_min_pa"), ".0f")}–{_fmt(m.get("pressure_max_pa"), ".0f")} Pa; '
              f'position {_fmt(m["position_min_m"], ".2f", 1e3)}…{_fmt(m["position_max_m"], ".2f", 1e3)} mm.']
    if m.get('command_periods_expected'):
        lines += ['', f'Commands: {m["commands"]} for {m["command_periods_expected"]} periods, '
                  f'{m["command_periods_missing"]} periods without one '
                  f'({_fmt(m["command_missing_fraction"], ".1f", 100)} %), longest gap '
                  f'{_fmt(m["command_gap_max_s"], ".1f", 1e3)} ms; age on arrival at the recorder p50 '
                  f'{_fmt(m["command_age_p50_s"], ".1f", 1e3)} ms, p99 {_fmt(m["command_age_p99_s"], ".1f", 1e3)} ms, '
                  f'max {_fmt(m["command_age_max_s"], ".1f", 1e3)} ms.']
    if m['missing_topics'] or m['notes']:
        lines += ['', '## Notes', ''] + [f'- missing: `{t}`' for t in m['missing_topics']] + [f'- {n}' for n in m['notes']]
    if doc.get('plots'):
        lines += ['', '## Plots', ''] + [f'![{Path(p).stem}]({Path(p).name})' for p in doc['plots']]
    return '\n'.join(lines) + '\n'


def write_plots(sig: RunSignals, m: dict[str, Any], envelope: Envelope | None, out: Path, title: str = '') -> list[str]:
    """``overview.png`` (position with setpoint and envelope, valve command, pressures, load force)
    and ``step_<i>.png`` for every step; returns the paths."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    out.mkdir(parents=True, exist_ok=True)
    t = sig.t['joint_state']
    y = sig.values['joint_state']['position']
    paths = []
    fig, ax = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
    ax[0].plot(t, 1e3 * y, label='position (measured)')
    ax[0].step(sig.t['setpoint'], 1e3 * sig.values['setpoint']['position'], where='post', label='setpoint')
    if envelope is not None:
        ends = [s['t_start_s'] for s in m['steps'][1:]] + [float(t[-1]) + 1.0]
        for s, end in zip(m['steps'], ends):
            tt = t[(t >= s['t_start_s']) & (t < end)]
            lo, hi = envelope.around(tt, s['t_start_s'], s['from'], s['to'])
            ax[0].fill_between(tt, 1e3 * lo, 1e3 * hi, color='tab:green', alpha=0.15, lw=0)
    ax[0].set_ylabel('mm')
    ax[0].legend(loc='upper right')
    if 'valve_command' in sig.t:
        ax[1].plot(sig.t['valve_command'], sig.values['valve_command']['u'])
    ax[1].set_ylabel('valve command V')
    for key, label in (('chamber_a/pressure', 'P_a'), ('chamber_b/pressure', 'P_b')):
        if key in sig.t:
            ax[2].plot(sig.t[key], 1e-5 * sig.values[key]['pressure'], label=label)
    ax[2].set_ylabel('bar (abs)')
    if ax[2].get_legend_handles_labels()[0]:
        ax[2].legend(loc='upper right')
    if 'load_force' in sig.t:
        ax[3].step(sig.t['load_force'], sig.values['load_force']['force'], where='post')
    ax[3].set_ylabel('load force N')
    ax[3].set_xlabel('time s')
    fig.suptitle(title or 'run overview')
    fig.tight_layout()
    p = out / 'overview.png'
    fig.savefig(p, dpi=90)
    plt.close(fig)
    paths.append(str(p))
    for i, s in enumerate(m['steps']):
        nxt = m['steps'][i + 1]['t_start_s'] if i + 1 < len(m['steps']) else t[-1]
        sel = (t >= s['t_start_s'] - 0.05) & (t <= nxt)
        fig, a = plt.subplots(figsize=(7, 4))
        a.plot(t[sel] - s['t_start_s'], 1e3 * y[sel], label='position')
        a.axhline(1e3 * s['to'], color='k', lw=0.8, ls='--', label='setpoint')
        if envelope is not None:
            tt = t[sel & (t >= s['t_start_s'])]
            lo, hi = envelope.around(tt, s['t_start_s'], s['from'], s['to'])
            a.fill_between(tt - s['t_start_s'], 1e3 * lo, 1e3 * hi, color='tab:green', alpha=0.2, lw=0,
                           label=f'QFT envelope ({envelope.case})')
        a.set_xlabel('time since the step s')
        a.set_ylabel('mm')
        a.set_title(f'step {i + 1}: {1e3 * s["from"]:.1f} → {1e3 * s["to"]:.1f} mm')
        a.legend(loc='lower right')
        fig.tight_layout()
        p = out / f'step_{i + 1}.png'
        fig.savefig(p, dpi=90)
        plt.close(fig)
        paths.append(str(p))
    return paths


def _json_default(o: Any) -> Any:
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    raise TypeError(type(o).__name__)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='pneuservo-metrics', description=__doc__.splitlines()[0])
    ap.add_argument('bag', help='rosbag2 folder or .mcap file')
    ap.add_argument('--scenario', help='scenario YAML: controller, design case, plant limits')
    ap.add_argument('--case', choices=('small', 'wide'), help='design case for the QFT envelope check')
    ap.add_argument('--namespace', default='/pneuservo', help='namespace of the loop topics (default /pneuservo)')
    ap.add_argument('--topic', action='append', default=[], metavar='NAME=TOPIC',
                    help='full topic name of one signal (joint_state, setpoint, valve_command, load_force, '
                    'chamber_a/pressure, chamber_b/pressure)')
    ap.add_argument('--json', help='write the metrics JSON here')
    ap.add_argument('--plots', help='write PNG plots into this folder')
    ap.add_argument('--report', help='write a markdown report here')
    args = ap.parse_args(argv)
    try:
        topics = {}
        for item in args.topic:
            name, sep, topic = item.partition('=')
            if not sep or not topic:
                raise ValueError(f'--topic {item!r}: expected NAME=TOPIC')
            topics[name] = topic
        doc = analyse(args.bag, scenario=args.scenario, case=args.case, namespace=args.namespace, topics=topics,
                      plots=args.plots, report=args.report)
    except (BagError, ValueError, OSError) as exc:
        print(f'pneuservo-metrics: error: {exc}', file=sys.stderr)
        return 2
    text = json.dumps(doc, indent=2, default=_json_default)
    if args.json:
        Path(args.json).write_text(text)
    for n in doc['metrics']['notes']:
        print(f'note: {n}', file=sys.stderr)
    print(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
