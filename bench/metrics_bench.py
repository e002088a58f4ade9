"""Bag decoding speed, measured in one run (goal from the metrics issue; printed, never asserted).

Writes a synthetic one-hour 1 kHz rosbag2/MCAP bag of the loop (joint_state, setpoint,
valve_command, load_force: 4 x 3.6 M messages) with rosbags, then decodes it
1. with pneuservo-metrics' bulk path (:func:`pneuservo_sim.analysis.reader.read_topics`), whole bag;
2. with plain per-message rosbags deserialisation (``Reader.messages`` + ``deserialize_cdr``) on
   the first ``--sample`` messages (its rate does not depend on the bag's length).
Goal: bulk >= 1 M msgs/s and >= 10x the per-message path.

``python bench/metrics_bench.py [--minutes 60] [--sample 300000] [--keep DIR]``
"""
from __future__ import annotations

import shutil
import tempfile
import time
from pathlib import Path

import numpy as np
from pneuservo_sim.loop import contract as c

from pneuservo_sim import cli_support

NS = c.NAMESPACE


def _template(msgtype: str, **kw) -> bytes:
    from pneuservo_sim.analysis.writer import TYPESTORE
    from rosbags.typesys.stores.ros2_jazzy import builtin_interfaces__msg__Time as T
    from rosbags.typesys.stores.ros2_jazzy import std_msgs__msg__Header as H
    msg = TYPESTORE.types[msgtype](header=H(stamp=T(sec=0, nanosec=0), frame_id=''), **kw)
    return bytes(TYPESTORE.serialize_cdr(msg, msgtype))


