# The law of small_pressure.yaml with a rest band, by pneuservo-design: |e| <= rest_band_m drives nothing.
# Re-run: pneuservo-design rest-band --controller small --controller small_pressure --out config/controllers --force
version: 3
case: small
sensor_gain: 400.0
rest_band_m: 0.00017
K:
  num: [0.01573054138, -28.92968947, 27452.3006, 4272.116106]
  den: [1.0, 3308.677716, 101820.353, 15919.48952]
F:
  num: [0.0002600749559, 0.03616203135, 1.0]
  den: [8.7211789e-06, 0.004627062658, 0.1352366039, 1.0]
pressure:
  signal: load_pressure
  H:
    num: [6.728653727602244e-06, 0.0]
    den: [1.0, 12.32846739442066]
source: {K: 'the small controller (config/controllers/small.yaml), unchanged', F: 'the small controller, unchanged',
  H: 'pneuservo-design pressure: dynamic pressure feedback g s/(s + w_h), g and w_h from a log grid (pressure/search.py)',
  rest_band_m: 'pneuservo-design rest-band --controller small --controller small_pressure: ranked on the Monte Carlo
    cylinders (montecarlo/rest_band.py)'}
design:
  orders: {K: 3, F: 3, H: 1}
  pressure_feedback: {gain_v_per_pa: 6.728653727602244e-06, corner_rad_s: 12.32846739442066}
  search: {grid: 12 x 12 log-spaced pairs, evaluated: 144, feasible_on_grid: 104, certification_attempts: 1}
  certificate:
    claim: stable, margins at both loop-breaking points, Table 3 rows and the load goal; worst case over the grid
      and the sample, at every transducer gain error
    plants: 2325
    samples: 2000
    sample_seed: 0
    gain_errors: [0.99, 1.0, 1.01]
    certified: true
    misses: []
    worst: {rise_time_s: 0.2842479294556252, settling_time_s: 0.4009240054307658, overshoot_pct: 0.0, position_gm_db: 13.389651402633092,
      position_pm_deg: 54.79954833606587, pressure_gm_db: 58.30146165490275, pressure_pm_deg: 105.35333452498504,
      load_peak_m: 0.003806937850202804, load_recovery_s: 0.202, load_steady_error_m: 0.0, max_pole_real: -0.1555774009886849}
  date: '2026-12-18'
  rest_band:
    base: small_pressure
    friction_model: stick
    box: default
    seed: 0
    screen_samples: 600
    confirm_samples: 2000
    goal_rows: [load recovery, overshoot_pct (Table 3), rise_time_s (Table 3), settling_time_s (Table 3), stable]
    candidates:
    - {law: small, band_m: 0.0, screen_goal_yield: 0.6517}
    - {law: small, band_m: 5.0e-05, screen_goal_yield: 0.67}
    - {law: small, band_m: 0.0001, screen_goal_yield: 0.7267}
    - {law: small, band_m: 0.00013000000000000002, screen_goal_yield: 0.7733}
    - {law: small, band_m: 0.00015000000000000001, screen_goal_yield: 0.815}
    - {law: small, band_m: 0.00017, screen_goal_yield: 0.8317}
    - {law: small_pressure, band_m: 0.0, screen_goal_yield: 0.4717}
    - {law: small_pressure, band_m: 5.0e-05, screen_goal_yield: 0.6867}
    - {law: small_pressure, band_m: 0.0001, screen_goal_yield: 0.77}
    - {law: small_pressure, band_m: 0.00013000000000000002, screen_goal_yield: 0.8117}
    - {law: small_pressure, band_m: 0.00015000000000000001, screen_goal_yield: 0.8467, confirm_goal_yield: 0.834}
    - {law: small_pressure, band_m: 0.00017, screen_goal_yield: 0.8583, confirm_goal_yield: 0.854}
    seconds: 64.4
    date: '2026-12-22'
