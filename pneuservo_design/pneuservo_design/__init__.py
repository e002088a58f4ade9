"""pneuservo_design: robust H-infinity/QFT 2-DOF design of the pneumatic servo loop (offline).

Weights (eqs 16-21), shifted H-infinity synthesis (15, 22), PSO (34-35) under the QFT constraint
(31), prefilter and bounds (27-30), verification against Table 3, controller files. Pure Python
(python-control, slycot, scipy); imports neither rclpy nor any ROS message. What runs in the loop
(the discretised law, controller files, scenarios) is :mod:`pneuservo_sim.loop`, so a node never
loads this package. Names are imported lazily (PEP 562).

Reading the configuration (:mod:`.design_config`, :mod:`.freq`, :mod:`.uncertainty_weight`,
:mod:`.hinf.weights`, :mod:`.tracking.bounds`) loads neither python-control nor scipy.optimize:
the functions that build or fit a system import them on first use. A Monte Carlo run's driver
reads design.yaml for its rows and envelope only, and would otherwise pay for the imports
(``test/unit/design/test_import_cost.py`` holds it).
"""
from __future__ import annotations

from pneuservo_sim.lazy import lazy_getattr

_LAZY = {
    'DesignCase': 'design_config', 'DesignConfig': 'design_config', 'load_design_config': 'design_config',
    'DesignConfigError': 'errors', 'FitError': 'errors', 'SynthesisError': 'errors',
    'design_case': 'hinf.pipeline', 'evaluate_weights': 'hinf.pipeline', 'synthesize': 'hinf.synthesis', 'verify': 'judge.verify',
    'WeightParams': 'hinf.weights', 'control_weight': 'hinf.weights', 'performance_weight': 'hinf.weights',
}
__all__ = sorted(_LAZY)
__getattr__ = lazy_getattr(__name__, _LAZY)
