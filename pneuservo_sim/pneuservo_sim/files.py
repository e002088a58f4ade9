"""Where the project's configuration is found (one lookup for every file under ``config/``), and
the one way a file is written so that a failed write keeps the old one (:func:`write_atomic`).

``find_config('controllers/wide.yaml')`` tries, in order:

1. ``$PNEUSERVO_ROOT/config/`` -- a source checkout (``env.sh`` sets it), so edits are seen
   without a rebuild;
2. ``share/<package>/config/`` of the package that installs the file, found through the ament
   index (``ament_index_python``, or ``AMENT_PREFIX_PATH`` read the same way if it is missing),
   as ``ros2 run`` and ``ros2 launch`` find a package's share directory.

Nothing walks up from ``__file__``: an installed workspace answers from its share directory only.
"""
from __future__ import annotations

import os
from pathlib import Path

__all__ = ['OWNER', 'share_directory', 'find_config', 'named_config', 'write_atomic']

# which package installs what under config/ (each package's setup.py)
OWNER = {'plant.yaml': 'pneuservo_sim', 'controllers': 'pneuservo_sim', 'scenarios': 'pneuservo_sim',
         'montecarlo.yaml': 'pneuservo_sim', 'design.yaml': 'pneuservo_design'}


def share_directory(package: str) -> Path | None:
    """``<prefix>/share/<package>`` of the first prefix on the ament index that has it."""
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
    except ImportError:
        for prefix in filter(None, os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep)):
            if (Path(prefix) / 'share' / 'ament_index' / 'resource_index' / 'packages' / package).is_file():
                return Path(prefix) / 'share' / package
        return None
    try:
        return Path(get_package_share_directory(package))
    except (PackageNotFoundError, ValueError):
        return None


def find_config(relative: str) -> Path | None:
    """The first existing ``config/<relative>`` (module notes); ``None`` if there is none."""
    root = os.environ.get('PNEUSERVO_ROOT')
    if root and (Path(root) / 'config' / relative).is_file():
        return Path(root) / 'config' / relative
    package = OWNER.get(relative.split('/', 1)[0])
    share = share_directory(package) if package else None
    if share is not None and (share / 'config' / relative).is_file():
        return share / 'config' / relative
    return None


def named_config(name_or_path: str, folder: str) -> Path | None:
    """A path (ends in .yaml/.yml or exists), else ``config/<folder>/<name>.yaml`` via
    :func:`find_config`; ``None`` if neither."""
    p = Path(name_or_path)
    if p.suffix in ('.yaml', '.yml') or p.exists():
        return p
    return find_config(f'{folder}/{name_or_path}.yaml')


def write_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through ``PATH.tmp`` and a rename, creating the folder: a reader
    sees the old file or the new one, never half of one, and a failed write leaves the old file."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(p.name + '.tmp')
    try:
        tmp.write_text(text)
        os.replace(tmp, p)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return p
