# Parameters of the recorder node (pneuservo_ros.recorder_node), in the form of generate_parameter_library: read at start-up by
# pneuservo_ros.params; config/<node>_node.yaml and the README table are generated from it.
recorder:
  output:
    type: string
    default_value: ""
    read_only: true
    description: "bag folder to create (must not exist); empty: pneuservo_YYYY_MM_DD-HH_MM_SS in the working directory, as ros2 bag record names its bags"
  topics:
    type: string_array
    default_value: [""]
    read_only: true
    description: "topics to record (fully qualified); [\"\"] = every topic discovered"
  discovery_interval:
    type: double
    default_value: 0.2
    read_only: true
    description: "seconds between topic discovery passes"
    validation: {bounds<>: [0.01, 10.0]}
  flush_interval:
    type: double
    default_value: 0.5
    read_only: true
    description: "close and flush the MCAP chunk at least this often, s"
    validation: {bounds<>: [0.01, 60.0]}
  drain_interval:
    type: double
    default_value: 0.002
    read_only: true
    description: "seconds between two drains of the readers' queues: the recorder takes what arrived meanwhile in one go, one wake-up for a burst instead of one per message (off the loop's critical path; 0: take each message as it arrives)"
    validation: {bounds<>: [0.0, 0.1]}
  status_file:
    type: string
    default_value: ""
    read_only: true
    description: "write per-topic message counts as JSON here"
