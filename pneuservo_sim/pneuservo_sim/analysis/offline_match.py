"""A recorded lockstep run against the offline closed loop of the same scenario, signal by signal.

The lockstep ROS run is :func:`pneuservo_sim.loop.closed_loop.simulate` with topics in between, so
every period's state, command, setpoint and load force agree to rounding. Period ``k`` of the bag:
the first state stamped :math:`t_k` (a state the plant re-sent while it waited appears twice with
one stamp, and so does the controller's answer); setpoint and load force are held streams (a
sample per change and per ``/clock`` tick), the value of period ``k`` the latest stamped
:math:`\\le t_k`.
"""
from __future__ import annotations

import numpy as np

from ..loop import contract as c
from ..loop.closed_loop import ClosedLoopResult
from .errors import BagError
from .signals import RunSignals

__all__ = ['offline_differences', 'TOLERANCE']

TOLERANCE = 1e-9       # relative to max(1, |signal|)


def offline_differences(sig: RunSignals, ref: ClosedLoopResult) -> dict[str, float]:
    """Largest difference per signal, relative to ``max(1, max |offline|)``; raises
    :class:`~.errors.BagError` if the bag holds fewer periods than the offline run."""
    n = ref.t.size

    def once(topic: str, field: str) -> np.ndarray:
        t = sig.t[topic]
        first = np.concatenate([[True], np.diff(t) > 0])
        v = (t if field == 't' else sig.values[topic][field])[first]
        if v.size < n:
            raise BagError(f'{topic}: {v.size} periods in the bag, the offline run has {n}')
        return v[:n]

    def held(topic: str, field: str) -> np.ndarray:
        t, v = sig.t[topic], sig.values[topic][field]
        i = np.searchsorted(t, ref.t + 1e-9, side='right') - 1
        if (i < 0).any():
            raise BagError(f'{topic}: no sample at or before t = {ref.t[int(np.argmax(i < 0))]:g} s')
        return v[i]

    pairs = {
        'time': (once(c.JOINT_STATE, 't'), ref.t),
        'measured position': (once(c.JOINT_STATE, 'position'), ref.measured),
        'velocity': (once(c.JOINT_STATE, 'velocity'), ref.velocity),
        'pressure a': (once(c.PRESSURE_A, 'pressure'), ref.pressure_a),
        'pressure b': (once(c.PRESSURE_B, 'pressure'), ref.pressure_b),
        'command': (once(c.VALVE_COMMAND, 'u'), ref.u),
        'load force': (held(c.LOAD_FORCE, 'force'), ref.load_force),
        'setpoint': (held(c.SETPOINT, 'position'), ref.setpoint),
    }
    return {name: float(np.max(np.abs(ros - off)) / max(1.0, float(np.max(np.abs(off)))))
            for name, (ros, off) in pairs.items()}
