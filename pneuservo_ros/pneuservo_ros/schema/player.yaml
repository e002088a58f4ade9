# Parameters of the player node (pneuservo_ros.player_node), in the form of generate_parameter_library: read at start-up by
# pneuservo_ros.params; config/<node>_node.yaml and the README table are generated from it.
player:
  bag:
    type: string
    default_value: ""
    read_only: true
    description: "bag folder (metadata.yaml + storage files) or a bare .mcap"
    validation: {not_empty<>: []}
  rate:
    type: double
    default_value: 1.0
    read_only: true
    description: "replay speed factor (2 = twice as fast)"
    validation: {bounds<>: [0.001, 1000.0]}
  topics:
    type: string_array
    default_value: [""]
    read_only: true
    description: "topics to replay; [\"\"] = all"
  clock:
    type: bool
    default_value: false
    read_only: true
    description: "also publish /clock from the log times"
  start_delay:
    type: double
    default_value: 0.5
    read_only: true
    description: "wall seconds to wait for subscribers before the first message"
    validation: {bounds<>: [0.0, 60.0]}
  status_file:
    type: string
    default_value: ""
    read_only: true
    description: "write the per-topic replay counts as JSON here"
