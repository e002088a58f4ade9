# Parameters of the `plant` node (ros2 run pneuservo_ros plant --ros-args --params-file config/plant_node.yaml).
# `/**/plant` matches the node in any namespace.
/**/plant:
  ros__parameters:
    plant_config: ""        # empty: config/plant.yaml of the install
    rate: 1000.0            # Hz
    substeps: 10            # RK4 sub-steps per period
    load_mass: 0.0          # kg; 0 keeps the config's nominal mass
    joint_name: piston
