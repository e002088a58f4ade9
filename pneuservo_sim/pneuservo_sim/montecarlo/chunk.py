r"""One chunk of a Monte Carlo run: samples ``start .. start + count - 1`` of a
:class:`~.job.Job` through :mod:`.kernel`. :func:`run_chunk` is the Dask task; it returns the
chunk's parameters and metrics (no time series), a function of the job and the sample indices
alone.

**Sub-steps.** RK4 with step :math:`h` is stable for :math:`h |\lambda| \lesssim 2.8`. A light
piston with smooth Coulomb/Stribeck friction is stiff: :math:`F_s \tanh(v/v_r)` has the slope
:math:`F_s / v_r` at rest, so :math:`\lambda \approx (f + F_s / v_r)/M`. The stick/slip model has
no such slope (friction holds the applied force at rest); sliding, the Stribeck drop has the slope
:math:`(F_s - F_c)\sqrt{2/e}/v_s` at most, so :math:`\lambda \approx (f + 0.86 (F_s - F_c)/v_s)/M`.
A valve lag adds :math:`1/\tau`, the pneumatic spring :math:`\omega_n = \sqrt{2 n A^2 P_i/(V_0 M)}`.
Each sample gets the least :math:`n_0 2^j \ge \lceil T \lambda / 2 \rceil` sub-steps
(:func:`substeps_for`, at most :data:`MAX_SUBSTEPS`; powers of two, so that a block holds few
distinct counts, one lane group each), a function of its parameters, so its figures do not
depend on the chunk either; the replay and the SIL run use the same number.
"""
from __future__ import annotations

import math
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .. import model_lanes
from ..model import I_FC, I_FS, I_VALVE, pack_params
from ..params import PlantParams
from ..plant import equilibrium_state
from ..sensor import lag_factor, measure_volts, pressure_seed, transducer_step
from .job import MAX_SUBSTEPS, METRICS, Job
from .kernel import PSENS, RunSpec, SampleInputs, run_lanes, run_samples

if TYPE_CHECKING:
    from ..loop.law import TwoDofLaw

__all__ = ['ChunkResult', 'substeps_for', 'run_chunk', 'run_in_process', 'run_params', 'block_size', 'RK4_REACH']

RK4_REACH = 2.0         # h |lambda| allowed, below RK4's real-axis limit 2.785
BLOCK = 1024            # samples per kernel call, at most (block_size) ...
DRAWS = 2 ** 23         # ... so that a block's noise draws (block x steps floats) stay within this many
LANES = True            # the lane kernel (False: kernel.run_samples, the reference it equals bit for bit)


@dataclass
class ChunkResult:
    """Samples ``start ..``: the sampled values (count, len(names)), valve models, sub-steps and
    metrics (count, len(METRICS)), and the kernel's wall time (s)."""

    start: int
    values: np.ndarray
    models: list[str]
    substeps: np.ndarray
    metrics: np.ndarray
    seconds: float = 0.0

    @property
    def count(self) -> int:
        return len(self.models)


def substeps_for(p: PlantParams, dt: float, base: int = 10) -> int:
    """RK4 sub-steps for plant ``p`` at period ``dt`` (module notes)."""
    lam = p.viscous_friction / p.load_mass
    fric = max(p.coulomb_friction, p.static_friction)
    if fric > 0.0 and p.friction_model == 'smooth':
        lam += fric / p.friction_smoothing_velocity / p.load_mass
    elif p.static_friction > p.coulomb_friction:
        lam += math.sqrt(2.0 / math.e) * (p.static_friction - p.coulomb_friction) / p.stribeck_velocity / p.load_mass
    if p.valve_time_constant > 0.0:
        lam = max(lam, 1.0 / p.valve_time_constant)
    lam = max(lam, math.sqrt(2.0 * p.polytropic_exponent * p.piston_area ** 2 * p.chamber_pressure
                             / (p.volume_mid * p.load_mass)))
    need = math.ceil(dt * lam / RK4_REACH)
    n = base
    while n < need and 2 * n <= MAX_SUBSTEPS:
        n *= 2
    return n


