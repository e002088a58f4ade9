# A 32 mm bore x 100 mm stroke cylinder on a 6 bar (gauge) supply with a small proportional valve,
# 0.1-2 kg, and a 100 V/m potentiometer (10 V over the stroke). config/plant.yaml's format; what is
# left out keeps its defaults. The load-mass range is the specs' (specs.yaml).
parameters:
  piston_area: 8.042e-4          # A_P, m^2 (pi 0.016^2)
  piston_diameter: 0.032         # m
  stroke: 0.100                  # m
  volume_mid: {nominal: 5.0e-5, min: 4.5e-5, max: 6.5e-5}     # V_o, m^3: A_P stroke/2 = 4.02e-5 plus dead volume
  chamber_pressure: {nominal: 3.5e5, min: 3.2e5, max: 3.8e5}  # P_i, Pa absolute
  load_mass: 0.5                 # M, kg: the design nominal; the range is the specs' mass
  viscous_friction: {nominal: 20.0, min: 15.0, max: 30.0}     # f, N s/m
  valve_gain: {nominal: 1.5e-3, min: 1.4e-3, max: 1.5e-3}     # K, kg/(s V)
  supply_pressure: 7.0e5         # P_s, Pa absolute
  sensor_gain: 100.0             # K_P, V/m
  valve_limit: 10.0              # V
