"""The one atomic write: the new file whole, the folder made, and a failed write loses nothing."""
from __future__ import annotations

import pytest
from pneuservo_sim.files import write_atomic


def test_write_atomic_replaces_the_file_whole_and_keeps_it_on_failure(tmp_path):
    p = tmp_path / 'deep' / 'status.json'
    assert write_atomic(p, '{"a": 1}') == p and p.read_text() == '{"a": 1}'
    write_atomic(p, '{"a": 2}')
    assert p.read_text() == '{"a": 2}'
    with pytest.raises(TypeError):
        write_atomic(p, None)                       # the write itself fails
    assert p.read_text() == '{"a": 2}'              # the old file is still there, whole
    assert [x.name for x in p.parent.iterdir()] == ['status.json']      # and no temp file left
