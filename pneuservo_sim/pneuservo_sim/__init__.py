"""pneuservo_sim: nonlinear pneumatic servo cylinder, its linearisation and uncertainty sets.

Pure Python (numpy, scipy, numba, python-control); imports neither rclpy nor any ROS message.
"""
from __future__ import annotations

from .errors import ConfigError, ParameterError, SimulationError
from .linear import LinearModel, disturbance_tf, eq13_coefficients, linearize, plant_tf
from .params import ParamRange, PlantConfig, PlantParams, default_config_path, load_plant_config
from .plant import BatchPlant, Plant, PlantState
from .sensor import Potentiometer
from .uncertainty import UncertaintySet, uncertainty_set

__all__ = ['ConfigError', 'ParameterError', 'SimulationError', 'LinearModel', 'disturbance_tf',
           'eq13_coefficients', 'linearize', 'plant_tf', 'ParamRange', 'PlantConfig', 'PlantParams',
           'default_config_path', 'load_plant_config', 'BatchPlant', 'Plant', 'PlantState',
           'Potentiometer', 'UncertaintySet', 'uncertainty_set']
