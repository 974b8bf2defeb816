"""Section 6 of the report: every value that is an assumption rather than a sourced number."""

from __future__ import annotations

import pandas as pd

from tracksusp.active.spec import DEFAULT_FORCE_FACTOR, default_actuator
from tracksusp.paper.study import PAPER_CASE
from tracksusp.report.blocks import ReportContext, Section
from tracksusp.report.limits import DRIVER_ACC_LIMIT, PITCH_LIMIT_DEG
from tracksusp.report.render import format_number
from tracksusp.sim import characteristics
from tracksusp.sim.runners import RIGID_STEP, UNSPRUNG_STEP

__all__ = ["assumptions_section"]


def assumptions_section(ctx: ReportContext) -> Section:
    """Section 6: every value that is an assumption rather than a sourced number."""
    s = Section("Assumptions")
    a = ctx.design.assumptions
    if a:
        s.table(
            "assumptions",
            pd.DataFrame([{"value": k, "why it is assumed": t} for k, t in a.items()]),
            "Values in the design file that are assumptions (from its [assumptions] table)",
        )
    else:
        s.text("The design file declares no assumed values.")
    act = default_actuator(ctx.vehicle)
    model_rows = [
        (
            "both tracks identical",
            "station positions are the mean of the two sides (the paper's assumption)",
        ),
        (
            "linear models",
            "small angles; each damper's average coefficient (μ1 + μ2)/2, as the paper's Table 1",
        ),
        (
            "bump and rebound stops",
            f"progressive element k·p·(1 + p/p_ref), k = {format_number(characteristics.STOP_STIFFNESS)} N/m, "
            f"p_ref = {characteristics.STOP_PROGRESSION:g} m, beyond the travel limits (not published for the M113)",
        ),
        (
            "integration steps",
            f"fixed RK4 {1e3 * RIGID_STEP:g} ms (rigid wheels), "
            f"{1e3 * UNSPRUNG_STEP:g} ms (unsprung wheels)",
        ),
        (
            "Fig. 12 spring table",
            "the quasi-linear table of designs/m113_real.toml (the paper's Fig. 1 data are not public) "
            "when the design has none",
        ),
        ("Figs. 13–16 case", f"{PAPER_CASE} (the paper prints no numbers for its case)"),
        (
            "avoidance-chart limits",
            f"{PITCH_LIMIT_DEG:g}° pitch (the paper's usual maximum 3°–5°); "
            f"{DRIVER_ACC_LIMIT:.2f} m/s² (0.3 g) at the driver, a report choice",
        ),
        (
            "actuators without an [active] table",
            f"one per station, {act.force_limit / 1e3:.3g} kN ({DEFAULT_FORCE_FACTOR:g} × the "
            f"largest static station load), {act.bandwidth_hz:g} Hz first-order lag, "
            + ("replacing the dampers" if act.replaces_damper else "beside the dampers")
            + " (tracksusp.active.spec.default_actuator)"
            + ("; not used: this design has an [active] table" if ctx.design.actuators else ""),
        ),
    ]
    s.table(
        "model_assumptions",
        pd.DataFrame(model_rows, columns=["modelling choice", "value and why"]),
        "Assumptions made by the models and this report rather than by the design file",
    )
    ctx.metrics["assumptions"] = a
    return s
