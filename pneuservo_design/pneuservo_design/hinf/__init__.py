"""Shifted H-infinity design: the weights W_p, W_u (eqs 16-17, Table 2), the synthesis (15, 22),
the PSO pipeline over the weights (34-35) and the refinement of the reduced controller against
the worst case.
"""
from __future__ import annotations

__all__: list[str] = []
