"""The typed result: a real analysis fills exactly the keys the types declare, and the README's JSON
schema names exactly those keys."""
from __future__ import annotations

import re
import typing

import numpy as np

from ....conftest import ROOT
from .test_run_metrics import analyse, write_bag


def _keys(td: type) -> set[str]:
    return set(typing.get_type_hints(td))


def _document_keys() -> set[str]:
    from pneuservo_sim.analysis import result as r
    return set().union(*(_keys(t) for t in (r.MetricsDocument, r.RunMetrics, r.Step, r.EnvelopeCheck, r.Disturbance)))


def test_an_analysis_fills_only_declared_keys_and_every_run_key(tmp_path):
    from pneuservo_sim.analysis import result as r
    t = np.arange(4000) * 1e-3
    r_ = np.where(t >= 0.5, 0.01, 0.0)
    y = np.where(t >= 0.5, 0.01 * (1 - np.exp(-(t - 0.5) / 0.1)), 0.0)
    f = np.where(t >= 2.0, 100.0, 0.0)
    m = analyse(write_bag(tmp_path / 'b', t, y, r_, f), case='small')['metrics']
    # every key but those of the topics this bag lacks (valve_command, the pressures)
    need_u = {'u_peak', 'u_rms', 'saturated_fraction', 'commands', 'command_periods_expected',
              'command_periods_missing', 'command_missing_fraction', 'command_gap_max_s', 'command_age_p50_s',
              'command_age_p99_s', 'command_age_max_s', 'pressure_min_pa', 'pressure_max_pa',
              'state_periods_missing', 'degraded'}
    assert set(m) == _keys(r.RunMetrics) - need_u
    assert m['steps'] and all(set(s) <= _keys(r.Step) for s in m['steps'])
    assert all(set(s['envelope']) <= _keys(r.EnvelopeCheck) for s in m['steps'])
    assert m['disturbances'] and all(set(d) == _keys(r.Disturbance) for d in m['disturbances'])


def test_the_docs_json_schema_names_exactly_the_declared_keys():
    text = (ROOT / 'docs' / 'metrics.md').read_text()
    block = text.split('JSON (`--json`', 1)[1].split('```text', 1)[1].split('```', 1)[0]
    named = set(re.findall(r'"([a-z_0-9]+)"', block))
    values = {'small', 'wide', 'above', 'below', 'bulk', 'per_message', 'wall', 'simulated'}   # values, not keys
    assert named - values == _document_keys()
