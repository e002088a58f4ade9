"""pneuservo_design: robust H-infinity/QFT 2-DOF position control of a pneumatic servo.

Pure Python (python-control, slycot, scipy); imports neither rclpy nor any ROS message.
"""
from __future__ import annotations

from .closed_loop import ClosedLoopResult, simulate, step_summary
from .controller_io import ControllerSpec, TransferFunctionSpec, load_controller
from .discrete import DiscreteSS, TwoDofLaw, residualize_fast_poles, tustin
from .design_config import DesignCase, DesignConfig, load_design_config
from .errors import (ControllerConfigError, DesignConfigError, DiscretisationError, FitError, MetricsError,
                     SynthesisError)
from .metrics import StepMetrics, control_effort, step_metrics, tracking_errors
from .pipeline import design_case, evaluate_weights
from .synthesis import synthesize
from .verify import verify
from .weights import WeightParams, control_weight, performance_weight

__all__ = ['ClosedLoopResult', 'simulate', 'step_summary', 'ControllerSpec', 'TransferFunctionSpec',
           'load_controller', 'DiscreteSS', 'TwoDofLaw', 'residualize_fast_poles', 'tustin',
           'ControllerConfigError', 'DiscretisationError', 'MetricsError', 'StepMetrics', 'control_effort',
           'step_metrics', 'tracking_errors', 'DesignCase', 'DesignConfig', 'load_design_config', 'DesignConfigError',
           'FitError', 'SynthesisError', 'design_case', 'evaluate_weights', 'synthesize', 'verify', 'WeightParams',
           'control_weight', 'performance_weight']
