# Parameters of the `controller` node (ros2 run pneuservo_ros controller --ros-args --params-file ...).
/**/controller:
  ros__parameters:
    controller: wide        # config/controllers/<name>.yaml, or a path to a pneuservo-design YAML
    mode: realtime          # lockstep | realtime
    rate: 1000.0            # Hz
    valve_limit: 10.0       # V
    stroke_limit: 0.025     # m; setpoints beyond are clamped (NaN/inf are refused)
    feedback_timeout: 0.05  # s; older feedback -> 0 V (realtime)
    rt_priority: 50         # realtime: SCHED_FIFO priority (0: normal scheduling)
    status_file: ""         # JSON status (counts, real-time latency) written here at stop
    setpoint_source: topic  # topic | hold (hold the initial position)
