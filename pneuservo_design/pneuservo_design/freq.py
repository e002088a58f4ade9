"""Frequency-domain tools over whole plant sets: responses, grids, stability and margins, vectorised.

The design loop is :math:`L = K\\,K_P G_p` (see ``config/controllers/paper_small.yaml``), so the
"plant" of the design is :math:`G = K_P G_p` (valve volts to potentiometer volts), with
:math:`G_p = b_0/(s(s^2 + a_1 s + a_0))` of eq (13) for every member of an uncertainty set.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from pneuservo_sim.linear import eq13_coefficients
from pneuservo_sim.params import PlantParams

if TYPE_CHECKING:         # python-control is loaded by the functions that build or read its systems
    import control

__all__ = ['poly_response', 'tf_response', 'PlantSet', 'design_grid', 'margins', 'Margins']


def poly_response(num: np.ndarray, den: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """:math:`n(j\\omega)/d(j\\omega)` on ``omega`` (rad/s), coefficients in descending powers of s."""
    s = 1j * np.asarray(omega, dtype=float)
    return np.polyval(num, s) / np.polyval(den, s)


def tf_response(sys: control.TransferFunction | control.StateSpace, omega: np.ndarray) -> np.ndarray:
    """:math:`H(j\\omega)` of a SISO system on ``omega`` (rad/s)."""
    import control
    if isinstance(sys, control.TransferFunction):
        return poly_response(sys.num[0][0], sys.den[0][0], omega)
    return np.asarray(sys(1j * np.asarray(omega, dtype=float))).reshape(-1)


@dataclass(frozen=True)
class PlantSet:
    """``N`` linear plants :math:`G_i = K_P b_{0,i}/(s(s^2 + a_{1,i}s + a_{0,i}))`; row 0 is the nominal."""

    b0: np.ndarray
    a1: np.ndarray
    a0: np.ndarray
    sensor_gain: float
    params: tuple[PlantParams, ...]

    @classmethod
    def from_params(cls, nominal: PlantParams, grid: Sequence[PlantParams]) -> PlantSet:
        allp = (nominal, *grid)
        c = np.array([eq13_coefficients(p) for p in allp])
        return cls(c[:, 0], c[:, 1], c[:, 2], float(nominal.sensor_gain), allp)

    def __len__(self) -> int:
        return self.b0.size

    def with_pressure_feedback(self, gain: float) -> PlantSet:
        r"""The same plants seen through a static load-pressure feedback :math:`u = u_c - g P_L`
        (the inner loop of a cascade, :mod:`pneuservo_design.pressure.cascade`).

        With :math:`\dot P_L = k_q u - k_c v` and :math:`M\dot v = A P_L - f v` the feedback makes
        the chambers leak at the rate :math:`\lambda_i = g k_{q,i}` (:math:`k_{q,i} = b_{0,i} M_i/A`),
        and :math:`(Ms^2 + fs)(s + \lambda) y + A k_c s y = A k_q u_c` gives the same form,

        .. math:: G_i' = \frac{K_P b_{0,i}}{s\,(s^2 + (a_{1,i} + \lambda_i) s + a_{0,i} + a_{1,i}\lambda_i)},

        a resonance damped by :math:`\lambda_i` and a velocity gain :math:`b_0/(a_0 + a_1\lambda)`,
        lower than :math:`b_0/a_0` by the friction's share. ``gain`` 0 returns the set itself.

        Raises
        ------
        ValueError
            If ``gain`` is negative or not finite.
        """
        if not (gain >= 0.0 and np.isfinite(gain)):
            raise ValueError(f'pressure feedback gain {gain!r} V/Pa: expected a finite number >= 0')
        if gain == 0.0:
            return self
        lam = gain * self.b0 * np.array([p.load_mass / p.piston_area for p in self.params])
        return PlantSet(self.b0, self.a1 + lam, self.a0 + self.a1 * lam, self.sensor_gain, self.params)

    def tf(self, i: int = 0) -> control.TransferFunction:
        """Plant ``i`` (0 = nominal) as a transfer function, K_P included."""
        import control
        return control.tf([self.sensor_gain * self.b0[i]], [1.0, self.a1[i], self.a0[i], 0.0])

    def response(self, omega: np.ndarray) -> np.ndarray:
        """:math:`G_i(j\\omega)`, shape ``(N, len(omega))``."""
        s = 1j * np.asarray(omega, dtype=float)[None, :]
        return self.sensor_gain * self.b0[:, None] / (s * (s * s + self.a1[:, None] * s + self.a0[:, None]))

    def resonances(self) -> np.ndarray:
        """Undamped natural frequencies :math:`\\sqrt{a_0}` of all plants (rad/s)."""
        return np.sqrt(self.a0)

    def max_closed_loop_real(self, k_num: np.ndarray, k_den: np.ndarray) -> np.ndarray:
        """Largest real part of the closed-loop poles per plant (< 0: stable), all plants at once
        (eigenvalues of the stacked companion matrices of :math:`d_K d_G + n_K n_G`)."""
        kd = np.asarray(k_den, float)
        kn = np.asarray(k_num, float)
        n = len(self)
        dg = np.stack([np.ones(n), self.a1, self.a0, np.zeros(n)], axis=1)
        char = np.zeros((n, kd.size + 3))
        for j, c in enumerate(kd):                 # d_K * d_G for all plants at once
            char[:, j:j + 4] += c * dg
        ng = self.sensor_gain * self.b0
        kn_pad = np.concatenate([np.zeros(char.shape[1] - kn.size), kn])
        char = char + ng[:, None] * kn_pad[None, :]
        char = char / char[:, :1]
        deg = char.shape[1] - 1
        comp = np.zeros((n, deg, deg))
        comp[:, 0, :] = -char[:, 1:]
        comp[:, np.arange(1, deg), np.arange(deg - 1)] = 1.0
        return np.linalg.eigvals(comp).real.max(axis=1)


def design_grid(wmin: float, wmax: float, points: int, extra: np.ndarray | None = None) -> np.ndarray:
    """Log-spaced grid plus ``extra`` frequencies (e.g. the plants' resonances, ±0.2 % around them,
    where lightly damped peaks would fall between log-spaced points)."""
    w = np.geomspace(wmin, wmax, points)
    if extra is not None and len(extra):
        e = np.asarray(extra, dtype=float)
        e = np.concatenate([e * (1 - 2e-3), e, e * (1 + 2e-3)])
        w = np.concatenate([w, e[(e > wmin) & (e < wmax)]])
    return np.unique(w)


@dataclass(frozen=True)
class Margins:
    """Per-loop margins: gain margin (dB, ``inf`` if the phase never crosses -180 deg), phase margin
    (deg, ``inf`` if |L| never crosses 1), and the crossover frequencies (rad/s, NaN if none)."""

    gm_db: np.ndarray
    pm_deg: np.ndarray
    w_gain: np.ndarray       # |L| = 1
    w_phase: np.ndarray      # angle L = -180 deg


def _smallest(n: int, rows: np.ndarray, values: np.ndarray, log_w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per row of ``n`` the smallest of ``values`` (``inf`` where a row has none below ``inf``;
    NaN values never count) and :math:`e^{\\text{log\\_w}}` at the first crossing that takes it
    (NaN where none does). ``rows`` lists each value's row, ascending, crossings in frequency order."""
    best, w = np.full(n, np.inf), np.full(n, np.nan)
    ok = values < np.inf                      # NaN and +inf never beat the start
    rows, values, log_w = rows[ok], values[ok], log_w[ok]
    if rows.size:
        np.minimum.at(best, rows, values)
        first = np.flatnonzero(values == best[rows])      # ties: the lowest frequency, as a scan keeps it
        take = first[np.unique(rows[first], return_index=True)[1]]
        w[rows[take]] = np.exp(log_w[take])
    return best, w


