# A 63 mm bore x 300 mm stroke cylinder moving heavy loads, 5-150 kg, on a 6 bar (gauge) supply,
# with a 33.3 V/m potentiometer (10 V over the stroke). config/plant.yaml's format; what is left
# out keeps its defaults. The load-mass range is the specs' (specs.yaml).
parameters:
  piston_area: 3.117e-3          # A_P, m^2 (pi 0.0315^2)
  piston_diameter: 0.063         # m
  stroke: 0.300                  # m
  volume_mid: {nominal: 5.5e-4, min: 5.0e-4, max: 7.0e-4}     # V_o, m^3: A_P stroke/2 = 4.68e-4 plus dead volume
  chamber_pressure: {nominal: 3.5e5, min: 3.2e5, max: 3.8e5}  # P_i, Pa absolute
  load_mass: 20.0                # M, kg: the design nominal; the range is the specs' mass
  viscous_friction: {nominal: 150.0, min: 100.0, max: 250.0}  # f, N s/m
  valve_gain: {nominal: 6.0e-3, min: 5.5e-3, max: 6.0e-3}     # K, kg/(s V)
  supply_pressure: 7.0e5         # P_s, Pa absolute
  sensor_gain: 33.3              # K_P, V/m
  valve_limit: 10.0              # V
