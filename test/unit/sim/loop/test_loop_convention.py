"""The potentiometer gain K_P sits in the loop: L = K_P K G_p reproduces Table 3's margins."""
from __future__ import annotations

import control
import numpy as np
import pytest
from pneuservo_sim.linear import plant_tf
from pneuservo_sim.loop.controller_file import load_controller


def _margins(L, w):
    h = np.asarray(L(1j * w)).ravel()
    mag, ph = np.abs(h), np.unwrap(np.angle(h))
    i = np.flatnonzero(np.diff(np.sign(mag - 1)))[0]
    pm = 180 + np.degrees(ph[i])
    j = np.flatnonzero(np.diff(np.sign(ph + np.pi)))[0]
    gm = -20 * np.log10(mag[j])
    return gm, pm


@pytest.mark.parametrize('name, mass, pm_paper, gm_paper', [('paper_wide', 1.0, 55.7, 9.4),
                                                            ('paper_small', 5.0, 53.2, 6.35)])
def test_margins_with_sensor_gain_in_the_loop(nominal, name, mass, pm_paper, gm_paper):
    c = load_controller(name)
    g = plant_tf(nominal.replace(load_mass=mass))
    k = control.tf(list(c.K.num), list(c.K.den))
    w = np.logspace(-4, 4, 400001)
    gm, pm = _margins(c.sensor_gain * k * g, w)
    # independent check of our sweep against python-control's margin()
    gm_ct, pm_ct, _, _ = control.margin(c.sensor_gain * k * g)
    assert pm == pytest.approx(pm_ct, abs=0.05) and gm == pytest.approx(20 * np.log10(gm_ct), abs=0.05)
    assert pm == pytest.approx(pm_paper, abs=1.0)
    assert gm == pytest.approx(gm_paper, abs=1.5)
    # without K_P the loop would cross over near 0.05 rad/s with ~90 deg: not the paper's design
    _, pm_no_kp = _margins(k * g, w)
    assert pm_no_kp > 85
