"""The runtime processes import only what they run: no synthesis stack, no plotting, no progress
bars in a node; no rclpy in the loop and analysis libraries. Checked in a fresh interpreter per
module, after importing it, through ``sys.modules``."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

DESIGN_STACK = {'slycot', 'control', 'matplotlib', 'tqdm', 'pneuservo_design'}
NODES = ['plant_node', 'controller_node', 'setpoint_node', 'disturbance_node', 'player_node', 'recorder_node',
         'relay_node']


def _loaded(module: str) -> set[str]:
    code = (f'import importlib, json, sys; importlib.import_module({module!r}); '
            'print(json.dumps(sorted({m.split(".")[0] for m in sys.modules})))')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120, check=True)
    return set(json.loads(out.stdout.strip().splitlines()[-1]))


@pytest.mark.parametrize('node', NODES)
def test_a_node_module_loads_no_design_stack(node):
    loaded = _loaded(f'pneuservo_ros.{node}')
    assert 'rclpy' in loaded                          # the check sees what the module pulls in
    assert not loaded & DESIGN_STACK, sorted(loaded & DESIGN_STACK)


@pytest.mark.parametrize('module', ['pneuservo_sim.loop.closed_loop', 'pneuservo_sim.loop.scenario',
                                    'pneuservo_sim.analysis.run_metrics', 'pneuservo_sim.analysis.writer',
                                    'pneuservo_sim.loop.contract'])
def test_the_loop_and_analysis_libraries_load_neither_rclpy_nor_the_design_stack(module):
    loaded = _loaded(module)
    assert module.split('.')[0] in loaded          # the check sees what the module pulls in
    assert not loaded & (DESIGN_STACK | {'rclpy'}), sorted(loaded & (DESIGN_STACK | {'rclpy'}))


def test_the_linearisation_loads_python_control_when_a_system_is_built():
    import pneuservo_sim
    assert pneuservo_sim.plant_tf.__module__ == 'pneuservo_sim.linear'
    assert 'control' not in _loaded('pneuservo_sim.linear')
    code = ('import json, sys; from pneuservo_sim.linear import plant_tf; from pneuservo_sim.params import PlantParams; '
            'plant_tf(PlantParams()); print(json.dumps(sorted({m.split(".")[0] for m in sys.modules})))')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120, check=True)
    assert 'control' in json.loads(out.stdout.strip().splitlines()[-1])


def test_package_names_load_only_their_own_module():
    """``pneuservo_sim.Plant`` (PEP 562 lazy attribute) loads the plant, not the linearisation."""
    code = ('import json, sys, pneuservo_sim, pneuservo_design; pneuservo_sim.Plant; pneuservo_sim.load_plant_config; '
            'print(json.dumps(sorted({m.split(".")[0] for m in sys.modules})))')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120, check=True)
    loaded = set(json.loads(out.stdout.strip().splitlines()[-1]))
    assert 'pneuservo_sim' in loaded and not loaded & {'control', 'slycot'}
