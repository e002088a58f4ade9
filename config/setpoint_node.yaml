# Parameters of the `setpoint` node.
/**/setpoint:
  ros__parameters:
    profile: "{type: steps, times: [1.0, 3.0], values: [0.01, -0.01]}"
    mode: realtime          # lockstep (follows /clock) | realtime
    rate: 1000.0            # Hz
    lead: 20                # lockstep: samples published ahead of /clock
    duration: 0.0           # s; 0: no end
    stroke_limit: 0.025     # m; profiles reaching beyond are refused
    start_on: now           # realtime: t = 0 at start-up (now) or at the first joint_state
    status_file: ""         # JSON status (samples published) written here when set
