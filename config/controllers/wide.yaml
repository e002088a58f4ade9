# Synthesised by pneuservo-design (H-infinity/QFT). Loop convention as in paper_small.yaml:
# L = K_P K G_p, y/r = F T. Re-run: pneuservo-design synthesize --case wide
case: wide
sensor_gain: 400.0
K:
  num: [-0.002407929171, 8.524309276, 1249.485194, 755069.0634, -1121776.536, 472150356.6]
  den: [1.0, 604.76223, 214842.5807, 39805017.54, 3272020937.0, 14308201150.0]
F:
  num: [0.01416405302, 1.0]
  den: [0.008530471125, 0.1847515433, 1.0]
source: {K: 'pneuservo-design synthesize (H-infinity, reduced from order 9), then refined: keep what is met (refine.py)',
  F: 'pneuservo-design prefilter fit (QFT tracking bounds, both domains), then refined: keep what is met'}
design:
  weights: {beta: 1.0697624493095723, a: 0.5, wc: 0.5, zeta1: 10.000000000000002, zeta2: 29.30622997902391, wbc: 99.99887378988264,
    Mu: 1.0}
  gamma: 0.7853367584757507
  cost: 345.47860331340553
  wm:
    num: [49.20744731185416, 151.01787511652276, 431.98131711928136]
    den: [1.0, 7.942513931519379, 572.3077824065452]
    certificate: 0.06594217658663482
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
    nominal: {rise_time_s: 0.9460486683632685, rise_time_10_90_s: 0.6600060459710078, settling_time_s: 1.9776312488886902,
      overshoot_pct: 6.125084771021605, peak_s: 1.330469388279834, peak_t: 1.011537554403667, wm_t_inf: 0.9798430421677458,
      wp_s_inf: 0.5077685709255609, wu_ks_inf: 2.33361337899501, gm_db: 31.19342688532739, pm_deg: 62.0863045951931,
      order: 5}
    worst: {rise_time_s: 1.2335508173918663, rise_time_10_90_s: 0.907272693117761, settling_time_s: 2.1319047044828983,
      overshoot_pct: 13.593306618407631, peak_s: 1.8103309467110569, peak_t: 1.1602246575786506, wm_t_inf: 65.83869546298172,
      wp_s_inf: 0.8305080432974101, wu_ks_inf: 2.3336133940364787, gm_db: 9.509407171375354, pm_deg: 51.21631535628313,
      order: 5}
    bounds: {freq_ok: false, time_ok: false, freq_worst_db: 4.016569835807363, freq_worst_at_rad_s: 18.644085339704873,
      time_worst: 0.04936031024037345, time_worst_at_s: 0.316, freq_failing_plants: 113, time_failing_plants: 113}
    robust_stability: {wm_t_inf: 0.9798430421677458, certified: true}
  tradeoff:
  - label: H-infinity design (refined below)
    worst: {rise_time_s: 1.3388990887048455, rise_time_10_90_s: 0.9572614750606293, settling_time_s: 2.6828252473174152,
      overshoot_pct: 14.884322490988744, peak_s: 1.7635623470590285, peak_t: 1.2215415870350033, wm_t_inf: 87.27356853388726,
      wp_s_inf: 0.7832794269556019, wu_ks_inf: 2.8090056911475054, gm_db: 9.639531198585233, pm_deg: 48.58668414942653,
      order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 1.0697624493095723, a: 0.5, wc: 0.5, zeta1: 10.000000000000002, zeta2: 29.30622997902391, wbc: 99.99887378988264,
      Mu: 1.0}
    K:
      num: [-0.002961812994, 8.503582389, 480.4894723, 835049.4486, 6333247.504, 521484779.6]
      den: [1.0, 402.7272188, 201978.3467, 45223029.93, 4758533892.0, 15806794110.0]
    F:
      num: [0.01410764248, 1.0]
      den: [0.01592002758, 0.2523512982, 1.0]
  - label: 'refined: keep what is met (chosen)'
    worst: {rise_time_s: 1.2335508173918663, rise_time_10_90_s: 0.907272693117761, settling_time_s: 2.1319047044828983,
      overshoot_pct: 13.593306618407631, peak_s: 1.8103309467110569, peak_t: 1.1602246575786506, wm_t_inf: 65.83869546298172,
      wp_s_inf: 0.8305080432974101, wu_ks_inf: 2.3336133940364787, gm_db: 9.509407171375354, pm_deg: 51.21631535628313,
      order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 1.0697624493095723, a: 0.5, wc: 0.5, zeta1: 10.000000000000002, zeta2: 29.30622997902391, wbc: 99.99887378988264,
      Mu: 1.0}
    K:
      num: [-0.002407929171, 8.524309276, 1249.485194, 755069.0634, -1121776.536, 472150356.6]
      den: [1.0, 604.76223, 214842.5807, 39805017.54, 3272020937.0, 14308201150.0]
    F:
      num: [0.01416405302, 1.0]
      den: [0.008530471125, 0.1847515433, 1.0]
    hard_goals: [freq_bounds, gm_db, robust, time_bounds]
  - label: 'refined: Table 3 rows first'
    worst: {rise_time_s: 1.4287157828136072, rise_time_10_90_s: 1.1025969902561052, settling_time_s: 1.8876341606254692,
      overshoot_pct: 7.805890669325177, peak_s: 1.8816881865705788, peak_t: 1.1680907184246887, wm_t_inf: 112.44329284229035,
      wp_s_inf: 0.8632439150221364, wu_ks_inf: 5.341252067296673, gm_db: 7.660699538433908, pm_deg: 58.62242513404098,
      order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: false, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 1.0697624493095723, a: 0.5, wc: 0.5, zeta1: 10.000000000000002, zeta2: 29.30622997902391, wbc: 99.99887378988264,
      Mu: 1.0}
    K:
      num: [-0.00572753231, 12.58759766, 100.3939348, 1371998.329, 8869943.976, 854979644.4]
      den: [1.0, 367.6824162, 235631.2474, 46641266.31, 6210007133.0, 29568080140.0]
    F:
      num: [0.01416006375, 1.0]
      den: [0.008567049398, 0.1963534064, 1.0]
    hard_goals: [robust]
  - label: fastest (least worst rise time)
    worst: {rise_time_s: 1.3092919596554566, rise_time_10_90_s: 0.921230477933757, settling_time_s: 2.707567714823821,
      overshoot_pct: 16.272953807065726, peak_s: 1.8175391978894628, peak_t: 1.2652813832096712, wm_t_inf: 93.30241325449914,
      wp_s_inf: 0.8074694047118516, wu_ks_inf: 1.6085400719631457, gm_db: 9.292439916792187, pm_deg: 46.736720129603384,
      order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: false, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 3.1934080636290916, a: 0.5, wc: 0.572904022799263, zeta1: 5.708931995576911, zeta2: 40.0, wbc: 58.60959135526077,
      Mu: 21.170245094940217}
    K:
      num: [-0.001599473345, 4.359193184, 41.40801255, 430702.0846, 3536420.814, 277272483.0]
      den: [1.0, 276.0820062, 139535.4506, 25623148.97, 2532453800.0, 8022676859.0]
    F:
      num: [0.007320588669, 1.0]
      den: [0.01623881449, 0.2549547951, 1.0]
  - label: most robust (largest worst GM)
    worst: {rise_time_s: 1.316661842001866, rise_time_10_90_s: 0.9210645615655269, settling_time_s: 2.626572439868148,
      overshoot_pct: 18.16277382932505, peak_s: 1.7509142530414816, peak_t: 1.3582401636189028, wm_t_inf: 88.72277309452528,
      wp_s_inf: 0.4999452030755824, wu_ks_inf: 0.9901392981358205, gm_db: 12.754848086462152, pm_deg: 43.24414998862815,
      order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 0.5, a: 0.5, wc: 5.928128637133438, zeta1: 0.7284697538113142, zeta2: 8.860457629857637, wbc: 2.0637190809391877,
      Mu: 11.348298585206672}
    K:
      num: [-0.0003347622994, 501203.269, 249146289.5, 2927277730.0, 129033760700.0, 163522477000.0]
      den: [1.0, 1840703123.0, 65176858020.0, 1358242280000.0, 5440542691000.0, 5108993872000.0]
    F:
      num: [0.009712236803, 1.0]
      den: [0.01011071258, 0.2363602481, 1.0]
  - label: paper (eqs 36-39)
    worst: {rise_time_s: 1.111735961436081, rise_time_10_90_s: 0.8228249726277181, settling_time_s: 2.2180229569101426,
      overshoot_pct: 36.257626717902, peak_s: 3.017233029058285, peak_t: 2.0401111730740524, wm_t_inf: 21.914422132138522,
      wp_s_inf: 0.1547145707744611, wu_ks_inf: 0.0595797020357697, gm_db: 3.5340097740627785, pm_deg: 37.885563040005565,
      order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: false, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 3.5725, a: 0.013, wc: 4.94, zeta1: 1.38, zeta2: 16.1242, wbc: 10.01, Mu: 11.001}
    K:
      num: [0.0003002, 0.06373, 30.96, 388.0, 15500.0]
      den: [1.0, 32.33, 1342.0, 12360.0, 123900.0, 446200.0]
    F:
      num: [0.5, 1.0]
      den: [1.0e-06, 0.6, 1.0]
