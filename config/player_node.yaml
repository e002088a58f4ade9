# Parameters of the `player` node (replays a rosbag2 bag like `ros2 bag play`).
/**/player:
  ros__parameters:
    bag: bags/pneuservo_run      # bag folder or bare .mcap
    rate: 1.0                    # speed factor
    topics: [""]                 # [""] = all
    clock: false                 # also publish /clock from the log times
    start_delay: 0.5             # s to wait for subscribers
    status_file: ""
