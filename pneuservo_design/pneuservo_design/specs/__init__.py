"""What a design answers to, at the floor of the package: the rows (:mod:`.rows`, Table 3's or a
project's), a cylinder project's specs (:mod:`.spec_file`) and the case derived from them
(:mod:`.derive`), the tracking bounds T_L/T_U (:mod:`.bounds`, eqs 27-31), the weights W_p/W_u
(:mod:`.weights`, eqs 16-17) and the settings each method is given (:mod:`.qft_settings`,
:mod:`.pressure_settings`). Nothing here imports a design method.
"""
from __future__ import annotations

__all__: list[str] = []