def margins(omega: np.ndarray, loop: np.ndarray, *, two_sided: bool = False) -> Margins:
    """Gain and phase margins of loop responses ``loop`` (shape ``(N, len(omega))`` or 1-D).

    Phase crossings are the sign changes of :math:`\\operatorname{Im} L` with
    :math:`\\operatorname{Re} L < 0`; gain crossovers the sign changes of :math:`|L| - 1`; both are
    interpolated linearly in :math:`\\log\\omega`. GM is the smallest :math:`-20\\log_{10}|L|` over the
    phase crossings, PM the smallest :math:`180° + \\angle L` (wrapped to (-180, 180]) over the gain
    crossovers: the worst margin when there are several crossings.

    With ``two_sided`` GM is the smallest :math:`|20\\log_{10}|L||` over the phase crossings: by how
    much the gain may rise or fall before a crossing reaches -1. That is the margin of a
    conditionally stable loop, which crosses -180° where :math:`|L| > 1` and goes unstable when
    its gain falls (the pressure loop of a cascade, :mod:`pneuservo_design.pressure.cascade`,
    around a position law designed on the damped plant); there the signed GM is negative although
    the loop is stable. Where every crossing has :math:`|L| < 1` both read the same. Neither
    judges stability itself: that is the closed loop's poles.
    """
    lw = np.atleast_2d(loop)
    lo = np.log(np.asarray(omega, dtype=float))
    n = lw.shape[0]
    with np.errstate(divide='ignore', invalid='ignore'):     # NaN or zero responses: no crossing there
        mag = np.abs(lw)
        logmag = np.log(mag)
        im, re = lw.imag, lw.real
        # phase crossings: Im L changes sign where Re L < 0
        ii, jj = np.nonzero((np.sign(im[:, :-1]) != np.sign(im[:, 1:])) & (re[:, :-1] + re[:, 1:] < 0))
        f = im[ii, jj] / (im[ii, jj] - im[ii, jj + 1])
        lm = np.exp(logmag[ii, jj] + f * (logmag[ii, jj + 1] - logmag[ii, jj]))
        g = np.abs(20.0 * np.log10(lm)) if two_sided else -20.0 * np.log10(lm)
        gm, wp = _smallest(n, ii, g, lo[jj] + f * (lo[jj + 1] - lo[jj]))
        # gain crossovers: log|L| changes sign
        ii, jj = np.nonzero(np.sign(logmag[:, :-1]) != np.sign(logmag[:, 1:]))
        d0, d1 = logmag[ii, jj], logmag[ii, jj + 1]
        f = d0 / (d0 - d1)
        l0, l1 = lw[ii, jj], lw[ii, jj + 1]
        ph = np.angle(l0) + f * np.angle(l1 / l0)
        p = (np.degrees(ph) + 180.0 + 180.0) % 360.0 - 180.0
        pm, wg = _smallest(n, ii, p, lo[jj] + f * (lo[jj + 1] - lo[jj]))
    return Margins(gm, pm, wg, wp)
