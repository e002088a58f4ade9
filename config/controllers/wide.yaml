# Synthesised by pneuservo-design (H-infinity/QFT). Loop convention as in paper_small.yaml:
# L = K_P K G_p, y/r = F T. Re-run: make design (pneuservo-design synthesize --case wide --refine ..., then pneuservo-design refine; the exact steps: source below)
case: wide
sensor_gain: 400.0
K:
  num: [-0.0001534070621, 661851.4297, 199168137.7, 4839253191.0, 257759691000.0, 52128728060.0]
  den: [1.0, 1020358162.0, 67175878600.0, 863472277600.0, 5699527386000.0, 824084509200.0]
F:
  num: [0.001260943926, 0.07180844139, 1.0]
  den: [1.591708119e-05, 0.008396802413, 0.2211309084, 1.0]
source: {K: 'pneuservo-design synthesize (H-infinity, reduced from order 9), then refined: rows first, then the
    bounds and the load (refine.py); then refined again: rows first, certified by a W_m fitted to K (pneuservo-design
    refine, seed 1)', F: 'pneuservo-design prefilter fit (QFT tracking bounds, both domains), then refined: rows
    first, then the bounds and the load; then refined again: rows first, certified by a W_m fitted to K (pneuservo-design
    refine, seed 1)'}
design:
  weights: {beta: 18.825914678218414, a: 0.001049058400503347, wc: 8.470292002706522, zeta1: 1.1859555580227612,
    zeta2: 8.944378864232775, wbc: 1.6093470412276822, Mu: 40.335703194014606}
  gamma: 0.9109264397177448
  cost: 67.1935513028881
  wm:
    num: [196.36544004399866, 782.7426749388231, 14574.968735622873, 29126.29740316902]
    den: [1.0, 60.940377272192876, 2143.8377598528627, 56451.346323453174]
    certificate: 0.17874081601749026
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
    nominal: {rise_time_s: 0.6611993167532496, rise_time_10_90_s: 0.4532951912608546, settling_time_s: 0.9895447341786406,
      overshoot_pct: 2.045185299176455, peak_s: 1.5467776688851052, peak_t: 1.0140383828139072, wm_t_inf: 0.9489377432365598,
      wp_s_inf: 0.5889244968730444, wu_ks_inf: 1.571544577698033, load_peak_m: 0.002048175218829692, load_recovery_s: 0.431,
      load_steady_error_m: 0.0, gm_db: 12.765997730558322, pm_deg: 61.09811575645875, order: 5}
    worst: {rise_time_s: 0.8879071208843836, rise_time_10_90_s: 0.6508845427475209, settling_time_s: 1.1748728356014013,
      overshoot_pct: 2.1427085028262516, peak_s: 1.6311488602887843, peak_t: 1.0144884794919766, wm_t_inf: 58.87996265653129,
      wp_s_inf: 0.8155250100616527, wu_ks_inf: 1.6951876247694402, load_peak_m: 0.003710835649582843, load_recovery_s: 5.973,
      load_steady_error_m: 2.993999592911158e-14, gm_db: 10.70848533135617, pm_deg: 60.234392501562695, order: 5}
    bounds: {freq_ok: false, time_ok: false, freq_worst_db: 5.03262723891106, freq_worst_at_rad_s: 22.631295683995297,
      time_worst: 0.02370427032331679, time_worst_at_s: 2.194, freq_failing_plants: 361, time_failing_plants: 361}
    robust_stability: {wm_t_inf: 0.9489377432365598, certified: true}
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
  - label: 'refined: Table 3 rows first'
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
  - label: 'refined: rows first, certified by a W_m fitted to K'
    worst: {rise_time_s: 1.0007742189112165, rise_time_10_90_s: 0.7634680850712894, settling_time_s: 1.349974615625569,
      overshoot_pct: 3.2744913171742107, peak_s: 1.5282833097967514, peak_t: 0.9999830192989854, wm_t_inf: 46.5907420017372,
      wp_s_inf: 0.9316869678224854, wu_ks_inf: 1.8014858426717069, load_peak_m: 0.0037026330399868293, load_recovery_s: inf,
      load_steady_error_m: 1.0527946740721608e-14, gm_db: 16.307170767524067, pm_deg: 63.03309330428425, order: 5}
    beats: {rise_time_s: true, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 18.825914678218414, a: 0.001049058400503347, wc: 8.470292002706522, zeta1: 1.1859555580227612,
      zeta2: 8.944378864232775, wbc: 1.6093470412276822, Mu: 40.335703194014606}
    K:
      num: [-0.0003459327195, 790973.6156, 282492461.7, 12376282970.0, 282516970600.0, 47558722960.0]
      den: [1.0, 812394389.6, 98831592940.0, 1470990711000.0, 7265393543000.0, 1288906220000.0]
    F:
      num: [0.001892191214, 0.08699864866, 1.0]
      den: [1.994843963e-05, 0.0103843169, 0.2070485437, 1.0]
    hard_goals: [robust]
  - label: 'refined: rows first, then the bounds and the load'
    worst: {rise_time_s: 1.0001102696227868, rise_time_10_90_s: 0.7598425748525793, settling_time_s: 1.409945735200135,
      overshoot_pct: 3.544741437787735, peak_s: 1.4917087548660073, peak_t: 1.003889373001277, wm_t_inf: 18.478331611294568,
      wp_s_inf: 1.0448639616752338, wu_ks_inf: 0.9472218333816201, load_peak_m: 0.0037222259723855853, load_recovery_s: 5.985,
      load_steady_error_m: 2.952730595156143e-14, gm_db: 13.36830970338301, pm_deg: 63.29560369301771, order: 5}
    beats: {rise_time_s: true, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 18.825914678218414, a: 0.001049058400503347, wc: 8.470292002706522, zeta1: 1.1859555580227612,
      zeta2: 8.944378864232775, wbc: 1.6093470412276822, Mu: 40.335703194014606}
    K:
      num: [-0.0001820563901, 886603.1842, 331474067.5, 8025307474.0, 481829510300.0, 88487852340.0]
      den: [1.0, 1716039909.0, 201457204700.0, 2510075084000.0, 13957892430000.0, 2284972178000.0]
    F:
      num: [0.001412324791, 0.07535238029, 1.0]
      den: [8.704502975e-06, 0.004558316067, 0.1475452953, 1.0]
    hard_goals: [gm_db, pm_deg, rise_time_s, robust]
  - label: fastest (least worst rise time)
    worst: {rise_time_s: 1.3108685820508803, rise_time_10_90_s: 0.9616841305444138, settling_time_s: 3.179945225527197,
      overshoot_pct: 8.185091779349607, peak_s: 1.5226432406676598, peak_t: 1.1486719345166525, wm_t_inf: 22.73767434421038,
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
      num: [0.1416519571, 0.7651714724, 1.0]
      den: [0.0198533117, 0.2634650857, 1.014066181, 1.0]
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
  - label: 'refined again: rows first, certified by a W_m fitted to K (chosen)'
    worst: {rise_time_s: 0.8879071208843836, rise_time_10_90_s: 0.6508845427475209, settling_time_s: 1.1748728356014013,
      overshoot_pct: 2.1427085028262516, peak_s: 1.6311488602887843, peak_t: 1.0144884794919766, wm_t_inf: 58.87996265653129,
      wp_s_inf: 0.8155250100616527, wu_ks_inf: 1.6951876247694402, load_peak_m: 0.003710835649582843, load_recovery_s: 5.973,
      load_steady_error_m: 2.993999592911158e-14, gm_db: 10.70848533135617, pm_deg: 60.234392501562695, order: 5}
    beats: {rise_time_s: true, settling_time_s: true, overshoot_pct: true, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 18.825914678218414, a: 0.001049058400503347, wc: 8.470292002706522, zeta1: 1.1859555580227612,
      zeta2: 8.944378864232775, wbc: 1.6093470412276822, Mu: 40.335703194014606}
    K:
      num: [-0.0001534070621, 661851.4297, 199168137.7, 4839253191.0, 257759691000.0, 52128728060.0]
      den: [1.0, 1020358162.0, 67175878600.0, 863472277600.0, 5699527386000.0, 824084509200.0]
    F:
      num: [0.001260943926, 0.07180844139, 1.0]
      den: [1.591708119e-05, 0.008396802413, 0.2211309084, 1.0]
    hard_goals: [robust]
