# standard QFT wide controller (pneuservo-design qft --case wide): a 10 mm step and back, a 50 N load-force step while holding, at the two ends
# of its case's load range. Lockstep.
name: qft_wide
description: standard QFT wide controller, 10 mm steps and a 50 N load step, load range ends
controller: qft_wide
mode: lockstep
rate: 1000.0
duration: 6.0
setpoint: {type: steps, times: [0.1, 3.0], values: [0.010, 0.0]}
disturbance: {type: step, time: 2.1, value: 50.0}
runs:
  - {name: m1p0, plant: {load_mass: 1.0}}
  - {name: m100p0, plant: {load_mass: 100.0}}
