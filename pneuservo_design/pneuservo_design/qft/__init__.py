"""Standard QFT: specifications, templates, the bounds they put on the nominal loop, fixed-
structure loop shaping, the design and its report.
"""
from __future__ import annotations

__all__: list[str] = []
