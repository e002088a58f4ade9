"""rosbag2 metadata as a typed schema: real bags of several versions, ours, and bad ones."""
from __future__ import annotations

import pytest
import yaml

from .test_run_metrics import SHARED_BAGS


@pytest.mark.parametrize('name, version, storage', [('mcap_cdr_test_v7', 7, 'mcap'), ('db3_cdr_test_v7', 7, 'sqlite3'),
                                                     ('mcap_wbag_split5_v4', 4, 'mcap')])
def test_real_rosbag2_metadata_parses_typed(name, version, storage):
    from pneuservo_sim.analysis.metadata import load_metadata
    m = load_metadata(SHARED_BAGS / name)
    assert (m.version, m.storage_identifier) == (version, storage)
    assert m.relative_file_paths and m.topics
    assert sum(t.count for t in m.topics.values()) == m.message_count
    assert all(t.serialization == 'cdr' and '/msg/' in t.msgtype for t in m.topics.values())
    assert m.duration_ns > 0 and m.starting_time_ns > 0


def test_the_metadata_our_writer_writes_is_version_9_and_typed(tmp_path):
    from pneuservo_sim.analysis.metadata import load_metadata
    from pneuservo_sim.analysis.writer import BagWriter
    from pneuservo_sim.loop import contract as c
    w = BagWriter(tmp_path / 'bag')
    w.add_topic('/x', c.CLOCK_TYPE)
    w.close({'who': 'test'})
    m = load_metadata(tmp_path / 'bag')
    assert m.version == 9 and m.message_count == 0 and m.topics['/x'].msgtype == c.CLOCK_TYPE
    assert m.custom_data == {'who': 'test'}


@pytest.mark.parametrize('edit, words', [
    (lambda d: d.pop('rosbag2_bagfile_information'), 'rosbag2_bagfile_information: expected dict, got None'),
    (lambda d: d['rosbag2_bagfile_information'].update(storage_identifier='bag'), "storage_identifier 'bag' is not"),
    (lambda d: d['rosbag2_bagfile_information'].update(version='9'), "version: expected int, got '9'"),
    (lambda d: d['rosbag2_bagfile_information']['topics_with_message_count'][0]['topic_metadata'].pop('type'),
     'topics_with_message_count[0].topic_metadata: type: expected str'),
])
def test_bad_metadata_names_the_key(tmp_path, edit, words):
    from pneuservo_sim.analysis.errors import BagError
    from pneuservo_sim.analysis.metadata import parse_metadata
    doc = yaml.safe_load((SHARED_BAGS / 'mcap_cdr_test_v7' / 'metadata.yaml').read_text())
    edit(doc)
    with pytest.raises(BagError) as e:
        parse_metadata(doc, 'm.yaml')
    assert words in str(e.value) and str(e.value).startswith('m.yaml')


@pytest.mark.parametrize('written, read', [('FILE', 'file'), ('MESSAGE', 'message'), ('NONE', ''), ('', ''),
                                           ('message', 'message')])
def test_compression_modes_are_matched_case_insensitively(written, read):
    from pneuservo_sim.analysis.metadata import parse_metadata
    doc = yaml.safe_load((SHARED_BAGS / 'mcap_cdr_test_v7' / 'metadata.yaml').read_text())
    doc['rosbag2_bagfile_information']['compression_mode'] = written
    assert parse_metadata(doc).compression_mode == read
