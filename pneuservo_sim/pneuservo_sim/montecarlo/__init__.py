"""Monte Carlo qualification of a controller on the nonlinear plant (issue 17; started).

:mod:`.sampling` draws the samples: every uncertain parameter of a case's box and the
nonlinearity ranges of ``config/montecarlo.yaml``, with sample ``i`` a function of the seed and
``i`` alone (not of the number of samples, workers or chunks). numpy and scipy only.
"""
from __future__ import annotations

from ..lazy import lazy_getattr

_LAZY = {'MonteCarloConfig': 'sampling', 'load_montecarlo_config': 'sampling', 'parse_montecarlo_config': 'sampling',
         'Sampler': 'sampling'}
__all__ = sorted(_LAZY)
__getattr__ = lazy_getattr(__name__, _LAZY)
