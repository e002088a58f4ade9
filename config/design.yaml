# H-infinity/QFT design settings for pneuservo-design (verify-paper, synthesize, report).
#
# Transfer functions are {num, den} in descending powers of s; a list of lists is a product of
# factors, e.g. den: [[1, 4], [1, 20]] = (s + 4)(s + 20).
common:
  shift: 0.1                 # eq 15: jw-axis moved 0.1 to the left (p1 = -0.1, p2 = infinity)
  epsilon: 1.0e-3            # eq 17's small epsilon (not given in the paper): W_u(inf) = 1/epsilon
  frequency: {min: 1.0e-2, max: 1.0e4, points: 500}   # plus every plant's resonance, see freq.design_grid
  qft_form: db               # eq 31 as a dB spread (db) or literally as printed (printed), see qft.py
  wm_order: 2                # order of the fitted multiplicative uncertainty weight W_m
  # order of the W_m fitted to a refined K to certify it, where the refinement judged robust
  # stability on the set's envelope (pipeline.refined_candidates; an order-2 fit certifies within
  # ~11 % of the envelope figure, order 3 within ~2 %)
  wm_certificate_order: 3
  dt: 1.0e-3                 # s, sampling of the step-response checks
  pso_dt: 5.0e-3             # s, coarser sampling of the step responses inside the PSO cost
  # allowed excursion outside the T_L/T_U step envelopes, fraction of the step: after its peak the
  # T_U step dips to 0.998 (small) / 0.992 (wide) while T_L approaches 1 from below, so near steady
  # state the envelope is thinner than the numerical error of a settled response.
  time_tolerance: 1.0e-3

