"""The pneuservo loop on a real ROS 2 Jazzy install: plant, controller, setpoint, disturbance and,
with ``record:=true``, the recorder.

    ros2 launch pneuservo_ros pneuservo.launch.py                      # real time at 1 kHz until Ctrl-C
    ros2 launch pneuservo_ros pneuservo.launch.py duration:=6.0 record:=true bag:=run1
    ros2 launch pneuservo_ros pneuservo.launch.py mode:=lockstep controller:=small duration:=5.0 record:=true
    ros2 launch pneuservo_ros pneuservo.launch.py setpoint:=external   # the setpoint is yours: ros2 topic pub

The arguments are those of a scenario (config/scenarios/*.yaml): mode, rate, controller, namespace,
the setpoint and disturbance profiles, duration. With ``setpoint:=external`` no setpoint node
runs: the controller takes the latest setpoint any node publishes (``ros2 topic pub``, rqt,
Foxglove; ``setpoint_source: latest``) and holds the piston where it is until the first one.
Each node starts from its parameter file in
share/pneuservo_ros/config and gets these on top, the way ``sil`` sets them: in lockstep every
node uses simulated time (``/clock`` from the plant); in real time the plant's clock starts once
the controller is connected and the profiles start at the plant's first state.

With a ``duration`` the launch ends by itself: the plant stops stepping, lingers 0.5 s so that its
last messages reach the recorder, and exits 0 (``exit_after_duration``); its exit shuts the launch
down, which stops the other nodes with SIGINT, the recorder closing its bag.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, RegisterEventHandler
from launch.conditions import IfCondition
from launch.event_handlers import OnProcessExit
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution, PythonExpression
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue
from launch_ros.substitutions import FindPackageShare

MODES = ('lockstep', 'realtime')
SETPOINTS = ('profile', 'external')
# (name, default, description) of every launch argument
ARGUMENTS = (
    ('mode', 'realtime', 'lockstep: the plant owns /clock; realtime: wall clock at rate'),
    ('rate', '1000.0', 'control and step rate, Hz'),
    ('signal_rate', '100.0', 'real time: setpoint and load-force sample rate, Hz (lockstep: rate)'),
    ('controller', 'wide', 'controller YAML: a name in config/controllers or a path'),
    ('namespace', 'pneuservo', 'namespace of the loop'),
    ('setpoint', 'profile', 'profile: the setpoint node plays setpoint_profile; external: no setpoint node, the '
                            'controller takes the latest setpoint published by anyone (e.g. ros2 topic pub)'),
    ('setpoint_profile', '{type: steps, times: [1.0, 3.0], values: [0.01, -0.01]}', 'setpoint profile (YAML mapping, m)'),
    ('disturbance_profile', '{type: constant, value: 0.0}', 'load-force profile (YAML mapping, N)'),
    ('duration', '0.0', 'simulated seconds, then the plant stops stepping (0: no end)'),
    ('plant_config', '', "the cylinder's plant.yaml, e.g. a project's (empty: the installed config/plant.yaml)"),
    ('load_mass', '0.0', 'load mass, kg (0: plant.yaml nominal)'),
    ('clock_every', '10', 'lockstep: /clock every this many periods (the signal nodes lead by twice that)'),
    ('record', 'false', 'also start the recorder'),
    ('bag', 'pneuservo_run', 'bag folder the recorder creates'),
)


def generate_launch_description() -> LaunchDescription:
    mode = LaunchConfiguration('mode')
    rate = LaunchConfiguration('rate')
    namespace = LaunchConfiguration('namespace')
    duration = LaunchConfiguration('duration')
    lockstep = PythonExpression(["'", mode, "' == 'lockstep'"])
    start_on = PythonExpression(["'now' if '", mode, "' == 'lockstep' else 'joint_state'"])
    config = PathJoinSubstitution([FindPackageShare('pneuservo_ros'), 'config'])

    def node_file(name: str) -> PathJoinSubstitution:
        return PathJoinSubstitution([config, f'{name}_node.yaml'])

    common = {'use_sim_time': lockstep, 'mode': mode, 'rate': rate}
    # in real time the setpoint and disturbance nodes need not sample at the control rate (two more
    # 1 kHz timers cost this loop's 2 cores their margin); in lockstep they follow the plant's periods
    signal_rate = PythonExpression(["'", rate, "' if '", mode, "' == 'lockstep' else '",
                                    LaunchConfiguration('signal_rate'), "'"])
    clock_every = LaunchConfiguration('clock_every')
    signals = {**common, 'rate': signal_rate, 'lead': PythonExpression(['2 * ', clock_every])}
    choices = {'mode': list(MODES), 'setpoint': list(SETPOINTS)}
    arguments = [DeclareLaunchArgument(name, default_value=default, description=text,
                                       **({'choices': choices[name]} if name in choices else {}))
                 for name, default, text in ARGUMENTS]
    setpoint = LaunchConfiguration('setpoint')
    profile = PythonExpression(["'", setpoint, "' != 'external'"])
    plant = Node(package='pneuservo_ros', executable='plant', name='plant', namespace=namespace, output='screen',
                 parameters=[node_file('plant'), {**common, 'duration': duration, 'wait_for_loop': True,
                                                  'clock_every': clock_every, 'exit_after_duration': True,
                                                  'load_mass': LaunchConfiguration('load_mass'),
                                                  'plant_config': ParameterValue(LaunchConfiguration('plant_config'),
                                                                                 value_type=str)}])
    # the plant exits after its duration (or when it fails): the whole launch ends with it
    end = RegisterEventHandler(OnProcessExit(target_action=plant, on_exit=[
        EmitEvent(event=Shutdown(reason='the plant has finished (duration) or exited'))]))
    nodes = [
        plant,
        Node(package='pneuservo_ros', executable='controller', name='controller', namespace=namespace,
             output='screen',
             parameters=[node_file('controller'), {
                 **common, 'controller': LaunchConfiguration('controller'), 'duration': duration,
                 'setpoint_source': PythonExpression(["'latest' if '", setpoint, "' == 'external' else 'topic'"])}]),
        Node(package='pneuservo_ros', executable='setpoint', name='setpoint', namespace=namespace, output='screen',
             condition=IfCondition(profile),
             parameters=[node_file('setpoint'), {
                 **signals, 'start_on': start_on, 'duration': duration,
                 'profile': ParameterValue(LaunchConfiguration('setpoint_profile'), value_type=str)}]),
        Node(package='pneuservo_ros', executable='disturbance', name='disturbance', namespace=namespace,
             output='screen',
             parameters=[node_file('disturbance'), {
                 **signals, 'start_on': start_on, 'duration': duration,
                 'profile': ParameterValue(LaunchConfiguration('disturbance_profile'), value_type=str)}]),
        Node(package='pneuservo_ros', executable='recorder', name='recorder', namespace=namespace, output='screen',
             condition=IfCondition(LaunchConfiguration('record')),
             parameters=[node_file('recorder'), {'use_sim_time': lockstep, 'output': LaunchConfiguration('bag')}]),
    ]
    return LaunchDescription(arguments + nodes + [end])
