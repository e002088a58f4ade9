# Parameters of the `disturbance` node. Profiles: constant, step, steps, pulse, sine, ramp, chirp,
# random (seeded), sequence (timed list of these).
/**/disturbance:
  ros__parameters:
    profile: "{type: pulse, start: 2.0, width: 0.5, amplitude: 100.0}"
    mode: realtime
    rate: 1000.0
    lead: 20
    duration: 0.0
    start_on: now
    status_file: ""
