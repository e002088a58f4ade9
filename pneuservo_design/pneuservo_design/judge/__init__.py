"""Judging a controller: verification on a set of plants, qualification (grid, random sample,
nonlinear plant), the load-rejection limits, and the tables and reports made from them.
"""
from __future__ import annotations

__all__: list[str] = []
