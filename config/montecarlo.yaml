# Monte Carlo qualification (pneuservo-mc, issue 17): what is sampled besides the case's
# uncertainty box (plant.yaml's ranges, load mass log-uniform). Ranges are [min, max] in SI units;
# a parameter left out keeps plant.yaml's nominal value. Names are PlantParams fields
# (pneuservo_sim/params.py), except supply_pressure_rel (relative to the nominal supply pressure).
sampler: sobol                # sobol (scrambled, scipy.stats.qmc) | lhs (Latin hypercube)
valve_models: [linear, orifice]   # drawn with equal probability per sample
ranges:
  coulomb_friction: [0.0, 20.0]        # N
  static_friction: [0.0, 30.0]         # N (Stribeck peak; the plant clamps it to >= Coulomb)
  valve_time_constant: [0.0, 5.0e-3]   # s
  supply_pressure_rel: [-0.1, 0.1]     # +-10 % of the nominal supply pressure
  sensor_noise_std: [0.0, 2.0e-3]      # V
  sensor_quantisation: [0.0, 1.0e-3]   # V per count
