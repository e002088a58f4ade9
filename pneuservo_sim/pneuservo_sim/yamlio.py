"""YAML loading with YAML 1.2 floats: PyYAML (YAML 1.1) reads ``2.5e-4`` as a float but ``3.0e5``
as a *string*; this loader reads both as floats, so configs can use plain scientific notation."""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from .errors import ConfigError

__all__ = ['load_yaml', 'parse_yaml']


class _Loader(yaml.SafeLoader):
    pass


_FLOAT = re.compile(r'''^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$''', re.X)
_Loader.add_implicit_resolver('tag:yaml.org,2002:float', _FLOAT, list('-+0123456789.'))


def parse_yaml(text: str, source: str = '<string>') -> Any:
    """Parse YAML text; raise :class:`ConfigError` naming ``source`` on a syntax error."""
    try:
        return yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as exc:
        detail = ' '.join(str(exc).split())         # PyYAML's message spans lines; errors are one line
        raise ConfigError(f'{source}: not valid YAML: {detail}') from None


def load_yaml(path: str | Path) -> Any:
    """Read and parse a YAML file; :class:`ConfigError` if it is missing, unreadable or malformed."""
    p = Path(path)
    try:
        text = p.read_text()
    except OSError as exc:
        raise ConfigError(f'cannot read {str(p)!r}: {exc.strerror or exc}') from None
    return parse_yaml(text, str(p))
