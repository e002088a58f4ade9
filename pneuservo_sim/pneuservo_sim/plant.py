"""Plant objects: one cylinder (:class:`Plant`) or many at once (:class:`BatchPlant`)."""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import model, model_lanes
from .errors import SimulationError
from .params import PlantParams

__all__ = ['PlantState', 'Plant', 'BatchPlant', 'equilibrium_state']


@dataclass(frozen=True, slots=True)
class PlantState:
    """Plant state after a step (SI units, pressures absolute)."""

    time: float
    position: float
    velocity: float
    pressure_a: float
    pressure_b: float
    valve: float
    force: float  # pneumatic force A_P (P_a - P_b), N


def equilibrium_state(params: PlantParams, position: float = 0.0,
                      pressures: tuple[float, float] | None = None) -> np.ndarray:
    """State at rest at ``position`` with both chambers at ``P_i`` (or the given pressures)."""
    pa, pb = pressures if pressures is not None else (params.chamber_pressure, params.chamber_pressure)
    return np.array([position, 0.0, pa, pb, 0.0])


def _check_substeps(substeps: int) -> int:
    if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
        raise ValueError(f'substeps: expected an integer >= 1, got {substeps!r}')
    return substeps


def _check_dt(dt: float) -> float:
    if not (dt > 0.0 and math.isfinite(dt)):
        raise SimulationError(f'dt: expected a finite time step > 0 s, got {dt!r}')
    return float(dt)


def _check_finite(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value):
        raise SimulationError(f'{name}: expected a finite number, got {value!r}')
    return value


class Plant:
    """One pneumatic cylinder, integrated with fixed-step RK4.

    Parameters
    ----------
    params
        Plant parameters.
    substeps
        RK4 sub-steps per call of :meth:`step`.
    position, pressures
        Initial piston position (m) and chamber pressures (Pa); default mid-stroke at ``P_i``.

    Examples
    --------
    >>> plant = Plant(PlantParams())
    >>> s = plant.step(u=0.5, load_force=0.0, dt=1e-3)
    """

    def __init__(self, params: PlantParams, *, substeps: int = 10, position: float = 0.0,
                 pressures: tuple[float, float] | None = None) -> None:
        self.params = params
        self.substeps = _check_substeps(substeps)
        self._p = model.pack_params(params)
        self.reset(position, pressures)

    def reset(self, position: float = 0.0, pressures: tuple[float, float] | None = None) -> PlantState:
        """Put the plant at rest at ``position`` (clamped to the stroke) and time 0."""
        half = self.params.half_stroke
        pos = min(max(_check_finite('position', position), -half), half)
        self._x = equilibrium_state(self.params, pos, pressures)
        self._t = 0.0
        return self.state

    def set_params(self, params: PlantParams) -> None:
        """Change the parameters (e.g. a new load mass) from the next step on, keeping the state."""
        self._p = model.pack_params(params)
        self.params = params

    @property
    def x(self) -> np.ndarray:
        """Copy of the raw state vector ``[y, v, P_a, P_b, u_v]``."""
        return self._x.copy()

    @property
    def time(self) -> float:
        return self._t

    @property
    def state(self) -> PlantState:
        y, v, pa, pb, uv = self._x.tolist()
        return PlantState(self._t, y, v, pa, pb, uv, self.params.piston_area * (pa - pb))

    def step(self, u: float, load_force: float, dt: float) -> PlantState:
        """Advance by ``dt`` seconds holding valve command ``u`` (V) and load force (N).

        Raises
        ------
        SimulationError
            If an input is NaN/inf or the integration leaves the finite numbers (too few sub-steps
            for a stiff friction or valve setting).
        """
        u = _check_finite('u', u)
        fl = _check_finite('load_force', load_force)
        dt = _check_dt(dt)
        before = self._x.copy()
        model.advance(self._x, u, fl, dt, self.substeps, self._p)
        if not np.isfinite(self._x).all():
            self._x = before
            raise SimulationError(f'integration diverged over dt={dt} s with {self.substeps} sub-steps '
                                  f'(state before: {before.tolist()}); increase substeps')
        self._t += dt
        return self.state


class BatchPlant:
    """Many plants stepped together: row ``i`` of :attr:`x` is plant ``params[i]``.

    Without Coulomb/Stribeck friction and with one valve model for all, the plants are kept in
    structure-of-arrays lanes and stepped by a SIMD kernel, one chunk per core; otherwise the
    single plant's kernel runs per row. Either way each row equals the single plant bit for bit.
    """

    def __init__(self, params: Sequence[PlantParams], *, substeps: int = 10, position: float = 0.0) -> None:
        if not params:
            raise ValueError('params: expected at least one PlantParams')
        self.params = list(params)
        self.substeps = _check_substeps(substeps)
        self._p = np.ascontiguousarray(np.stack([model.pack_params(q) for q in self.params]))
        x = np.stack([equilibrium_state(q, position) for q in self.params])
        self._lanes = model_lanes.lanes_supported(self._p)
        if self._lanes:
            chunks = model_lanes.lane_chunks(len(x))
            self._xl = model_lanes.to_lanes(x, chunks)
            self._cl = model_lanes.lane_table(self._p, chunks)
            self._orifice = bool(self._p[0, model.I_VALVE])
            self._ul = np.zeros(self._xl[:, 0].shape)   # command/load per lane (padding: 0)
            self._fl = np.zeros(self._xl[:, 0].shape)
        else:
            self._x = x
        self._t = 0.0

    def __len__(self) -> int:
        return len(self.params)

    @property
    def x(self) -> np.ndarray:
        """Copy of the states, shape (N, 5)."""
        return model_lanes.from_lanes(self._xl, len(self.params)) if self._lanes else self._x.copy()

    @property
    def time(self) -> float:
        return self._t

    def step(self, u: float | np.ndarray, load_force: float | np.ndarray, dt: float) -> np.ndarray:
        """Advance every plant by ``dt``; ``u`` and ``load_force`` are scalars or length-N arrays.

        Returns
        -------
        numpy.ndarray
            The new states, shape (N, 5) (a copy).
        """
        dt = _check_dt(dt)
        u_in = np.asarray(u, dtype=float)
        f_in = np.asarray(load_force, dtype=float)
        if not (np.isfinite(u_in).all() and np.isfinite(f_in).all()):
            raise SimulationError('u and load_force must be finite for every plant')
        n = len(self.params)
        if self._lanes:
            before = self._xl.copy()
            self._ul.reshape(-1)[:n] = u_in        # broadcasts a scalar; padding lanes stay 0
            self._fl.reshape(-1)[:n] = f_in
            model_lanes.advance_chunks(self._xl, self._ul, self._fl, dt, self.substeps, self._orifice, self._cl)
            ok = np.isfinite(self._xl).all()
        else:
            before = self._x.copy()
            model_lanes.advance_batch(self._x, np.broadcast_to(u_in, (n,)).copy(),
                                np.broadcast_to(f_in, (n,)).copy(), dt, self.substeps, self._p)
            ok = np.isfinite(self._x).all()
        if not ok:
            bad = np.where(~np.isfinite(self.x).all(axis=1))[0].tolist()
            if self._lanes:
                self._xl = before
            else:
                self._x = before
            raise SimulationError(f'integration diverged for plants {bad}; increase substeps')
        self._t += dt
        return self.x
