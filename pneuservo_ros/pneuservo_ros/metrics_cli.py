"""``pneuservo-metrics``: honest metrics and plots from a recorded bag.

``pneuservo-metrics BAG [--scenario FILE | --case CASE [--design FILE]] [--namespace NS] [--topic NAME=TOPIC]
[--json OUT] [--plots DIR] [--report FILE]`` (also ``ros2 run pneuservo_ros metrics``).

BAG is a rosbag2 folder (MCAP or sqlite3, split, compressed) or a bare ``.mcap``, from our recorder
or from ``ros2 bag record``. Only the loop topics are decoded; anything else is listed in the
notes. Exit codes: 0 done, 2 bad input or a bag without the needed topics (the message names
them), never a traceback.
"""
from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from pneuservo_sim.analysis.envelope import Envelope, case_envelope
from pneuservo_sim.analysis.errors import BagError
from pneuservo_sim.analysis.result import MetricsDocument, report_markdown
from pneuservo_sim.analysis.run_metrics import run_metrics
from pneuservo_sim.analysis.signals import RunSignals, read_run
from pneuservo_sim.loop import contract as c

from pneuservo_sim import cli_support

__all__ = ['main', 'analyse', 'write_plots', 'TIME_LABEL']

TIME_LABEL = "time since the run's first message, s"



def analyse(bag: str | Path, *, scenario: str | None = None, case: str | None = None, namespace: str = c.NAMESPACE,
            topics: dict[str, str] | None = None, valve_limit: float | None = None,
            half_stroke: float | None = None, plots: str | Path | None = None,
            report: str | Path | None = None, title: str = '', design: str | None = None) -> MetricsDocument:
    """Read, measure, plot and report one bag; returns the metrics document (README schema).
    ``design`` names the design.yaml of the case's bounds (default: the scenario's, else config/design.yaml)."""
    envelope: Envelope | None = None
    controller = None
    if scenario:
        from pneuservo_sim.loop.scenario import load_scenario
        sc = load_scenario(scenario)
        spec = sc.controller_spec()
        params = sc.plant_params(sc.runs[0])
        case = case or spec.case
        controller = sc.controller
        design = design or sc.design
        valve_limit = valve_limit if valve_limit is not None else params.valve_limit
        half_stroke = half_stroke if half_stroke is not None else params.half_stroke
    if case:
        envelope = case_envelope(case, design)
    sig = read_run(bag, namespace, topics)
    m = run_metrics(sig, valve_limit if valve_limit is not None else 10.0,
                    half_stroke if half_stroke is not None else 0.025, envelope)
    doc: MetricsDocument = {'bag': str(bag), 'controller': controller, 'case': case, 'metrics': m, 'plots': [], 'report': None}
    if plots:
        doc['plots'] = write_plots(sig, m, envelope, Path(plots), title)
    if report:
        Path(report).parent.mkdir(parents=True, exist_ok=True)
        Path(report).write_text(report_markdown(doc, title))
        doc['report'] = str(report)
    return doc


