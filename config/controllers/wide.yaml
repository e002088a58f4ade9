# Synthesised by pneuservo-design (H-infinity/QFT). Loop convention as in paper_small.yaml:
# L = K_P K G_p, y/r = F T. Re-run: pneuservo-design synthesize --case wide
case: wide
sensor_gain: 400.0
K:
  num: [0.0002755364978, 4706.672128, 1189827.7, 99309464.13, 1868512726.0, 30416979420.0]
  den: [1.0, 4450375.255, 1449965788.0, 43726275480.0, 428188759400.0, 1095606236000.0]
F:
  num: [0.5553712812, 1.0]
  den: [0.07045382434, 0.8657204047, 1.0]
source: {K: 'pneuservo-design synthesize (H-infinity, reduced from order 9)', F: 'pneuservo-design prefilter fit
    (QFT tracking bounds, both domains)'}
design:
  weights: {beta: 3.6632121929221735, a: 0.12466634828273081, wc: 0.5, zeta1: 10.000000000000002, zeta2: 40.0, wbc: 1.0,
    Mu: 17.8294876241775}
  gamma: 0.7919326362229231
  cost: 69.0333512056628
  wm:
    num: [49.20744731185416, 151.01787511652276, 431.98131711928136]
    den: [1.0, 7.942513931519379, 572.3077824065452]
    certificate: 0.06594217658663482
  provenance:
    seed: 0
    pso_method: constricted
    evaluations: 410
    date: '2026-12-14'
    python: 3.11.7
    packages: {control: 0.10.2, slycot: 0.7.1, scipy: 1.17.1, numpy: 2.4.6}
  verification:
    nominal: {rise_time_s: 1.2350841968764177, rise_time_10_90_s: 0.8984698421289576, settling_time_s: 2.8733539923406766,
      overshoot_pct: 1.4524059815516077, peak_s: 1.4677974774796656, peak_t: 1.0653018882443908, wm_t_inf: 0.7548054357183177,
      wp_s_inf: 0.2461927099124095, wu_ks_inf: 1.0572962126644847, gm_db: 20.568042000098593, pm_deg: 56.449011902179706,
      order: 5}
    worst: {rise_time_s: 1.6429987516984352, rise_time_10_90_s: 1.2545510848660162, settling_time_s: 2.876999611842144,
      overshoot_pct: 7.519583179879086, peak_s: 1.7899404434554567, peak_t: 1.3519398696286906, wm_t_inf: 42.2368091744789,
      wp_s_inf: 0.29961389128842203, wu_ks_inf: 1.0572962237332753, gm_db: 14.591042794473585, pm_deg: 43.5944306899913,
      order: 5}
    bounds: {freq_ok: false, time_ok: false, freq_worst_db: 3.8736944538781657, freq_worst_at_rad_s: 6.510693555481462,
      time_worst: 0.11329107928038448, time_worst_at_s: 0.579, freq_failing_plants: 113, time_failing_plants: 113}
    robust_stability: {wm_t_inf: 0.7548054357183177, certified: true}
  tradeoff:
  - label: chosen (least cost)
    worst: {rise_time_s: 1.6429987516984352, rise_time_10_90_s: 1.2545510848660162, settling_time_s: 2.876999611842144,
      overshoot_pct: 7.519583179879086, peak_s: 1.7899404434554567, peak_t: 1.3519398696286906, wm_t_inf: 42.2368091744789,
      wp_s_inf: 0.29961389128842203, wu_ks_inf: 1.0572962237332753, gm_db: 14.591042794473585, pm_deg: 43.5944306899913,
      order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 3.6632121929221735, a: 0.12466634828273081, wc: 0.5, zeta1: 10.000000000000002, zeta2: 40.0,
      wbc: 1.0, Mu: 17.8294876241775}
    K:
      num: [0.0002755364978, 4706.672128, 1189827.7, 99309464.13, 1868512726.0, 30416979420.0]
      den: [1.0, 4450375.255, 1449965788.0, 43726275480.0, 428188759400.0, 1095606236000.0]
    F:
      num: [0.5553712812, 1.0]
      den: [0.07045382434, 0.8657204047, 1.0]
  - label: fastest (least worst rise time)
    worst: {rise_time_s: 1.3501845800107488, rise_time_10_90_s: 0.9169159370461623, settling_time_s: 3.908639344503694,
      overshoot_pct: 15.166279646274749, peak_s: 4.32385547592256, peak_t: 3.4867955091775698, wm_t_inf: 366.5481851916493,
      wp_s_inf: 0.3706691693557896, wu_ks_inf: 1.800669595217457, gm_db: 2.033113191701989, pm_deg: -54.22219921249717,
      order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: false, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 4.264380242829967, a: 0.003433845513221504, wc: 0.725007744783732, zeta1: 1.9364099787946272,
      zeta2: 0.9735062786776341, wbc: 22.079526514765835, Mu: 2.2634381737871334}
    K:
      num: [0.002417740829, 3.393693829, 12129.33392, 257050.3125, 8913967.473, 1843778.049]
      den: [1.0, 8120.27842, 671998.2029, 85902786.77, 235988538.9, 55147148.6]
    F:
      num: [0.005231196532, 1.0]
      den: [0.0313758662, 0.3543536163, 1.0]
  - label: most robust (largest worst GM)
    worst: {rise_time_s: 2.2828101777043965, rise_time_10_90_s: 1.8748276144869753, settling_time_s: 3.5399968621149207,
      overshoot_pct: 8.388353988887598, peak_s: 1.361009916303592, peak_t: 1.001485138917892, wm_t_inf: 30.126319225205645,
      wp_s_inf: 0.7975111086651167, wu_ks_inf: 0.7692454694811709, gm_db: 20.461937652558344, pm_deg: 64.3861346591512,
      order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: true, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 11.329298151027833, a: 0.5, wc: 0.5, zeta1: 10.000000000000002, zeta2: 40.0, wbc: 1.0, Mu: 20.755806118333943}
    K:
      num: [-0.0002492559962, 88304.61167, 55484779.94, 1975184365.0, 37570665190.0, 3948860632.0]
      den: [1.0, 215999146.2, 62217816920.0, 714824439200.0, 2439150316000.0, 240370221100.0]
    F:
      num: [0.4260439567, 1.0]
      den: [0.0542033858, 0.4656923015, 1.0]
  - label: closest to the bounds
    worst: {rise_time_s: 1.639998760896269, rise_time_10_90_s: 1.2515835957490047, settling_time_s: 2.879999502646622,
      overshoot_pct: 7.810839781055101, peak_s: 1.7846577399761259, peak_t: 1.3466996605299952, wm_t_inf: 42.09331240795831,
      wp_s_inf: 0.3144113828912164, wu_ks_inf: 1.0555765516717364, gm_db: 14.635470260664583, pm_deg: 43.76796594905818,
      order: 5}
    beats: {rise_time_s: false, settling_time_s: false, overshoot_pct: false, gm_db: true, pm_deg: false, order: true}
    bounds: {freq_ok: false, time_ok: false}
    weights: {beta: 3.671623820538561, a: 0.1375514813176638, wc: 0.5, zeta1: 10.000000000000002, zeta2: 40.0, wbc: 1.0,
      Mu: 16.033399215187032}
    K:
      num: [0.0002758680018, 21911.39124, 5858535.809, 488028529.9, 9179773363.0, 148428752800.0]
      den: [1.0, 20750299.81, 7190979257.0, 214674934500.0, 2098487145000.0, 5370724346000.0]
    F:
      num: [0.5684459086, 1.0]
      den: [0.07262632703, 0.8741918662, 1.0]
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
