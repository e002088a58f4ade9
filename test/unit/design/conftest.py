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