cases:
  small:
    horizon: 3.0             # s, step-response length (about 3x T_Ls's settling time)
    bounds:
      T_L: {num: [4.0e5], den: [[1, 4], [1, 20], [1, 50], [1, 100]], eq: 27}
      T_U: {num: [[800, 4000]], den: [[1, 10, 40], [1, 100]], eq: 28}
      lower_floor: 0.1       # |T_L| >= -20 dB: the tracking band where the lower bound applies
    table2: {beta: 100.0, a: 2.8e-2, wc: 12.5, zeta1: 1.8, zeta2: 4.96, wbc: 50.0, Mu: 15.0}
    table3: {rise_time_s: 0.292, settling_time_s: 0.533, overshoot_pct: 0.0, gm_db: 6.35, pm_deg: 53.2, order: 3}
    controller_order: 3      # balanced reduction of K to this order (Table 3: 3)
    # F = prod(tz_i s + 1)/prod(tp_j s + 1), s. Two zeros and three poles: besides the shaping pole,
    # two slow pole-zero doublets that let the fastest plants creep into the band under T_U's dip to
    # 0.998 while the slowest still rise in time (one zero and two poles, the paper's order, cannot)
    prefilter: {zeros: 2, poles: 3, tau_range: [2.0e-3, 3.0]}
    # PSO search box (log-uniform) for the seven weight parameters
    search: {beta: [1.0, 300.0], a: [1.0e-3, 0.5], wc: [1.0, 60.0], zeta1: [0.2, 10.0],
             zeta2: [0.2, 30.0], wbc: [2.0, 300.0], Mu: [1.0, 60.0]}
    # extra constraints of the PSO cost and the prefilter fit, worst case over the grid: Table 3's
    # rows to beat, with a small margin (overshoot '-' in Table 3 read as 0 %)
    constraints: {gm_db: 6.4, pm_deg: 53.5, rise_time_s: 0.285, settling_time_s: 0.52, overshoot_pct: 0.0}
    # load rejection (beyond the paper): after a 100 N load step, back within 0.2 mm of the setpoint
    # within Table 3's settling time, and no steady-state error
    load: {force_n: 100.0, band_m: 2.0e-4, recovery_s: 0.533}
    # chamber-pressure feedback around the small law, as for wide (which explains the keys): the
    # small law already meets its load goal; H shortens the recovery, keeping Table 3's small rows
    # and margins
    pressure:
      base: small
      gain_v_per_pa: [1.0e-6, 2.0e-5]
      corner_rad_s: [1.0, 100.0]
      points: 12
      margins: {position_gm_db: 6.35, position_pm_deg: 53.2, pressure_gm_db: 6.0, pressure_pm_deg: 45.0}
      load: {force_n: 100.0, band_m: 2.0e-4, recovery_s: 0.533}
      transducer_bandwidth_hz: 1000.0
      gain_errors: [0.99, 1.01]
    # standard QFT design (pneuservo-design qft, qft_config.py): design frequencies (rad/s), specs
    # (each optional), the fixed structure of K, the prefilter and the search
    qft:
      frequencies: [0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50, 70, 100, 150, 200, 300, 500, 1000, 3000, 10000]
      stability_points: 150    # log-spaced frequencies over that range where the other specs hold too
      phase_step_deg: 1.0      # the phase grid of the bounds (deg)
      samples: 2000            # random plants of the box besides the grid (qualify's sample)
      # |T_i| <= M_s with M_s from the margins (margin_ms): GM 5.5 dB gives M_s = 1.13, above the
      # paper's standard-QFT GM of 5.16 dB
      stability: {gm_db: 5.5}
      tracking: true           # the spread of |T_i| allowed by T_U/T_L within the tracking band
      # ask the loop for half that spread: the other half is the prefilter's room to fit both
      # domains (with the whole spread the loop is as slow as the bounds allow and F cannot keep
      # the steps inside the T_L/T_U envelope)
      tracking_fraction: 0.5
      controller: {real_zeros: 1, real_poles: 2, complex_zeros: 0, complex_poles: 0,
                   gain: [1.0e-3, 1.0e+2], corners_rad_s: [0.1, 3.0e+3], damping: [0.3, 2.0]}
      prefilter: {zeros: 2, poles: 3, tau_range: [2.0e-3, 3.0]}
      pso: {swarm: 24, iterations: 60}
      # Table 3's standard-QFT column, the rows to beat ('–' overshoot as 0.0: read as <= 0.1 %)
      paper: {rise_time_s: 0.661, settling_time_s: 1.06, overshoot_pct: 0.0, gm_db: 5.16, pm_deg: 30.8, order: 4}
      constraints: {rise_time_s: 0.6, settling_time_s: 1.0, overshoot_pct: 0.0}   # prefilter targets
  wide:
    horizon: 6.0
    bounds:
      # eq 29 prints 3600: DC gain 3600 / (2.3 x 2.127 x 7359) = 0.100. A bound must settle at 1,
      # so the numerator lost a zero: 36000 (DC gain 1.0000).
      T_L: {num: [36000.0], printed_num: [3600.0], den: [[1, 2.3], [1, 2.127], [1, 166.1, 7359]], eq: 29}
      T_U: {num: [[213.4454, 1270.000]], den: [[1, 4.399, 12.05], [1, 105.4]], eq: 30}
      lower_floor: 0.1
    table2: {beta: 3.5725, a: 1.3e-2, wc: 4.94, zeta1: 1.38, zeta2: 16.1242, wbc: 10.01, Mu: 11.001}
    table3: {rise_time_s: 1.03, settling_time_s: 1.3, overshoot_pct: 3.0, gm_db: 9.4, pm_deg: 55.7, order: 5}
    controller_order: 5
    prefilter: {zeros: 2, poles: 3, tau_range: [2.0e-3, 3.0]}   # as for small
    search: {beta: [0.5, 100.0], a: [1.0e-3, 0.5], wc: [0.5, 30.0], zeta1: [0.2, 10.0],
             zeta2: [0.2, 40.0], wbc: [1.0, 100.0], Mu: [1.0, 60.0]}
    # chamber-pressure feedback (pneuservo-design pressure, pressure/): the base position law with a
    # dynamic pressure feedback H = g s/(s + w_h) on P_L = P_a - P_b closed inside it; g and w_h are
    # searched on a log grid, judged worst case over the grid, then certified on the sample too
    pressure:
      base: wide                          # the position law kept (its K and F)
      gain_v_per_pa: [1.0e-6, 2.0e-5]     # g, V/Pa (0.1 to 2 V/bar)
      corner_rad_s: [1.0, 50.0]           # w_h, rad/s
      points: 12                          # log-spaced values of each
      # what a candidate must meet, worst case: Table 3's wide rows, margins at both loop-breaking
      # points (position: Table 3's; pressure: the classical 6 dB / 45 deg) and the load goal
      margins: {position_gm_db: 9.4, position_pm_deg: 55.7, pressure_gm_db: 6.0, pressure_pm_deg: 45.0}
      load: {force_n: 100.0, band_m: 2.0e-4, recovery_s: 1.3}
      transducer_bandwidth_hz: 1000.0     # plant.yaml's pressure_bandwidth: the lag in the loop
      # gain error of the measured P_L (the mean of the two transducers' gains, montecarlo.yaml's
      # pressure_ranges): the certificate holds at both ends and at 1
      gain_errors: [0.99, 1.01]
    constraints: {gm_db: 9.5, pm_deg: 56.0, rise_time_s: 1.0, settling_time_s: 1.27, overshoot_pct: 2.9}
    load: {force_n: 100.0, band_m: 2.0e-4, recovery_s: 1.3}
    # standard QFT design, as for small
    qft:
      frequencies: [0.2, 0.5, 1, 2, 3, 5, 7, 10, 15, 20, 30, 50, 70, 100, 150, 200, 300, 500, 1000, 3000, 10000]
      stability_points: 150
      phase_step_deg: 2.0
      samples: 2000
      # the wide set's heavy loads resonate at 23-30 rad/s with damping down to 0.01: there |T_i|
      # may peak up to M_s = 2.0 (GM 3.5 dB, above the paper's 3.2), but below 15 rad/s, where a
      # peak costs tracking, M_s = 1.10 (PM 54 deg)
      stability: {gm_db: 3.5}
      stability_below: {rad_s: 15.0, pm_deg: 54.0}
      tracking: true
      tracking_fraction: 0.5
      # |S| <= 2 w/sqrt(w^2 + 4^2): disturbance rejection up to 4 rad/s for every plant (without
      # it the least-gain loop leaves the lightest-gain plants too slow for the T_L envelope)
      output_disturbance: {db: 6.0, corner_rad_s: 4.0}
      controller: {real_zeros: 2, real_poles: 2, complex_zeros: 1, complex_poles: 1,
                   gain: [1.0e-3, 1.0e+2], corners_rad_s: [0.1, 3.0e+3], damping: [0.3, 2.0]}
      prefilter: {zeros: 2, poles: 3, tau_range: [2.0e-3, 3.0]}
      pso: {swarm: 40, iterations: 80}
      # Table 3's standard-QFT column ('–' overshoot as 0.0: read as <= 0.1 %)
      paper: {rise_time_s: 1.49, settling_time_s: 2.0, overshoot_pct: 0.0, gm_db: 3.2, pm_deg: 57.0, order: 5}
      constraints: {rise_time_s: 1.4, settling_time_s: 1.9, overshoot_pct: 2.0}

pso:
  method: constricted        # constricted (Clerc-Kennedy, default) | paper (eqs 34-35)
  swarm: 10
  iterations: 40
  seed: 0
  # eqs 34-35 as the paper runs them. The text gives two settings: inertia 1.5 with a swarm of 100,
  # and "population 10, h = 2, c1 = c2 = 2, 100 iterations" as what it finally found sufficient.
  # We take the latter (the one the paper reports as used). Any inertia >= 1 makes the velocity
  # recursion divergent, so velocities are clamped to vmax x (box width) and positions to the box.
  paper: {inertia: 2.0, c1: 2.0, c2: 2.0, swarm: 10, iterations: 100, vmax: 0.2}
  constricted: {chi: 0.7298, c1: 2.05, c2: 2.05}
  # synthesize --refine: three fixed-order refinements of the chosen design (pneuservo_design/refine.py), each a
  # PSO of swarm x iterations in a box of +/- window (log units) around its start, then polish Nelder-Mead iterations
  refine: {swarm: 16, iterations: 40, window: 0.7, polish: 800}
