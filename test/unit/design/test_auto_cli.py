"""pneuservo-design auto: a project to a qualified controller, its files in a new folder; bad
input exits 2 with nothing written."""
from __future__ import annotations

import shutil

import pytest
from pneuservo_design.cli.auto import next_run_dir
from pneuservo_design.cli.design import main

from test.conftest import ROOT

SMALL = ['--swarm', '3', '--iterations', '1', '--samples', '20', '--mc', '16', '--no-refine', '--no-pressure', '--no-qft',
         '--no-cascade', '--no-progress', '--workers', '1']


def _copy(tmp_path, name='cyl32x100'):
    d = tmp_path / name
    shutil.copytree(ROOT / 'examples' / name, d, ignore=shutil.ignore_patterns('out'))
    return d


def test_run_folders_are_numbered_and_never_reused(tmp_path):
    a, b = next_run_dir(tmp_path), next_run_dir(tmp_path)
    assert (a.name, b.name) == ('auto-001', 'auto-002') and a.is_dir() and b.is_dir()
    (tmp_path / 'auto-007').mkdir()
    assert next_run_dir(tmp_path).name == 'auto-008'


def test_a_cylinder_that_cannot_be_exits_2_naming_the_value_and_writes_nothing(tmp_path, capsys):
    d = _copy(tmp_path)
    plant = d / 'plant.yaml'
    plant.write_text(plant.read_text().replace('min: 4.5e-5', 'min: 3.0e-5'))
    assert main(['auto', '--project', str(d), *SMALL]) == 2
    err = capsys.readouterr().err
    assert 'volume_mid' in err and '3e-05' in err and 'Traceback' not in err
    assert not (d / 'out').exists()


def test_a_project_without_specs_is_refused(capsys):
    assert main(['auto', '--project', str(ROOT / 'config'), *SMALL]) == 2
    assert 'specs.yaml' in capsys.readouterr().err


def test_the_monte_carlo_friction_is_scaled_to_the_cylinders_force(tmp_path):
    from pneuservo_design.cli.auto import _montecarlo_config
    from pneuservo_design.project import load_project
    from pneuservo_sim.montecarlo.sampling import load_montecarlo_config
    from pneuservo_sim.params import PlantParams
    p = load_project(_copy(tmp_path))
    paper = load_montecarlo_config()
    mine = load_montecarlo_config(_montecarlo_config(p, tmp_path))
    ratio = p.plant().nominal.holding_force / PlantParams().holding_force       # 480 N over 2493 N
    assert 0.1 < ratio < 0.3
    for key in ('coulomb_friction', 'static_friction'):
        assert mine.ranges[key] == pytest.approx([ratio * v for v in paper.ranges[key]], rel=1e-5)
        assert mine.boxes['standard_seals'][key] == pytest.approx([ratio * v for v in paper.boxes['standard_seals'][key]],
                                                                  rel=1e-5)
    assert mine.ranges['valve_time_constant'] == paper.ranges['valve_time_constant']
    own = p.root / 'montecarlo.yaml'
    shutil.copy(ROOT / 'config' / 'montecarlo.yaml', own)
    assert _montecarlo_config(p, tmp_path) == own          # a project's own file is used as it is


def test_the_standard_qft_stage_writes_a_law_of_the_specs_order(tmp_path):
    """auto's standard QFT stage on the derived qft settings (shrunk: few frequencies, a small
    search): a controller file of the case, K within the spec's order, F as the settings say."""
    import dataclasses

    from pneuservo_design.cli.auto import _qft_law
    from pneuservo_design.project import load_project
    from pneuservo_sim.loop.controller_file import load_controller
    project = load_project(ROOT / 'examples' / 'cyl32x100')
    design, case = project.design, project.specs.case
    c = design.case(case)
    small = dataclasses.replace(c.qft, frequencies=tuple(c.qft.frequencies[::4]), stability_points=8, samples=20,
                                phase_step_deg=5.0, swarm=4, iterations=2)
    design = dataclasses.replace(design, cases={**design.cases, case: dataclasses.replace(c, qft=small)})
    path = _qft_law(design, case, tmp_path, workers=1, progress=False)
    assert path == tmp_path / f'qft_{case}.yaml'
    law = load_controller(path)
    assert law.case == case and law.K.order <= project.specs.rows['order'] and law.F.order <= small.prefilter_poles


