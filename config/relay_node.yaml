# Parameters of the `relay` node, generated from pneuservo_ros/schema/relay.yaml by `make params`
# (do not edit: edit the schema). `/**/relay` matches the node in any namespace:
#   ros2 run pneuservo_ros relay --ros-args -r __ns:=/pneuservo --params-file config/relay_node.yaml
/**/relay:
  ros__parameters:
    input: "valve_command_raw"  # a string, read-only: topic to read
    output: "valve_command"     # a string, read-only: topic to write
    drop_fraction: 0.0          # a double in [0, 1]: probability of dropping each message
    delay: 0                    # an integer in [0, 10000]: messages held back before forwarding (periods at the control rate)
    seed: 0                     # an integer in [0, 2.14748e+09], read-only: seed of the drop decisions
    mode: "lockstep"            # one of lockstep, realtime, read-only: lockstep or realtime (QoS of the input)
