# A small cylinder with static friction (stick/slip model: 3.5 N Coulomb, an 18.3 N breakaway) and
# a 2.1 ms valve lag, under the small pressure-feedback law with and without its rest band: 10 mm
# steps out and back, a 50 N load step while holding. Without the band the piston sticks short,
# breaks away, jumps past the setpoint and hunts; with it the piston stops inside the band after
# each move and stays. Lockstep; `make demo` runs it after demo.yaml.
name: friction
description: >-
  a cylinder with static friction, the small pressure-feedback law with its rest band (comes to rest)
  and without it (hunts)
controller: small_pressure_rest
mode: lockstep
rate: 1000.0
duration: 6.0
plant: {load_mass: 0.98, coulomb_friction: 3.5, static_friction: 18.3, valve_time_constant: 2.1e-3}
setpoint: {type: steps, times: [0.1, 3.0], values: [0.010, 0.0]}
disturbance: {type: step, time: 1.6, value: 50.0}
runs:
  - {name: rest_band}
  - {name: no_band, controller: small_pressure}
