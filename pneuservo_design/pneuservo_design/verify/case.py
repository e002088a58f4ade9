"""A controller file's design case, as its ``design:`` block (:class:`~pneuservo_sim.loop.controller_file.DesignBlock`)
says: certified with the W_m the file carries, judged with the weights it was synthesised with."""
from __future__ import annotations

from pneuservo_sim.loop.controller_file import ControllerSpec

from ..design_config import DesignCase, DesignConfig
from ..specs.weights import WeightParams
from ..uncertainty_weight import multiplicative_envelope, weight_from_tf

__all__ = ['controller_case', 'design_weights']


def controller_case(design: DesignConfig, spec: ControllerSpec) -> DesignCase:
    """The design case of ``spec``, certified with the W_m the file carries (``design.wm``: a
    controller ships with its robustness certificate) and otherwise with the case's fitted W_m.
    Whether that W_m bounds this set is recomputed here, not taken from the file. A cascade's law
    (``design.inner_pressure_gain``) gets the plants it was designed on, seen through its static
    pressure feedback."""
    import control
    ctx = DesignCase(design, design.case(spec.case), inner_pressure_gain=spec.design.inner_pressure_gain)
    if spec.design.wm is not None:
        tf = control.tf(list(spec.design.wm[0]), list(spec.design.wm[1]))
        ctx = ctx.with_weight(weight_from_tf(tf, ctx.omega, multiplicative_envelope(ctx.plants, ctx.omega)))
    return ctx


def design_weights(spec: ControllerSpec, case: DesignCase) -> WeightParams:
    """The weights a controller was designed with (its ``design.weights``), else Table 2 of its case."""
    return WeightParams.from_mapping(spec.design.weights) if spec.design.weights else case.case.table2
