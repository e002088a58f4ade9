"""``sil --mc-run DIR --sample I``: one Monte Carlo sample over ROS 2 in lockstep, its bag against
the offline run.

The sample's plant, law and scenario come from the run folder (``pneuservo-mc``'s ``summary.json``,
:func:`pneuservo_design.montecarlo.replay.sample_plant`) and become a ``sil`` scenario with every plant
parameter an override, judged by the design of the run's project where it has one
(:func:`~pneuservo_design.montecarlo.replay.sil_scenario`); the recorded bag is
then compared, signal by signal, with the offline lockstep cores
(:func:`pneuservo_sim.analysis.offline_match.offline_differences`): a lockstep ROS run is the
offline run with topics in between, so the two agree to rounding.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pneuservo_sim.analysis.offline_match import TOLERANCE, offline_differences
from pneuservo_sim.analysis.signals import read_run
from pneuservo_sim.loop import contract as c

from pneuservo_sim import cli_support, numfmt

__all__ = ['run_sample']


def run_sample(run_dir: str | Path, index: int, out: str | Path | None = None,
               timeout: float = 600.0, force: bool = False) -> dict[str, Any]:
    """Sample ``index`` of ``run_dir`` over ROS 2 (module notes); writes ``OUT/sil.json`` and
    returns it: the bag, the largest relative difference per signal, the tolerance, ``equal``. An
    earlier replay in ``OUT`` is refused unless ``force``."""
    from pneuservo_design.montecarlo.replay import offline_run, sample_plant, sil_scenario

    from .sil import run_scenario
    summary, job, p, nsub = sample_plant(run_dir, index)
    dest = cli_support.refuse_existing(Path(out) if out else Path(run_dir) / f'sil_{index}', force, 'an earlier replay')
    dest.mkdir(parents=True, exist_ok=True)
    scen = dest / 'scenario.yaml'
    scen.write_text(yaml.safe_dump(sil_scenario(job, p, nsub, f'mc_sample_{index}', summary, dest), sort_keys=False))
    run_scenario(str(scen), dest, timeout=timeout, force=True)     # dest is this replay's own folder
    diffs = offline_differences(read_run(dest / 'sample' / 'bag', c.NAMESPACE), offline_run(job, p, nsub))
    doc = {'run': str(run_dir), 'sample': index, 'bag': str(dest / 'sample' / 'bag'),
           'relative_differences': diffs, 'tolerance': TOLERANCE,
           'equal': bool(all(d <= TOLERANCE for d in diffs.values()))}
    cli_support.write_json(dest / 'sil.json', doc)
    worst = max(diffs.values())
    # differences of a few eps are rounding (stamps, CDR round trips): printed as a bound
    print(f'ROS lockstep bag equals the offline run: {doc["equal"]} (largest relative difference '
          f'{numfmt.sig(worst, 2, floor=1e-12)}, tolerance {numfmt.power(TOLERANCE)}); bag {doc["bag"]}')
    return doc
