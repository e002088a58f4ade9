# Parameters of the relay node (pneuservo_ros.relay_node), in the form of generate_parameter_library: read at start-up by
# pneuservo_ros.params; config/<node>_node.yaml and the README table are generated from it.
relay:
  input:
    type: string
    default_value: "valve_command_raw"
    read_only: true
    description: "topic to read"
  output:
    type: string
    default_value: "valve_command"
    read_only: true
    description: "topic to write"
  drop_fraction:
    type: double
    default_value: 0.0
    description: "probability of dropping each message"
    validation: {bounds<>: [0.0, 1.0]}
  delay:
    type: integer
    default_value: 0
    description: "messages held back before forwarding (periods at the control rate)"
    validation: {bounds<>: [0, 10000]}
  seed:
    type: integer
    default_value: 0
    read_only: true
    description: "seed of the drop decisions"
    validation: {bounds<>: [0, 2147483647]}
  mode:
    type: string
    default_value: "lockstep"
    read_only: true
    description: "lockstep or realtime (QoS of the input)"
    validation: {one_of<>: [["lockstep", "realtime"]]}
