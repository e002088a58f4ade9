"""The README and docs/: a short README that links every docs page, links that resolve (files and
headings), a formats page that names every key the loaders accept, and no lab notes."""
from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / 'README.md'
DOCS = sorted((ROOT / 'docs').glob('*.md'))
LINK = re.compile(r'\[[^\]]*\]\(([^)\s]+)\)')


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r'[^\w\- ]', '', heading.strip().lower().replace('`', ''))
    return text.replace(' ', '-')


def _anchors(page: Path) -> set[str]:
    return {_slug(m) for m in re.findall(r'^#+ (.+)$', page.read_text(), flags=re.M)}


def test_the_readme_is_short_and_links_every_docs_page():
    text = README.read_text()
    assert len(text.splitlines()) <= 200
    linked = {(README.parent / t.split('#')[0]).resolve() for t in LINK.findall(text) if not t.startswith('http')}
    missing = [p.name for p in DOCS if p.resolve() not in linked]
    assert not missing, f'docs pages the README does not link: {missing}'


@pytest.mark.parametrize('page', [README, *DOCS], ids=lambda p: p.name)
def test_every_relative_link_resolves(page):
    for target in LINK.findall(page.read_text()):
        if target.startswith(('http://', 'https://', 'mailto:')):
            continue
        path, _, anchor = target.partition('#')
        dest = (page.parent / path).resolve() if path else page
        assert dest.exists(), f'{page.name}: link to {target!r}: no such file'
        if anchor and dest.suffix == '.md':
            assert anchor in _anchors(dest), f'{page.name}: link to {target!r}: no such heading in {dest.name}'


def test_the_formats_page_names_every_key_the_loaders_accept():
    from pneuservo_sim.loop import scenario
    from pneuservo_sim.montecarlo.job import SCENARIO_KEYS

    from pneuservo_sim import profiles
    text = (ROOT / 'docs' / 'formats.md').read_text()
    named = set(re.findall(r'`([A-Za-z_0-9]+)`', text))
    want = set(scenario._KEYS) | set(profiles._KINDS) | set(SCENARIO_KEYS) | {'drop_fraction', 'delay', 'seed'}
    for cls in (profiles.Pulse, profiles.Sine, profiles.Ramp, profiles.Chirp):
        want |= {f.name for f in dataclasses.fields(cls)}
    want |= {'std', 'hold', 'limit', 'times', 'values', 'segments', 'at', 'initial', 'value', 'time'}
    want |= {'case', 'sensor_gain', 'K', 'F', 'source', 'design'}
    assert not want - named, f'keys the loaders accept that docs/formats.md does not name: {sorted(want - named)}'


LAB_NOTES = ('this session', 'scratch script', 'one-off', 'was not re-run', 'earlier session', 'last session')


@pytest.mark.parametrize('page', [README, *DOCS], ids=lambda p: p.name)
def test_no_lab_notes(page):
    text = page.read_text().lower()
    found = [w for w in LAB_NOTES if w in text]
    assert not found, f'{page.name}: lab notes ({found}); history goes to CHANGELOG.md'
