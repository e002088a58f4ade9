"""pneuservo_design in three layers, each importing only its own and those below it:

* the floor: what a design answers to and how it is judged, defined once: ``specs/`` (rows, a
  project's specs and the case derived from them, bounds, weights, method settings), ``verify/``
  (a controller on a set of plants, the nonlinear plant, the floors), the case record
  (``design_config``, ``project``) and the numerics every method shares;
* the methods: ``hinf/``, ``tracking/``, ``qft/``, ``pressure/``;
* on top: qualification, tables and reports (``judge/``), the Monte Carlo (``montecarlo/``), the CLIs.

``specs/`` itself imports nothing of the package but ``errors`` and the shared numerics (``freq``).
Imports under ``if TYPE_CHECKING:`` are annotations, not dependencies, and are not counted.
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[3] / 'pneuservo_design' / 'pneuservo_design'
FLOOR_PACKAGES = ('specs', 'verify')
FLOOR_MODULES = ('errors', 'freq', 'timeresp', 'uncertainty_weight', 'pso', 'design_config', 'project', 'controller_doc')
METHODS = ('hinf', 'tracking', 'qft', 'pressure')
TOP = ('judge', 'montecarlo', 'cli')


def layer(module: str) -> int:
    head = module.split('.')[0]
    if head in FLOOR_PACKAGES or module in FLOOR_MODULES:
        return 0
    if head in METHODS:
        return 1
    if head in TOP or module == '':
        return 2
    raise AssertionError(f'pneuservo_design.{module}: in no layer; add it to test_layers')


def _module_name(path: Path) -> str:
    rel = path.relative_to(PKG).with_suffix('')
    parts = rel.parts[:-1] if rel.name == '__init__' else rel.parts
    return '.'.join(parts)


def _runtime_imports(path: Path) -> set[str]:
    """The package modules ``path`` imports at run time (module level or in a function)."""
    tree = ast.parse(path.read_text())
    typing_only = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and 'TYPE_CHECKING' in ast.unparse(node.test):
            typing_only |= {id(n) for n in ast.walk(node)}
    name = _module_name(path)
    pkg = name.split('.') if path.name == '__init__.py' else name.split('.')[:-1]
    out = set()
    for node in ast.walk(tree):
        if id(node) in typing_only or not isinstance(node, (ast.Import, ast.ImportFrom)):
            continue
        if isinstance(node, ast.ImportFrom) and node.level:
            base = pkg[:len(pkg) - (node.level - 1)] if node.level > 1 else pkg
            target = '.'.join([*base, *([node.module] if node.module else [])])
            out |= {f'{target}.{a.name}'.strip('.') if not node.module else target for a in node.names}
        else:
            names = [node.module] if isinstance(node, ast.ImportFrom) else [a.name for a in node.names]
            out |= {n[len('pneuservo_design.'):] for n in names if n and n.startswith('pneuservo_design.')}
    return {m for m in out if (PKG / m.replace('.', '/')).with_suffix('.py').exists()
            or (PKG / m.replace('.', '/') / '__init__.py').exists()}


MODULES = sorted(p for p in PKG.rglob('*.py') if '__pycache__' not in p.parts)


@pytest.mark.parametrize('path', MODULES, ids=lambda p: _module_name(p) or '__init__')
def test_a_module_imports_only_its_own_layer_and_those_below(path):
    name = _module_name(path)
    up = sorted(m for m in _runtime_imports(path) if layer(m) > layer(name))
    assert not up, f'pneuservo_design.{name} (layer {layer(name)}) imports from above: {up}'
    if name.startswith('specs'):
        other = sorted(m for m in _runtime_imports(path) if not m.startswith('specs') and m not in ('errors', 'freq'))
        assert not other, f'pneuservo_design.{name}: specs/ imports only specs/, errors and freq, not {other}'


def test_the_walk_sees_relative_and_absolute_imports(tmp_path):
    """The check itself: a floor module that imported a method would be caught."""
    imports = _runtime_imports(PKG / 'verify' / 'linear.py')
    assert 'design_config' in imports and 'specs.rows' in imports
    assert layer('hinf.pipeline') == 1 > layer('verify.linear') == 0 < layer('judge.qualify') == 2
    assert 'hinf.pipeline' not in _runtime_imports(PKG / 'controller_doc.py')     # TYPE_CHECKING only
