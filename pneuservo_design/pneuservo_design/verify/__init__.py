"""Verification, at the floor of the package with :mod:`..specs`: a controller judged on a set of
plants (:mod:`.linear`), on the nonlinear plant (:mod:`.nonlinear`), the floors a cylinder puts
under its specs (:mod:`.limits`, :mod:`.floors`), where the margins hold on the mass range (:mod:`.mass_range`)
and a controller file's own case (:mod:`.case`).
"""
from __future__ import annotations

__all__: list[str] = []
