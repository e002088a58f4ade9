# Standard QFT design by pneuservo-design. Loop convention as in paper_small.yaml: L = K_P K G_p, y/r = F T.
# Re-run: pneuservo-design qft --case small --seed 0 --out config/controllers --force
case: small
sensor_gain: 400.0
K:
  num: [0.6588873469]
  den: [1.0, 12.26566572]
F:
  num: [0.05172143406, 0.5653073617, 1.0]
  den: [0.0004903299766, 0.03455277036, 0.537797906, 1.0]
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
    num: [49.3635728641268, 761.4514975851448, 9983.114520289366]
    den: [1.0, 521.9649573864358, 27796.554690427485]
    certificate: 0.02861229882402766
  provenance: {seed: 0, swarm: 24, iterations: 60, evaluations: 1464, date: '2026-12-18', python: 3.11.7}
  verification:
    nominal: {rise_time_s: 0.3958950638224616, rise_time_10_90_s: 0.325420911186043, settling_time_s: 0.544474176443889,
      overshoot_pct: 0.0, peak_s: 1.199685274700269, peak_t: 0.9999990292782414, wm_t_inf: 0.35914892216470357,
      wp_s_inf: 3.0550846223740438, wu_ks_inf: 0.20835451320859277, load_peak_m: 0.0020479913688536697, load_recovery_s: 0.394,
      load_steady_error_m: 0.0, gm_db: 47.532341261713924, pm_deg: 72.17816495048419, order: 1}
    worst: {rise_time_s: 0.6370000218404216, rise_time_10_90_s: 0.5538374609613499, settling_time_s: 1.048858646871911,
      overshoot_pct: 4.520988827749761e-06, peak_s: 1.204585464898178, peak_t: 0.999999049033813, wm_t_inf: 0.47526896592983037,
      wp_s_inf: 4.267647967292975, wu_ks_inf: 0.20835464759839503, load_peak_m: 0.003530328119997923, load_recovery_s: 0.668,
      load_steady_error_m: 5.997336866692187e-17, gm_db: 34.4823822760131, pm_deg: 71.97703123969364, order: 1}
    bounds: {freq_ok: false, time_ok: false, freq_worst_db: 0.0012126895623896655, freq_worst_at_rad_s: 0.6362198492657489,
      time_worst: 5.200112328297181e-06, time_worst_at_s: 1.583, freq_failing_plants: 81, time_failing_plants: 6}
    robust_stability: {wm_t_inf: 0.35914892216470357, certified: true}
