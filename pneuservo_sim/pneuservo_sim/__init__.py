"""pneuservo_sim: the pneumatic servo loop without ROS and without synthesis.

Three zones, none of which imports rclpy:

* this package's modules: the cylinder (eqs 1-11: :mod:`.model`, :mod:`.plant`), its parameters
  (Table 1: :mod:`.params`), sensor, profiles and uncertainty sets; :mod:`.linear` (eqs 13-14)
  is the one that needs python-control and is only loaded when asked for;
* :mod:`.loop`: what runs in the loop (control law, controller files, scenarios, the lockstep
  cores of plant and controller, real-time pacing, the offline closed loop) -- numpy and scipy;
* :mod:`.analysis`: what reads a run afterwards (bag reader and writer, step/run/disturbance
  metrics, the tracking-envelope check) -- numpy, rosbags and mcap.

Names are imported lazily (PEP 562, as python-control does for its optional parts), so
``import pneuservo_sim.plant`` loads neither python-control nor slycot.
"""
from __future__ import annotations

from .lazy import lazy_getattr

_LAZY = {
    'ConfigError': 'errors', 'ParameterError': 'errors', 'SimulationError': 'errors',
    'LinearModel': 'linear', 'disturbance_tf': 'linear', 'eq13_coefficients': 'linear', 'linearize': 'linear',
    'plant_tf': 'linear',
    'ParamRange': 'params', 'PlantConfig': 'plant_config', 'PlantParams': 'params',
    'default_config_path': 'plant_config', 'load_plant_config': 'plant_config',
    'BatchPlant': 'plant', 'Plant': 'plant', 'PlantState': 'plant',
    'Potentiometer': 'sensor', 'UncertaintySet': 'uncertainty', 'uncertainty_set': 'uncertainty',
}
__all__ = sorted(_LAZY)
__getattr__ = lazy_getattr(__name__, _LAZY)
