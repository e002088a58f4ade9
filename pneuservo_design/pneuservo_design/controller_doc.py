"""Controller files as the design writes them: the YAML document (K, F, the W_m that certifies
robust stability, the verification, provenance), its atomic write, and how two designs rank."""
from __future__ import annotations

import datetime
import math
import platform
from collections.abc import Mapping, Sequence
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING, Any

import control
import numpy as np
import yaml
from pneuservo_sim.files import write_atomic

from .timeresp import STEADY_ERROR_FLOOR_M

if TYPE_CHECKING:
    from .hinf.pipeline import DesignResult

__all__ = ['design_score', 'tf_coeffs', 'controller_document', 'monic', 'certificate_doc', 'verification_doc',
           'write_controller']


def design_score(row: Mapping[str, Any]) -> tuple[int, int, int, int, float]:
    """Rank of a trade-off row (higher is better): robust stability certified, then the number of
    Table 3 rows met or beaten, then the load step recovered in time, then the bounds met (0-2),
    then how far outside them it is (dB outside / 20 + 10 x fraction of the step outside)."""
    ver = row.get('verification') or {}
    worst = row['worst']
    goal = (ver.get('load_step') or {}).get('recovery_goal_s', math.inf)
    load_ok = int(worst.get('load_recovery_s', math.inf) <= goal
                  and worst.get('load_steady_error_m', 1.0) <= STEADY_ERROR_FLOOR_M)
    b = row['bounds']
    outside = max(b.get('freq_worst_db', 0.0), 0.0) / 20.0 + 10.0 * max(b.get('time_worst', 0.0), 0.0)
    return (int(bool(row.get('robust_stability', {}).get('certified', False))), sum(bool(v) for v in row['beats'].values()),
            load_ok, int(b['freq_ok']) + int(b['time_ok']), -outside)


def tf_coeffs(tf: control.TransferFunction) -> dict[str, list[float]]:
    """Numerator and denominator of a SISO transfer function, 10 significant digits."""
    return {'num': [float(f'{c:.10g}') for c in np.real(tf.num[0][0])],
            'den': [float(f'{c:.10g}') for c in np.real(tf.den[0][0])]}


def controller_document(result: DesignResult, sensor_gain: float,
                        adopted: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The controller YAML content: ``case``, ``sensor_gain``, ``K``, ``F`` plus design provenance.

    ``adopted`` (a row of :func:`refined_candidates`) replaces K, F and the verification by the
    refined ones; weights, gamma and provenance stay those of the synthesis it started from.
    """
    c = result.candidate
    k = monic(tf_coeffs(c.k) if adopted is None else adopted['K'])
    versions = {}
    for pkg in ('control', 'slycot', 'scipy', 'numpy'):
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:   # pragma: no cover
            versions[pkg] = 'unknown'
    v = result.verification if adopted is None else adopted['verification']
    src_k = f'pneuservo-design synthesize (H-infinity, reduced from order {c.k_full.nstates})'
    src_f = 'pneuservo-design prefilter fit (QFT tracking bounds, both domains)'
    if adopted is not None:
        src_k += f', then {adopted["label"]} (refine.py)'
        src_f += f', then {adopted["label"]}'
    return {
        'case': result.case, 'sensor_gain': float(sensor_gain), 'K': k,
        'F': tf_coeffs(result.prefilter.tf) if adopted is None else dict(adopted['F']),
        'source': {'K': src_k, 'F': src_f},
        'design': {
            'weights': c.weights.as_dict(), 'gamma': c.gamma, 'cost': c.cost,
            'wm': certificate_doc(v),
            'provenance': {'seed': result.seed, 'pso_method': result.method, 'swarm': result.swarm,
                           'iterations': result.iterations, 'evaluations': result.pso.evaluations,
                           'date': datetime.date.today().isoformat(), 'python': platform.python_version(),
                           'packages': versions},
            'verification': verification_doc(v),
        },
    }


def monic(k: Mapping[str, Sequence[float]]) -> dict[str, list[float]]:
    """``{num, den}`` scaled so that the denominator's leading coefficient is 1."""
    lead = k['den'][0]
    return {'num': [v / lead for v in k['num']], 'den': [v / lead for v in k['den']]}


def certificate_doc(v: Mapping[str, Any]) -> dict[str, Any]:
    """The W_m a verification ``v`` certified with, as the controller file carries it."""
    wm = v['robust_stability']['wm']
    return {'num': wm['num'], 'den': wm['den'], 'certificate': wm['certificate']}


def verification_doc(v: Mapping[str, Any]) -> dict[str, Any]:
    """The part of a verification ``v`` the controller file records."""
    rs = v['robust_stability']
    return {'nominal': v['nominal'], 'worst': v['worst'], 'bounds': v['bounds'],
            'robust_stability': {'wm_t_inf': rs['wm_t_inf'], 'certified': rs['certified']}}


def write_controller(path: str | Path, doc: dict[str, Any], header: str | None = None) -> Path:
    """Write a controller YAML atomically (temp file + rename: a failed write keeps the old file),
    under ``header`` (comment lines; default the H-infinity design's)."""
    header = header or ('# Synthesised by pneuservo-design (H-infinity/QFT). Loop convention as in paper_small.yaml:\n'
              '# L = K_P K G_p, y/r = F T. Re-run: make design (pneuservo-design synthesize --case ' + doc['case']
              + ' --refine ..., then pneuservo-design refine; the exact steps: source below)\n')
    return write_atomic(path, header + yaml.safe_dump(_plain(doc), sort_keys=False, default_flow_style=None,
                                                      width=110))


def _plain(o: Any) -> Any:
    if isinstance(o, dict):
        return {str(k): _plain(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_plain(v) for v in o]
    if isinstance(o, (np.floating, float)):
        f = float(o)
        return f if math.isfinite(f) else str(f)
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, np.bool_):
        return bool(o)
    return o
