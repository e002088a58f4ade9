# A heavy-load axis: 5-150 kg, a 30x mass range, worst case over it and plant.yaml's ranges.
case: cyl63
mass: {min: 5.0, max: 150.0, points: 8}
step_m: 0.02
rows: {rise_time_s: 1.0, settling_time_s: 1.5, overshoot_pct: 3.0, gm_db: 8.0, pm_deg: 50.0, order: 5}
load: {force_n: 100.0, band_m: 5.0e-4, recovery_s: 6.0}
