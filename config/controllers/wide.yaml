# Synthesised by pneuservo-design (H-infinity/QFT). Loop convention as in paper_small.yaml:
# L = K_P K G_p, y/r = F T. Re-run: pneuservo-design synthesize --case wide
case: wide
sensor_gain: 400.0
K:
  num: [-0.0003702660233, 814626.2978, 256239233.0, 11739772850.0, 244261936100.0, 39765155190.0]
  den: [1.0, 845806714.1, 100726777900.0, 1394446892000.0, 6505835917000.0, 1223927820000.0]
F:
  num: [0.001697789369, 0.08250344465, 1.0]
  den: [1.594534501e-05, 0.008335524223, 0.1834258596, 1.0]
source: {K: 'pneuservo-design synthesize (H-infinity, reduced from order 9), then refined: Table 3 rows first (refine.py)',
  F: 'pneuservo-design prefilter fit (QFT tracking bounds, both domains), then refined: Table 3 rows first'}
design:
  weights: {beta: 18.825914678218414, a: 0.001049058400503347, wc: 8.470292002706522, zeta1: 1.1859555580227612,
    zeta2: 8.944378864232775, wbc: 1.6093470412276822, Mu: 40.335703194014606}
  gamma: 0.9109264397177448
  cost: 67.19355130295526
  wm:
    num: [45.02343613302273, 115.94107772426015, 346.6013024909293]
    den: [1.0, 14.473031108746143, 879.2440268507987]
    certificate: 0.031360746464502154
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
    nominal: {rise_time_s: 0.7349340392911644, rise_time_10_90_s: 0.5318252385106775, settling_time_s: 1.3160123707736862,
      overshoot_pct: 3.565962900107844, peak_s: 1.3841393058885298, peak_t: 0.9999586735260694, wm_t_inf: 0.9772966504451228,
      wp_s_inf: 0.7057202555748435, wu_ks_inf: 1.5230783322373764, load_peak_m: 0.002048013109975894, load_recovery_s: 0.551,
      load_steady_error_m: 0.0, gm_db: 25.3081483152231, pm_deg: 63.38694180356802, order: 5}
    worst: {rise_time_s: 1.000527587595949, rise_time_10_90_s: 0.7648144850323119, settling_time_s: 1.3849996174727122,
      overshoot_pct: 3.6481827931574395, peak_s: 1.4989221036430442, peak_t: 0.9999587061756531, wm_t_inf: 55.58083258144285,
      wp_s_inf: 0.9626165586051114, wu_ks_inf: 1.577288518484125, load_peak_m: 0.0037062792144004837, load_recovery_s: inf,
      load_steady_error_m: 1.2201173543983578e-14, gm_db: 17.414398194953694, pm_deg: 62.884876082622185, order: 5}
    bounds: {freq_ok: false, time_ok: false, freq_worst_db: 10.779447556299186, freq_worst_at_rad_s: 22.631295683995297,
      time_worst: 0.007946930203500235, time_worst_at_s: 4.2010000000000005, freq_failing_plants: 361, time_failing_plants: 361}
    robust_stability: {wm_t_inf: 0.9772966504451228, certified: true}
  tradeoff:
  - label: H-infinity design (refined below)
    worst: {rise_time_s: 1.248038882449851, rise_time_10_90_s: 0.9241875323772322, settling_time_s: 1.6878351215102136,
      overshoot_pct: 3.434063564307288, peak_s: 1.3944986409830675, peak_t: 0.9999917146798746, wm_t_inf: 38.2862829528396,
      wp_s_inf: 1.1059409738405348, wu_ks_inf: 1.0994217445091614, load_peak_m: 0.0037170395224635144, load_recovery_s: inf,
      load_steady_error_m: 1.2632995441577142e-14, gm_db: 19.86216288033249, pm_deg: 62.68797391119631, order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 18.825914678218414, a: 0.001049058400503347, wc: 8.470292002706522, zeta1: 1.1859555580227612,
      zeta2: 8.944378864232775, wbc: 1.6093470412276822, Mu: 40.335703194014606}
    K:
      num: [-0.0002501048425, 510695.3242, 161391681.2, 7012206409.0, 169785453600.0, 33955829040.0]
      den: [1.0, 772819322.2, 86444073870.0, 1230357895000.0, 5252889907000.0, 1051226876000.0]
    F:
      num: [0.001298854278, 0.07208181814, 1.0]
      den: [3.487961121e-05, 0.0179681122, 0.266153295, 1.0]
  - label: 'refined: keep what is met'
    worst: {rise_time_s: 1.051427157140666, rise_time_10_90_s: 0.7512948407158807, settling_time_s: 2.269435723721284,
      overshoot_pct: 6.872993546257611, peak_s: 1.5582465104163061, peak_t: 1.0652600180596385, wm_t_inf: 28.600007422335754,
      wp_s_inf: 0.942853712644063, wu_ks_inf: 0.9599178630868597, load_peak_m: 0.0037203906054819823, load_recovery_s: 5.9830000000000005,
      load_steady_error_m: 1.6136833096785894e-14, gm_db: 13.935163728345128, pm_deg: 56.17409529634557, order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 18.825914678218414, a: 0.001049058400503347, wc: 8.470292002706522, zeta1: 1.1859555580227612,
      zeta2: 8.944378864232775, wbc: 1.6093470412276822, Mu: 40.335703194014606}
    K:
      num: [-0.0002063075851, 314760.4305, 88538404.09, 3380080928.0, 179725051000.0, 94794127930.0]
      den: [1.0, 357226841.3, 66822494970.0, 965296805700.0, 4855972130000.0, 2013152090000.0]
    F:
      num: [0.002862893562, 0.1070857189, 1.0]
      den: [4.587434583e-05, 0.02354476422, 0.3057956522, 1.0]
    hard_goals: [freq_bounds, gm_db, pm_deg, robust, time_bounds]
  - label: 'refined: Table 3 rows first (chosen)'
    worst: {rise_time_s: 1.000527587595949, rise_time_10_90_s: 0.7648144850323119, settling_time_s: 1.3849996174727122,
      overshoot_pct: 3.6481827931574395, peak_s: 1.4989221036430442, peak_t: 0.9999587061756531, wm_t_inf: 55.58083258144285,
      wp_s_inf: 0.9626165586051114, wu_ks_inf: 1.577288518484125, load_peak_m: 0.0037062792144004837, load_recovery_s: inf,
      load_steady_error_m: 1.2201173543983578e-14, gm_db: 17.414398194953694, pm_deg: 62.884876082622185, order: 5}
    beats: {rise_time_s: true, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 18.825914678218414, a: 0.001049058400503347, wc: 8.470292002706522, zeta1: 1.1859555580227612,
      zeta2: 8.944378864232775, wbc: 1.6093470412276822, Mu: 40.335703194014606}
    K:
      num: [-0.0003702660233, 814626.2978, 256239233.0, 11739772850.0, 244261936100.0, 39765155190.0]
      den: [1.0, 845806714.1, 100726777900.0, 1394446892000.0, 6505835917000.0, 1223927820000.0]
    F:
      num: [0.001697789369, 0.08250344465, 1.0]
      den: [1.594534501e-05, 0.008335524223, 0.1834258596, 1.0]
    hard_goals: [robust]
  - label: 'refined: rows first, then the bounds and the load'
    worst: {rise_time_s: 1.0402088905496314, rise_time_10_90_s: 0.7604035255582118, settling_time_s: 1.378998908427376,
      overshoot_pct: 4.308429608678055, peak_s: 1.5107710132569196, peak_t: 1.0106175575097145, wm_t_inf: 31.61370990072515,
      wp_s_inf: 0.9843303036213444, wu_ks_inf: 1.0010490498083187, load_peak_m: 0.0037265919155146966, load_recovery_s: 5.94,
      load_steady_error_m: 1.944737405684242e-14, gm_db: 14.052735404596921, pm_deg: 59.64196625479951, order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 18.825914678218414, a: 0.001049058400503347, wc: 8.470292002706522, zeta1: 1.1859555580227612,
      zeta2: 8.944378864232775, wbc: 1.6093470412276822, Mu: 40.335703194014606}
    K:
      num: [-0.0001840084466, 203201.0135, 113967134.6, 3951316024.0, 491590840200.0, 166752425800.0]
      den: [1.0, 681419270.5, 154160949100.0, 2575885704000.0, 13466755530000.0, 4868243886000.0]
    F:
      num: [0.0009849324178, 0.06579271599, 1.0]
      den: [1.644020148e-05, 0.008634872417, 0.2093858376, 1.0]
    hard_goals: [gm_db, pm_deg, robust]
  - label: fastest (least worst rise time)
    worst: {rise_time_s: 1.3108766292438392, rise_time_10_90_s: 0.9619248288467463, settling_time_s: 3.1722881116554142,
      overshoot_pct: 8.168668600320771, peak_s: 1.5226432406676598, peak_t: 1.1486719345166525, wm_t_inf: 22.73767434421038,
      wp_s_inf: 0.21693879768777516, wu_ks_inf: 0.5961123407195811, load_peak_m: 0.003727676662065646, load_recovery_s: 5.9990000000000006,
      load_steady_error_m: 1.6140468294551516e-14, gm_db: 20.46717351031603, pm_deg: 51.85682293724602, order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 47.80460840797325, a: 0.004645598136319041, wc: 0.891513134833112, zeta1: 2.7507110919555777,
      zeta2: 8.818377452384903, wbc: 2.158270414932835, Mu: 5.050805675091983}
    K:
      num: [-0.0002306404768, 281831.7438, 140868014.0, 4484068386.0, 131962903100.0, 21970367930.0]
      den: [1.0, 1315352811.0, 92827028440.0, 1461358381000.0, 4179598044000.0, 431904230200.0]
    F:
      num: [0.1439102951, 0.7732226299, 1.0]
      den: [0.02006700441, 0.2670912241, 1.022411323, 1.0]
  - label: most robust (largest worst GM)
    worst: {rise_time_s: 1.3748472983564712, rise_time_10_90_s: 1.0279553366884322, settling_time_s: nan, overshoot_pct: 3.837648501463886,
      peak_s: 1.3936006607021998, peak_t: 0.9998983986436399, wm_t_inf: 26.38776534995036, wp_s_inf: 0.3845261533806426,
      wu_ks_inf: 0.657110167927232, load_peak_m: 0.003725452702637491, load_recovery_s: inf, load_steady_error_m: 1.3669124272337848e-14,
      gm_db: 22.099635314859974, pm_deg: 61.655909419424944, order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 2.285754675336684, a: 0.0016852803902344942, wc: 8.037843582214569, zeta1: 1.045214139440624,
      zeta2: 8.83743179525459, wbc: 2.455842668640949, Mu: 14.011536113915588}
    K:
      num: [-0.0003021950036, 387242.3767, 275180932.0, 7447580303.0, 239117621700.0, 59829351750.0]
      den: [1.0, 2257460038.0, 138909337100.0, 2496710526000.0, 8576929708000.0, 3053821058000.0]
    F:
      num: [0.001272671421, 0.0716307227, 1.0]
      den: [0.0003537279516, 0.01505837141, 0.212952288, 1.0]
  - label: paper (eqs 36-39)
    worst: {rise_time_s: 1.1117359614561229, rise_time_10_90_s: 0.8228249731756739, settling_time_s: 1.9190547369321305,
      overshoot_pct: 2.0701016918641235, peak_s: 1.6886976341726407, peak_t: 1.079507303752865, wm_t_inf: 10.926092081078814,
      wp_s_inf: 0.1547145707744611, wu_ks_inf: 0.03953491668780159, load_peak_m: 0.003743199280470215, load_recovery_s: inf,
      load_steady_error_m: 6.955648351231873e-17, gm_db: 8.01221856665008, pm_deg: 55.18208150930806, order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: true, gm_db: false, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 3.5725, a: 0.013, wc: 4.94, zeta1: 1.38, zeta2: 16.1242, wbc: 10.01, Mu: 11.001}
    K:
      num: [0.0003002, 0.06373, 30.96, 388.0, 15500.0]
      den: [1.0, 32.33, 1342.0, 12360.0, 123900.0, 446200.0]
    F:
      num: [0.5, 1.0]
      den: [1.0e-06, 0.6, 1.0]
