"""The rest-band design stage and the friction limits: seeded and reproducible, a version-3 file
holding its base law unchanged, bad input refused; the restart jumps' formulas."""
from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from pneuservo_design.cli.design import main
from pneuservo_design.judge.friction_limits import restart_jumps
from pneuservo_design.montecarlo.job import build_job, case_rows
from pneuservo_design.montecarlo.rest_band import choose_rest_band, rest_band_document
from pneuservo_sim.loop.controller_file import controller_path, load_controller


@pytest.mark.slow
def test_the_rest_band_is_chosen_on_cylinders_the_screen_did_not_see_and_reproducibly():
    job, design = build_job('small', seed=0)
    rows = case_rows(design, job)
    a = choose_rest_band([job], [rows], screen=24, confirm=24, fractions=(0.0, 0.85))
    b = choose_rest_band([job], [rows], screen=24, confirm=24, fractions=(0.0, 0.85))
    assert [(c.band_m, c.screen, c.confirm) for c in a.candidates] == [(c.band_m, c.screen, c.confirm)
                                                                       for c in b.candidates]
    assert [c.band_m for c in a.candidates] == pytest.approx([0.0, 0.85 * 0.02 * 0.01])
    assert all(c.confirm is not None for c in a.candidates)           # keep=2: both confirmed
    assert a.chosen.confirm == max(c.confirm for c in a.candidates)
    assert set(a.chosen.screen_rows) == {'rise_time_s (Table 3)', 'settling_time_s (Table 3)',
                                         'overshoot_pct (Table 3)', 'load recovery', 'stable'}


@pytest.mark.slow
def test_several_laws_of_one_case_are_ranked_together_on_the_same_cylinders():
    jobs, rows = [], []
    for name in ('small', 'small_pressure'):
        job, design = build_job(name, seed=0)
        jobs.append(job)
        rows.append(case_rows(design, job))
    c = choose_rest_band(jobs, rows, screen=16, confirm=16, fractions=(0.0, 0.85), keep=3)
    assert [(x.law, round(1e6 * x.band_m)) for x in c.candidates] == [(0, 0), (0, 170), (1, 0), (1, 170)]
    assert sum(x.confirm is not None for x in c.candidates) == 3
    wide, wd = build_job('wide', seed=0)
    with pytest.raises(ValueError, match='not of one case'):
        choose_rest_band([jobs[0], wide], [rows[0], case_rows(wd, wide)], screen=4, confirm=4)


def test_a_rest_band_file_is_its_base_law_with_the_band(tmp_path):
    from pneuservo_design.montecarlo.rest_band import Candidate, RestBandChoice
    job, _ = build_job('small_pressure', seed=0)
    chosen = Candidate(1.7e-4, 0.8, {'stable': 0.9}, 0.79, {'stable': 0.9})
    chosen.law = 1
    choice = RestBandChoice([Candidate(0.0, 0.5, {'stable': 0.8}), chosen], chosen, 24, 24, 0, 1.0)
    base_doc = yaml.safe_load(controller_path('small_pressure').read_text())
    doc = rest_band_document(base_doc, 'small_pressure', choice, job, ['small', 'small_pressure'])
    path = tmp_path / 'x_rest.yaml'
    path.write_text(yaml.safe_dump(doc))
    spec, base = load_controller(path), load_controller('small_pressure')
    assert spec.version == 3 and spec.rest_band_m == 1.7e-4
    assert (spec.K, spec.F, spec.H, spec.case, spec.sensor_gain) == (base.K, base.F, base.H, base.case, base.sensor_gain)
    assert doc['design']['certificate'] == base_doc['design']['certificate']
    assert doc['design']['rest_band']['candidates'][1] == {'law': 'small_pressure', 'band_m': 1.7e-4,
                                                           'screen_goal_yield': 0.8, 'confirm_goal_yield': 0.79}
    assert doc['design']['rest_band']['candidates'][0]['law'] == 'small'
    assert '--controller small --controller small_pressure' in doc['source']['rest_band_m']


def test_rest_band_refuses_a_banded_law_and_an_existing_file(tmp_path, capsys):
    assert main(['rest-band', '--controller', 'small_pressure_rest', '--out', str(tmp_path)]) == 2
    assert 'has a rest band already' in capsys.readouterr().err
    (tmp_path / 'small_rest.yaml').write_text('mine\n')
    assert main(['rest-band', '--controller', 'small_pressure', '--controller', 'small', '--out', str(tmp_path)]) == 2
    assert 'small_rest.yaml' in capsys.readouterr().err
    assert (tmp_path / 'small_rest.yaml').read_text() == 'mine\n'
    assert main(['rest-band', '--controller', 'small', '--controller', 'wide', '--out', str(tmp_path / 'x')]) == 2
    assert "is of case 'wide'" in capsys.readouterr().err


def test_restart_jumps_follow_their_formulas(nominal):
    p = nominal.replace(coulomb_friction=3.5, static_friction=18.3, load_mass=0.98, valve_time_constant=2.1e-3)
    j = restart_jumps([p, nominal, p.replace(static_friction=0.0)], 1e-3)
    k = 2 * 1.4 * p.piston_area ** 2 * p.chamber_pressure / p.volume_mid
    assert j.drop_n.tolist() == pytest.approx([14.8, 0.0, 0.0])
    assert j.free_jump_m[0] == pytest.approx(2 * 14.8 / k) and j.free_jump_m[0] == pytest.approx(352e-6, rel=1e-2)
    assert j.min_jump_m[0] == pytest.approx(14.8 * 3.1e-3 ** 2 / (2 * 0.98))
    assert j.min_jump_m[1] == j.free_jump_m[1] == 0.0
    heavy = restart_jumps([p.replace(load_mass=1e-3)], 1e-3)       # free fall farther than the spring lets it
    assert heavy.min_jump_m[0] == heavy.free_jump_m[0]
    assert j.share(j.free_jump_m, 2e-4) == pytest.approx(1 / 3) and math.isnan(j.share(np.array([]), 0.0))


def test_friction_limits_prints_the_classes(capsys):
    assert main(['friction-limits', '--controller', 'small', '--samples', '300']) == 0
    out = capsys.readouterr().out
    assert 'x_free > 200 um' in out and 'x_min <= 10 um' in out and '300 Monte Carlo cylinders of the small case' in out
    assert main(['friction-limits']) == 2
    assert 'give --controller C or --run DIR' in capsys.readouterr().err
