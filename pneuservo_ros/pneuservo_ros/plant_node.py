"""``plant`` node: the nonlinear cylinder of pneuservo_sim, stepped at a fixed rate (real time).

Subscribes ``valve_command`` (std_msgs/Float64, V; held between messages) and ``load_force``
(geometry_msgs/WrenchStamped, force.x in N). Publishes ``joint_state`` (sensor_msgs/JointState:
measured position m, velocity m/s, pneumatic force N) and ``chamber_a/pressure``,
``chamber_b/pressure`` (sensor_msgs/FluidPressure, Pa absolute).
"""
from __future__ import annotations

import math

import rclpy
from geometry_msgs.msg import WrenchStamped
from pneuservo_sim.errors import ParameterError
from pneuservo_sim.params import PlantParams, load_plant_config
from pneuservo_sim.plant import Plant
from pneuservo_sim.sensor import Potentiometer
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64

__all__ = ['PlantNode', 'main']


def _float_desc(text: str, lo: float, hi: float) -> ParameterDescriptor:
    return ParameterDescriptor(description=text, floating_point_range=[FloatingPointRange(from_value=lo, to_value=hi)])


class PlantNode(Node):
    """Thin wrapper: parameters -> :class:`pneuservo_sim.plant.Plant`; timer -> ``step()`` -> messages."""

    def __init__(self) -> None:
        super().__init__('plant')
        self.declare_parameter('plant_config', '', ParameterDescriptor(
            description='plant YAML (empty: config/plant.yaml of the install)', read_only=True))
        self.declare_parameter('rate', 1000.0, _float_desc('step rate, Hz', 1.0, 10000.0))
        self.declare_parameter('substeps', 10, ParameterDescriptor(
            description='RK4 sub-steps per period', integer_range=[IntegerRange(from_value=1, to_value=1000)]))
        self.declare_parameter('load_mass', 0.0, _float_desc('load mass override, kg (0: config nominal)', 0.0, 1000.0))
        self.declare_parameter('joint_name', 'piston', ParameterDescriptor(description='JointState joint name',
                                                                          read_only=True))
        path = self.get_parameter('plant_config').value or None
        self._cfg = load_plant_config(path)
        self._build_plant(self.get_parameter('load_mass').value)
        self._u = 0.0
        self._fl = 0.0
        self.add_on_set_parameters_callback(self._on_params)
        self._pub_js = self.create_publisher(JointState, 'joint_state', 10)
        self._pub_pa = self.create_publisher(FluidPressure, 'chamber_a/pressure', 10)
        self._pub_pb = self.create_publisher(FluidPressure, 'chamber_b/pressure', 10)
        self.create_subscription(Float64, 'valve_command', self._on_command, 10)
        self.create_subscription(WrenchStamped, 'load_force', self._on_force, 10)
        # fixed at start-up (updates are refused), so the tick reads plain attributes
        self._dt = 1.0 / self.get_parameter('rate').value
        self._joint = [self.get_parameter('joint_name').value]
        self._timer = self.create_timer(self._dt, self._tick)

    def _build_plant(self, load_mass: float) -> None:
        params = self._plant_params(load_mass)
        self._plant = Plant(params, substeps=self.get_parameter('substeps').value)
        self._sensor = Potentiometer.from_params(params)

    def _plant_params(self, load_mass: float) -> PlantParams:
        """Nominal parameters with ``load_mass`` (0 keeps the config's); ParameterError if invalid."""
        if not math.isfinite(load_mass):
            raise ParameterError(f'load_mass: expected a finite mass in kg, got {load_mass!r}')
        return self._cfg.nominal if load_mass == 0.0 else self._cfg.nominal.replace(load_mass=load_mass)

    def _on_params(self, params: list[Parameter]) -> SetParametersResult:
        new = None
        for p in params:
            if p.name == 'load_mass':
                try:
                    new = self._plant_params(p.value)
                except ParameterError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
            elif p.name in ('rate', 'substeps'):
                return SetParametersResult(successful=False, reason=f'{p.name} is fixed at start-up')
        if new is not None:
            self._plant.set_params(new)   # takes effect from the next step, state kept
        return SetParametersResult(successful=True)

    def _on_command(self, msg: Float64) -> None:
        if math.isfinite(msg.data):
            self._u = msg.data

    def _on_force(self, msg: WrenchStamped) -> None:
        if math.isfinite(msg.wrench.force.x):
            self._fl = msg.wrench.force.x

    def _tick(self) -> None:
        s = self._plant.step(self._u, self._fl, self._dt)
        stamp = self.get_clock().now().to_msg()
        js = JointState()
        js.header.stamp = stamp
        js.name = self._joint
        js.position = [self._sensor.measure_position(s.position)]
        js.velocity = [s.velocity]
        js.effort = [s.force]
        self._pub_js.publish(js)
        for pub, value, frame in ((self._pub_pa, s.pressure_a, 'chamber_a'), (self._pub_pb, s.pressure_b, 'chamber_b')):
            m = FluidPressure()
            m.header.stamp = stamp
            m.header.frame_id = frame
            m.fluid_pressure = value
            pub.publish(m)


def main(args: list[str] | None = None) -> None:
    rclpy.init(args=args)
    node = None
    try:
        node = PlantNode()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
