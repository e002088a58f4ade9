"""The design side of a Monte Carlo run (the engine is pneuservo_sim.montecarlo): the job, the spec
rows and summary, the report, the replay of one sample.
"""
from __future__ import annotations

__all__: list[str] = []
