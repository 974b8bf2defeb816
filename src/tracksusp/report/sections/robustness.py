"""Section of the report: each controller's worst case over load cases and imperfect sensors,
preview and actuators (:mod:`tracksusp.study.robustness`, on its quick grid)."""

from __future__ import annotations

import math
from dataclasses import replace

import pandas as pd

from tracksusp.active.spec import default_controller_specs
from tracksusp.plots.robustness import plot_axis_effects, plot_worst_case
from tracksusp.report.blocks import ReportContext, Section
from tracksusp.study.robustness import (
    QUICK_GRID,
    axis_effects,
    margin_table,
    robustness_table,
    worst_case,
)

__all__ = ["robustness_section", "REPORT_SEMI_ACTIVE"]

#: Semi-active laws the report's robustness grid includes (continuous skyhook, clipped LQR).
REPORT_SEMI_ACTIVE = ("skyhook_sa", "clipped_lqr")


def _fmt(x, spec: str = ".3g") -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    if isinstance(x, float) and math.isinf(x):
        return "unlimited" if x > 0 else "−unlimited"
    return format(x, spec)


def _setting(r) -> str:
    parts = []
    if r["load_case"] not in (None, "nominal"):
        parts.append(str(r["load_case"]))
    if r["failure"] not in (None, "none"):
        parts.append(f"failed actuator {r['failure']}")
    if isinstance(r["sensor_noise"], float) and r["sensor_noise"]:
        parts.append(f"sensor noise ×{r['sensor_noise']:g}")
    if isinstance(r["sensor_bias"], float) and r["sensor_bias"]:
        parts.append(f"sensor bias ×{r['sensor_bias']:g}")
    if isinstance(r["preview_distance_error"], float) and r["preview_distance_error"]:
        parts.append(f"preview distance {r['preview_distance_error']:+g} m")
    if isinstance(r["preview_height_noise"], float) and r["preview_height_noise"]:
        parts.append(f"preview noise {r['preview_height_noise']:g} m")
    if isinstance(r["bandwidth_hz"], float) and not math.isnan(r["bandwidth_hz"]):
        parts.append(f"actuator {r['bandwidth_hz']:g} Hz")
    return ", ".join(parts) or "nominal"


