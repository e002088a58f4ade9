"""ControllerCore: setpoint guard, pairing, re-sent states, stale feedback, with fake time."""
from __future__ import annotations

import math

import pytest
from pneuservo_sim.loop.controller_core import ControllerCore
from pneuservo_sim.loop.controller_file import load_controller
from pneuservo_sim.loop.law import TwoDofLaw

T_NS = 1_000_000


class FakeClock:
    def __init__(self) -> None:
        self.t = 10.0

    def __call__(self) -> float:
        return self.t


def _law() -> TwoDofLaw:
    return TwoDofLaw(load_controller('small'))


def test_lockstep_answers_each_state_once_with_the_setpoint_of_its_period():
    core = ControllerCore(_law())
    ref = _law()
    assert core.feedback(0.0, 0) == []                 # the setpoint of period 0 is not known yet
    ref.reset(0.0)
    (c0,) = core.setpoint(0.01, 0)
    assert c0.stamp_ns == 0 and c0.u == ref.step(0.01, 0.0)
    assert core.feedback(0.001, T_NS) == [] and core.feedback(0.002, 2 * T_NS) == []
    cmds = core.setpoint(0.02, 2 * T_NS)               # decides periods 1 (held 0.01) and 2 (0.02)
    assert [c.stamp_ns for c in cmds] == [T_NS, 2 * T_NS]
    assert [c.u for c in cmds] == [ref.step(0.01, 0.001), ref.step(0.02, 0.002)]
    (again,) = core.feedback(0.002, 2 * T_NS)          # the plant sent state 2 again: same command
    assert again == cmds[1] and core.counts['commands_resent'] == 1
    assert core.feedback(0.003, T_NS) == []            # an older state: nothing
    assert core.counts['commands'] == 4


def test_lockstep_with_latest_setpoints_never_waits_and_takes_an_unstamped_setpoint_from_then_on():
    """What a volatile ``ros2 topic pub`` setpoint (stamp 0, any time) needs: each state is
    answered at once, holding the first position until a setpoint arrives, then with it."""
    core = ControllerCore(_law(), latest_setpoints=True)
    ref = _law()
    ref.reset(0.0)
    (c0,) = core.feedback(0.0, 0)                      # no setpoint yet: answered, holding 0.0
    assert c0.u == ref.step(0.0, 0.0)
    assert core.setpoint(0.01, 0) == []                # unstamped, arrives during period 1
    (c1,) = core.feedback(0.0005, T_NS)
    assert c1.stamp_ns == T_NS and c1.u == ref.step(0.01, 0.0005)
    assert core.setpoint(math.nan, 0) == [] and core.counts['setpoints_refused'] == 1
    (c2,) = core.feedback(0.001, 2 * T_NS)             # the refused one changes nothing
    assert c2.u == ref.step(0.01, 0.001)


def test_setpoints_that_are_not_finite_are_refused_and_beyond_the_limit_clamped():
    core = ControllerCore(_law(), setpoint_limit=0.02)
    ref = _law()
    core.feedback(0.0, 0)
    ref.reset(0.0)
    assert core.setpoint(math.nan, 0)[0].u == ref.step(0.0, 0.0)      # refused: the position holds
    assert core.counts['setpoints_refused'] == 1 and 'refused setpoint nan' in core.events[-1][1]
    core.feedback(0.0, T_NS)
    assert core.setpoint(0.5, T_NS)[0].u == ref.step(0.02, 0.0)       # clamped to 0.02 m
    assert core.counts['setpoints_clamped'] == 1 and 'clamped setpoint 0.5 m to 0.02 m' in core.events[-1][1]


def test_hold_mode_holds_the_first_measured_position():
    core = ControllerCore(_law(), setpoints=False)
    ref = _law()
    ref.reset(0.004)
    (c,) = core.feedback(0.004, 0)
    assert c.u == ref.step(0.004, 0.004) and abs(c.u) < 1e-12


def test_realtime_stale_feedback_gives_0_V_and_resumes_bumplessly_at_the_measured_position():
    clock = FakeClock()
    core = ControllerCore(_law(), mode='realtime', feedback_timeout=0.05, clock=clock)
    assert core.check_stale() is None                  # no feedback yet: nothing to watch
    core.setpoint(0.01, 0)
    for i in range(100):
        (c,) = core.feedback(0.0, i * T_NS)
        assert c.stamp_ns is None                      # real time: stamped when published
        clock.t += 1e-3
    assert c.u > 0.0
    assert core.check_stale() is None
    clock.t += 0.06
    assert core.check_stale().u == 0.0 and core.check_stale().u == 0.0
    assert core.counts['stale_feedback'] == 1 and core.status[0] == 'warn'
    ref = _law()
    ref.reset(0.003)                                   # where the piston is when feedback returns
    (back,) = core.feedback(0.003, 200 * T_NS)
    assert back.u == ref.step(0.01, 0.003)             # from 0 V on, not K's whole-step jump
    assert abs(back.u) < 0.05 and core.status == ('ok', 'realtime: feedback back')


@pytest.mark.parametrize('samples, ended', [(1000, True), (850, True), (500, False)])
def test_feedback_that_stops_after_the_runs_duration_is_the_end_not_a_warning(samples, ended):
    """With run_duration 1 s: feedback stopping after 1 s (or 0.85 s: within the 0.2 s slack for
    states that reach the controller late) is the end of the run (0 V, an OK event, not counted
    stale); stopping after 0.5 s is stale feedback, a WARN."""
    clock = FakeClock()
    core = ControllerCore(_law(), mode='realtime', feedback_timeout=0.05, run_duration=1.0, clock=clock)
    for i in range(samples):
        core.feedback(0.0, i * T_NS)
        clock.t += 1e-3
    clock.t += 0.06
    assert core.check_stale().u == 0.0
    level, text = core.events[-1]
    assert (level == 'ok' and 'after the run' in text) == ended and (core.counts['stale_feedback'] == 0) == ended
    assert core.status[0] == ('ok' if ended else 'warn')


def test_realtime_warns_once_when_feedback_arrives_at_another_rate():
    core = ControllerCore(_law(), mode='realtime', clock=FakeClock())
    for i in range(401):
        core.feedback(0.0, i * 2 * T_NS)               # every 2 ms against a 1 kHz law
    warns = [t for lvl, t in core.events if lvl == 'warn']
    assert len(warns) == 1 and 'feedback arrives every 2.000 ms' in warns[0]


def test_bad_mode_is_refused():
    with pytest.raises(ValueError, match="mode: expected 'lockstep' or 'realtime', got 'rt'"):
        ControllerCore(_law(), mode='rt')


def test_realtime_status_counts_the_feedback_periods_and_a_gappy_run_is_degraded():
    """The feedback stamps count the periods: every 25th sample lost (4 %) is a degraded second
    and a degraded run; with all of them the status is running, with the figures."""
    core = ControllerCore(_law(), mode='realtime', clock=FakeClock())
    assert 'waiting for feedback' in core.status[1]
    for i in range(1001):
        core.feedback(0.0, i * T_NS)
    assert core.status[0] == 'ok' and 'a new feedback sample in 100.0 % of 1000 periods' in core.status[1]
    assert core.run_warning() is None
    for i in range(1001, 2002):
        if i % 25:
            core.feedback(0.0, i * T_NS)
    assert core.status[0] == 'warn' and 'degraded: a new feedback sample in 96.0 %' in core.status[1]
    assert core.run_warning().startswith('degraded run: a new feedback sample in 98.0 % of 2001 periods')
    assert 'deadline' not in core.run_warning()
