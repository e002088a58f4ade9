"""Start-up as a ROS user meets it: every executable refuses each class of bad value with exit code 2
and one line naming the parameter, the value and what is expected (never a traceback); integers are
accepted for doubles; ``--help`` lists the parameters and exits 0."""
from __future__ import annotations

import os
import subprocess
from concurrent.futures import ThreadPoolExecutor

import pytest

from .procs import ENV_SH, check_environment, exe

# (executable, parameter, value, class, words the message must hold)
BAD = [
    ('plant', 'rate', 'abc', 'type', ['rate', "'abc'", 'double']),
    ('plant', 'watchdog_timeout', '.nan', 'nan', ['watchdog_timeout', 'nan', 'finite']),
    ('plant', 'substeps', '0', 'range', ['substeps', '0', '[1, 1000]']),
    ('plant', 'plant_config', '/nonexistent/plant.yaml', 'file', ['plant_config', '/nonexistent/plant.yaml']),
    ('plant', 'plant', '"{supply_pressure: -6e5}"', 'value', ['plant', 'supply_pressure', '-600000']),
    ('plant', 'plant', '"{load_mass: [1"', 'value', ['plant', 'not valid YAML', 'line 1']),
    ('controller', 'rate', 'abc', 'type', ['rate', "'abc'", 'double']),
    ('controller', 'feedback_timeout', '.nan', 'nan', ['feedback_timeout', 'nan']),
    ('controller', 'valve_limit', '1000.0', 'range', ['valve_limit', '1000.0', '[0.01, 100]']),
    ('controller', 'controller', '/nonexistent/k.yaml', 'file', ['parameter controller', '/nonexistent/k.yaml']),
    ('setpoint', 'lead', 'x', 'type', ['lead', "'x'", 'integer']),
    ('setpoint', 'rate', '.inf', 'nan', ['rate', 'inf', 'finite']),
    ('setpoint', 'profile', '"{type: steps, times: [1.0], values: [0.5]}"', 'range', ['profile', 'stroke']),
    ('setpoint', 'mode', 'fast', 'choice', ['mode', "'fast'", 'lockstep, realtime']),
    ('disturbance', 'rate', 'abc', 'type', ['rate', "'abc'"]),
    ('disturbance', 'duration', '-1.0', 'range', ['duration', '-1.0']),
    ('disturbance', 'profile', '"{type: nope}"', 'value', ['profile', "'nope'"]),
    ('recorder', 'flush_interval', '.nan', 'nan', ['flush_interval', 'nan']),
    ('recorder', 'discovery_interval', '100.0', 'range', ['discovery_interval', '[0.01, 10]']),
    ('recorder', 'output', '/proc/nonexistent/bag', 'file', ['output', '/proc/nonexistent/bag']),
    ('recorder', 'topics', '7', 'type', ['topics', 'string array']),
    ('player', 'bag', '/nonexistent/bag', 'file', ['/nonexistent/bag', 'no such file']),
    ('player', 'rate', '0.0', 'range', ['rate', '0.0']),
    ('relay', 'drop_fraction', '2.0', 'range', ['drop_fraction', '2.0', '[0, 1]']),
    ('relay', 'delay', '.nan', 'type', ['delay', 'nan', 'integer']),
]
EXECUTABLES = ('plant', 'controller', 'setpoint', 'disturbance', 'recorder', 'player', 'relay')


def _run(argv: list[str], domain_id: int, timeout: float = 60.0) -> subprocess.CompletedProcess:
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    proc = subprocess.Popen([str(ENV_SH), *argv], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    check_environment(proc.pid, argv[0])
    try:
        out, err = proc.communicate(timeout=timeout)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, 9)
            proc.wait(5)
    return subprocess.CompletedProcess(argv, proc.returncode, out, err)


def test_every_bad_start_up_value_exits_2_with_one_line_and_no_traceback(domain_id, tmp_path):
    def one(case):
        name, param, value, _, _ = case
        argv = [exe(name), '--ros-args', '-p', f'{param}:={value}']
        if name == 'recorder' and param != 'output':
            argv += ['-p', f'output:={tmp_path / ("bag_" + param)}']
        if name == 'player' and param != 'bag':
            argv += ['-p', f'bag:={tmp_path}']             # refused for its rate first
        return case, _run(argv, domain_id)
    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(one, BAD))
    table = []
    for (name, param, value, kind, words), r in results:
        text = r.stdout + r.stderr
        errors = [ln for ln in text.splitlines() if ln.startswith('[ERROR]')]
        table.append(f'{name:12s} {param:18s} {kind:6s} exit {r.returncode}  {errors[0] if errors else text[-200:]}')
        assert 'Traceback' not in text, (name, param, value, text)
        assert r.returncode == 2, (name, param, value, r.returncode, text)
        assert len(errors) == 1, (name, param, text)
        assert [ln for ln in text.splitlines() if ln.strip()] == errors, (name, param, text)    # one line
        for w in words:
            assert w in errors[0], (name, param, w, errors[0])
    print('\n'.join(table))
    assert {k for *_, k, _ in BAD} == {'type', 'nan', 'range', 'file', 'value', 'choice'}
    assert {c[0] for c in BAD} == set(EXECUTABLES)


@pytest.mark.parametrize('name', EXECUTABLES)
def test_help_prints_every_parameter_and_exits_0(name, domain_id):
    from pneuservo_ros.params import load_schema
    specs = load_schema(name)
    r = _run([exe(name), '--help'], domain_id)
    assert r.returncode == 0 and 'Traceback' not in r.stderr, r.stderr
    assert r.stdout.startswith(f'usage: ros2 run pneuservo_ros {name}')
    for s in specs:
        line = next((ln for ln in r.stdout.splitlines() if ln.startswith(f'  {s.name} ')), None)
        assert line and s.type_name in line, (s.name, r.stdout)
        assert s.description.split(',')[0][:30] in r.stdout


def test_integer_for_a_double_parameter_is_accepted(spawn):
    """`-p rate:=200` (an integer) used to end in InvalidParameterTypeException."""
    p = spawn(exe('plant'), '--ros-args', '-p', 'rate:=200', '-p', 'mode:=realtime', '-p', 'watchdog_timeout:=1')
    from .procs import wait_until
    assert wait_until(lambda: 'realtime at 200 Hz' in p.output() or p.proc.poll() is not None, 60.0), p.output()
    assert p.proc.poll() is None, p.output()
    assert 'watchdog 1 s' in p.output()
    assert p.stop() == 0 and 'Traceback' not in p.output()


def test_the_plant_nodes_own_override_example_runs(spawn):
    """`-p 'plant:="{supply_pressure: 6e5}"'`, the example of the plant node's own help, exited 2:
    PyYAML's YAML 1.1 read 6e5 as a string. It now starts and runs with 6 bar supply."""
    p = spawn(exe('plant'), '--ros-args', '-p', 'mode:=realtime', '-p', 'plant:="{supply_pressure: 6e5}"')
    from .procs import wait_until
    assert wait_until(lambda: 'realtime at 1000 Hz' in p.output() or p.proc.poll() is not None, 60.0), p.output()
    assert p.proc.poll() is None, p.output()
    assert p.stop() == 0 and 'Traceback' not in p.output() and 'cannot start' not in p.output()
