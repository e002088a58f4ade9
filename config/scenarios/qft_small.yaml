# standard QFT small controller (pneuservo-design qft --case small): a 10 mm step and back, a 50 N load-force step while holding, at the two ends
# of its case's load range. Lockstep.
name: qft_small
description: standard QFT small controller, 10 mm steps and a 50 N load step, load range ends
controller: qft_small
mode: lockstep
rate: 1000.0
duration: 3.0
setpoint: {type: steps, times: [0.1, 1.5], values: [0.010, 0.0]}
disturbance: {type: step, time: 1.05, value: 50.0}
runs:
  - {name: m0p1, plant: {load_mass: 0.1}}
  - {name: m5p0, plant: {load_mass: 5.0}}
