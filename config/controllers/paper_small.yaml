# Combined H-infinity/QFT controller of the seed paper, small load range (M = 0.1..5 kg).
#
# Loop convention (the paper does not state it; we derived it from its Table 3):
#   r [m] --K_P--> r_V [V] --F(s)--> +( )--e [V]--> K(s) --u [V]--> G_p(s) --> y [m]
#                                     -|                                      |
#                                      +------------------ K_P <--------------+
# i.e. the potentiometer gain K_P = 400 V/m is part of the loop: L = K_P K G_p. With L = K G_p
# (no K_P) the nominal margins would be GM ~ 60 dB, PM ~ 90 deg and a crossover of 0.05 rad/s;
# with K_P in the loop they are GM 7.8 dB, PM 54.3 deg (M = 1 kg; 6.8 dB / 53.4 deg at 5 kg),
# against Table 3's 6.35 dB / 53.2 deg, and the wide-range controller gives PM 55.7 deg exactly as
# Table 3. The setpoint is scaled by the same K_P so that y/r = F T has unit DC gain.
case: small
sensor_gain: 400.0          # V/m, K_P
K:                          # eq (36), descending powers of s; u [V] per e [V]
  num: [0.04935, 49.36, 1.234e5]
  den: [1.0, 193.5, 1.266e4, 4.515e5]
F:                          # eq (37); parasitic pole at about -4.9e3 rad/s
  num: [0.07, 1.0]
  den: [3.0e-5, 0.1481, 1.0]
source:
  K: eq 36
  F: eq 37
  paper_table3: {rise_time_s: 0.292, settling_time_s: 0.533, overshoot_pct: 0.0, gm_db: 6.35, pm_deg: 53.2, order: 3}
