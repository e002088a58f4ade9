"""Monte Carlo qualification of a controller on the nonlinear plant: the engine.

:mod:`.sampling` draws the samples (a case's box and the nonlinearity ranges of
``config/montecarlo.yaml``; sample ``i`` a function of the seed and ``i`` alone), :mod:`.kernel`
runs a sample's closed loop compiled with streaming metrics, :mod:`.job` holds what the samples
of a run share (no numba: the driver's import), :mod:`.chunk` is one Dask task
(samples ``start .. start + count - 1``), :mod:`.cluster` runs the chunks on a LocalCluster or a
scheduler. Workers import numpy, scipy and numba only; ``distributed`` is imported by
:mod:`.cluster` alone. The judging against the design's specs is ``pneuservo_design.mc_*``.
"""
from __future__ import annotations

from ..lazy import lazy_getattr

_LAZY = {'MonteCarloConfig': 'sampling', 'load_montecarlo_config': 'sampling', 'parse_montecarlo_config': 'sampling',
         'Sampler': 'sampling', 'METRICS': 'job', 'McScenario': 'job', 'Job': 'job', 'ChunkResult': 'chunk',
         'run_chunk': 'chunk', 'run_in_process': 'chunk', 'substeps_for': 'chunk', 'McResult': 'cluster',
         'connect': 'cluster', 'run_on_cluster': 'cluster'}
__all__ = sorted(_LAZY)
__getattr__ = lazy_getattr(__name__, _LAZY)
