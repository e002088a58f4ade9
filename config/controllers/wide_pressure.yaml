# Position law wide.yaml plus chamber-pressure feedback, by pneuservo-design.
# u = K (F K_P r - K_P y) - H (P_a - P_b). Re-run: pneuservo-design pressure --case wide --out config/controllers --force
version: 2
case: wide
sensor_gain: 400.0
K:
  num: [-0.0001534070621, 661851.4297, 199168137.7, 4839253191.0, 257759691000.0, 52128728060.0]
  den: [1.0, 1020358162.0, 67175878600.0, 863472277600.0, 5699527386000.0, 824084509200.0]
F:
  num: [0.001260943926, 0.07180844139, 1.0]
  den: [1.591708119e-05, 0.008396802413, 0.2211309084, 1.0]
pressure:
  signal: load_pressure
  H:
    num: [2.972362794946056e-06, 0.0]
    den: [1.0, 12.05487551636476]
source: {K: 'the wide controller (config/controllers/wide.yaml), unchanged', F: 'the wide controller, unchanged',
  H: 'pneuservo-design pressure: dynamic pressure feedback g s/(s + w_h), g and w_h from a log grid (pressure/search.py)'}
design:
  orders: {K: 5, F: 3, H: 1}
  pressure_feedback: {gain_v_per_pa: 2.972362794946056e-06, corner_rad_s: 12.05487551636476}
  search: {grid: 12 x 12 log-spaced pairs, evaluated: 144, feasible_on_grid: 14, certification_attempts: 1}
  certificate:
    claim: stable, margins at both loop-breaking points, Table 3 rows and the load goal; worst case over the grid
      and the sample, at every transducer gain error
    plants: 2361
    samples: 2000
    sample_seed: 0
    gain_errors: [0.99, 1.0, 1.01]
    certified: true
    misses: []
    worst: {rise_time_s: 0.8859262806583676, settling_time_s: 1.1754544408573582, overshoot_pct: 2.2550965454231964,
      position_gm_db: 9.557804059087449, position_pm_deg: 59.54738715476714, pressure_gm_db: 25.315271590081085,
      pressure_pm_deg: 71.01735243989786, load_peak_m: 0.004325400953098795, load_recovery_s: 0.93, load_steady_error_m: 0.0,
      max_pole_real: -0.2063427744047291}
  date: '2026-12-18'
