"""A cylinder project: a folder with ``plant.yaml`` (the cylinder and its uncertainty, as
config/plant.yaml) and either ``specs.yaml`` (:mod:`.specs`: the design case is derived from it)
or ``design.yaml`` (every setting explicit: the paper's project is ``config/``, with eqs 27-30's
bounds and Table 2's weights). Its results go under ``out/``.
"""
from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path

from pneuservo_sim.errors import ParameterError
from pneuservo_sim.plant_config import PlantConfig, UncertaintySpec, load_plant_config
from pneuservo_sim.uncertainty import uncertainty_set

from .design_config import DesignCase, DesignConfig, load_design_config, parse_design_config
from .errors import DesignConfigError
from .specs.spec_file import Specs, load_specs

__all__ = ['Project', 'load_project']


@dataclass(frozen=True)
class Project:
    """A loaded project: its folder, the plant file, the specs (None for an explicit design.yaml)
    and the design configuration its commands use."""

    root: Path
    plant_path: Path
    specs: Specs | None
    design: DesignConfig

    @property
    def out(self) -> Path:
        return self.root / 'out'

    @property
    def cases(self) -> list[str]:
        return list(self.design.cases)

    def plant(self) -> PlantConfig:
        return self.design.load_plant()

    def design_file(self, dest: Path) -> Path:
        """A design.yaml with every setting this project's design uses, the file ``sil`` and
        ``pneuservo-metrics`` judge its steps by: the project's own design.yaml, else the case
        derived from specs.yaml (:func:`.specs.derive.design_document`, with the PSO settings in
        use) written to ``dest`` (a file path) and returned."""
        if self.specs is None:
            return self.root / 'design.yaml'
        import yaml

        from .specs.derive import design_document
        doc = design_document(self.specs, self.plant().nominal) | {'pso': dict(self.design.pso)}
        dest.write_text(f'# derived from {self.specs.source} by pneuservo_design.specs.derive (the formulas: '
                        'docs/your-cylinder.md): every setting the design used; the steps of a scenario '
                        'are judged against its bounds\n'
                        + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=110))
        return dest


def load_project(root: str | os.PathLike[str]) -> Project:
    """Load and check the project in ``root``: the files parse, and every plant of every case's
    grid is a cylinder that can be (the checks of :class:`pneuservo_sim.params.PlantParams`: V_o
    above the half-stroke volume, P_atm < P_i < P_s, positive masses, ...), with the nominal load
    mass inside the specs' mass range.

    Raises
    ------
    DesignConfigError
        A missing folder or file, a bad spec, or a cylinder that cannot be (the message names the
        file, the value and what was expected).
    """
    r = Path(root)
    if not r.is_dir():
        raise DesignConfigError(f'project {str(r)!r}: not a folder (expected one with plant.yaml and specs.yaml)')
    plant = r / 'plant.yaml'
    if not plant.is_file():
        raise DesignConfigError(f'project {str(r)!r}: no plant.yaml (the cylinder, in config/plant.yaml\'s format)')
    specs_path, design_path = r / 'specs.yaml', r / 'design.yaml'
    specs = None
    if specs_path.is_file():
        from .specs.derive import design_document
        specs = load_specs(specs_path)
        sets = {specs.case: UncertaintySpec(specs.case, specs.mass, specs.mass_points)}
        try:
            nominal = load_plant_config(plant).nominal
        except ParameterError as exc:
            raise DesignConfigError(f'{plant}: {exc}') from None
        design = parse_design_config(design_document(specs, nominal),
                                     f'{specs_path} (derived: pneuservo_design.specs.derive)')
        design = dataclasses.replace(design, plant_path=str(plant), mass_sets=sets)
    elif design_path.is_file():
        design = dataclasses.replace(load_design_config(design_path), plant_path=str(plant))
    else:
        raise DesignConfigError(f'project {str(r)!r}: neither specs.yaml nor design.yaml (one says what the '
                                'controller must do)')
    try:
        cfg = design.load_plant()
        if specs is not None:
            lo, hi = specs.mass
            m = cfg.nominal.load_mass
            if not lo <= m <= hi:
                raise DesignConfigError(f'{plant}: load_mass nominal = {m!r} kg: expected a mass inside the range '
                                        f'of {specs.source}, [{lo:g}, {hi:g}] kg (the design nominal is one of '
                                        'the set)')
        for case in design.cases:
            ctx = DesignCase(design, design.case(case), cfg)     # checks the load step against the cylinder
            uncertainty_set(ctx.plant_config, case)              # builds, and so checks, every plant of the grid
    except ParameterError as exc:
        raise DesignConfigError(f'{plant}: {exc}') from None
    return Project(r, plant, specs, design)
