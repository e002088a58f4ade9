"""The held-stream protocol: what a source publishes and what a receiver decides from it."""
from __future__ import annotations

import math

from pneuservo_sim.loop.lockstep import HeldSource, HeldStream, period_index


def test_period_index_rounds_to_the_nearest_period():
    assert [period_index(ns, 1_000_000) for ns in (0, 499_999, 500_000, 999_999, 3_000_001)] == [0, 0, 1, 1, 3]


def test_source_and_stream_give_every_period_its_profile_value():
    """Whatever the lead and the clock's steps, a receiver fed with what the source publishes
    knows each period's value once the clock passes it, and it equals the profile there."""
    prof = lambda t: 0.0 if t < 0.0105 else (math.nan if t < 0.012 else 0.01 * (t >= 0.015))  # noqa: E731
    for lead, every in ((1, 1), (20, 10), (7, 3)):
        src, rx = HeldSource(prof, 1e-3, lead, last=40), HeldStream(0.0)
        sent = []
        for k in range(0, 41, every):
            for j, v in src.on_clock(k):
                sent.append(j)
                rx.add(j, v)
            assert rx.known(k)
            assert rx.value(k) == (0.0 if k < 15 else 0.01) or (11 <= k < 15)
        assert src.finished and len(sent) < 41       # a constant stretch costs one message per batch
        assert 11 not in sent                         # NaN is never published (the previous value holds)


def test_a_refused_sample_moves_the_horizon_and_keeps_the_value():
    rx = HeldStream()
    rx.add(0, 1.0)
    rx.add(5, None)
    assert rx.known(5) and not rx.known(6) and rx.value(5) == 1.0


def test_run_counts_are_what_the_cores_publish(nominal):
    """The counts ``sil`` waits for equal what the plant and controller cores hand out in a
    loss-free lockstep run (the plant's /clock goes with every clock_every-th state)."""
    from pneuservo_sim.loop.controller_core import ControllerCore
    from pneuservo_sim.loop.controller_file import load_controller
    from pneuservo_sim.loop.law import TwoDofLaw
    from pneuservo_sim.loop.lockstep import run_counts
    from pneuservo_sim.loop.plant_core import PlantCore
    for steps, every in ((25, 10), (30, 10), (7, 1)):
        plant = PlantCore(nominal, load_force=False, n_steps=steps)
        ctrl = ControllerCore(TwoDofLaw(load_controller('small')), setpoints=False)
        states = [plant.start(0)]
        commands = 0
        while states[-1] is not None and not plant.finished:
            (cmd,) = ctrl.feedback(states[-1].measured, states[-1].stamp_ns)
            commands += 1
            states.append(plant.command(cmd.u, cmd.stamp_ns))
        commands += len(ctrl.feedback(states[-1].measured, states[-1].stamp_ns))   # the last state is answered too
        clock = sum(1 for k in range(len(states)) if k % every == 0)
        assert run_counts(steps, every) == {'states': len(states), 'commands': commands, 'clock': clock}
