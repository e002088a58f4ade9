"""Printed figures: digits per quantity, floors instead of solver noise, one spelling of the
non-finite values, and the comparison of printed tables by their figures."""
from __future__ import annotations

import math

from pneuservo_sim import numfmt


def test_a_figure_below_its_floor_prints_the_floor_not_the_noise():
    assert numfmt.fixed(3e-13, 4, floor=1e-6) == '< 1e-6'
    assert numfmt.fixed(-2e-11, 4, floor=1e-6) == '< 1e-6'
    assert numfmt.fixed(5e-4, 4, floor=1e-6) == '0.0005'
    assert numfmt.sig(9e-14, 2, floor=1e-9) == '< 1e-9'
    assert numfmt.sig(0.000123456, 3) == '0.000123'


def test_non_finite_values_have_one_spelling_each():
    assert numfmt.fixed(None, 3) == numfmt.sig(None) == '–'
    assert numfmt.fixed(math.nan, 3) == numfmt.sig(math.nan) == 'never'
    assert numfmt.fixed(math.inf, 3) == '∞' and numfmt.fixed(-math.inf, 3) == '−∞'
    assert numfmt.fixed(5, 2) == '5' and numfmt.fixed(5.0, 0) == '5'


def test_parse_figures_keeps_the_words_and_the_unit_of_the_last_digit():
    tmpl, figs = numfmt.parse_figures('| PM (deg) | −174.6 ✗ | 0.285 ✓ | 3e-13 | 12 |')
    assert tmpl == '| PM (deg) | # ✗ | # ✓ | # | # |'
    vals = [v for v, _ in figs]
    units = [u for _, u in figs]
    assert vals == [-174.6, 0.285, 3e-13, 12.0]
    assert units == [0.1, 0.001, 1e-13, 0.0]            # a count is exact


def test_printed_tables_differ_only_beyond_a_unit_of_the_last_digit():
    a = '| rise | 0.285 ✓ | 11.99 ✓ |\n| order | 3 |'
    assert numfmt.printed_differences(a, '| rise | 0.286 ✓ | 11.98 ✓ |\n| order | 3 |') == []
    assert numfmt.printed_differences(a, '| rise | 0.287 ✓ | 11.99 ✓ |\n| order | 3 |')      # two units
    assert numfmt.printed_differences(a, '| rise | 0.285 ✗ | 11.99 ✓ |\n| order | 3 |')      # a mark is text
    assert numfmt.printed_differences(a, '| rise | 0.285 ✓ | 11.99 ✓ |')                     # a row lost
    assert numfmt.printed_differences(a, '| rise | 0.285 ✓ | 11.99 ✓ |\n| order | 4 |')


def test_json_has_one_spelling_of_the_non_finite_values():
    import json
    doc = {'a': [math.nan, math.inf, -math.inf, 1.5], 'b': (2, {'c': float('inf')}), 'd': 'text'}
    safe = numfmt.json_safe(doc)
    assert safe == {'a': [None, 'inf', '-inf', 1.5], 'b': [2, {'c': 'inf'}], 'd': 'text'}
    text = json.dumps(safe, allow_nan=False)            # valid JSON: no NaN or Infinity tokens
    assert float(json.loads(text)['a'][1]) == math.inf  # and the strings read back
