# Parameters of the `recorder` node (a rosbag2 bag with MCAP storage).
/**/recorder:
  ros__parameters:
    output: bags/pneuservo_run   # bag folder to create; must not exist
    topics: [""]                 # [""] = every topic discovered; else fully qualified names
    discovery_interval: 0.2      # s
    flush_interval: 0.5          # s; bounds what a SIGKILL can lose
    status_file: ""
