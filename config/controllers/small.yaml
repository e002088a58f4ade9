# Synthesised by pneuservo-design (H-infinity/QFT). Loop convention as in paper_small.yaml:
# L = K_P K G_p, y/r = F T. Re-run: make design (pneuservo-design synthesize --case small --refine ..., then pneuservo-design refine; the exact steps: source below)
case: small
sensor_gain: 400.0
K:
  num: [0.01573054138, -28.92968947, 27452.3006, 4272.116106]
  den: [1.0, 3308.677716, 101820.353, 15919.48952]
F:
  num: [0.0002600749559, 0.03616203135, 1.0]
  den: [8.7211789e-06, 0.004627062658, 0.1352366039, 1.0]
source: {K: 'pneuservo-design synthesize (H-infinity, reduced from order 9), then refined: rows first, then the
    bounds and the load (refine.py)', F: 'pneuservo-design prefilter fit (QFT tracking bounds, both domains), then
    refined: rows first, then the bounds and the load'}
design:
  weights: {beta: 69.51840596900423, a: 0.0024411829644297917, wc: 26.452901845928874, zeta1: 0.6301633768433325,
    zeta2: 13.841661581870866, wbc: 40.89175608015761, Mu: 19.23334124197074}
  gamma: 0.6596718494453914
  cost: 2.4240702082888084
  wm:
    num: [49.36339368991065, 761.4583829200948, 9983.11213957376]
    den: [1.0, 521.9622759317344, 27796.78264175966]
    certificate: 0.028611844343903847
  provenance:
    seed: 0
    pso_method: constricted
    swarm: 16
    iterations: 80
    evaluations: 1296
    date: '2026-12-17'
    python: 3.11.7
    packages: {control: 0.10.2, slycot: 0.7.1, scipy: 1.17.1, numpy: 2.4.6}
  verification:
    nominal: {rise_time_s: 0.2508932923508687, rise_time_10_90_s: 0.1928120582901312, settling_time_s: 0.38965838949585313,
      overshoot_pct: 0.0, peak_s: 1.4001038909355406, peak_t: 1.0546413308669969, wm_t_inf: 0.9707397656274668,
      wp_s_inf: 0.4509779435004735, wu_ks_inf: 14.696493252219295, load_peak_m: 0.0020447801870586467, load_recovery_s: 0.084,
      load_steady_error_m: 0.0, gm_db: 25.403132061450183, pm_deg: 57.72715260074136, order: 3}
    worst: {rise_time_s: 0.28493299190559596, rise_time_10_90_s: 0.21857351445870388, settling_time_s: 0.402330870527661,
      overshoot_pct: 0.0, peak_s: 1.5554353380599888, peak_t: 1.0711443683679227, wm_t_inf: 6.4474356799739425,
      wp_s_inf: 0.5593037302139912, wu_ks_inf: 14.696505740442811, load_peak_m: 0.0034765783719370455, load_recovery_s: 0.481,
      load_steady_error_m: 2.3322938024448403e-16, gm_db: 11.994455195962988, pm_deg: 56.21014073598772, order: 3}
    bounds: {freq_ok: false, time_ok: false, freq_worst_db: 1.0067965617334282, freq_worst_at_rad_s: 17.639772753140452,
      time_worst: 0.0007133701672733537, time_worst_at_s: 1.219, freq_failing_plants: 163, time_failing_plants: 325}
    robust_stability: {wm_t_inf: 0.9707397656274668, certified: true}
  tradeoff:
  - label: H-infinity design (refined below)
    worst: {rise_time_s: 0.3275631851505437, rise_time_10_90_s: 0.25427373556015564, settling_time_s: 0.4499779666656167,
      overshoot_pct: 0.0, peak_s: 1.334962073387867, peak_t: 1.000899623768756, wm_t_inf: 4.006439087708649, wp_s_inf: 0.7769975584620925,
      wu_ks_inf: 12.154974852483312, load_peak_m: 0.0034943365408902243, load_recovery_s: 0.47500000000000003, load_steady_error_m: 1.665334536937735e-16,
      gm_db: 15.472629455630827, pm_deg: 63.551197767734664, order: 3}
    beats: {rise_time_s: false, settling_time_s: true, overshoot_pct: true, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: true}
    weights: {beta: 69.51840596900423, a: 0.0024411829644297917, wc: 26.452901845928874, zeta1: 0.6301633768433325,
      zeta2: 13.841661581870866, wbc: 40.89175608015761, Mu: 19.23334124197074}
    K:
      num: [0.0130737511, -17.39181476, 18440.83009, 3680.139724]
      den: [1.0, 3310.08748, 97894.82198, 20780.50445]
    F:
      num: [0.0003096481641, 0.0454188075, 1.0]
      den: [9.131802138e-06, 0.004836298698, 0.1371988144, 1.0]
  - label: 'refined: keep what is met'
    worst: {rise_time_s: 0.31999457980981044, rise_time_10_90_s: 0.24678484593820915, settling_time_s: 0.444773656261881,
      overshoot_pct: 0.0, peak_s: 1.4080781251010954, peak_t: 1.0203238768555272, wm_t_inf: 4.793919000368267, wp_s_inf: 0.6674745650929441,
      wu_ks_inf: 12.415519788190812, load_peak_m: 0.003486792576272555, load_recovery_s: 0.47700000000000004, load_steady_error_m: 1.665334536937735e-16,
      gm_db: 13.955141265173602, pm_deg: 60.48080526263726, order: 3}
    beats: {rise_time_s: false, settling_time_s: true, overshoot_pct: true, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: true, time_ok: true}
    weights: {beta: 69.51840596900423, a: 0.0024411829644297917, wc: 26.452901845928874, zeta1: 0.6301633768433325,
      zeta2: 13.841661581870866, wbc: 40.89175608015761, Mu: 19.23334124197074}
    K:
      num: [0.01335555492, -19.27900478, 21677.79292, 4907.444123]
      den: [1.0, 3296.524616, 98695.56817, 23789.2159]
    F:
      num: [0.0002824093887, 0.03946419215, 1.0]
      den: [9.994442465e-06, 0.005176919833, 0.1421720449, 1.0]
    hard_goals: [freq_bounds, gm_db, load_recovery_s, overshoot_pct, pm_deg, robust, settling_time_s, time_bounds]
  - label: 'refined: Table 3 rows first'
    worst: {rise_time_s: 0.24144609372430179, rise_time_10_90_s: 0.18431904441311714, settling_time_s: 0.3238864346850225,
      overshoot_pct: 0.0, peak_s: 1.5450538633706536, peak_t: 1.0605543127332198, wm_t_inf: 6.303131123928548, wp_s_inf: 0.5675336070878557,
      wu_ks_inf: 13.552868500976812, load_peak_m: 0.0034760799162143075, load_recovery_s: 0.481, load_steady_error_m: 1.7763568394002508e-16,
      gm_db: 12.074378563028741, pm_deg: 56.95160559023674, order: 3}
    beats: {rise_time_s: true, settling_time_s: true, overshoot_pct: true, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 69.51840596900423, a: 0.0024411829644297917, wc: 26.452901845928874, zeta1: 0.6301633768433325,
      zeta2: 13.841661581870866, wbc: 40.89175608015761, Mu: 19.23334124197074}
    K:
      num: [0.01445849002, -21.23524804, 24289.83402, 4628.987256]
      den: [1.0, 2998.272759, 92286.85849, 19831.8348]
    F:
      num: [0.0002927152418, 0.04447133153, 1.0]
      den: [6.622587474e-06, 0.003541527985, 0.1171171242, 1.0]
    hard_goals: [robust]
  - label: 'refined: rows first, then the bounds and the load (chosen)'
    worst: {rise_time_s: 0.28493299190559596, rise_time_10_90_s: 0.21857351445870388, settling_time_s: 0.402330870527661,
      overshoot_pct: 0.0, peak_s: 1.5554353380599888, peak_t: 1.0711443683679227, wm_t_inf: 6.4474356799739425,
      wp_s_inf: 0.5593037302139912, wu_ks_inf: 14.696505740442811, load_peak_m: 0.0034765783719370455, load_recovery_s: 0.481,
      load_steady_error_m: 2.3322938024448403e-16, gm_db: 11.994455195962988, pm_deg: 56.21014073598772, order: 3}
    beats: {rise_time_s: true, settling_time_s: true, overshoot_pct: true, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 69.51840596900423, a: 0.0024411829644297917, wc: 26.452901845928874, zeta1: 0.6301633768433325,
      zeta2: 13.841661581870866, wbc: 40.89175608015761, Mu: 19.23334124197074}
    K:
      num: [0.01573054138, -28.92968947, 27452.3006, 4272.116106]
      den: [1.0, 3308.677716, 101820.353, 15919.48952]
    F:
      num: [0.0002600749559, 0.03616203135, 1.0]
      den: [8.7211789e-06, 0.004627062658, 0.1352366039, 1.0]
    hard_goals: [gm_db, load_recovery_s, overshoot_pct, pm_deg, rise_time_s, robust, settling_time_s]
  - label: fastest (least worst rise time)
    worst: {rise_time_s: 0.49398619244106734, rise_time_10_90_s: 0.4205325586175633, settling_time_s: 0.8500171762734529,
      overshoot_pct: 0.24743955343440316, peak_s: 1.9441849873814596, peak_t: 1.615068432918386, wm_t_inf: 9.564992262972673,
      wp_s_inf: 5.106763786245986, wu_ks_inf: 55.26509200491097, load_peak_m: 0.0034996102350671656, load_recovery_s: 0.428,
      load_steady_error_m: 6.124535558085779e-17, gm_db: 9.046990287363121, pm_deg: -97.85882052050363, order: 3}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 217.72614087524158, a: 0.0021992548330343107, wc: 34.49106521778787, zeta1: 0.2523816675765943,
      zeta2: 1.3477873333400125, wbc: 17.22890092385451, Mu: 7.4002847842100685}
    K:
      num: [-0.05541335105, 12.61561353, 191.4158901, 38.32050792]
      den: [1.0, 48.8834079, 279.2896494, 256.2186292]
    F:
      num: [1.864136815, 2.78918264, 1.0]
      den: [0.3778820076, 2.407206541, 2.942932208, 1.0]
  - label: most robust (largest worst GM)
    worst: {rise_time_s: nan, rise_time_10_90_s: nan, settling_time_s: nan, overshoot_pct: 12.672313357489816, peak_s: 1.0512948748452464,
      peak_t: 0.9988144302699321, wm_t_inf: 0.5976771049290585, wp_s_inf: 2.2800336238001515, wu_ks_inf: 2.158019237771012,
      load_peak_m: 0.003528007507302546, load_recovery_s: inf, load_steady_error_m: 1.0942454551722645e-14, gm_db: 26.989412989006386,
      pm_deg: 91.38972260065907, order: 3}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 2.3361810490369357, a: 0.42178972300963347, wc: 38.23314476031524, zeta1: 4.991355019905233,
      zeta2: 2.215784505480995, wbc: 6.407589409858378, Mu: 26.66029518851908}
    K:
      num: [-0.0003612651239, 5412755.238, 2229612760.0, 10845988430.0]
      den: [1.0, 2914897602.0, 165553079600.0, 3900826679000.0]
    F:
      num: [9.0, 6.0, 1.0]
      den: [0.07119935147, 0.8124593466, 1.794858254, 1.0]
  - label: closest to the bounds
    worst: {rise_time_s: 0.3115187711463332, rise_time_10_90_s: 0.23432553872027861, settling_time_s: 0.47698854127444723,
      overshoot_pct: 8.593509259746668e-06, peak_s: 1.4504718678696802, peak_t: 1.2067510138874937, wm_t_inf: 5.196176635781209,
      wp_s_inf: 0.9491217613709824, wu_ks_inf: 10.438480945510442, load_peak_m: 0.003485284748290957, load_recovery_s: 0.47900000000000004,
      load_steady_error_m: 2.8844914977995917e-16, gm_db: 13.547118509860523, pm_deg: 50.659582433070085, order: 3}
    beats: {rise_time_s: false, settling_time_s: true, overshoot_pct: true, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: true, time_ok: false}
    weights: {beta: 169.442872048894, a: 0.009424778885497311, wc: 11.42517588527115, zeta1: 0.6307763883646348,
      zeta2: 4.571874442005289, wbc: 46.08475189268734, Mu: 24.12710444135967}
    K:
      num: [0.0108061007, -7.690802985, 9068.719137, 113383.5819]
      den: [1.0, 1293.423029, 56508.18035, 341526.9835]
    F:
      num: [0.1373661504, 0.7465715974, 1.0]
      den: [0.01886276453, 0.2351794406, 0.8789501263, 1.0]
  - label: paper (eqs 36-39)
    worst: {rise_time_s: 0.31772860526242624, rise_time_10_90_s: 0.27406445897201, settling_time_s: 0.555240706074911,
      overshoot_pct: 0.0, peak_s: 2.229412174961429, peak_t: 1.3689610848402096, wm_t_inf: 3.46952715062445, wp_s_inf: 0.8570590150830839,
      wu_ks_inf: 0.49520530467254836, load_peak_m: 0.003520902231249773, load_recovery_s: 0.295, load_steady_error_m: 8.840612293476327e-18,
      gm_db: 5.691099357592217, pm_deg: 51.548955532455466, order: 3}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: true, gm_db: false, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 100.0, a: 0.028, wc: 12.5, zeta1: 1.8, zeta2: 4.96, wbc: 50.0, Mu: 15.0}
    K:
      num: [0.04935, 49.36, 123400.0]
      den: [1.0, 193.5, 12660.0, 451500.0]
    F:
      num: [0.07, 1.0]
      den: [3.0e-05, 0.1481, 1.0]
