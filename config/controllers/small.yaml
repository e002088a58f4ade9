# Synthesised by pneuservo-design (H-infinity/QFT). Loop convention as in paper_small.yaml:
# L = K_P K G_p, y/r = F T. Re-run: pneuservo-design synthesize --case small
case: small
sensor_gain: 400.0
K:
  num: [0.007885962651, -17.32579354, 12450.99299, 1803.284194]
  den: [1.0, 1493.335081, 46895.36078, 8953.710962]
F:
  num: [0.000217387674, 0.03001030307, 1.0]
  den: [8.042827626e-06, 0.004275106192, 0.1288461894, 1.0]
source: {K: 'pneuservo-design synthesize (H-infinity, reduced from order 9), then refined: rows first, then the
    bounds and the load (refine.py)', F: 'pneuservo-design prefilter fit (QFT tracking bounds, both domains), then
    refined: rows first, then the bounds and the load'}
design:
  weights: {beta: 69.51840596900423, a: 0.0024411829644297917, wc: 26.452901845928874, zeta1: 0.6301633768433325,
    zeta2: 13.841661581870866, wbc: 40.89175608015761, Mu: 19.23334124197074}
  gamma: 0.6596718494453914
  cost: 2.42407020828876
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
    date: '2026-12-15'
    python: 3.11.7
    packages: {control: 0.10.2, slycot: 0.7.1, scipy: 1.17.1, numpy: 2.4.6}
  verification:
    nominal: {rise_time_s: 0.24937848654338376, rise_time_10_90_s: 0.18913045595155825, settling_time_s: 0.38287166489433666,
      overshoot_pct: 0.0, peak_s: 1.40473114007384, peak_t: 1.0483163634532113, wm_t_inf: 0.9799992047688499, wp_s_inf: 0.45106473392339064,
      wu_ks_inf: 7.7394690703056686, load_peak_m: 0.002046179385357168, load_recovery_s: 0.084, load_steady_error_m: 0.0,
      gm_db: 23.5728996339269, pm_deg: 58.05933922723935, order: 3}
    worst: {rise_time_s: 0.28499998874229626, rise_time_10_90_s: 0.2163802036243588, settling_time_s: 0.40085498095727073,
      overshoot_pct: 0.0, peak_s: 1.5278834737155564, peak_t: 1.0645575199002213, wm_t_inf: 6.310224051043742, wp_s_inf: 0.5619686357527299,
      wu_ks_inf: 7.739471796573503, load_peak_m: 0.003483258716350602, load_recovery_s: 0.47900000000000004, load_steady_error_m: 5.280264423903501e-16,
      gm_db: 12.32118939122196, pm_deg: 56.53814665602894, order: 3}
    bounds: {freq_ok: false, time_ok: false, freq_worst_db: 1.0628779657192444, freq_worst_at_rad_s: 17.158089856100048,
      time_worst: 0.0012918460388052786, time_worst_at_s: 2.428, freq_failing_plants: 325, time_failing_plants: 325}
    robust_stability: {wm_t_inf: 0.9799992047688499, certified: true}
  tradeoff:
  - label: H-infinity design (refined below)
    worst: {rise_time_s: 0.32482484534024375, rise_time_10_90_s: 0.25281034867297564, settling_time_s: 0.44269644098949296,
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
      num: [0.000391943986, 0.04073711918, 1.0]
      den: [8.299394353e-06, 0.004407504694, 0.1309037587, 1.0]
  - label: 'refined: keep what is met'
    worst: {rise_time_s: 0.3249999447728241, rise_time_10_90_s: 0.25368147445940464, settling_time_s: 0.45500680705250446,
      overshoot_pct: 0.0, peak_s: 1.458522409346922, peak_t: 1.0016206415551157, wm_t_inf: 5.3462384280828, wp_s_inf: 0.6852443897328027,
      wu_ks_inf: 11.202871290956024, load_peak_m: 0.003484909728212883, load_recovery_s: 0.47900000000000004, load_steady_error_m: 1.8536306821493533e-16,
      gm_db: 13.103793473212033, pm_deg: 63.130469773738696, order: 3}
    beats: {rise_time_s: false, settling_time_s: true, overshoot_pct: true, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: true}
    weights: {beta: 69.51840596900423, a: 0.0024411829644297917, wc: 26.452901845928874, zeta1: 0.6301633768433325,
      zeta2: 13.841661581870866, wbc: 40.89175608015761, Mu: 19.23334124197074}
    K:
      num: [0.0116140052, -10.82109703, 12073.92939, 2701.989748]
      den: [1.0, 1683.363742, 56482.23885, 13439.11377]
    F:
      num: [0.0003181244332, 0.03761910043, 1.0]
      den: [9.281314764e-06, 0.00491340147, 0.1383720437, 1.0]
    hard_goals: [freq_bounds, gm_db, load_recovery_s, overshoot_pct, pm_deg, robust, settling_time_s, time_bounds]
  - label: 'refined: Table 3 rows first'
    worst: {rise_time_s: 0.24155048282371813, rise_time_10_90_s: 0.18561057687149515, settling_time_s: 0.3216471156242536,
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
      num: [0.0003705107664, 0.03971317309, 1.0]
      den: [6.018906702e-06, 0.003229050006, 0.1117983277, 1.0]
    hard_goals: [robust]
  - label: 'refined: rows first, then the bounds and the load (chosen)'
    worst: {rise_time_s: 0.28499998874229626, rise_time_10_90_s: 0.2163802036243588, settling_time_s: 0.40085498095727073,
      overshoot_pct: 0.0, peak_s: 1.5278834737155564, peak_t: 1.0645575199002213, wm_t_inf: 6.310224051043742, wp_s_inf: 0.5619686357527299,
      wu_ks_inf: 7.739471796573503, load_peak_m: 0.003483258716350602, load_recovery_s: 0.47900000000000004, load_steady_error_m: 5.280264423903501e-16,
      gm_db: 12.32118939122196, pm_deg: 56.53814665602894, order: 3}
    beats: {rise_time_s: true, settling_time_s: true, overshoot_pct: true, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 69.51840596900423, a: 0.0024411829644297917, wc: 26.452901845928874, zeta1: 0.6301633768433325,
      zeta2: 13.841661581870866, wbc: 40.89175608015761, Mu: 19.23334124197074}
    K:
      num: [0.007885962651, -17.32579354, 12450.99299, 1803.284194]
      den: [1.0, 1493.335081, 46895.36078, 8953.710962]
    F:
      num: [0.000217387674, 0.03001030307, 1.0]
      den: [8.042827626e-06, 0.004275106192, 0.1288461894, 1.0]
    hard_goals: [gm_db, load_recovery_s, overshoot_pct, pm_deg, rise_time_s, robust, settling_time_s]
  - label: fastest (least worst rise time)
    worst: {rise_time_s: 0.31974880978184644, rise_time_10_90_s: 0.24563738450514205, settling_time_s: 0.6293911220997742,
      overshoot_pct: 0.0, peak_s: 1.9441849873814596, peak_t: 1.615068432918386, wm_t_inf: 9.564992262972673, wp_s_inf: 5.106763786245986,
      wu_ks_inf: 55.26509200491097, load_peak_m: 0.0034996102350671656, load_recovery_s: 0.428, load_steady_error_m: 6.124535558085779e-17,
      gm_db: 9.046990287363121, pm_deg: -97.85882052050363, order: 3}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: true, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 217.72614087524158, a: 0.0021992548330343107, wc: 34.49106521778787, zeta1: 0.2523816675765943,
      zeta2: 1.3477873333400125, wbc: 17.22890092385451, Mu: 7.4002847842100685}
    K:
      num: [-0.05541335105, 12.61561353, 191.4158901, 38.32050792]
      den: [1.0, 48.8834079, 279.2896494, 256.2186292]
    F:
      num: [0.0009523044378, 0.06431098878, 1.0]
      den: [0.000386026635, 0.01596374568, 0.2192273325, 1.0]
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
    worst: {rise_time_s: 0.3116660559816829, rise_time_10_90_s: 0.23447527755239167, settling_time_s: 0.47882095640260613,
      overshoot_pct: 7.691138725895996e-05, peak_s: 1.4504718678696802, peak_t: 1.2067510138874937, wm_t_inf: 5.196176635781209,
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
      num: [0.1339261508, 0.7383485223, 1.0]
      den: [0.01838466565, 0.2308140575, 0.8706971794, 1.0]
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
