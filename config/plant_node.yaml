# Parameters of the `plant` node:
#   ros2 run pneuservo_ros plant --ros-args -r __ns:=/pneuservo --params-file config/plant_node.yaml
# `/**/plant` matches the node in any namespace. Ranges are in the node's parameter descriptors.
/**/plant:
  ros__parameters:
    mode: realtime          # lockstep (plant owns /clock; set use_sim_time on every node) | realtime
    rate: 1000.0            # Hz
    clock_every: 1          # lockstep: /clock every N periods (stamps stay exact)
    spin_margin: 0.0003     # s; realtime: busy-waited before each deadline
    substeps: 10            # RK4 sub-steps per period
    duration: 0.0           # s of simulated time, then stop stepping (0: run until stopped)
    plant_config: ""        # empty: config/plant.yaml of the install
    plant: ""               # YAML overrides, e.g. "{supply_pressure: 6.0e5, valve_model: orifice}"
    load_mass: 0.0          # kg; 0 keeps the config's nominal mass; may change while running
    initial_position: 0.0   # m from mid-stroke
    watchdog_timeout: 0.1   # s without a command -> valve neutral (realtime) / error diagnostic (lockstep)
    load_force_source: topic  # topic | none
    min_subscribers: 1      # start once joint_state has this many subscribers (and valve_command a publisher)
    wait_for_loop: false    # realtime: wait for that too (true) or start the clock at once (false)
    joint_name: piston
    status_file: ""         # JSON status (steps, counts) written here when set
