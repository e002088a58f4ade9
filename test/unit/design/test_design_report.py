"""The design report of a law with pressure feedback: its step and load plots close both loops
(the certificate's closed loops), and its page says what its table is."""
from __future__ import annotations

import numpy as np
import pytest
from pneuservo_design.controller_doc import write_controller
from pneuservo_design.judge.report import _two_loop_steps, write_report
from pneuservo_design.pressure.cascade import cascade_document
from pneuservo_sim.analysis.metrics import step_metrics
from pneuservo_sim.loop.controller_file import load_controller


@pytest.mark.xdist_group('small_cascade')   # one small_cascade per run, on one worker
def test_a_two_loop_laws_report_plots_the_certified_closed_loops(small_cascade, tmp_path):
    design, ctx, s, casc = small_cascade
    law = load_controller(write_controller(tmp_path / 'cyl50_cascade.yaml', cascade_document(casc, s)))
    t, y, tl, yl = _two_loop_steps(law, ctx, s.force_n)
    rise = np.array([step_metrics(t, yi, 1.0, 0.0).rise_time_s for yi in y])
    per = casc.certificate.evaluations[0].per_plant          # the grid's, at transducer gain error 1
    assert np.allclose(rise, per['rise_time_s'], rtol=1e-9, atol=1e-9)
    assert np.allclose(np.abs(yl).max(axis=1), per['load_peak_m'], rtol=1e-9, atol=0.0)
    page = write_report(law, design, tmp_path / 'report').read_text()
    assert 'pressure feedback H' in page and 'the static pressure feedback g = ' in page
    assert 'without its load rows' in page
    assert 'load step 50 N: worst peak' not in page
    for png in ('steps', 'load', 'bode', 'nichols'):
        assert (tmp_path / 'report' / f'{png}.png').stat().st_size > 10_000
