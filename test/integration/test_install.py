"""The colcon install is right for ``ros2 run``: package prefix, executable, clean start and stop."""
from __future__ import annotations

import os
import signal
from pathlib import Path

from pneuservo_sim.loop import contract as c

from .procs import ROOT, call_service, spin_until


def test_ament_index_resolves_the_packages():
    from ament_index_python.packages import get_package_prefix, get_package_share_directory
    for pkg in ('pneuservo_sim', 'pneuservo_design', 'pneuservo_ros'):
        prefix = Path(get_package_prefix(pkg))
        assert prefix == ROOT / 'install' / pkg
        assert (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / pkg).is_file()
    plant = Path(get_package_prefix('pneuservo_ros')) / 'lib' / 'pneuservo_ros' / 'plant'
    assert plant.is_file() and os.access(plant, os.X_OK)
    share = Path(get_package_share_directory('pneuservo_sim'))
    assert (share / 'config' / 'controllers' / 'paper_small.yaml').is_file()
    assert (Path(get_package_share_directory('pneuservo_design')) / 'config' / 'design.yaml').is_file()
    for node in ('plant', 'controller', 'setpoint', 'disturbance', 'recorder', 'player', 'relay'):
        assert (Path(get_package_share_directory('pneuservo_ros')) / 'config' / f'{node}_node.yaml').is_file()


def test_plant_node_publishes_and_stops_on_sigint(ros_context, spawn):
    from ament_index_python.packages import get_package_prefix
    from rclpy.node import Node
    from sensor_msgs.msg import FluidPressure, JointState

    exe = Path(get_package_prefix('pneuservo_ros')) / 'lib' / 'pneuservo_ros' / 'plant'
    params = ROOT / 'config' / 'plant_node.yaml'
    proc = spawn(str(exe), '--ros-args', '--params-file', str(params), '-p', 'rate:=200.0', '-p', 'mode:=realtime')
    node = Node('probe', context=ros_context)
    got: dict[str, list] = {'js': [], 'pa': []}
    node.create_subscription(JointState, c.JOINT_STATE, got['js'].append, 10)
    node.create_subscription(FluidPressure, c.PRESSURE_A, got['pa'].append, 10)
    cmd = node.create_publisher(JointState, c.VALVE_COMMAND, 10)
    from rclpy.executors import SingleThreadedExecutor
    ex = SingleThreadedExecutor(context=ros_context)
    ex.add_node(node)

    try:
        assert spin_until(ex, lambda: len(got['js']) >= 5 and got['pa'], 30.0), proc.output()
        js = got['js'][-1]
        assert js.name == ['piston'] and abs(js.position[0]) < 1e-9
        # a transducer reading of 3 bar (plant.yaml: 1 kPa noise std, 244 Pa counts): within 5 sigma
        # and a count, its noise stated as the message's variance
        pa = got['pa'][-1]
        assert abs(pa.fluid_pressure - 3.0e5) < 5 * 1e3 + 245.0 and pa.variance == 1e3 ** 2
        # a positive valve command moves the piston towards +y
        n0 = len(got['js'])
        assert spin_until(ex, lambda: (cmd.publish(JointState(name=['valve'], effort=[1.0])) or True) and len(got['js']) > n0 + 40
                        and got['js'][-1].position[0] > 1e-4, 20.0), proc.output()
        assert got['js'][-1].position[0] <= 0.025
    finally:
        ex.shutdown()
        node.destroy_node()
    os.killpg(proc.proc.pid, signal.SIGINT)
    assert proc.proc.wait(15) == 0, proc.output()
    assert 'Traceback' not in proc.output()


def test_plant_node_refuses_invalid_load_mass_and_keeps_running(ros_context, spawn):
    from ament_index_python.packages import get_package_prefix
    from rcl_interfaces.msg import Parameter as ParamMsg
    from rcl_interfaces.msg import ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    exe = Path(get_package_prefix('pneuservo_ros')) / 'lib' / 'pneuservo_ros' / 'plant'
    proc = spawn(str(exe), '--ros-args', '-p', 'rate:=100.0')
    node = Node('probe_params', context=ros_context)
    ex = SingleThreadedExecutor(context=ros_context)
    ex.add_node(node)
    try:
        def set_mass(v: float):
            req = SetParameters.Request(parameters=[ParamMsg(name='load_mass', value=ParameterValue(
                type=ParameterType.PARAMETER_DOUBLE, double_value=v))])
            return call_service(node, ex, SetParameters, '/plant/set_parameters', req).results[0]

        for bad, word in ((-1.0, 'range'), (5000.0, 'range'), (float('nan'), 'nan')):
            r = set_mass(bad)
            assert not r.successful and r.reason, (bad, r)
            assert word in r.reason, r.reason
        assert set_mass(2.5).successful
        assert proc.proc.poll() is None
    finally:
        ex.shutdown()
        node.destroy_node()
    assert proc.stop() == 0, proc.output()
