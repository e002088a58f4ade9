"""The packages depend one way, pneuservo_sim <- pneuservo_design <- pneuservo_ros: no module
imports a package above its own (read from the source with ast, every import at any depth,
lazy ones in functions included), and none finds one through the ament index instead."""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ORDER = ('pneuservo_sim', 'pneuservo_design', 'pneuservo_ros')
AMENT_LOOKUPS = {'get_package_prefix', 'get_package_share_directory', 'get_package_share_path'}


def _edges(pkg: str) -> list[tuple[str, int, str]]:
    """(file, line, package) for every reference of a module of ``pkg`` to another pneuservo package."""
    out = []
    for path in sorted((ROOT / pkg).rglob('*.py')):
        tree = ast.parse(path.read_text(), str(path))
        rel = str(path.relative_to(ROOT))
        for node in ast.walk(tree):
            names: list[str] = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            elif isinstance(node, ast.Call):
                f = node.func
                fname = f.attr if isinstance(f, ast.Attribute) else getattr(f, 'id', '')
                if fname in AMENT_LOOKUPS or fname == 'import_module':
                    names = [a.value for a in node.args if isinstance(a, ast.Constant) and isinstance(a.value, str)]
            for name in names:
                top = name.split('.')[0]
                if top in ORDER and top != pkg:
                    out.append((rel, node.lineno, top))
    return out


@pytest.mark.parametrize('pkg', ORDER)
def test_no_package_reaches_one_above_it(pkg):
    rank = ORDER.index(pkg)
    back = [(f, line, to) for f, line, to in _edges(pkg) if ORDER.index(to) > rank]
    assert not back, f'{pkg} must not depend on {ORDER[rank + 1:]}: ' + ', '.join(f'{f}:{n} -> {t}' for f, n, t in back)


def test_the_check_sees_the_edges_that_are_allowed():
    """A check that finds nothing proves nothing: the design and ROS packages do use the ones below."""
    assert {t for _, _, t in _edges('pneuservo_design')} == {'pneuservo_sim'}
    assert {t for _, _, t in _edges('pneuservo_ros')} == {'pneuservo_sim', 'pneuservo_design'}


def test_every_entry_point_is_installed_by_one_package():
    import re
    seen: dict[str, str] = {}
    for pkg in ORDER:
        text = (ROOT / pkg / 'setup.py').read_text()
        for name, target in re.findall(r"'([\w-]+) = ([\w.]+):\w+'", text):
            assert name not in seen, f'{name} is installed by {seen[name]} and {pkg}'
            assert target.split('.')[0] == pkg, f'{pkg} installs {name} from {target}, another package'
            seen[name] = pkg
    assert {'pneuservo-sim', 'pneuservo-design', 'pneuservo-mc', 'sil', 'pneuservo-metrics'} <= set(seen)
