# Standard QFT design by pneuservo-design. Loop convention as in paper_small.yaml: L = K_P K G_p, y/r = F T.
# Re-run: pneuservo-design qft --case small --seed 0 --out config/controllers/qft_small.yaml
case: small
sensor_gain: 400.0
K:
  num: [0.6588873469]
  den: [1.0, 12.26566572]
F:
  num: [0.1294604692, 1.229144297, 1.0]
  den: [0.001184667319, 0.07698799274, 1.186240426, 1.0]
source: {K: 'pneuservo-design qft --case small --seed 0 (standard QFT: bounds on the Nichols chart, automatic loop
    shaping for the least high-frequency gain)', F: 'pneuservo-design prefilter fit (QFT tracking bounds, both domains)'}
design:
  method: standard QFT
  structure: {real_zeros: 1, real_poles: 2, complex_zeros: 0, complex_poles: 0}
  parameters: [0.05371802574431197, 0.10000000000000002, 0.10000000000000002, 12.265665718883948]
  k_hf: 0.6588873468581328
  specs:
    ms: 1.1316709448287643
    gm_db: 5.5
    pm_deg: null
    tracking_fraction: 0.5
    frequencies: [0.5, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0, 50.0, 70.0, 100.0, 150.0, 200.0, 300.0,
      500.0, 1000.0, 3000.0, 10000.0]
  bounds_check:
    met: {stability: true, tracking: true}
    all_met: true
    nominal_stable: true
    robust_stable: true
  wm:
    num: [49.36339368991065, 761.4583829200948, 9983.11213957376]
    den: [1.0, 521.9622759317344, 27796.78264175966]
    certificate: 0.028611844343903847
  provenance: {seed: 0, swarm: 24, iterations: 60, evaluations: 1464, date: '2026-12-17', python: 3.11.7}
  verification:
    nominal: {rise_time_s: 0.3701100577498903, rise_time_10_90_s: 0.3019098950504973, settling_time_s: 0.48867274073172173,
      overshoot_pct: 0.8094821849319755, peak_s: 1.199685274700269, peak_t: 0.9999990292782414, wm_t_inf: 0.3591458912702984,
      wp_s_inf: 3.0550846223740438, wu_ks_inf: 0.20835451320859277, load_peak_m: 0.0020479913688513153, load_recovery_s: 0.394,
      load_steady_error_m: 0.0, gm_db: 47.532341261713924, pm_deg: 72.17816495048419, order: 1}
    worst: {rise_time_s: 0.6030000476060117, rise_time_10_90_s: 0.5227830353871932, settling_time_s: 0.9753881056866321,
      overshoot_pct: 0.8798668050219227, peak_s: 1.204585464898178, peak_t: 0.999999049033813, wm_t_inf: 0.4752697237443176,
      wp_s_inf: 4.267647967292975, wu_ks_inf: 0.20835464759839503, load_peak_m: 0.0035303281199978364, load_recovery_s: 0.668,
      load_steady_error_m: 4.49800265001914e-17, gm_db: 34.4823822760131, pm_deg: 71.97703123969364, order: 1}
    bounds: {freq_ok: true, time_ok: true, freq_worst_db: -5.294862208198264e-07, freq_worst_at_rad_s: 0.01, time_worst: -0.00021555376171733445,
      time_worst_at_s: 2.077, freq_failing_plants: 0, time_failing_plants: 0}
    robust_stability: {wm_t_inf: 0.3591458912702984, certified: true}
