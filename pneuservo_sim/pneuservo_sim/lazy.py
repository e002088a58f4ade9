"""Lazy package attributes (PEP 562), as python-control loads its optional parts: a package's
``__init__`` names what it offers, and a module is imported only when one of its names is used."""
from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ['lazy_getattr']


def lazy_getattr(package: str, names: Mapping[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` for ``package``: ``names`` maps an attribute to its submodule."""
    def __getattr__(name: str) -> Any:
        if name not in names:
            raise AttributeError(f'module {package!r} has no attribute {name!r}')
        return getattr(importlib.import_module(f'.{names[name]}', package), name)
    return __getattr__
