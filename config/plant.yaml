# Pneumatic servo actuator: Table 1 of the seed paper in SI units, plus what the paper leaves out.
#
# Every parameter is either a number (fixed) or {nominal, min, max} (uncertain; min/max span the
# uncertainty set). Units are SI: m, m^2, m^3, kg, s, Pa (absolute), K, N, V.
#
# Table 1 scale factors: the column headers read "V_o (m^3) x 10^4" and "K (kg/(s.V)) x 10^3",
# i.e. the printed numbers are the value times 10^4 (resp. 10^3). So V_o = 2.5e-4 m^3 and
# K = 3.4e-3 kg/(s.V). The other reading (V_o = 2.5e4 m^3) is absurd for an 80 mm x 50 mm cylinder
# whose swept volume per side is A_P * stroke/2 = 1.25e-4 m^3; and with K = 3.4e-3 the paper's own
# controllers reproduce its Table 3 phase margins (55.7 deg wide case) - see config/controllers/.
parameters:
  piston_area: 0.005            # A_P, m^2 (Table 1; pi*0.040^2 = 5.03e-3 for the 80 mm piston)
  piston_diameter: 0.080        # m, informational (text: "diameter and stroke ... 80 and 50 mm")
  stroke: 0.050                 # m, end stops at +/- stroke/2 about mid-stroke
  air_density: 1.185            # rho, kg/m^3: reference density of the ISO 6358 orifice model
  gas_constant: 287.0           # R, J/(kg.K)
  temperature: 293.15           # T, K (supply air; chambers kept at this temperature in R*T)
  # The paper says "isothermal" but writes alpha = 1.4 into eqs 7, 8 and 13 and Table 1. We read
  # the chamber law as polytropic with exponent n; n = 1.4 here so that the nonlinear model
  # linearises exactly to eq 13 as printed. Set 1.0 for the isothermal model.
  polytropic_exponent: 1.4
  # Table 1 as printed. Where the table leaves a cell blank (no P_i minimum, no K maximum) the range
  # ends at the value it does print: the paper's own controllers reproduce Table 3 on this reading
  # (pneuservo-design verify-paper), and widening it is a named alternative below, never the default.
  volume_mid: {nominal: 2.5e-4, min: 1.5e-4, max: 4.0e-4}      # V_o, m^3 (includes dead volume)
  chamber_pressure: {nominal: 3.0e5, min: 3.0e5, max: 4.0e5}   # P_i, Pa absolute (printed: 3, 4 bar)
  load_mass: {nominal: 1.0, min: 0.1, max: 100.0}               # M, kg (Table 1 "wide" range)
  viscous_friction: {nominal: 60.0, min: 50.0, max: 80.0}       # f, N.s/m
  valve_gain: {nominal: 3.4e-3, min: 3.2e-3, max: 3.4e-3}       # K = K_V*P_s/2, kg/(s.V) (printed: 3.2, 3.4)
  # Eq 10 assumes chamber pressure ~ P_s/2 at the operating point: P_s = 2*P_i = 6 bar absolute.
  supply_pressure: 6.0e5        # P_s, Pa absolute
  atmospheric_pressure: 1.01325e5   # Pa absolute (exhaust)
  sensor_gain: 400.0            # K_P, V/m (potentiometer)
  valve_limit: 10.0             # |u| <= valve_limit, V (input saturation)
  valve_model: linear           # linear (eqs 10-11) | orifice (ISO 6358, subsonic and choked)
  valve_time_constant: 0.0      # s, first-order valve lag; 0 = static valve (paper)
  # Orifice model (valve_model: orifice). The sonic conductance at full opening is calibrated so
  # that the small-signal gain dm/du at u = 0 and P_a = P_b = P_i equals valve_gain (mean of the
  # supply->chamber and chamber->exhaust edges), so both valve models share one Table 1 parameter.
  critical_pressure_ratio: 0.3  # b of ISO 6358
  laminar_pressure_ratio: 0.995 # above this ratio the flow is linear in the pressure drop
  valve_leakage: 0.0            # conductance of each closed edge, as a fraction of full opening
  # Friction beyond the viscous term (0 = off, as in the paper).
  coulomb_friction: 0.0         # F_c, N
  static_friction: 0.0          # F_s >= F_c, N (Stribeck peak; the breakaway force)
  stribeck_velocity: 0.01       # v_s, m/s
  friction_model: stick         # stick (stick/slip: a piston stays still below the breakaway) | smooth (tanh, creeps)
  stick_velocity: 1.0e-4        # stick: |v| below which the piston is held (the stick band), m/s
  friction_smoothing_velocity: 0.001   # smooth: velocity that regularises sign(v) as tanh(v / v_reg), m/s
  # Potentiometer read-out
  sensor_noise_std: 0.0         # V, white Gaussian, seeded
  sensor_quantisation: 0.0      # V per count; 0 = none
  sensor_seed: 0
  # Chamber pressure transducers (P_a, P_b): a typical 0-10 bar absolute transducer, about 0.1 % of
  # full scale (noise std), a 12-bit read-out (10 bar / 4096 counts) and a 1 kHz first-order
  # bandwidth, sampled at the plant rate. Their noise is seeded from sensor_seed (its own stream).
  pressure_full_scale: 1.0e6    # Pa absolute; readings clip to [0, full scale]
  pressure_noise_std: 1.0e3     # Pa (0.1 % of full scale)
  pressure_quantisation: 244.140625   # Pa per count (1e6 / 4096)
  pressure_bandwidth: 1000.0    # Hz, first-order lag; 0 = none
  pressure_gain_a: 1.0          # gain error of each transducer (1 = none); montecarlo.yaml samples them
  pressure_gain_b: 1.0
  pressure_offset_a: 0.0        # Pa, offset of each transducer
  pressure_offset_b: 0.0

# Parameter sets: named readings of Table 1's ranges. `printed` is the ranges above (only the values
# the table prints) and the default; `extended` closes the blank cells symmetrically about the nominal
# (P_i down to 2 bar, K up to 3.6e-3: a 2.25x loop-gain spread, on which the paper's own small
# controller keeps a gain margin of only 0.36 dB). Select one here or with --set on any command.
parameter_set: printed
parameter_sets:
  extended:
    chamber_pressure: {min: 2.0e5}
    valve_gain: {max: 3.6e-3}

# Uncertainty sets per case: the full factorial of each uncertain parameter's min / nominal / max
# (printed set: V_o {1.5, 2.5, 4}e-4, P_i {3, 4} bar, f {50, 60, 80}, K {3.2, 3.4}e-3 = 36 plants)
# times n_masses log-spaced load masses between the case's bounds, the ends and 1 kg included.
uncertainty_sets:
  small: {load_mass: [0.1, 5.0], n_masses: 8}
  wide: {load_mass: [0.1, 100.0], n_masses: 10}
