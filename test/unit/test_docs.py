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


ISSUE_NUMBER = re.compile(r'\b(?:issue|task)s? ?#?\d+|\(#\d+\)', re.I)


def test_no_issue_numbers_in_the_tree():
    """Which issue asked for a line is history: CHANGELOG.md's, not the code's, configs' or docs'."""
    import subprocess
    number = 7                       # built here, so that the check's own line names no issue
    assert ISSUE_NUMBER.search(f'set by issue {number}') and ISSUE_NUMBER.search(f'see (#{number})')
    assert not ISSUE_NUMBER.search('tissue 3 mm') and not ISSUE_NUMBER.search('the issue is friction')
    files = subprocess.run(['git', 'ls-files'], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    found = []
    for name in files:
        if name == 'CHANGELOG.md' or not name.endswith(('.py', '.yaml', '.yml', '.md', '.xml', '.txt', '.sh', 'Makefile')):
            continue
        for i, line in enumerate((ROOT / name).read_text(errors='replace').splitlines(), 1):
            if ISSUE_NUMBER.search(line) and 'ISSUE_NUMBER' not in line:
                found.append(f'{name}:{i}: {line.strip()[:80]}')
    assert not found, 'issue numbers outside CHANGELOG.md:\n' + '\n'.join(found)


@pytest.mark.parametrize('page', [README, *DOCS], ids=lambda p: p.name)
def test_no_lab_notes(page):
    text = page.read_text().lower()
    found = [w for w in LAB_NOTES if w in text]
    assert not found, f'{page.name}: lab notes ({found}); history goes to CHANGELOG.md'


# a repository path as the docs name it: from a top-level folder, not inside another path
# (install/pneuservo_sim/... is an install path, out/... what a run writes)
TOP = ('pneuservo_sim', 'pneuservo_design', 'pneuservo_ros', 'config', 'examples', 'test', 'bench', 'docs', '.ci')
REPO_PATH = re.compile(r'(?<![\w./<>{}-])((?:' + '|'.join(re.escape(t) for t in TOP) + r')/[\w./*<>{},-]*)')


def _expand(path: str) -> list[str]:
    """``a/{b,c}.py`` -> ``a/b.py``, ``a/c.py``; ``<name>`` and ``*`` become glob wildcards."""
    m = re.search(r'\{([^{}]*)\}', path)
    if m:
        return [q for alt in m.group(1).split(',') for q in _expand(path[:m.start()] + alt + path[m.end():])]
    return [re.sub(r'<[^<>]*>', '*', path)]


def _tracked() -> set[str]:
    """What a clean clone has: the tracked files and every folder above them (an ignored
    ``out/`` or ``build/`` on this machine does not count)."""
    import subprocess
    files = subprocess.run(['git', 'ls-files'], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    found = set(files)
    for name in files:
        parts = name.split('/')
        found.update('/'.join(parts[:i]) for i in range(1, len(parts)))
    return found


TRACKED = _tracked()


def _glob(pattern: str) -> re.Pattern[str]:
    """A glob as ``Path.glob`` reads it: ``*`` within one path segment."""
    return re.compile('[^/]*'.join(re.escape(part) for part in pattern.split('*')))


def _resolves(path: str) -> bool:
    """In a clean clone from the repository root, or as a package path (``pneuservo_sim/loop/x.py``
    is ``pneuservo_sim/pneuservo_sim/loop/x.py``). What a run writes (``<project>/out/...``) is
    not in a clone: its project folder must be."""
    path = path.rstrip('/')
    if '/out/' in f'/{path}/':
        path = f'/{path}/'.split('/out/')[0].strip('/')
    candidates = [path]
    pkg, _, rest = path.partition('/')
    if pkg.startswith('pneuservo_') and rest:
        candidates.append(f'{pkg}/{pkg}/{rest}')
    return any(any(_glob(c).fullmatch(t) for t in TRACKED) if '*' in c else c in TRACKED for c in candidates)


def _named_paths(text: str) -> set[str]:
    found = set()
    for m in REPO_PATH.finditer(text):
        p = m.group(1).rstrip('.,;:')
        if p.count('{') != p.count('}'):       # a brace list cut by the pattern: take the rest of the line
            line_end = text.find('\n', m.start())
            p = re.match(r'[^\s`)]*', text[m.start():line_end]).group(0).rstrip('.,;:')
        if '/' in p.rstrip('/'):
            found.add(p)
    return found


@pytest.mark.parametrize('page', [README, *DOCS], ids=lambda p: p.name)
def test_every_repository_path_the_docs_name_exists(page):
    """Backticked or not, in prose or code blocks: a path that moved or went is named nowhere."""
    missing = sorted(p for p in _named_paths(page.read_text()) if not all(_resolves(q) for q in _expand(p)))
    assert not missing, f'{page.name} names paths that are not in the repository: {missing}'


def test_the_path_check_catches_a_moved_file():
    assert _named_paths('see `pneuservo_sim/loop/plant_core.py` and install/pneuservo_sim/lib/x') == \
        {'pneuservo_sim/loop/plant_core.py'}
    assert _resolves('pneuservo_sim/loop/plant_core.py') and not _resolves('pneuservo_design/limits.py')
    assert _expand('config/controllers/qft_{small,wide}.yaml') == ['config/controllers/qft_small.yaml',
                                                                   'config/controllers/qft_wide.yaml']


@pytest.mark.parametrize('page', [README, *DOCS], ids=lambda p: p.name)
def test_no_path_outside_the_repository(page):
    """A user's clone has no ../shared: the paper is cited, the test bags named by what they are."""
    named = re.findall(r'(?<![\w.])((?:\.\./)+[\w./-]*)', page.read_text())
    outside = [p for p in named if not (page.parent / p).resolve().is_relative_to(ROOT)]
    assert not outside, f'{page.name} names paths outside the repository: {outside}'


def test_the_running_page_names_every_shipped_scenario_and_every_launch_argument():
    import ast
    text = (ROOT / 'docs' / 'running.md').read_text()
    named = set(re.findall(r'`([\w.]+)`', text))
    scenarios = {p.stem for p in (ROOT / 'config' / 'scenarios').glob('*.yaml')}
    assert scenarios and not scenarios - named, f'scenarios docs/running.md does not name: {scenarios - named}'
    launch = (ROOT / 'pneuservo_ros' / 'launch' / 'pneuservo.launch.py').read_text()
    args = next(ast.literal_eval(n.value) for n in ast.parse(launch).body
                if isinstance(n, ast.Assign) and getattr(n.targets[0], 'id', '') == 'ARGUMENTS')
    missing = {a[0] for a in args} - named
    assert len(args) > 10 and not missing, f'launch arguments docs/running.md does not name: {missing}'
