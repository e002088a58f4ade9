"""PlantCore: the plant's side of the loop protocol, with fake time and no processes."""
from __future__ import annotations

import math

import pytest
from pneuservo_sim.loop.plant_core import ERROR, OK, PlantCore

T_NS = 1_000_000          # 1 kHz


class FakeClock:
    def __init__(self) -> None:
        self.t = 50.0

    def __call__(self) -> float:
        return self.t


@pytest.fixture
def clock():
    return FakeClock()


def _core(nominal, clock, **kw):
    return PlantCore(nominal, clock=clock, **{'watchdog_timeout': 0.1, **kw})


def test_lockstep_advances_only_with_the_command_and_the_force_of_its_period(nominal, clock):
    core = _core(nominal, clock)
    s0 = core.start()
    assert s0.stamp_ns == 0 and core.k == 0
    assert core.command(1.0, 0) is None               # the load force of period 0 is not known yet
    s1 = core.force(0.0, 0)
    assert s1 is not None and s1.stamp_ns == T_NS and core.k == 1
    assert core.force(5.0, 3 * T_NS) is None          # a force ahead: period 1 is decided (held 0 N)...
    s2 = core.command(1.0, T_NS)                      # ...so the command alone advances
    assert s2.stamp_ns == 2 * T_NS and core.counts['periods_with_command'] == 2
    assert s2.velocity > s1.velocity > 0.0            # +1 V moves the piston out
    assert core.command(1.0, T_NS) is None            # an answer to an older state: stale
    assert core.counts['commands_stale'] == 1 and core.k == 2


def test_refused_inputs_are_counted_reported_and_hold_the_previous_value(nominal, clock):
    core = _core(nominal, clock)
    core.start()
    assert core.command(math.nan, 0) is None
    assert core.counts['commands_refused'] == 1 and core.events[-1][0] == 'warn'
    assert 'refused valve command nan' in core.events[-1][1]
    core.command(0.5, 0)
    assert core.force(math.inf, 0) is not None         # refused, but period 0 is decided: 0 N holds
    assert core.counts['commands_refused'] == 2 and 'refused load force inf' in core.events[-1][1]


def test_a_lockstep_wait_is_reported_after_the_timeout_and_the_state_resent(nominal, clock):
    core = _core(nominal, clock)
    core.start()
    clock.t += 0.05
    assert core.check_wait() is False                  # not yet
    clock.t += 0.06
    assert core.check_wait() is True                   # no command for 0.11 s: send the state again
    assert core.counts['states_resent'] == 1 and core.status[0] == ERROR
    assert 'no command for t=0.000000 s' in core.status[1] and 'not skipping' in core.status[1]
    assert core.check_wait() is False                  # the wait restarts from the report
    core.command(0.0, 0)                               # the command, but no force yet
    clock.t += 0.2
    assert core.check_wait() is False and 'no load force' in core.status[1]
    assert core.counts['lockstep_waits_reported'] == 2 and core.k == 0
    core.force(0.0, 0)
    assert core.k == 1 and core.status[0] == OK


def test_lockstep_without_a_load_force_stream_and_the_end_of_the_run(nominal, clock):
    core = _core(nominal, clock, load_force=False, n_steps=3)
    core.start()
    for k in range(3):
        assert core.command(0.0, k * T_NS) is not None
    assert core.finished and core.k == 3 and core.command(0.0, 3 * T_NS) is None


def test_realtime_watchdog_arms_at_the_first_command(nominal, clock):
    """A plant started before its controller is a normal start: neutral valve, no trip, no error."""
    core = _core(nominal, clock, mode='realtime')
    core.start(0)
    clock.t += 5.0                                     # 50 timeouts without a controller
    for _ in range(100):
        core.tick(1)
    assert not core.watchdog_tripped and core.counts['watchdog_trips'] == 0
    assert core.status[0] == OK and 'waiting for the first valve command' in core.status[1]
    assert not [e for e in core.events if e[0] == ERROR] and abs(core.plant.state.velocity) < 1e-9
    core.command(1.0, 0)                               # armed now: silence trips it
    core.tick(1)
    clock.t += 0.2
    core.tick(1)
    assert core.watchdog_tripped and core.counts['watchdog_trips'] == 1


