# wide_pressure controller (the wide position law plus chamber-pressure feedback): a 10 mm step,
# then a 100 N load-force step while holding, at 0.1, 30 and 100 kg with both valve models.
# Lockstep. The case's load goal: back within 0.2 mm (2 % of the step) in <= 1.3 s.
name: wide_pressure
description: wide position law plus pressure feedback, 10 mm step and a 100 N load step, 0.1-100 kg, both valves
controller: wide_pressure
mode: lockstep
rate: 1000.0
duration: 8.0
setpoint: {type: steps, times: [0.1], values: [0.010]}
disturbance: {type: step, time: 3.1, value: 100.0}
runs:
  - {name: m0p1_linear, plant: {load_mass: 0.1, valve_model: linear}}
  - {name: m30_linear, plant: {load_mass: 30.0, valve_model: linear}}
  - {name: m100_linear, plant: {load_mass: 100.0, valve_model: linear}}
  - {name: m0p1_orifice, plant: {load_mass: 0.1, valve_model: orifice}}
  - {name: m30_orifice, plant: {load_mass: 30.0, valve_model: orifice}}
  - {name: m100_orifice, plant: {load_mass: 100.0, valve_model: orifice}}
