# Synthesised by pneuservo-design (H-infinity/QFT). Loop convention as in paper_small.yaml:
# L = K_P K G_p, y/r = F T. Re-run: pneuservo-design synthesize --case small
case: small
sensor_gain: 400.0
K:
  num: [-0.02843404516, -186.4547168, 132857.9313, 23351.25759]
  den: [1.0, 28105.52124, 1026080.68, 147044.9807]
F:
  num: [0.02655915836, 1.0]
  den: [0.004105894582, 0.1285060403, 1.0]
source: {K: 'pneuservo-design synthesize (H-infinity, reduced from order 9)', F: 'pneuservo-design prefilter fit
    (QFT tracking bounds, both domains)'}
design:
  weights: {beta: 35.76344940926657, a: 0.11821562141767566, wc: 2.3437255338243412, zeta1: 2.58096376340436, zeta2: 3.853696456865885,
    wbc: 47.18786366212909, Mu: 47.05954916969222}
  gamma: 0.7191108118791757
  cost: 11.450895982327898
  wm:
    num: [49.066935899784525, 789.6118873629234, 9054.957210621273]
    den: [1.0, 318.7078110780029, 13273.164867908634]
    certificate: 0.04102944774298545
  provenance:
    seed: 0
    pso_method: constricted
    evaluations: 410
    date: '2026-12-14'
    python: 3.11.7
    packages: {control: 0.10.2, slycot: 0.7.1, scipy: 1.17.1, numpy: 2.4.6}
  verification:
    nominal: {rise_time_s: 0.3464542127110239, rise_time_10_90_s: 0.2655627154789762, settling_time_s: 0.46966271930803405,
      overshoot_pct: 0.2831210946568685, peak_s: 1.1905718878454472, peak_t: 1.0024019769107628, wm_t_inf: 0.8640422051471291,
      wp_s_inf: 0.35616581618812626, wu_ks_inf: 11.529834324966858, gm_db: 31.108379940238166, pm_deg: 73.85125852373193,
      order: 3}
    worst: {rise_time_s: 0.4277987610525321, rise_time_10_90_s: 0.3355282921326761, settling_time_s: 0.5935655332910617,
      overshoot_pct: 0.38690073882730047, peak_s: 1.7442229828995315, peak_t: 1.0029856877468628, wm_t_inf: 10.55690299446547,
      wp_s_inf: 0.45625318964954553, wu_ks_inf: 11.529834808071605, gm_db: 9.10305481917274, pm_deg: 64.15886423515093,
      order: 3}
    bounds: {freq_ok: false, time_ok: false, freq_worst_db: 0.014771643104488356, freq_worst_at_rad_s: 0.21610725088083776,
      time_worst: 0.00716069548073299, time_worst_at_s: 0.08, freq_failing_plants: 97, time_failing_plants: 97}
    robust_stability: {wm_t_inf: 0.8640422051471291, certified: true}
  tradeoff:
  - label: chosen (least cost)
    worst: {rise_time_s: 0.4277987610525321, rise_time_10_90_s: 0.3355282921326761, settling_time_s: 0.5935655332910617,
      overshoot_pct: 0.38690073882730047, peak_s: 1.7442229828995315, peak_t: 1.0029856877468628, wm_t_inf: 10.55690299446547,
      wp_s_inf: 0.45625318964954553, wu_ks_inf: 11.529834808071605, gm_db: 9.10305481917274, pm_deg: 64.15886423515093,
      order: 3}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 35.76344940926657, a: 0.11821562141767566, wc: 2.3437255338243412, zeta1: 2.58096376340436,
      zeta2: 3.853696456865885, wbc: 47.18786366212909, Mu: 47.05954916969222}
    K:
      num: [-0.02843404516, -186.4547168, 132857.9313, 23351.25759]
      den: [1.0, 28105.52124, 1026080.68, 147044.9807]
    F:
      num: [0.02655915836, 1.0]
      den: [0.004105894582, 0.1285060403, 1.0]
  - label: fastest (least worst rise time)
    worst: {rise_time_s: 0.3949937333593089, rise_time_10_90_s: 0.3055321443935126, settling_time_s: 0.5188440194091788,
      overshoot_pct: 1.2767563674425553, peak_s: 1.6104692229620274, peak_t: 1.1793785895499658, wm_t_inf: 8.517043026464858,
      wp_s_inf: 0.2324115401501307, wu_ks_inf: 13.184182343430072, gm_db: 9.675666293277066, pm_deg: 50.78665793966755,
      order: 3}
    beats: {rise_time_s: false, settling_time_s: true, overshoot_pct: false, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 10.049025795787305, a: 0.003433845513221504, wc: 1.450015489567464, zeta1: 1.9364099787946272,
      zeta2: 0.8933467039746542, wbc: 57.98987541509259, Mu: 2.2634381737871334}
    K:
      num: [0.01362370484, 3.183989387, 5.959882674, 1.208311876]
      den: [1.0, 20.82634822, 28.11100315, 8.356849543]
    F:
      num: [0.0343515266, 1.0]
      den: [0.003689278169, 0.1644273807, 1.0]
  - label: most robust (largest worst GM)
    worst: {rise_time_s: 0.7547521993272723, rise_time_10_90_s: 0.6493435398925389, settling_time_s: 1.1100007937075844,
      overshoot_pct: 3.0391684067899494, peak_s: 1.4869819721404076, peak_t: 1.0064649863399278, wm_t_inf: 1.32497098936613,
      wp_s_inf: 0.7875958823579682, wu_ks_inf: 3.089258886849078, gm_db: 16.76395298999946, pm_deg: 73.24922272037347,
      order: 3}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 25.179064908443916, a: 0.4513357184632474, wc: 2.8129252652574914, zeta1: 1.5632497931563025,
      zeta2: 5.902482059865766, wbc: 6.418894126410563, Mu: 35.75910749175427}
    K:
      num: [-0.003089943399, 0.5494221163, 9.829483724, 1.796828688]
      den: [1.0, 17.47102956, 204.1195179, 29.35989456]
    F:
      num: [0.680133061, 1.0]
      den: [0.01330804156, 0.6591787057, 1.0]
  - label: closest to the bounds
    worst: {rise_time_s: 0.43787703749117596, rise_time_10_90_s: 0.3453482700482817, settling_time_s: 0.6100230455369031,
      overshoot_pct: 0.6256151865276394, peak_s: 1.8874222714143298, peak_t: 1.0051912177673592, wm_t_inf: 11.747783159639441,
      wp_s_inf: 0.48146337325592814, wu_ks_inf: 20.558158557230264, gm_db: 7.997500705560797, pm_deg: 67.54359572090232,
      order: 3}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 50.84926191817541, a: 0.1214110590891275, wc: 2.6596783609747847, zeta1: 2.790042886046212,
      zeta2: 7.141331323243321, wbc: 61.76980512915779, Mu: 47.88271736139771}
    K:
      num: [-0.02378098165, 0.4316700817, 24823.91719, 4272.01255]
      den: [1.0, 5212.231562, 202958.7933, 24975.88099]
    F:
      num: [0.01564663396, 1.0]
      den: [0.002993891274, 0.1136479037, 1.0]
  - label: paper (eqs 36-39)
    worst: {rise_time_s: 0.31772860525245433, rise_time_10_90_s: 0.2740644588773476, settling_time_s: nan, overshoot_pct: 30.34825742410503,
      peak_s: 21.94577111323423, peak_t: 20.974163139923974, wm_t_inf: 112.51612673921167, wp_s_inf: 3.6729795732373898,
      wu_ks_inf: 4.949649774669232, gm_db: 0.3617743053604888, pm_deg: -81.86154870873003, order: 3}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: false, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 100.0, a: 0.028, wc: 12.5, zeta1: 1.8, zeta2: 4.96, wbc: 50.0, Mu: 15.0}
    K:
      num: [0.04935, 49.36, 123400.0]
      den: [1.0, 193.5, 12660.0, 451500.0]
    F:
      num: [0.07, 1.0]
      den: [3.0e-05, 0.1481, 1.0]
