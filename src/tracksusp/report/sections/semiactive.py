"""Report section: passive, semi-active and active suspension on the same roads, with power."""

from __future__ import annotations

import math

from tracksusp.active.spec import semi_active_for
from tracksusp.plots.semiactive import plot_ride_power, plot_semiactive_reductions
from tracksusp.report.blocks import ReportContext, Section
from tracksusp.study.semiactive import semiactive_comparison

__all__ = ["semiactive_section"]

#: Columns shown in the report table.
COLUMNS = (
    "road",
    "speed_kmh",
    "controller",
    "kind",
    "pitch_acc_rms",
    "aw_driver",
    "absorbed_power",
    "absorbed_power_reduction",
    "pitch_acc_reduction",
    "stroke_use",
    "dissipated_power",
    "actuator_power_rms",
    "actuator_positive_power",
    "c_mean",
)


def semiactive_section(ctx: ReportContext) -> Section:
    """Semi-active dampers against passive and active suspension, and the power each needs."""
    s = Section("Semi-active dampers")
    spec = semi_active_for(ctx.design)
    where = (
        "the design's [semi_active] table"
        if ctx.design.semi_active is not None
        else "tracksusp's default: 0.2 to 3.5 times the passive coefficient, 30 Hz; the design "
        "has no [semi_active] table"
    )
    bw = "an ideal valve" if math.isinf(spec.bandwidth_hz) else f"{spec.bandwidth_hz:g} Hz"
    s.text(
        f"Controllable dampers replace the passive ones at stations "
        f"{', '.join(map(str, spec.stations))} (both sides): the controller commands a damping "
        f"coefficient, clipped to {spec.c_min / 1e3:.3g}–{spec.c_max / 1e3:.3g} kN·s/m and passed "
        f"through a first-order valve lag ({bw}) ({where}). The plant applies the force "
        "−c(t)·ḋ(t) at every integration step, so the damper can only dissipate. Laws: on-off "
        "skyhook, continuous skyhook, groundhook, clipped-optimal LQR (the active LQR's force "
        "projected onto what the damper can give at the measured stroke velocity) and a "
        "semi-active MPC (force bounds from the measured stroke velocities, still a QP). "
        "Active: the LQR with force actuators of the [active] table at every station."
    )
    ctx.progress("  semi-active: comparison runs")
    table = semiactive_comparison(ctx.design, active=("lqr",), quick=True)
    s.table(
        "semiactive_comparison",
        table[list(COLUMNS)],
        "Passive, semi-active and active on the same roads (nonlinear plant, 8 s drives). SI: "
        "rad/s², m/s², W; reductions are 1 − value/passive; c_mean in N·s/m. Power, whole "
        "vehicle: dissipated_power is the mean power the dampers take out; actuator_power_rms "
        "and actuator_positive_power (mean of the positive part) the actuators' mechanical "
        "power. Mechanical power only: the semi-active valve's electrical power (tens of watts) "
        "is not modelled.",
        floatfmt="{:.3g}",
    )
    s.figure(
        "semiactive_reductions_power",
        plot_semiactive_reductions(table, "absorbed_power_reduction"),
        "Reduction of the driver's absorbed power against the passive dampers (bars below "
        "−100 % cut, their value written).",
    )
    s.figure(
        "semiactive_ride_power",
        plot_ride_power(table),
        "The driver's absorbed power against the power the suspension handles: dissipated by "
        "the dampers (passive, semi-active) or delivered by the actuators (active, mean positive "
        "mechanical power).",
    )
    semi = table[table["kind"] == "semi-active"]
    best = semi.groupby("controller")["absorbed_power_reduction"].mean().sort_values()
    if len(best):
        name = best.index[-1]
        s.text(
            f"Best semi-active law on these roads: {name} (mean absorbed-power reduction "
            f"{100 * best.iloc[-1]:.0f} %, against "
            f"{100 * table[table['kind'] == 'active']['absorbed_power_reduction'].mean():.0f} % "
            "for the active LQR), with no power supply beyond the valves."
        )
    ctx.metrics["semiactive"] = {
        "spec": dict(table.attrs["semi_active"]),
        "comparison": table.to_dict(orient="records"),
    }
    return s
