"""The generated tables of the docs are the output of their commands, not typed in: the
verification tables of docs/results.md (`pneuservo-design table`) and the README's Table 3
comparison (`pneuservo-design compare`). They are compared as printed figures, not as strings: words and marks must be equal,
each figure within one unit of its last printed digit (:func:`pneuservo_sim.numfmt.printed_differences`),
which is what rounding allows when another CPU computes the same figure to ~1e-12."""
from __future__ import annotations

from pathlib import Path

import pytest
from pneuservo_design.design_config import load_design_config
from pneuservo_design.judge.qualify import DEFAULT_SAMPLES
from pneuservo_sim.numfmt import printed_differences

# slow; in one xdist group with test_committed_controllers, which shares its qualifications
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group('qualified')]

ROOT = Path(__file__).resolve().parents[3]
PAGES = {'pneuservo-design table': ROOT / 'docs' / 'results.md', 'pneuservo-design compare': ROOT / 'README.md'}


def _quoted(name: str) -> str:
    begin, end = f'<!-- {name}: begin -->', f'<!-- {name}: end -->'
    text = PAGES[name].read_text()
    assert text.count(begin) == 1 and text.count(end) == 1
    return text[text.index(begin) + len(begin):text.index(end)].strip()


def test_readme_tables_are_the_commands_output(shared_qualify):
    from pneuservo_design.judge.tables import readme_tables
    produced = readme_tables(load_design_config(), samples=DEFAULT_SAMPLES, seed=0, nonlinear=True)
    assert not printed_differences(_quoted('pneuservo-design table'), produced), \
        '\n'.join(printed_differences(_quoted('pneuservo-design table'), produced))


def test_readme_table3_comparison_is_the_commands_output(shared_qualify):
    from pneuservo_design.judge.compare import compare_table
    produced = compare_table(load_design_config(), samples=DEFAULT_SAMPLES, seed=0)
    diff = printed_differences(_quoted('pneuservo-design compare'), produced)
    assert not diff, '\n'.join(diff)


def test_a_workspace_without_pressure_laws_gets_the_four_columns(shared_qualify, monkeypatch):
    """A user's workspace without <case>_pressure.yaml files: compare prints Table 3's four columns
    per case, with no pressure column and no note about one."""
    from pneuservo_design.judge import compare, tables
    assert tables.has_pressure_laws()                       # this repository has both
    monkeypatch.setattr(tables, 'has_pressure_laws', lambda: False)
    monkeypatch.setattr(compare, 'has_pressure_laws', lambda: False)
    text = compare.compare_table(load_design_config(), samples=DEFAULT_SAMPLES, seed=0)
    head = next(line for line in text.splitlines() if line.startswith('| row'))
    assert head.count('|') == 10 and 'P_L' not in text and 'pressure' not in text
