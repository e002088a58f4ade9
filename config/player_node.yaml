# Parameters of the `player` node, generated from pneuservo_ros/schema/player.yaml by `make params`
# (do not edit: edit the schema). `/**/player` matches the node in any namespace:
#   ros2 run pneuservo_ros player --ros-args -r __ns:=/pneuservo --params-file config/player_node.yaml
/**/player:
  ros__parameters:
    bag: ""           # a non-empty string, read-only: bag folder (metadata.yaml + storage files) or a bare .mcap
    rate: 1.0         # a double in [0.001, 1000], read-only: replay speed factor (2 = twice as fast)
    topics: [""]      # a string array, read-only: topics to replay; [""] = all
    clock: false      # a bool, read-only: also publish /clock from the log times
    start_delay: 0.5  # a double in [0, 60], read-only: wall seconds to wait for subscribers before the first message
    status_file: ""   # a string, read-only: write the per-topic replay counts as JSON here
