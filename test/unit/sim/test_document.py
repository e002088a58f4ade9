"""The one validated-document helper every loader uses."""
from __future__ import annotations

import math

import pytest
from pneuservo_sim.document import Document, check_number
from pneuservo_sim.errors import ConfigError


class MyError(ValueError):
    pass


@pytest.mark.parametrize('value, kw, words', [
    ('3', {}, ["expected a finite number, got '3' (str)"]),
    (True, {}, ['got True (bool)']),
    (math.nan, {}, ['got nan']),
    (0.0, {'lo': 0.0, 'hi': 1.0, 'lo_open': True}, ['0.0 is outside (0, 1]']),
    (2.5, {'lo': 1, 'hi': 5, 'integer': True}, ['expected an integer in [1, 5], got 2.5']),
])
def test_check_number_names_the_value_and_what_was_expected(value, kw, words):
    with pytest.raises(MyError) as e:
        check_number('f.yaml: a.b', value, error=MyError, **kw)
    assert str(e.value).startswith('f.yaml: a.b: ')
    for w in words:
        assert w in str(e.value)


def test_check_number_accepts_ints_for_floats_and_whole_floats_for_ints():
    assert check_number('x', 3) == 3.0 and isinstance(check_number('x', 3), float)
    assert check_number('x', 4.0, integer=True) == 4 and isinstance(check_number('x', 4.0, integer=True), int)


def test_document_getters_keys_and_nesting(tmp_path):
    p = tmp_path / 'd.yaml'
    p.write_text('rate: 6e5\nmode: fast\nsub: {n: 3}\n')
    d = Document.load(p, MyError)
    assert d.number('rate') == 6e5                    # YAML 1.2: 6e5 is a number, not a string
    assert d.mapping('sub').integer('n', 0, 10) == 3 and d.number('missing', default=1.5) == 1.5
    with pytest.raises(MyError, match=r"d\.yaml: mode: 'fast' is not one of lockstep, realtime"):
        d.choice('mode', ('lockstep', 'realtime'))
    with pytest.raises(MyError, match=r"unknown key\(s\) \['sub'\]"):
        d.check_keys(('rate', 'mode'))
    with pytest.raises(MyError, match="missing key 'duration'"):
        d.check_keys(('rate', 'mode', 'sub'), required=('duration',))
    with pytest.raises(MyError, match=r'd\.yaml: sub\.n: 3 is outside \[5, 10\]'):
        d.mapping('sub').integer('n', 5, 10)
    (tmp_path / 'l.yaml').write_text('[1, 2]\n')
    with pytest.raises(MyError, match='expected a mapping'):
        Document.load(tmp_path / 'l.yaml', MyError)
    (tmp_path / 'bad.yaml').write_text('a: [1,\n')
    with pytest.raises(ConfigError, match='bad.yaml: not valid YAML'):
        Document.load(tmp_path / 'bad.yaml')
