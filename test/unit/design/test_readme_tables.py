"""The README's verification tables are the output of `pneuservo-design table`, not typed in."""
from __future__ import annotations

from pathlib import Path

from pneuservo_design.design_config import load_design_config
from pneuservo_design.qualify import DEFAULT_SAMPLES
from pneuservo_design.tables import readme_tables

README = Path(__file__).resolve().parents[3] / 'README.md'
BEGIN, END = '<!-- pneuservo-design table: begin -->', '<!-- pneuservo-design table: end -->'


def test_readme_tables_are_the_commands_output():
    text = README.read_text()
    assert text.count(BEGIN) == 1 and text.count(END) == 1
    quoted = text[text.index(BEGIN) + len(BEGIN):text.index(END)].strip()
    produced = readme_tables(load_design_config(), samples=DEFAULT_SAMPLES, seed=0, nonlinear=True).strip()
    assert quoted == produced


def test_readme_table3_comparison_is_the_commands_output():
    from pneuservo_design.qft_tables import compare_table
    begin, end = '<!-- pneuservo-design compare: begin -->', '<!-- pneuservo-design compare: end -->'
    text = README.read_text()
    assert text.count(begin) == 1 and text.count(end) == 1
    quoted = text[text.index(begin) + len(begin):text.index(end)].strip()
    assert quoted == compare_table(load_design_config(), samples=DEFAULT_SAMPLES, seed=0).strip()
