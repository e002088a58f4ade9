# Parameters of the `plant` node, generated from pneuservo_ros/schema/plant.yaml by `make params`
# (do not edit: edit the schema). `/**/plant` matches the node in any namespace:
#   ros2 run pneuservo_ros plant --ros-args -r __ns:=/pneuservo --params-file config/plant_node.yaml
/**/plant:
  ros__parameters:
    mode: "realtime"            # one of lockstep, realtime, read-only: timing mode: lockstep (plant owns /clock) or realtime (wall clock)
    rate: 1000.0                # a double in [1, 10000], read-only: control/step rate, Hz
    clock_every: 10             # an integer in [1, 1000], read-only: lockstep: publish /clock every this many periods (the stamps stay exact; like ros2 bag play --clock, nodes then see time in steps of this many periods)
    spin_margin: 0.0003         # a double in [0, 0.01], read-only: realtime: the last this many seconds before each deadline are busy-waited instead of waiting in spin_once (which overshoots its timeout by ~0.1 ms)
    substeps: 10                # an integer in [1, 1000], read-only: RK4 sub-steps per period
    duration: 0.0               # a double in [0, 1e+06], read-only: stop stepping after this much simulated time, s (0: run until stopped)
    exit_after_duration: false  # a bool, read-only: with a duration: once finished, linger 0.5 s (the last messages reach the recorder), then exit 0; the launch file sets it, so that the launch ends by itself
    plant_config: ""            # a string, read-only: plant YAML (empty: config/plant.yaml of the install)
    plant: ""                   # a string, read-only: YAML mapping of plant parameter overrides, e.g. "{supply_pressure: 6e5}"
    load_mass: 0.0              # a double in [0, 1000]: load mass, kg (0: the value of plant_config and plant); may change while running
    initial_position: 0.0       # a double in [-0.5, 0.5], read-only: piston position at start, m (0 = mid-stroke)
    watchdog_timeout: 0.1       # a double in [0.001, 60]: realtime: no command for this long -> valve neutral; lockstep: waiting this long (wall) for a command -> error diagnostic, s
    load_force_source: "topic"  # one of topic, none, read-only: topic: F_L from load_force (lockstep waits for it); none: F_L = 0
    min_subscribers: 1          # an integer in [0, 100], read-only: start once joint_state has this many subscribers and valve_command a publisher (lockstep always; realtime with wait_for_loop)
    wait_for_loop: false        # a bool, read-only: realtime: start the clock only once the loop is connected (min_subscribers, a valve_command publisher); false: at once, controller or not
    joint_name: "piston"        # a string, read-only: JointState joint name
    status_file: ""             # a string, read-only: write a JSON status (steps, messages published) here
