# Parameters of the `recorder` node, generated from pneuservo_ros/schema/recorder.yaml by `make params`
# (do not edit: edit the schema). `/**/recorder` matches the node in any namespace:
#   ros2 run pneuservo_ros recorder --ros-args -r __ns:=/pneuservo --params-file config/recorder_node.yaml
/**/recorder:
  ros__parameters:
    output: ""               # a string, read-only: bag folder to create (must not exist); empty: pneuservo_YYYY_MM_DD-HH_MM_SS in the working directory, as ros2 bag record names its bags
    topics: [""]             # a string array, read-only: topics to record (fully qualified); [""] = every topic discovered
    discovery_interval: 0.2  # a double in [0.01, 10], read-only: seconds between topic discovery passes
    flush_interval: 0.5      # a double in [0.01, 60], read-only: close and flush the MCAP chunk at least this often, s
    drain_interval: 0.002    # a double in [0, 0.1], read-only: seconds between two drains of the readers' queues: the recorder takes what arrived meanwhile in one go, one wake-up for a burst instead of one per message (off the loop's critical path; 0: take each message as it arrives)
    status_file: ""          # a string, read-only: write per-topic message counts as JSON here
