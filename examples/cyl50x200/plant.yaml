# A 50 mm bore x 200 mm stroke cylinder on a 7 bar (gauge) supply, 0.5-20 kg, with a 50 V/m
# potentiometer (10 V over the stroke). The format is config/plant.yaml's: a number is fixed,
# {nominal, min, max} is uncertain; what is left out keeps plant.yaml's defaults (no Coulomb
# friction, a static valve, ideal sensors). The load-mass range is the specs' (specs.yaml).
parameters:
  piston_area: 1.963e-3          # A_P, m^2 (pi 0.025^2)
  piston_diameter: 0.050         # m
  stroke: 0.200                  # m
  volume_mid: {nominal: 2.3e-4, min: 2.1e-4, max: 2.8e-4}     # V_o, m^3: A_P stroke/2 = 1.96e-4 plus dead volume
  chamber_pressure: {nominal: 4.0e5, min: 3.5e5, max: 4.5e5}  # P_i, Pa absolute, about P_s/2
  load_mass: 2.0                 # M, kg: the design nominal; the range is the specs' mass
  viscous_friction: {nominal: 40.0, min: 30.0, max: 60.0}     # f, N s/m
  valve_gain: {nominal: 3.0e-3, min: 2.8e-3, max: 3.0e-3}     # K, kg/(s V)
  supply_pressure: 8.0e5         # P_s, Pa absolute (7 bar gauge)
  sensor_gain: 50.0              # K_P, V/m
  valve_limit: 10.0              # V
