"""A Monte Carlo run's driver builds its job without the synthesis stack, numba or scipy.signal
(each import would be paid by every run: python-control ~1.5 s, scipy.signal ~1 s, numba ~0.4 s),
and a worker runs a chunk without python-control or scipy.signal. Checked in a fresh interpreter
through ``sys.modules``."""
from __future__ import annotations

import json
import subprocess
import sys

HEAVY = {'control', 'slycot', 'matplotlib', 'numba', 'scipy.signal', 'scipy.optimize'}


def _loaded(code: str) -> set[str]:
    code += '; import json, sys; print(json.dumps(sorted(sys.modules)))'
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=180, check=True)
    return set(json.loads(out.stdout.strip().splitlines()[-1]))


def test_the_driver_builds_a_job_and_its_rows_without_the_heavy_imports():
    loaded = _loaded('from pneuservo_design.montecarlo.job import build_job, case_rows; '
                     "job, design = build_job('small', seed=0); rows = case_rows(design, job); "
                     'assert rows and len(job.envelope[0]) == job.scenario.n_load; job.sampler().indices(600, 75)')
    assert 'pneuservo_design.design_config' in loaded        # the check sees what was loaded
    assert not loaded & HEAVY, sorted(loaded & HEAVY)


def test_a_worker_runs_a_chunk_without_python_control_or_scipy_signal():
    loaded = _loaded('from pneuservo_design.montecarlo.job import build_job; '
                     'from pneuservo_sim.montecarlo.chunk import run_chunk; '
                     "r = run_chunk(build_job('small', seed=0)[0], 0, 2); assert r.count == 2")
    assert 'numba' in loaded
    assert not loaded & {'control', 'slycot', 'matplotlib', 'scipy.signal'}, sorted(loaded & {'control', 'scipy.signal'})
