# Monte Carlo qualification (pneuservo-mc): what is sampled besides the case's
# uncertainty box (plant.yaml's ranges, load mass log-uniform). Ranges are [min, max] in SI units;
# a parameter left out keeps plant.yaml's nominal value. Names are PlantParams fields
# (pneuservo_sim/params.py), except supply_pressure_rel (relative to the nominal supply pressure).
sampler: sobol                # sobol (scrambled, scipy.stats.qmc) | lhs (Latin hypercube)
valve_models: [linear, orifice]   # drawn with equal probability per sample
friction_model: stick         # every sample's (plant.yaml): stick (a piston stays still below the breakaway) | smooth
# The default box (pneuservo-mc run without --box): light seals.
ranges:
  coulomb_friction: [0.0, 20.0]        # N
  static_friction: [0.0, 30.0]         # N (Stribeck peak; the plant clamps it to >= Coulomb)
  valve_time_constant: [0.5e-3, 5.0e-3] # s (proportional valves: 30-300 Hz; 0 = static, the paper, is the plant default)
  supply_pressure_rel: [-0.1, 0.1]     # +-10 % of the nominal supply pressure
  sensor_noise_std: [0.0, 2.0e-3]      # V
  sensor_quantisation: [0.0, 1.0e-3]   # V per count
# Named boxes (pneuservo-mc run --box NAME): ranges that replace those above, the other dimensions
# and so the other parameters of each cylinder unchanged.
boxes:
  # Standard sealed cylinders: Coulomb friction up to 2 % of the full force A_P (P_s - P_atm)
  # (2493 N for plant.yaml's cylinder, so 50 N), the breakaway up to 1.5 times that.
  standard_seals:
    coulomb_friction: [0.0, 50.0]      # N
    static_friction: [0.0, 75.0]       # N
# The chamber pressure transducers' errors, sampled only for a controller that reads the pressures
# (a position-only run keeps its samples): gain +-1 % and offset +-0.5 % of the 10 bar full scale
# per transducer, so the load pressure P_a - P_b carries up to 10 kPa of offset and 2 % of gain error.
pressure_ranges:
  pressure_gain_a: [0.99, 1.01]
  pressure_gain_b: [0.99, 1.01]
  pressure_offset_a: [-5.0e3, 5.0e3]   # Pa
  pressure_offset_b: [-5.0e3, 5.0e3]   # Pa
# What every sample runs (pneuservo-mc --scenario FILE takes a file with these keys). null: the
# controller's case in config/design.yaml decides (load_time_s: the case's horizon, 3 s / 6 s;
# duration_s: twice that; force_n and band_m: the case's load step).
scenario:
  step_m: 0.01          # m, the setpoint step at t = 0 from rest at mid-stroke
  force_n: null         # N, the load step at load_time_s
  load_time_s: null     # s
  duration_s: null      # s
  band_m: null          # m, load recovery (and at rest at the end: position span over the last 5 %)
  rate_hz: 1000.0       # Hz, control rate
  substeps: 10          # RK4 sub-steps per period at least (stiff samples get more, chunk.substeps_for)
