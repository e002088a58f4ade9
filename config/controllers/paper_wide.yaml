# Combined H-infinity/QFT controller of the seed paper, wide load range (M = 0.1..100 kg).
# Loop convention as in paper_small.yaml: L = K_P K G_p, reference scaled by K_P before F.
case: wide
sensor_gain: 400.0          # V/m, K_P
K:                          # eq (38)
  num: [0.0003002, 0.06373, 30.96, 388.0, 1.55e4]
  den: [1.0, 32.33, 1342.0, 1.236e4, 1.239e5, 4.462e5]
F:                          # eq (39); parasitic pole at about -6e5 rad/s
  num: [0.5, 1.0]
  den: [1.0e-6, 0.6, 1.0]
source:
  K: eq 38
  F: eq 39
  paper_table3: {rise_time_s: 1.03, settling_time_s: 1.3, overshoot_pct: 3.0, gm_db: 9.4, pm_deg: 55.7, order: 5}
