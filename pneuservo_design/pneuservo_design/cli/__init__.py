"""The command lines, apart from the engine: pneuservo-design (design), its QFT subcommands (qft),
pneuservo-mc (mc), and what they print (output).
"""
from __future__ import annotations

__all__: list[str] = []
