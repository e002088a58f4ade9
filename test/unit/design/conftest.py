"""Fixtures of the design tests: one qualification per controller and parameter set for the session.

The README tables (``table``, ``compare``) and the committed-controller claims judge the same
controllers on the same seeded sample; :func:`qualified` computes each once and hands the same
:class:`~pneuservo_design.judge.qualify.Qualification` to every test (and to the table functions, whose
``qualify`` it stands in for). A request without the nonlinear check is served by one with it.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pytest


@pytest.fixture(scope='session')
def qualified() -> Callable[..., Any]:
    from pneuservo_design.judge import qualify as q_mod
    from pneuservo_sim.plant_config import load_plant_config
    cache: dict[tuple, Any] = {}
    real = q_mod.qualify
    default_set = load_plant_config().parameter_set

    def qualify(design, spec, *, samples=q_mod.DEFAULT_SAMPLES, seed=0, nonlinear=False, **kw):
        key = (str(design.source), design.parameter_set or default_set, str(spec.path), samples, seed,
               tuple(sorted(kw.items())))
        hit = cache.get(key)
        if hit is None or (nonlinear and not hit.nonlinear):
            hit = cache[key] = real(design, spec, samples=samples, seed=seed, nonlinear=nonlinear, **kw)
        return hit
    return qualify


@pytest.fixture
def shared_qualify(qualified, monkeypatch) -> Callable[..., Any]:
    """:func:`qualified` put in place of ``qualify`` in the modules that build the README tables."""
    from pneuservo_design.judge import compare as qft_tables
    from pneuservo_design.judge import tables
    monkeypatch.setattr(tables, 'qualify', qualified)
    monkeypatch.setattr(qft_tables, 'qualify', qualified)
    return qualified


@pytest.fixture(scope='session')
def small_cascade() -> tuple[Any, Any, Any, Any]:
    """One cascade of examples/cyl50x200 on a tiny search (a 3 x 1 PSO, 3 corners, the grid only)
    for the session: ``(design, ctx, pressure settings, Cascade)``."""
    import dataclasses

    from pneuservo_design.design_config import DesignCase
    from pneuservo_design.pressure.cascade import design_cascade
    from pneuservo_design.project import load_project

    from test.conftest import ROOT
    project = load_project(ROOT / 'examples' / 'cyl50x200')
    design, case = project.design, project.specs.case
    c = design.case(case)
    design = dataclasses.replace(design, pso={**design.pso, 'swarm': 3, 'iterations': 1},
                                 cases={**design.cases, case: dataclasses.replace(
                                     c, pressure=dataclasses.replace(c.pressure, points=3))})
    ctx = DesignCase(design, design.case(case))
    s = dataclasses.replace(ctx.case.pressure, base=case)
    return design, ctx, s, design_cascade(design, ctx, s, samples=0, workers=1)