@pytest.mark.xdist_group('small_cascade')   # one small_cascade per run, on one worker
def test_the_cascade_stage_writes_a_two_loop_law_that_records_its_inner_gain(tmp_path, small_cascade, monkeypatch):
    """auto's cascade stage (the design: the session's tiny one): a version-2 file of the case with
    H = g s/(s + w_h), the g its design block records, read back by load_controller, the
    certificate of the qualification on the grid and the sample, and a note that names g, the
    corner and what the law misses or meets."""
    from types import SimpleNamespace

    from pneuservo_design.cli.auto import _cascade_law, _rank
    from pneuservo_design.pressure import cascade
    from pneuservo_sim.loop.controller_file import load_controller
    design, ctx, _, casc = small_cascade
    monkeypatch.setattr(cascade, 'design_cascade', lambda *a, **k: casc)
    nothing = SimpleNamespace(robust=False, beats={}, load_ok=False)        # a law that meets nothing
    path, law, qc, better, note = _cascade_law(design, ctx, tmp_path, nothing, samples=10, workers=1, progress=False)
    assert path == tmp_path / f'{ctx.case.name}_cascade.yaml'
    assert (law.K, law.F, law.H) == (load_controller(path).K, load_controller(path).F, load_controller(path).H)
    g = casc.gain
    assert law.version == 2 and law.uses_pressure and law.design.inner_pressure_gain == pytest.approx(g, rel=1e-12)
    assert law.H.num == pytest.approx((g, 0.0)) and law.H.den[1] == pytest.approx(casc.chosen.corner, rel=1e-12)
    assert f'g = {g:.3g} V/Pa' in note and f'w_h = {casc.chosen.corner:.3g} rad/s' in note
    final = load_controller(path).design
    assert final.certificate['samples'] == 10 and final.other['search']['evaluated'] == 3
    assert final.certificate['worst']['rise_time_s'] == pytest.approx(qc.worst['rise_time_s'], rel=1e-12)
    assert better == (_rank(qc) > (0, 0, 0)) and qc.plants == len(ctx.plants) + 10


@pytest.mark.xdist_group('small_cascade')   # one small_cascade per run, on one worker
def test_a_cascade_that_cannot_rank_higher_on_the_grid_is_not_judged_on_the_sample(tmp_path, small_cascade,
                                                                                   monkeypatch):
    from types import SimpleNamespace

    from pneuservo_design.cli.auto import _cascade_law
    from pneuservo_design.pressure import cascade
    from pneuservo_sim.loop.controller_file import load_controller
    design, ctx, _, casc = small_cascade
    monkeypatch.setattr(cascade, 'design_cascade', lambda *a, **k: casc)
    best = SimpleNamespace(robust=True, beats={k: True for k in ('a', 'b', 'c', 'd', 'e', 'f', 'g')}, load_ok=True)
    path, law, qc, better, note = _cascade_law(design, ctx, tmp_path, best, samples=10, workers=1, progress=False)
    assert not better and 'cannot rank higher (not judged on the sample)' in note
    assert load_controller(path).design.certificate['samples'] == 0 and qc.plants == len(ctx.plants)


def test_a_binding_margin_names_the_masses_it_holds_on():
    """A missed GM binds (by more than the missed settling time, relative to their specs) and its
    text carries where on the mass range both margins hold; a met margin gets no such clause."""
    import types

    import numpy as np
    from pneuservo_design.cli.auto import _binding
    from pneuservo_design.verify.mass_range import margins_over_mass
    mass = margins_over_mass(np.array([0.5, 1.0, 5.0, 20.0]), {'gm_db': np.array([9.0, 8.0, 7.0, 4.5]),
                             'pm_deg': np.array([60.0, 55.0, 50.0, 47.0])}, {'gm_db': 6.0, 'pm_deg': 45.0}, 1.0)
    specs = types.SimpleNamespace(rows={'gm_db': 6.0, 'pm_deg': 45.0, 'settling_time_s': 0.8})
    grid = {'robust_stability': {'wm_t_inf': 0.5}}
    q = types.SimpleNamespace(beats={'gm_db': False, 'pm_deg': True, 'settling_time_s': False},
                              worst={'gm_db': 4.5, 'pm_deg': 47.0, 'settling_time_s': 0.9}, grid=grid)
    b = _binding(specs, q, [], mass)
    assert b['spec'] == 'gm_db' and '(+25 %)' in b['text']          # missed by 25 % of the spec
    assert 'against the mass range: GM >= 6 dB and PM >= 45 deg hold for masses 0.5 kg-5 kg of the range ' \
           '0.5 kg-20 kg (worst GM 4.5 dB at 20 kg' in b['text']
    q.beats['gm_db'], q.worst['gm_db'] = True, 6.5
    b = _binding(specs, q, [], mass)
    assert b['spec'] == 'settling_time_s' and 'mass range' not in b['text']
