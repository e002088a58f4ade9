"""pneuservo_design: robust H-infinity/QFT 2-DOF position control of a pneumatic servo.

Pure Python (python-control, slycot, scipy); imports neither rclpy nor any ROS message.
"""
from __future__ import annotations

from .closed_loop import ClosedLoopResult, simulate, step_summary
from .controller_io import ControllerSpec, TransferFunctionSpec, load_controller
from .discrete import DiscreteSS, TwoDofLaw, residualize_fast_poles, tustin
from .errors import ControllerConfigError, DiscretisationError, MetricsError
from .metrics import StepMetrics, control_effort, step_metrics, tracking_errors

__all__ = ['ClosedLoopResult', 'simulate', 'step_summary', 'ControllerSpec', 'TransferFunctionSpec',
           'load_controller', 'DiscreteSS', 'TwoDofLaw', 'residualize_fast_poles', 'tustin',
           'ControllerConfigError', 'DiscretisationError', 'MetricsError', 'StepMetrics', 'control_effort',
           'step_metrics', 'tracking_errors']
