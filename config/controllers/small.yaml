# Synthesised by pneuservo-design (H-infinity/QFT). Loop convention as in paper_small.yaml:
# L = K_P K G_p, y/r = F T. Re-run: pneuservo-design synthesize --case small
case: small
sensor_gain: 400.0
K:
  num: [0.0078855416, 2.544096739, 6459.284596, 34416.77648]
  den: [1.0, 1754.894467, 54321.77949, 208381.3342]
F:
  num: [0.03005636242, 1.0]
  den: [0.003153156798, 0.1500161677, 1.0]
source: {K: 'pneuservo-design synthesize (H-infinity, reduced from order 9), then refined: keep what is met (refine.py)',
  F: 'pneuservo-design prefilter fit (QFT tracking bounds, both domains), then refined: keep what is met'}
design:
  weights: {beta: 80.61192088053865, a: 0.0014299580050425105, wc: 18.086084831377228, zeta1: 2.910296691706843,
    zeta2: 11.13981355505975, wbc: 29.4208236672187, Mu: 23.625800884995716}
  gamma: 0.8982387459741559
  cost: 10.003559098261855
  wm:
    num: [49.066935899784525, 789.6118873629234, 9054.957210621273]
    den: [1.0, 318.7078110780029, 13273.164867908634]
    certificate: 0.04102944774298545
  provenance:
    seed: 0
    pso_method: constricted
    swarm: 16
    iterations: 80
    evaluations: 1296
    date: '2026-12-15'
    python: 3.11.7
    packages: {control: 0.10.2, slycot: 0.7.1, scipy: 1.17.1, numpy: 2.4.6}
  verification:
    nominal: {rise_time_s: 0.3456368523443792, rise_time_10_90_s: 0.26704181443390584, settling_time_s: 0.4669052634896643,
      overshoot_pct: 0.21626023272400818, peak_s: 1.2585154968046863, peak_t: 1.0234604520054613, wm_t_inf: 0.7829998458771822,
      wp_s_inf: 0.6734999128871537, wu_ks_inf: 7.645196415455065, gm_db: 35.7136465510029, pm_deg: 64.79699807292118,
      order: 3}
    worst: {rise_time_s: 0.40966541960647207, rise_time_10_90_s: 0.3195015755281382, settling_time_s: 0.529995380287122,
      overshoot_pct: 0.7309033738234216, peak_s: 1.5425645719689733, peak_t: 1.0986544360449708, wm_t_inf: 8.067796585792928,
      wp_s_inf: 0.8879292387855707, wu_ks_inf: 7.645197854985967, gm_db: 11.138417666623994, pm_deg: 55.21308933075855,
      order: 3}
    bounds: {freq_ok: true, time_ok: false, freq_worst_db: -1.619583059892039e-05, freq_worst_at_rad_s: 0.01, time_worst: 0.0020446880873901787,
      time_worst_at_s: 0.043000000000000003, freq_failing_plants: 0, time_failing_plants: 97}
    robust_stability: {wm_t_inf: 0.7829998458771822, certified: true}
  tradeoff:
  - label: H-infinity design (refined below)
    worst: {rise_time_s: 0.40290751903195443, rise_time_10_90_s: 0.3124865021402415, settling_time_s: 0.5249989665295186,
      overshoot_pct: 0.6026528362117256, peak_s: 1.6526175671174552, peak_t: 1.0954672624540664, wm_t_inf: 9.425617279315228,
      wp_s_inf: 0.8360178308561481, wu_ks_inf: 8.216648361463513, gm_db: 10.125775567662583, pm_deg: 55.17022720616873,
      order: 3}
    beats: {rise_time_s: false, settling_time_s: true, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: true, time_ok: false}
    weights: {beta: 80.61192088053865, a: 0.0014299580050425105, wc: 18.086084831377228, zeta1: 2.910296691706843,
      zeta2: 11.13981355505975, wbc: 29.4208236672187, Mu: 23.625800884995716}
    K:
      num: [0.00844536948, -6.189137078, 7234.535544, 40589.68774]
      den: [1.0, 1655.387211, 57261.83057, 232771.4985]
    F:
      num: [0.0263325303, 1.0]
      den: [0.00344196144, 0.1495947456, 1.0]
  - label: 'refined: keep what is met (chosen)'
    worst: {rise_time_s: 0.40966541960647207, rise_time_10_90_s: 0.3195015755281382, settling_time_s: 0.529995380287122,
      overshoot_pct: 0.7309033738234216, peak_s: 1.5425645719689733, peak_t: 1.0986544360449708, wm_t_inf: 8.067796585792928,
      wp_s_inf: 0.8879292387855707, wu_ks_inf: 7.645197854985967, gm_db: 11.138417666623994, pm_deg: 55.21308933075855,
      order: 3}
    beats: {rise_time_s: false, settling_time_s: true, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: true, time_ok: false}
    weights: {beta: 80.61192088053865, a: 0.0014299580050425105, wc: 18.086084831377228, zeta1: 2.910296691706843,
      zeta2: 11.13981355505975, wbc: 29.4208236672187, Mu: 23.625800884995716}
    K:
      num: [0.0078855416, 2.544096739, 6459.284596, 34416.77648]
      den: [1.0, 1754.894467, 54321.77949, 208381.3342]
    F:
      num: [0.03005636242, 1.0]
      den: [0.003153156798, 0.1500161677, 1.0]
    hard_goals: [freq_bounds, gm_db, pm_deg, robust, settling_time_s, time_bounds]
  - label: 'refined: Table 3 rows first'
    worst: {rise_time_s: 0.3249993739940978, rise_time_10_90_s: 0.2439435086723416, settling_time_s: 0.45499201080476576,
      overshoot_pct: 1.4819752722344592, peak_s: 1.6601405701881846, peak_t: 1.2922334750677866, wm_t_inf: 8.404603110573161,
      wp_s_inf: 0.7753416531362363, wu_ks_inf: 10.105259077325005, gm_db: 11.16921235554208, pm_deg: 45.57495915576666,
      order: 3}
    beats: {rise_time_s: false, settling_time_s: true, overshoot_pct: false, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 80.61192088053865, a: 0.0014299580050425105, wc: 18.086084831377228, zeta1: 2.910296691706843,
      zeta2: 11.13981355505975, wbc: 29.4208236672187, Mu: 23.625800884995716}
    K:
      num: [0.01038850887, -7.588805027, 7211.943007, 47080.79344]
      den: [1.0, 1760.304063, 51485.33531, 212206.3171]
    F:
      num: [0.05210611903, 1.0]
      den: [0.004740683825, 0.1590755991, 1.0]
    hard_goals: [robust]
  - label: fastest (least worst rise time)
    worst: {rise_time_s: 0.3949938257438169, rise_time_10_90_s: 0.3053621319878963, settling_time_s: 0.5184241126388087,
      overshoot_pct: 1.2829565308730695, peak_s: 1.6104692229620274, peak_t: 1.1793785895499658, wm_t_inf: 8.517043026464858,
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
      num: [0.03423739726, 1.0]
      den: [0.00371449489, 0.1644085984, 1.0]
  - label: most robust (largest worst GM)
    worst: {rise_time_s: 0.5012408168281541, rise_time_10_90_s: 0.3388713640718315, settling_time_s: 1.7271026210111924,
      overshoot_pct: 28.953510202894073, peak_s: 1.7700957394048442, peak_t: 1.255769306468944, wm_t_inf: 0.9228652062054022,
      wp_s_inf: 3.9033960128730127, wu_ks_inf: 3.126600683881922, gm_db: 15.9032072780861, pm_deg: 47.75205496862287,
      order: 3}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 61.31553350998492, a: 0.0016342997000500239, wc: 17.974499332016283, zeta1: 2.5984683449184964,
      zeta2: 4.506159769090332, wbc: 2.117552994027264, Mu: 19.63043307653725}
    K:
      num: [0.002879312669, 0.3825392359, 13.19970648, 2.701234181]
      den: [1.0, 21.36647443, 186.331635, 63.99596345]
    F:
      num: [0.7193744949, 1.0]
      den: [0.09714003319, 0.6238016059, 1.0]
  - label: closest to the bounds
    worst: {rise_time_s: 0.414961589821966, rise_time_10_90_s: 0.32535591096427924, settling_time_s: 0.5850277187867202,
      overshoot_pct: 0.29118861548389496, peak_s: 1.69389702171638, peak_t: 1.1427025330985596, wm_t_inf: 9.95071361988137,
      wp_s_inf: 1.0442441946015915, wu_ks_inf: 2.3495332777628595, gm_db: 9.610588748705409, pm_deg: 52.05791812552826,
      order: 3}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 80.66685449133577, a: 0.0014098827816028878, wc: 19.0961075816002, zeta1: 2.7506082003196646,
      zeta2: 8.745143054329997, wbc: 29.335734153823502, Mu: 23.107347644172194}
    K:
      num: [0.01656188996, 387.9387608, 2742504.672, 547777.7657]
      den: [1.0, 631380.9312, 15898168.41, 3479549.775]
    F:
      num: [0.3561123957, 1.0]
      den: [0.04793417002, 0.4819195837, 1.0]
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