def write_plots(sig: RunSignals, m: dict[str, Any], envelope: Envelope | None, out: Path, title: str = '') -> list[str]:
    """``overview.png`` (position with setpoint and envelope, valve command, pressures, load force)
    and ``step_<i>.png`` for every step; returns the paths."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    out.mkdir(parents=True, exist_ok=True)
    t = sig.since_start(c.JOINT_STATE)
    y = sig.values[c.JOINT_STATE]['position']
    paths = []
    fig, ax = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
    ax[0].plot(t, 1e3 * y, label='position (measured)')
    # the setpoint as the loop holds it, from the first feedback (its value before any setpoint)
    # to the last: one message (a `ros2 topic pub --once`) is a step, not a lone point
    ts, rs = sig.since_start(c.SETPOINT), sig.values[c.SETPOINT]['position']
    ends = [float(min(t[0], ts[0]))], [float(max(t[-1], ts[-1]))]
    ax[0].step(np.concatenate([ends[0], ts, ends[1]]), 1e3 * np.concatenate([[y[0]], rs, [rs[-1]]]), where='post',
               label='setpoint')
    if envelope is not None:
        ends = [s['t_start_s'] for s in m['steps'][1:]] + [float(t[-1]) + 1.0]
        for s, end in zip(m['steps'], ends):
            tt = t[(t >= s['t_start_s']) & (t < end)]
            lo, hi = envelope.around(tt, s['t_start_s'], s['from'], s['to'])
            ax[0].fill_between(tt, 1e3 * lo, 1e3 * hi, color='tab:green', alpha=0.15, lw=0)
    ax[0].set_ylabel('mm')
    ax[0].legend(loc='upper right')
    if c.VALVE_COMMAND in sig.t:
        ax[1].plot(sig.since_start(c.VALVE_COMMAND), sig.values[c.VALVE_COMMAND]['u'])
    for i, key in ((1, c.VALVE_COMMAND), (2, c.PRESSURE_A), (3, c.LOAD_FORCE)):
        if key not in sig.t:
            ax[i].text(0.5, 0.5, f'no messages on {sig.topics.get(key, key)}', transform=ax[i].transAxes,
                       ha='center', va='center', color='0.4')
    ax[1].set_ylabel('valve command V')
    for key, label in ((c.PRESSURE_A, 'P_a'), (c.PRESSURE_B, 'P_b')):
        if key in sig.t:
            ax[2].plot(sig.since_start(key), 1e-5 * sig.values[key]['pressure'], label=label)
    ax[2].set_ylabel('bar (abs)')
    if ax[2].get_legend_handles_labels()[0]:
        ax[2].legend(loc='upper right')
    if c.LOAD_FORCE in sig.t:
        ax[3].step(sig.since_start(c.LOAD_FORCE), sig.values[c.LOAD_FORCE]['force'], where='post')
    ax[3].set_ylabel('load force N')
    ax[3].set_xlabel(TIME_LABEL)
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


def main(argv: Sequence[str] | None = None) -> int:
    ap = cli_support.parser('pneuservo-metrics', __doc__)
    ap.add_argument('bag', help='rosbag2 folder or .mcap file')
    ap.add_argument('--scenario', help='scenario YAML: controller, design case, plant limits')
    ap.add_argument('--case', help="design case for the QFT envelope check (small, wide, or a project's with --design)")
    ap.add_argument('--design', help="design.yaml holding the case's bounds (default: the scenario's, else config/design.yaml)")
    ap.add_argument('--namespace', default=c.NAMESPACE, help=f'namespace of the loop topics (default {c.NAMESPACE})')
    ap.add_argument('--topic', action='append', default=[], metavar='NAME=TOPIC',
                    help=f'full topic name of one signal ({", ".join(c.SIGNALS)})')
    ap.add_argument('--json', metavar='FILE', help='write the metrics JSON here (default: to stdout)')
    ap.add_argument('--plots', help='write PNG plots into this folder')
    ap.add_argument('--report', help='write a markdown report here')
    args = ap.parse_args(argv)
    return cli_support.run('pneuservo-metrics', lambda: _command(args))


def _command(args: argparse.Namespace) -> int:
    topics = {}
    for item in args.topic:
        name, sep, topic = item.partition('=')
        if not sep or not topic:
            raise ValueError(f'--topic {item!r}: expected NAME=TOPIC')
        topics[name] = topic
    try:
        doc = analyse(args.bag, scenario=args.scenario, case=args.case, namespace=args.namespace, topics=topics,
                      plots=args.plots, report=args.report, design=args.design)
    except (BagError, ValueError, OSError) as exc:
        text = str(exc)                    # every message names the bag it is about
        raise ValueError(text if args.bag in text else f'{args.bag}: {text}') from None
    for n in doc['metrics']['notes']:
        print(f'note: {n}', file=sys.stderr)
    if args.json:                  # the document goes to the file; stdout gets one line about it
        cli_support.write_json(args.json, doc)
        m = doc['metrics']
        print(f'{args.bag}: {len(m.get("steps", []))} steps, {len(m.get("disturbances", []))} load events; '
              f'metrics written to {args.json}')
    else:
        print(cli_support.json_text(doc), end='')
    return cli_support.OK


if __name__ == '__main__':
    sys.exit(main())
