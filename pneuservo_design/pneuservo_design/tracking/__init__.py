"""The tracking specification: the bounds T_L, T_U (eqs 27-30), the QFT constraint (31) and the
checks against them, and the prefilter fitted inside them.
"""
from __future__ import annotations

__all__: list[str] = []
