# What the controller must do, worst case over the cylinder's set (plant.yaml's ranges times the
# mass range below). The formulas that turn these into bounds, weights and search boxes:
# docs/your-cylinder.md.
case: cyl50
mass: {min: 0.5, max: 20.0, points: 6}   # kg, log-spaced, ends and plant.yaml's nominal included
step_m: 0.01                              # m, the step the time rows are judged on (nonlinear plant)
rows: {rise_time_s: 0.5, settling_time_s: 0.8, overshoot_pct: 2.0, gm_db: 6.0, pm_deg: 45.0, order: 4}
# a 50 N load, back within 0.2 mm in 3 s: above the floor of pneuservo-design limits --project
# examples/cyl50x200 (the least recovery any certified single-loop controller leaves this cylinder)
load: {force_n: 50.0, band_m: 2.0e-4, recovery_s: 3.0}
