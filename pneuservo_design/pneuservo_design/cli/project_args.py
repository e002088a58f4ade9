"""``--project DIR`` and ``--design FILE`` of pneuservo-design: the design configuration a command works on."""
from __future__ import annotations

import argparse

from ..design_config import DesignConfig, load_design_config

__all__ = ['design_config']


def design_config(args: argparse.Namespace) -> DesignConfig:
    """The project's (:func:`pneuservo_design.project.load_project`: its plant.yaml and the case of
    its specs.yaml, or its design.yaml) with ``--project``, else ``--design`` (default config/design.yaml)."""
    if getattr(args, 'project', None):
        from ..project import load_project
        return load_project(args.project).design
    return load_design_config(getattr(args, 'design', None))