def robustness_section(ctx: ReportContext) -> Section:
    """Worst case of every controller of the design over the quick robustness grid."""
    s = Section("Robustness: load cases, sensors, preview and actuator failure")
    design = ctx.design
    loads = ", ".join(
        f"**{c.name}** (+{c.mass:g} kg{': ' + c.description if c.description else ''})"
        for c in design.load_cases
    )
    # the report's grid; a quick report drops the sensor-noise axis and drives 4 s
    g = QUICK_GRID if not ctx.quick else replace(QUICK_GRID, sensor_noise=(0.0,), duration=4.0)
    s.text(
        "The controllers are designed once, for the empty vehicle with ideal sensors, and then "
        "driven unchanged on the nonlinear plant over every combination of: the load cases "
        + (f"nominal and {loads}" if loads else "nominal (the design has no [[load_cases]])")
        + (
            f"; sensor noise × {', '.join(f'{v:g}' for v in g.sensor_noise)} of the reference "
            "levels (tracksusp.active.faults.REFERENCE_NOISE: 0.002 rad/s gyro, 0.05 m/s² "
            "accelerometer, 0.5 mm deflection, 20 N force...)"
            if len(g.sensor_noise) > 1
            else ""
        )
        + "; a look-ahead sensor reading the "
        f"road {', '.join(f'{v:g}' for v in g.preview_distance_error)} m further ahead than it "
        "says; and the actuators of station 1 failed (no force). Each run is compared with the "
        "same controller's nominal run on the same road and speed (ratio 1 = unchanged). "
        "`tracksusp robustness DESIGN` runs the full grid (bandwidth, bias, preview noise, "
        "stuck actuators, more speeds) and writes it as a table."
    )
    ctx.progress("  robustness: controllers x load cases x sensor/preview errors x failure")
    # every controller of the design, and the two semi-active laws that ride best (the
    # comparison's section 'Semi-active dampers'); `tracksusp robustness` runs all of them
    names = None
    if getattr(design, "semi_active", None) is not None:
        names = [*(design.controllers or default_controller_specs()), *REPORT_SEMI_ACTIVE]
    table = robustness_table(design, g, names, executor="serial")
    worst = worst_case(table, "pitch_acc_ratio")
    worst_ap = worst_case(table, "absorbed_power_ratio").set_index("controller")
    ctx.metrics["robustness"] = {
        "rows": len(table),
        "worst_pitch_acc_ratio": {r.controller: r.worst for r in worst.itertuples()},
        "worst_absorbed_power_ratio": worst_ap["worst"].to_dict(),
        "failed_runs": int((table["status"] != "ok").sum()),
        "unstable_loops": int((table["cl_stable"] == False).sum()),  # noqa: E712
    }
    road = table["road"].iloc[0]
    speed = table["speed_kmh"].iloc[0]
    shown = pd.DataFrame(
        {
            "controller": worst["controller"],
            "nominal pitch acc. (rad/s²)": worst["nominal"].map(_fmt),
            "worst / nominal": worst["worst"].map(lambda x: _fmt(x, ".2f")),
            "worst pitch acc. (rad/s²)": worst["worst_value"].map(_fmt),
            "worst case": [_setting(r) for _, r in worst.iterrows()],
            "worst absorbed power / nominal": [
                _fmt(worst_ap.loc[c, "worst"], ".2f") for c in worst["controller"]
            ],
            "runs": worst["runs"],
            "failed runs": worst["failed_runs"],
            "unstable linear loops": worst["unstable_loops"],
        }
    )
    s.table(
        "robustness_worst_case",
        shown,
        f"Worst case of each controller ({road}, {speed:.0f} km/h, {len(table)} runs): the "
        "largest pitch-acceleration r.m.s. against its own nominal run (a large ratio of a small "
        "nominal can still be a good ride: compare the worst value with the passive vehicle's). "
        "Linear loops: the "
        "state-feedback loop Φ − ΓK on the loaded linear model (LQR, MPC).",
    )
    s.figure(
        "robustness_worst_case",
        plot_worst_case(worst),
        "Worst pitch-acceleration ratio to nominal per controller, with the setting of that run",
    )
    if ctx.quick:
        s.text(
            "Stability margins at the actuator inputs are left out of a quick report "
            "(`tracksusp.study.robustness.margin_table`)."
        )
    else:
        ctx.progress("  robustness: loop-at-a-time margins at the actuator inputs")
        margins = margin_table(design)
        if len(margins):
            worst_loop = margins.loc[
                margins.groupby(["controller", "load_case"])["disk_margin"].idxmin()
            ]
            ctx.metrics["robustness"]["min_disk_margin"] = {
                f"{r.controller}/{r.load_case}": float(r.disk_margin)
                for r in worst_loop.itertuples()
            }
            s.table(
                "robustness_margins",
                pd.DataFrame(
                    {
                        "controller": worst_loop["controller"],
                        "load case": worst_loop["load_case"],
                        "closed loop": worst_loop["closed_loop_stable"].map(
                            lambda b: "stable" if b else "UNSTABLE"
                        ),
                        "weakest loop": worst_loop["input"],
                        "disk margin α": worst_loop["disk_margin"].map(lambda x: _fmt(x, ".2f")),
                        "disk gain margin (dB)": worst_loop["disk_gain_margin_db"].map(
                            lambda x: _fmt(x, ".1f")
                        ),
                        "disk phase margin (°)": worst_loop["disk_phase_margin_deg"].map(
                            lambda x: _fmt(x, ".0f")
                        ),
                        "gain margin (dB)": worst_loop["gain_margin_db"].map(
                            lambda x: _fmt(x, ".1f")
                        ),
                        "peak |S|": worst_loop["peak_sensitivity"].map(lambda x: _fmt(x, ".2f")),
                    }
                ),
                "Loop-at-a-time margins at the actuator commands of the linear controllers "
                "(tracksusp.active.margins.loop_margins: one loop broken, the others closed, on "
                "the sampled linear plant of the nominal vehicle and of each load case; the "
                "controller designed once, empty). The weakest loop of each controller is shown: "
                "the balanced disk margin α (every simultaneous gain and phase change inside its "
                "disk keeps the loop stable), the classical gain margin and the sensitivity peak. "
                "The MPC is taken in its linear region (its law equals the LQR's there).",
            )
    effects = axis_effects(table, "pitch_acc_ratio")
    if len(effects):
        s.figure(
            "robustness_axes",
            plot_axis_effects(effects),
            "Pitch-acceleration ratio to nominal at each level of each axis: the level alone "
            "(every other axis nominal, solid) and at its worst over the other axes (dotted)",
        )
    return s
