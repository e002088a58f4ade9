# Standard QFT design by pneuservo-design. Loop convention as in paper_small.yaml: L = K_P K G_p, y/r = F T.
# Re-run: pneuservo-design qft --case wide --seed 0 --out config/controllers --force
case: wide
sensor_gain: 400.0
K:
  num: [1.515397427e-09, 7.383583184e-06, 0.02215103453, 40.91795531, 4.109590046]
  den: [1.0, 14.69701442, 198.7451765, 1085.000521, 106.5271973]
F:
  num: [0.001889729652, 0.08821541004, 1.0]
  den: [1.489321052e-05, 0.008253226619, 0.405310679, 1.0]
source: {K: 'pneuservo-design qft --case wide --seed 0 (standard QFT: bounds on the Nichols chart, automatic loop
    shaping for the least high-frequency gain)', F: 'pneuservo-design prefilter fit (QFT tracking bounds, both domains)'}
design:
  method: standard QFT
  structure: {real_zeros: 2, real_poles: 2, complex_zeros: 1, complex_poles: 1}
  parameters: [0.038577848196345056, 2999.9999999999977, 0.10044034394635283, 0.10000000000000002, 7.3963434680434865,
    2999.9999999999977, 0.31204561117615265, 12.001118257590313, 0.3]
  k_hf: 1.5153974267444048e-09
  specs:
    ms: 2.015171597846045
    gm_db: 3.5
    pm_deg: null
    tracking_fraction: 0.5
    frequencies: [0.2, 0.5, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0, 50.0, 70.0, 100.0, 150.0, 200.0, 300.0,
      500.0, 1000.0, 3000.0, 10000.0]
  bounds_check:
    met: {stability: true, tracking: true, output_disturbance: true}
    all_met: true
    nominal_stable: true
    robust_stable: true
  wm:
    num: [45.02343613302273, 115.94107772426015, 346.6013024909293]
    den: [1.0, 14.473031108746143, 879.2440268507987]
    certificate: 0.031360746464502154
  provenance: {seed: 0, swarm: 40, iterations: 80, evaluations: 3240, date: '2026-12-17', python: 3.11.7}
  verification:
    nominal: {rise_time_s: 1.1048522762263089, rise_time_10_90_s: 0.8084949951155094, settling_time_s: 1.6882591187789486,
      overshoot_pct: 0.009491144682693964, peak_s: 1.595408725375769, peak_t: 1.0094370602210632, wm_t_inf: 2.213406906467965,
      wp_s_inf: 0.10216113667195163, wu_ks_inf: 0.05939935675076577, load_peak_m: 0.0020485850674677544, load_recovery_s: 0.494,
      load_steady_error_m: 0.0, gm_db: 9.254584255923376, pm_deg: 60.15337892227927, order: 4}
    worst: {rise_time_s: 1.392592770659105, rise_time_10_90_s: 1.0577376809046917, settling_time_s: 1.9809978644191015,
      overshoot_pct: 0.07512531337825479, peak_s: 1.6999885758173998, peak_t: 1.0126111469447743, wm_t_inf: 22.137518657903783,
      wp_s_inf: 0.13776997787907286, wu_ks_inf: 0.06349015615575757, load_peak_m: 0.0037423252551667804, load_recovery_s: inf,
      load_steady_error_m: 6.263278887976013e-17, gm_db: 7.944697409666857, pm_deg: 59.56221427282614, order: 4}
    bounds: {freq_ok: false, time_ok: false, freq_worst_db: 0.00040748220609015625, freq_worst_at_rad_s: 0.01, time_worst: 0.058345861390384314,
      time_worst_at_s: 0.28300000000000003, freq_failing_plants: 361, time_failing_plants: 361}
    robust_stability: {wm_t_inf: 2.213406906467965, certified: false}
