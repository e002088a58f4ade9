# The demo (make demo): wide-range synthesised controller, a sequence of setpoint steps, then (with
# the setpoint at rest, so that each step's envelope check sees the step alone) a load-force pulse,
# and the load mass changed between runs; the heavy run once more with the pressure-feedback law.
# Lockstep, so it runs as fast as the machine allows and its recorded samples equal
# `pneuservo-sim closed-loop --scenario` exactly.
name: demo
description: >-
  wide-range H-infinity/QFT controller, setpoint steps, then a load-force pulse, light and heavy load;
  the heavy load again with chamber-pressure feedback
controller: wide
mode: lockstep
rate: 1000.0
duration: 15.0
plant: {valve_model: linear}
setpoint:
  type: steps
  times: [0.1, 2.6, 5.1]
  values: [0.010, -0.010, 0.0]
disturbance: {type: pulse, start: 7.6, width: 3.0, amplitude: 100.0}
watchdog_timeout: 0.5
runs:
  - {name: light, plant: {load_mass: 1.0}}
  - {name: heavy, plant: {load_mass: 50.0}}
  # the same heavy cylinder with the chamber-pressure feedback law (the wide law plus H on P_a - P_b)
  - {name: heavy_pressure, controller: wide_pressure, plant: {load_mass: 50.0}}
