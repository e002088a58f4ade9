# Parameters of the plant node (pneuservo_ros.plant_node), in the form of generate_parameter_library: read at start-up by
# pneuservo_ros.params; config/<node>_node.yaml and the README table are generated from it.
plant:
  mode:
    type: string
    default_value: "realtime"
    read_only: true
    description: "timing mode: lockstep (plant owns /clock) or realtime (wall clock)"
    validation: {one_of<>: [["lockstep", "realtime"]]}
  rate:
    type: double
    default_value: 1000.0
    read_only: true
    description: "control/step rate, Hz"
    validation: {bounds<>: [1.0, 10000.0]}
  clock_every:
    type: integer
    default_value: 10
    read_only: true
    description: "lockstep: publish /clock every this many periods (the stamps stay exact; like ros2 bag play --clock, nodes then see time in steps of this many periods)"
    validation: {bounds<>: [1, 1000]}
  spin_margin:
    type: double
    default_value: 0.0003
    read_only: true
    description: "realtime: the last this many seconds before each deadline are busy-waited instead of waiting in spin_once (which overshoots its timeout by ~0.1 ms)"
    validation: {bounds<>: [0.0, 0.01]}
  substeps:
    type: integer
    default_value: 10
    read_only: true
    description: "RK4 sub-steps per period"
    validation: {bounds<>: [1, 1000]}
  duration:
    type: double
    default_value: 0.0
    read_only: true
    description: "stop stepping after this much simulated time, s (0: run until stopped)"
    validation: {bounds<>: [0.0, 1000000.0]}
  exit_after_duration:
    type: bool
    default_value: false
    read_only: true
    description: "with a duration: once finished, linger 0.5 s (the last messages reach the recorder), then exit 0; the launch file sets it, so that the launch ends by itself"
  plant_config:
    type: string
    default_value: ""
    read_only: true
    description: "plant YAML (empty: config/plant.yaml of the install)"
  plant:
    type: string
    default_value: ""
    read_only: true
    description: "YAML mapping of plant parameter overrides, e.g. \"{supply_pressure: 6e5}\""
  load_mass:
    type: double
    default_value: 0.0
    description: "load mass, kg (0: the value of plant_config and plant); may change while running"
    validation: {bounds<>: [0.0, 1000.0]}
  initial_position:
    type: double
    default_value: 0.0
    read_only: true
    description: "piston position at start, m (0 = mid-stroke)"
    validation: {bounds<>: [-0.5, 0.5]}
  watchdog_timeout:
    type: double
    default_value: 0.1
    description: "realtime: no command for this long -> valve neutral; lockstep: waiting this long (wall) for a command -> error diagnostic, s"
    validation: {bounds<>: [0.001, 60.0]}
  load_force_source:
    type: string
    default_value: "topic"
    read_only: true
    description: "topic: F_L from load_force (lockstep waits for it); none: F_L = 0"
    validation: {one_of<>: [["topic", "none"]]}
  min_subscribers:
    type: integer
    default_value: 1
    read_only: true
    description: "start once joint_state has this many subscribers and valve_command a publisher (lockstep always; realtime with wait_for_loop)"
    validation: {bounds<>: [0, 100]}
  wait_for_loop:
    type: bool
    default_value: false
    read_only: true
    description: "realtime: start the clock only once the loop is connected (min_subscribers, a valve_command publisher); false: at once, controller or not"
  joint_name:
    type: string
    default_value: "piston"
    read_only: true
    description: "JointState joint name"
  status_file:
    type: string
    default_value: ""
    read_only: true
    description: "write a JSON status (steps, messages published) here"
