# A fast, light axis: worst case over plant.yaml's ranges and the masses below.
case: cyl32
mass: {min: 0.1, max: 2.0, points: 6}
step_m: 0.01
rows: {rise_time_s: 0.3, settling_time_s: 0.5, overshoot_pct: 1.0, gm_db: 6.0, pm_deg: 45.0, order: 4}
load: {force_n: 10.0, band_m: 2.0e-4, recovery_s: 1.0}