def test_realtime_watchdog_puts_the_valve_to_neutral_and_clears_when_commands_come_back(nominal, clock):
    core = _core(nominal, clock, mode='realtime')
    core.start(0)
    core.command(2.0, 0)
    core.tick(1)
    v_driven = core.plant.state.velocity
    assert v_driven > 0 and core.counts['periods_with_command'] == 1
    clock.t += 0.2                                     # no command for 0.2 s > 0.1 s
    for _ in range(200):
        core.tick(1)
    assert core.watchdog_tripped and core.counts['watchdog_trips'] == 1 and core.status[0] == ERROR
    assert [e for e in core.events if e[0] == ERROR][0][1].startswith('watchdog: no valve command')
    assert abs(core.plant.state.velocity) < 0.2 * v_driven or core.plant.state.velocity < v_driven
    core.command(0.0, 0)
    core.tick(1)
    assert not core.watchdog_tripped and core.status == (OK, 'realtime: commands back')
    assert core.counts['watchdog_trips'] == 1


def test_realtime_statistics_use_bounded_memory(nominal, clock):
    """An hour at 1 kHz is 3.6 M ticks: the period errors live in a fixed ring, the count grows."""
    core = _core(nominal, clock, mode='realtime')
    core.start(0)
    pacer = core.pacer
    buf = pacer.errors._buf
    for i in range(25_000):
        clock.t = pacer.next + (1e-5 if i % 2 else 0.0)
        pacer.tick()
    assert pacer.errors._buf is buf and buf.size == 10_000
    t = core.timing()
    assert t['period_error_n'] == 25_000 and t['period_error_max_s'] == pytest.approx(1e-5)
    assert t['period_error_p99_s'] == pytest.approx(1e-5)


def test_realtime_status_tells_running_with_figures_then_degraded_and_the_run_warns(nominal, clock):
    """After the first command the status leaves "waiting" (it used to stay there all run), shows
    the last second's figures, turns WARN when more than 1 % of a second's periods lack a
    command, and the run's end gives a WARN text with the run's figures."""
    core = _core(nominal, clock, mode='realtime', rate=1000.0)
    core.start(0)
    core.tick(1)
    assert 'waiting for the first valve command' in core.status[1]
    core.command(0.0, 0)
    core.tick(1)
    assert core.status[0] == OK and core.status[1].startswith('realtime: running')
    for _ in range(999):
        core.command(0.0, 0)
        core.tick(1)
    assert core.status[0] == OK and 'a new valve command in 100.0 % of 1000 periods' in core.status[1]
    assert core.run_warning() is None
    for i in range(1000):                              # every 20th period without a command
        if i % 20:
            core.command(0.0, 0)
        core.tick(1)
    assert core.status[0] == 'warn' and 'degraded: a new valve command in 95.0 % of 1000 periods' in core.status[1]
    assert core.run_warning().startswith('degraded run: a new valve command in 97.5 % of 2000 periods, 0 deadlines')
    assert not core.watchdog_tripped


def test_missed_deadlines_after_the_first_command_make_a_degraded_run(nominal, clock):
    core = _core(nominal, clock, mode='realtime')
    core.start(0)
    pacer = core.pacer
    clock.t = pacer.next + 0.0105                      # before the first command: not the run's
    pacer.tick()
    core.tick(1)
    for i in range(1000):
        clock.t = pacer.next + (3.5e-3 if i in (100, 500, 900, 901) else 0.0)   # 3 deadlines skipped each
        pacer.tick()
        core.command(0.0, 0)
        core.tick(1)
    assert pacer.missed == 10 + 12
    assert core.status[0] == 'warn' and '12 deadlines missed (1.2 %)' in core.status[1]
    assert '12 deadlines missed' in core.run_warning()
