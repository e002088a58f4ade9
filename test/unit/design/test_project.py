"""Cylinder projects: the paper's (config/, an explicit design.yaml) and the examples (specs.yaml)
load; a cylinder that cannot be is refused naming the value."""
from __future__ import annotations

import shutil

import numpy as np
import pytest
from pneuservo_design.design_config import DesignCase
from pneuservo_design.errors import DesignConfigError
from pneuservo_design.project import load_project

from test.conftest import ROOT


def test_the_papers_project_is_config_with_its_design_yaml():
    """``--project config`` is what every command did before projects: the same settings, the same plant."""
    import dataclasses

    from pneuservo_design.design_config import load_design_config
    p = load_project(ROOT / 'config')
    default = load_design_config()
    mine = dataclasses.replace(p.design, plant_path=None, source=default.source)
    assert {k: v for k, v in vars(mine).items() if k != 'cases'} == {k: v for k, v in vars(default).items() if k != 'cases'}
    for name, case in default.cases.items():
        other = mine.cases[name]
        assert (other.table2, other.table3, other.constraints, other.load, other.search, other.qft, other.pressure) == \
            (case.table2, case.table3, case.constraints, case.load, case.search, case.qft, case.pressure)
        assert all(np.array_equal(a, b) for a, b in zip([*other.bounds.lower_poly, *other.bounds.upper_poly],
                                                       [*case.bounds.lower_poly, *case.bounds.upper_poly]))
    assert p.plant().nominal == default.load_plant().nominal
    assert p.specs is None and p.cases == ['small', 'wide'] and p.plant_path == ROOT / 'config' / 'plant.yaml'
    small = DesignCase(p.design, p.design.case('small'))
    assert small.uncertainty.bounds['load_mass'] == (0.1, 5.0)


@pytest.mark.parametrize('name, case', [('cyl32x100', 'cyl32'), ('cyl50x200', 'cyl50'), ('cyl63x300', 'cyl63')])
def test_an_example_project_is_its_cylinder_over_its_specs_mass_range(name, case):
    p = load_project(ROOT / 'examples' / name)
    assert p.cases == [case] and p.specs.case == case
    ctx = DesignCase(p.design, p.design.case(case))
    masses = sorted({q.load_mass for q in ctx.uncertainty.grid})
    assert (masses[0], masses[-1]) == p.specs.mass
    assert ctx.plant_config.nominal.piston_area == pytest.approx(p.plant().nominal.piston_area)
    assert ctx.plant_config.source == str(p.plant_path) and ctx.plant_config.nominal.piston_area != 0.005


def _project(tmp_path, plant_edit: tuple[str, str] | None = None, specs_edit: tuple[str, str] | None = None):
    d = tmp_path / 'p'
    shutil.copytree(ROOT / 'examples' / 'cyl50x200', d, ignore=shutil.ignore_patterns('out'))
    for name, edit in (('plant.yaml', plant_edit), ('specs.yaml', specs_edit)):
        if edit:
            f = d / name
            text = f.read_text()
            assert edit[0] in text
            f.write_text(text.replace(*edit))
    return d


@pytest.mark.parametrize('plant_edit, specs_edit, words', [
    (('nominal: 2.3e-4, min: 2.1e-4', 'nominal: 2.3e-4, min: 1.5e-4'), None, 'volume_mid'),
    (('supply_pressure: 8.0e5', 'supply_pressure: 4.0e5'), None, 'chamber_pressure'),
    (('load_mass: 2.0 ', 'load_mass: 50.0 '), None, 'load_mass nominal = 50.0'),
    (None, ('mass: {min: 0.5', 'mass: {min: -0.5'), 'mass.min'),
    (None, ('force_n: 50.0', 'force_n: 5000.0'), 'force_n = 5000.0'),
])
def test_a_cylinder_that_cannot_be_is_refused_naming_the_value(tmp_path, plant_edit, specs_edit, words):
    with pytest.raises(DesignConfigError) as e:
        load_project(_project(tmp_path, plant_edit, specs_edit))
    assert words in str(e.value)


def test_a_folder_without_the_files_is_refused(tmp_path):
    with pytest.raises(DesignConfigError, match='not a folder'):
        load_project(tmp_path / 'none')
    with pytest.raises(DesignConfigError, match='no plant.yaml'):
        load_project(tmp_path)
    shutil.copy(ROOT / 'examples' / 'cyl50x200' / 'plant.yaml', tmp_path)
    with pytest.raises(DesignConfigError, match='neither specs.yaml nor design.yaml'):
        load_project(tmp_path)