def _envelope(job: Job) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = job.envelope
    n = job.scenario.n_load
    if len(lo) >= n:
        return np.ascontiguousarray(lo[:n], float), np.ascontiguousarray(hi[:n], float)
    return np.full(n, -np.inf), np.full(n, np.inf)       # no envelope: the metric stays -inf, reported NaN


def _groups(packed: np.ndarray, nsub: np.ndarray) -> list[tuple[np.ndarray, bool]]:
    """Row groups of a block for the lane kernel: one per valve model and number of sub-steps, and
    whether any of its plants has Coulomb/Stribeck friction."""
    out = []
    for valve, ns in sorted({(float(packed[i, I_VALVE]), int(nsub[i])) for i in range(len(packed))}):
        rows = np.flatnonzero((packed[:, I_VALVE] == valve) & (nsub == ns))
        out.append((rows, bool(np.any(packed[rows, I_FC] > 0.0) or np.any(packed[rows, I_FS] > 0.0))))
    return out


def block_size(steps: int) -> int:
    """Samples per kernel call for runs of ``steps`` periods: :data:`BLOCK`, fewer where their noise
    draws would pass :data:`DRAWS` floats (64 MiB; a pressure law holds twice as many more), at
    least 64. A call groups its plants by valve model and number of sub-steps, each group one lane
    kernel run, and fuller groups run faster per sample (600 samples of montecarlo.yaml in one
    task: 14.2 s with blocks of 256, 11.9 s with 1024); a sample's figures do not depend on it."""
    return max(64, min(BLOCK, DRAWS // max(1, steps)))


def run_params(job: Job, plist: list[PlantParams], threads: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Sub-steps and metrics of the plants ``plist`` (the samples' own sensor seeds).

    A block's lane groups (one valve model and one number of sub-steps each) are independent
    kernel calls that release the GIL: with ``threads`` > 1 they run on that many threads, the
    costliest first (lanes x sub-steps), so a local run keeps the block's groups as full as on one
    thread and still uses every core. The numbers do not depend on it."""
    sc = job.scenario
    steps, dt = sc.steps, sc.dt
    nsub = np.array([substeps_for(p, dt, sc.substeps) for p in plist], dtype=np.int64)
    out = np.empty((len(plist), len(METRICS)))
    lo, hi = _envelope(job)
    law = job.law(plist[0].valve_limit)        # the matrices; each sample's own valve limit goes in `limit`
    f = law.f
    spec = RunSpec(dt, steps, sc.n_load, sc.step_m, sc.force_n, sc.band_m, lo, hi)
    size = block_size(steps)
    pool = ThreadPoolExecutor(max_workers=threads, thread_name_prefix='pneuservo-mc') if threads > 1 else None
    try:
        for b in range(0, len(plist), size):
            block = plist[b:b + size]
            noise = np.zeros((len(block), steps))
            xf0 = np.empty((len(block), f.order))
            x0 = np.stack([equilibrium_state(p, 0.0) for p in block])
            pnoise, psens, xh0 = _pressure_inputs(law, block, x0, steps, 1.0 / dt)
            for j, p in enumerate(block):
                if p.sensor_noise_std > 0.0:       # the draws of Potentiometer(p), in order
                    noise[j] = np.random.default_rng(p.sensor_seed).standard_normal(steps)
                ym0 = measure_volts(0.0, p.sensor_gain, p.sensor_noise_std, p.sensor_quantisation, noise[j, 0]) \
                    / p.sensor_gain
                xf0[j] = f.steady_state(law.sensor_gain * ym0)      # the controller's bumpless reset
            packed = np.ascontiguousarray(np.stack([pack_params(p) for p in block]))
            sensor = np.array([[p.sensor_gain, p.sensor_noise_std, p.sensor_quantisation, p.valve_limit]
                               for p in block])
            ns = nsub[b:b + size]
            res = out[b:b + size]

            def group(rows: np.ndarray, friction: bool) -> None:
                o = np.empty((len(rows), len(METRICS)))
                s = sensor[rows]
                smp = SampleInputs(np.ascontiguousarray(xf0[rows]), np.ascontiguousarray(noise[rows].T),
                                   *(np.ascontiguousarray(s[:, j]) for j in range(4)),
                                   np.ascontiguousarray(xh0[rows]), np.ascontiguousarray(pnoise[:, :, rows]),
                                   np.ascontiguousarray(psens[:, rows]))
                if LANES:
                    xl = model_lanes.to_lanes(x0[rows], 1)[0]
                    cl = model_lanes.lane_table(packed[rows], 1)[0]
                    run_lanes(xl, cl, (bool(packed[rows[0], I_VALVE]), friction), int(ns[rows[0]]), law.packed,
                              smp, spec, o)
                else:                                   # the reference path, one sample after the other
                    run_samples(packed[rows], ns[rows], x0[rows], law.packed, smp, spec, o)
                res[rows] = o                           # rows of their own: the groups do not overlap
            groups = sorted(_groups(packed, ns), key=lambda g: -len(g[0]) * int(ns[g[0][0]]))
            if pool is None:
                for rows, friction in groups:
                    group(rows, friction)
            else:
                for fut in [pool.submit(group, rows, friction) for rows, friction in groups]:
                    fut.result()
    finally:
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
    if not len(job.envelope[0]):
        out[:, METRICS.index('envelope_violation_m')] = np.nan
    return nsub, out


def _pressure_inputs(law: TwoDofLaw, block: list[PlantParams], x0: np.ndarray, steps: int,
                     rate: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The transducers' draws (steps, 2, n), figures (8, n) and H's state at rest (n, n_H) for a
    block, as :class:`~pneuservo_sim.sensor.PressureSensors` and the controller's bumpless start
    give them; empty draws for a position-only law (the kernel then reads no pressure)."""
    n = len(block)
    if not law.uses_pressure:
        return np.zeros((0, 2, n)), np.zeros((len(PSENS), n)), np.zeros((n, 0))
    pnoise = np.zeros((steps, 2, n))
    psens = np.empty((len(PSENS), n))
    xh0 = np.empty((n, law.h_order))
    for j, p in enumerate(block):
        if p.pressure_noise_std > 0.0:         # the draws of PressureSensors(p), in order: a, b per period
            pnoise[:, :, j] = np.random.default_rng(pressure_seed(p.sensor_seed)).standard_normal((steps, 2))
        psens[:, j] = [getattr(p, key) for key in PSENS[:-1]] + [lag_factor(p.pressure_bandwidth, rate)]
        m = [transducer_step(0.0, x0[j, 2 + c], True, psens[7, j], psens[c, j], psens[2 + c, j], psens[4, j],
                             psens[5, j], psens[6, j], pnoise[0, c, j])[1] for c in (0, 1)]
        xh0[j] = law.h.steady_state(m[0] - m[1])
    return pnoise, psens, xh0


def run_chunk(job: Job, start: int, count: int, unit: np.ndarray | None = None, threads: int = 1) -> ChunkResult:
    """The Dask task: samples ``start .. start + count - 1`` of ``job`` (module notes), from their
    unit coordinates ``unit`` if the driver drew them (:meth:`~.sampling.Sampler.unit`, the same
    numbers the task would draw); its lane groups on ``threads`` threads (:func:`run_params`)."""
    t0 = time.perf_counter()
    values, models, plist = job.sampler().draw(start, count, unit)
    nsub, metrics = run_params(job, plist, threads)
    return ChunkResult(start, values, models, nsub, metrics, time.perf_counter() - t0)


def run_in_process(job: Job, chunks: list[tuple[int, int]]) -> list[ChunkResult]:
    """The same chunks one after the other in this process (the reference of the cluster path)."""
    return [run_chunk(job, s, c) for s, c in chunks]