def _payloads(template: bytes, field_offsets: dict[int, np.ndarray], t_ns: np.ndarray) -> np.ndarray:
    """(n, L) payloads: the template with the stamp and the given float64 columns filled."""
    rows = np.tile(np.frombuffer(template, np.uint8), (t_ns.size, 1))
    rows[:, 4:8] = (t_ns // 1_000_000_000).astype('<i4').view(np.uint8).reshape(-1, 4)
    rows[:, 8:12] = (t_ns % 1_000_000_000).astype('<u4').view(np.uint8).reshape(-1, 4)
    for off, values in field_offsets.items():
        rows[:, off:off + 8] = values.astype('<f8').view(np.uint8).reshape(-1, 8)
    return rows


def write_bag(path: Path, minutes: float) -> int:
    from pneuservo_sim.analysis.cdr import _joint_state, _Walker, _wrench_stamped
    from pneuservo_sim.analysis.writer import BagWriter
    n = int(minutes * 60 * 1000)
    t_ns = np.arange(n, dtype=np.int64) * 1_000_000
    t = t_ns * 1e-9
    r = 0.01 * np.sign(np.sin(2 * np.pi * t / 4.0))
    y = r * (1 - np.exp(-(t % 2.0) / 0.1))
    js = _template(c.JOINT_STATE_TYPE, name=[c.PISTON], position=np.zeros(1), velocity=np.zeros(1),
                   effort=np.zeros(1))
    w = _Walker(js)
    _joint_state(w)
    pos, vel, eff = (w.fields[k][0] for k in ('position0', 'velocity0', 'effort0'))
    cmd = _template(c.JOINT_STATE_TYPE, name=[c.VALVE], position=np.zeros(0), velocity=np.zeros(0),
                    effort=np.zeros(1))
    wc = _Walker(cmd)
    _joint_state(wc)
    from rosbags.typesys.stores.ros2_jazzy import geometry_msgs__msg__Vector3 as V
    from rosbags.typesys.stores.ros2_jazzy import geometry_msgs__msg__Wrench as Wr
    fo = _template(c.WRENCH_TYPE, wrench=Wr(force=V(x=0.0, y=0.0, z=0.0),
                                                                  torque=V(x=0.0, y=0.0, z=0.0)))
    wf = _Walker(fo)
    _wrench_stamped(wf)
    topics = {
        c.JOINT_STATE: (c.JOINT_STATE_TYPE, _payloads(js, {pos: y, vel: np.gradient(y, 1e-3), eff: 100 * y}, t_ns)),
        c.SETPOINT: (c.JOINT_STATE_TYPE, _payloads(js, {pos: r}, t_ns)),
        c.VALVE_COMMAND: (c.JOINT_STATE_TYPE, _payloads(cmd, {wc.fields['effort0'][0]: 50 * (r - y)}, t_ns)),
        c.LOAD_FORCE: (c.WRENCH_TYPE,
                       _payloads(fo, {wf.fields['force.x'][0]: np.where(t % 60 > 30, 50.0, 0.0)}, t_ns)),
    }
    bag = BagWriter(path, flush_interval=1e9)
    for name, (mtype, _) in topics.items():
        bag.add_topic(f'{NS}/{name}', mtype)
    names = [f'{NS}/{k}' for k in topics]
    rows = [v[1] for v in topics.values()]
    write = bag.write
    for k in range(n):
        tk = int(t_ns[k])
        for name, rr in zip(names, rows):
            write(name, tk, rr[k].tobytes())
    bag.close()
    return n * len(topics)


def main() -> None:
    ap = cli_support.parser('bench/metrics_bench.py', __doc__)
    ap.add_argument('--minutes', type=float, default=60.0)
    ap.add_argument('--sample', type=int, default=300_000)
    ap.add_argument('--keep', help='write the bag here and keep it')
    args = ap.parse_args()
    tmp = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix='pneuservo_bench_'))
    path = tmp / 'bag'
    try:
        t0 = time.perf_counter()
        total = write_bag(path, args.minutes)
        print(f'wrote {total} messages ({args.minutes:g} min at 1 kHz, 4 topics) in {time.perf_counter() - t0:.1f} s')
        from pneuservo_sim.analysis import mcap_fast
        from pneuservo_sim.analysis.reader import open_bag, read_topics
        timings = {}
        for verify in (False, True):              # the chunks carry CRCs (the recorder's writer)
            mcap_fast.VERIFY_CRC = verify
            t0 = time.perf_counter()
            bag = open_bag(path)
            sig, stats = read_topics(bag, [f'{NS}/{k}' for k in (c.JOINT_STATE, c.SETPOINT, c.VALVE_COMMAND,
                                                                 c.LOAD_FORCE)])
            timings[verify] = time.perf_counter() - t0
            n_bulk = sum(v['log_time'].size for v in sig.values())
            assert n_bulk == total and stats['per_message'] == 0 and not bag.notes, (stats, bag.notes)
        dt_bulk = timings[True]
        print(f'bulk path without CRC checks: {n_bulk} msgs in {timings[False]:.2f} s = '
              f'{n_bulk / timings[False] / 1e6:.2f} M msgs/s')
        from pneuservo_sim.analysis.writer import TYPESTORE
        from rosbags.rosbag2 import Reader
        t0 = time.perf_counter()
        n = 0
        with Reader(path) as reader:
            for conn, _, raw in reader.messages():
                msg = TYPESTORE.deserialize_cdr(raw, conn.msgtype)
                n += 1
                if n >= args.sample:
                    break
        dt_one = time.perf_counter() - t0
        bulk, one = n_bulk / dt_bulk, n / dt_one
        print(f'bulk path (pneuservo-metrics, chunk, data-section and summary CRCs checked): {n_bulk} msgs in {dt_bulk:.2f} s = '
              f'{bulk / 1e6:.2f} M msgs/s (goal >= 1 M)')
        print(f'per-message rosbags deserialisation: {n} msgs in {dt_one:.2f} s = {one / 1e6:.3f} M msgs/s; '
              f'ratio {bulk / one:.1f}x (goal >= 10x)')
        del msg
    finally:
        if not args.keep:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == '__main__':
    main()
