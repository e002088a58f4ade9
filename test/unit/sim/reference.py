"""A test oracle: the plant integrated by scipy's adaptive ``solve_ivp``, to check the fixed-step RK4."""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pneuservo_sim.params import PlantParams
from pneuservo_sim.plant import equilibrium_state
from scipy.integrate import solve_ivp

from pneuservo_sim import model

__all__ = ['simulate_reference']


def simulate_reference(params: PlantParams, u: Sequence[float], load_force: Sequence[float], dt: float,
                       x0: np.ndarray | None = None, rtol: float = 1e-10, atol: float = 1e-12) -> np.ndarray:
    """States after each of ``len(u)`` periods of ``dt`` with zero-order-held inputs.

    Each period is one ``solve_ivp`` (DOP853) call, so the held input is exact. End stops are not
    handled: use it for runs that stay inside the stroke. Returns an array (len(u), 5).
    """
    p = model.pack_params(params)
    x = equilibrium_state(params) if x0 is None else np.array(x0, dtype=float)
    lag = params.valve_time_constant > 0.0
    scale = np.array([1e-3, 1e-2, 1e5, 1e5, 1.0])
    out = np.empty((len(u), 5))
    for k, (uk, fk) in enumerate(zip(u, load_force)):
        uk = min(max(float(uk), -params.valve_limit), params.valve_limit)
        if not lag:
            x[4] = uk
        sol = solve_ivp(lambda _t, z: model.derivative(z, uk, float(fk), p), (0.0, dt), x,
                        method='DOP853', rtol=rtol, atol=atol * scale)
        x = sol.y[:, -1].copy()
        out[k] = x
    return out
