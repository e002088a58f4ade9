"""pneuservo-metrics, the command: real bags, JSON, report and plots, exit codes."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from pneuservo_sim.loop import contract as c

from ..sim.analysis.test_run_metrics import NS, SHARED_BAGS, first_order, write_bag


@pytest.mark.parametrize('name', ['mcap_cdr_test_v7', 'db3_cdr_test_v7', 'mcap_wbag_split5_v4',
                                  'db3_zstd_message_split4_v4', 'bare_mcap/evo_nav2_turtlebot.mcap'])
def test_real_rosbag2_bags_open_list_and_report_no_pneuservo_topics(name, capsys):
    from pneuservo_ros.metrics_cli import main
    from pneuservo_sim.analysis.reader import open_bag, read_topics
    bag = open_bag(SHARED_BAGS / name)
    assert bag.topics and all(t.msgtype for t in bag.topics.values())
    if name == 'mcap_wbag_split5_v4':
        assert len(bag.files) == 5 and sum(t.count for t in bag.topics.values()) == 6074
    assert main([str(SHARED_BAGS / name)]) == 2
    err = capsys.readouterr().err
    assert 'no pneuservo topics' in err and 'Traceback' not in err
    # a foreign topic of a known type decodes through the per-message path
    if name == 'db3_zstd_message_split4_v4':
        sig, stats = read_topics(bag, ['/topic'])
        assert stats['per_message'] == 369 and sig['/topic']['log_time'].size == 369


def test_metrics_cli_writes_json_report_and_plots(tmp_path):
    from pneuservo_ros.metrics_cli import main
    t, y, r = first_order()
    bag = write_bag(tmp_path / 'bag', t, y, r)
    out = tmp_path / 'o'
    out.mkdir()
    assert main([str(bag), '--case', 'small', '--json', str(out / 'm.json'), '--plots', str(out / 'plots'),
                 '--report', str(out / 'report.md')]) == 0
    doc = json.loads((out / 'm.json').read_text())
    assert set(doc) >= {'bag', 'case', 'metrics', 'plots', 'report'}
    assert {Path(p).name for p in doc['plots']} == {'overview.png', 'step_1.png'}
    assert '| 1 | 0.500 |' in (out / 'report.md').read_text()
    assert main([str(bag), '--topic', c.JOINT_STATE]) == 2            # malformed override


def test_empty_bags_and_a_wrong_serialisation_format_exit_2_with_the_reason(tmp_path, capsys):
    from pneuservo_ros.metrics_cli import main
    t, y, r = first_order(n=300)
    good = write_bag(tmp_path / 'good', t, y, r)
    wrong = tmp_path / 'wrong'
    shutil.copytree(good, wrong)
    meta = wrong / 'metadata.yaml'
    meta.write_text(meta.read_text().replace('serialization_format: cdr', 'serialization_format: ros1'))
    (tmp_path / 'e').mkdir()
    (tmp_path / 'e' / 'x.mcap').write_bytes(b'')
    from pneuservo_sim.analysis.writer import BagWriter
    w = BagWriter(tmp_path / 'nomsgs')
    w.add_topic(f'{NS}/{c.JOINT_STATE}', 'sensor_msgs/msg/JointState')
    w.close()
    (tmp_path / 'random.mcap').write_bytes(bytes(range(256)) * 8)
    (tmp_path / 'header_only.mcap').write_bytes((good / next(p.name for p in good.iterdir() if p.suffix == '.mcap'))
                                                .read_bytes()[:40])
    binary = tmp_path / 'binary'
    shutil.copytree(good, binary)
    (binary / 'metadata.yaml').write_bytes(b'\xff\xfe\x00rosbag2' * 10)
    for path, words in ((wrong, "serialization format 'ros1'"),
                        (tmp_path / 'e' / 'x.mcap', 'x.mcap: not an MCAP file (empty'),
                        (tmp_path / 'random.mcap', 'random.mcap: not an MCAP file (starts with'),
                        (tmp_path / 'header_only.mcap', 'header_only.mcap: an MCAP file with no channel'),
                        (binary, f'{binary / "metadata.yaml"}: not rosbag2 metadata'),
                        (tmp_path / 'nomsgs', 'joint_state x0')):
        assert main([str(path)]) == 2
        err = capsys.readouterr().err
        assert words in err and 'Traceback' not in err, err


def test_the_json_document_has_the_typed_keys(tmp_path):
    import typing

    from pneuservo_ros.metrics_cli import analyse
    from pneuservo_sim.analysis.result import MetricsDocument
    t, y, r = first_order()
    doc = analyse(write_bag(tmp_path / 'b', t, y, r), case='small')
    assert set(doc) == set(typing.get_type_hints(MetricsDocument))


def test_metadata_counts_that_differ_from_the_storage_give_a_warning(tmp_path, capsys):
    from pneuservo_ros.metrics_cli import main
    t, y, r = first_order(n=300)
    bag = write_bag(tmp_path / 'b', t, y, r)
    meta = bag / 'metadata.yaml'
    meta.write_text(meta.read_text().replace('message_count: 300', 'message_count: 299', 1))
    out = tmp_path / 'm.json'
    assert main([str(bag), '--json', str(out)]) == 0
    notes = json.loads(out.read_text())['metrics']['notes']
    assert any(n.startswith('WARNING:') and 'metadata.yaml lists 299 messages, the storage holds 300' in n
               for n in notes), notes


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_damaged_bags_never_end_in_a_traceback(tmp_path, storage):
    """A test-sized subset of the corruption campaign (bench/faults.py runs 320): every damaged
    bag gives metrics with a WARNING, metrics of values that still decode, or exit 2 naming the
    file; never a traceback or a hang."""
    import sys

    from ...conftest import ROOT
    sys.path.insert(0, str(ROOT / 'bench'))
    import bag_fuzz
    t, y, r = first_order(n=1500)
    counts, examples = bag_fuzz.campaign(write_bag(tmp_path / 'src', t, y, r, storage=storage), 30, tmp_path, seed=3)
    outcomes = {what for _, what in counts}
    assert outcomes <= set(bag_fuzz.GOOD), examples
    assert 'exit 2 naming the file' in outcomes and sum(counts.values()) == 30
