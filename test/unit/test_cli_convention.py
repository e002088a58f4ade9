"""Every command states its exit codes in its ``--help``: each installed executable (the
console scripts of the three packages' setup.py, nodes included) and each of its sub-commands,
and each ``python -m`` tool and bench script the README and docs/ name."""
from __future__ import annotations

import contextlib
import importlib
import io
import re
import runpy
import sys
from pathlib import Path

import pytest
from pneuservo_ros.params import NODE_EXIT_CODES

from pneuservo_sim import cli_support

ROOT = Path(__file__).resolve().parents[1].parent
PAGES = [ROOT / 'README.md', *sorted((ROOT / 'docs').glob('*.md'))]


def _flat(text: str) -> str:
    return ' '.join(text.split())


def _console_scripts() -> dict[str, str]:
    """``name -> module`` of every console script of the packages (setup.py's entry points)."""
    out = {}
    for setup in sorted(ROOT.glob('pneuservo_*/setup.py')):
        for name, module in re.findall(r"'([\w-]+) = ([\w.]+):main'", setup.read_text()):
            out[name] = module
    return out


SCRIPTS = _console_scripts()


def _help(call, argv: list[str]) -> tuple[int, str]:
    """Exit code and standard output of ``call(argv)`` (a ``main``), SystemExit or return alike."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        try:
            code = call(argv)
        except SystemExit as exc:
            code = exc.code
    return int(code or 0), out.getvalue()


def _subcommands(help_text: str) -> list[str]:
    """The sub-commands argparse lists first under "positional arguments" (``  {run,replay,...}``)."""
    m = re.search(r'^positional arguments:\n  \{([\w,-]+)\}', help_text, flags=re.M)
    return m.group(1).split(',') if m else []


def test_every_package_declares_its_commands():
    assert {'plant', 'controller', 'sil', 'pneuservo-metrics', 'pneuservo-sim', 'pneuservo-design',
            'pneuservo-mc'} <= set(SCRIPTS)


@pytest.mark.parametrize('name', sorted(SCRIPTS))
def test_every_installed_command_and_sub_command_states_its_exit_codes(name):
    main = importlib.import_module(SCRIPTS[name]).main
    node = SCRIPTS[name].endswith('_node')
    code, out = _help(main, [name, '--help'] if node else ['--help'])   # a node's main takes sys.argv whole
    codes = _flat(NODE_EXIT_CODES if node else cli_support.EXIT_CODES)
    assert code == 0 and codes in _flat(out), out
    subs = _subcommands(out)
    assert bool(subs) == (name in ('pneuservo-design', 'pneuservo-mc', 'pneuservo-sim')), (name, subs)
    for sub in subs:
        code, text = _help(main, [sub, '--help'])
        assert code == 0 and codes in _flat(text), f'{name} {sub} --help:\n{text}'


def _named_tools() -> set[str]:
    named = set()
    for page in PAGES:
        text = page.read_text()
        named |= {f'-m {m}' for m in re.findall(r'python -m (pneuservo_[\w.]+)', text)}
        named |= set(re.findall(r'(?<![\w/])(bench/\w+\.py)', text))
    return {t for t in named if not t.startswith('bench/') or 'if __name__' in (ROOT / t).read_text()}


TOOLS = sorted(_named_tools())


def test_the_docs_name_tools_to_check():
    assert '-m pneuservo_sim.precompile' in TOOLS and 'bench/faults.py' in TOOLS


@pytest.mark.parametrize('tool', TOOLS)
def test_every_tool_the_docs_name_states_its_exit_codes(tool, monkeypatch):
    if tool.startswith('-m '):
        run = importlib.import_module(tool[3:]).main       # what ``python -m`` runs
    else:
        monkeypatch.setattr(sys, 'argv', [str(ROOT / tool), '--help'])
        monkeypatch.syspath_prepend(str(ROOT / 'bench'))
        run = lambda _argv: runpy.run_path(str(ROOT / tool), run_name='__main__')            # noqa: E731
    code, out = _help(run, ['--help'] if tool.startswith('-m ') else [])
    assert code == 0 and _flat(cli_support.EXIT_CODES) in _flat(out), out
