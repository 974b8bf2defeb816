"""Section 5 of the report: passive, skyhook, LQR, LQG and MPC on the same roads and metrics."""

from __future__ import annotations

from tracksusp.active.spec import controllers_for
from tracksusp.plots.active import (
    plot_pitch_acc_history,
    plot_pitch_acc_psd,
    plot_reductions,
    plot_ride_speeds,
)
from tracksusp.report.blocks import ReportContext, Section
from tracksusp.study.active_speed import active_ride_speeds
from tracksusp.study.compare import comparison_table, pitch_acc_psd, run_comparison

__all__ = ["active_section"]


def active_section(ctx: ReportContext) -> Section:
    """Section 5: passive, skyhook, LQR, LQG and MPC on the same roads and metrics."""
    s = Section("Active suspension")
    ctrls = controllers_for(ctx.design)
    act = next((c.actuator for c in ctrls.values() if c.actuator is not None), None)
    if act is not None:
        s.text(
            f"Actuators at stations {', '.join(map(str, act.stations))} on both sides, force limit "
            f"{act.force_limit / 1e3:g} kN, bandwidth {act.bandwidth_hz:g} Hz"
            + (
                ", replacing the dampers"
                if act.replaces_damper
                else ", in parallel with spring and damper"
            )
            + (
                " (the design's [active] table)."
                if ctx.design.actuators is not None
                else " (tracksusp's default actuator: the design has no [active] table)."
            )
        )
    s.text(
        "Controllers are designed on the LTI hull model and run on the nonlinear plant (model "
        "mismatch as in a vehicle): skyhook (semi-active, can only dissipate), LQR with "
        "wheelbase preview, LQG (Kalman filter on pitch rate, accelerations and deflections "
        "with noise), MPC (CasADi QP, force bound and soft stroke limits, LQR fallback)."
    )
    ctx.progress("  active: comparison runs")
    runs = run_comparison(ctx.design, quick=ctx.quick)
    table = comparison_table(runs)
    cols = [
        "road",
        "speed_kmh",
        "controller",
        "pitch_acc_rms",
        "driver_acc_rms",
        "aw_driver",
        "absorbed_power",
        "pitch_peak",
        "stroke_use",
        "bumpstop_count",
        "force_rms",
        "force_peak",
        "power_mean",
        "fallbacks",
        "pitch_acc_reduction",
        "absorbed_power_reduction",
    ]
    s.table(
        "comparison",
        table[cols],
        "Comparison on the same roads (nonlinear plant, rigid wheels). "
        "SI units: rad/s², m/s², W, rad, N; reductions are 1 − value/passive.",
        floatfmt="{:.3g}",
    )
    s.figure(
        "active_reductions_pitch",
        plot_reductions(table, "pitch_acc_reduction"),
        "Reduction of pitch-acceleration r.m.s. against the passive vehicle.",
    )
    s.figure(
        "active_reductions_power",
        plot_reductions(table, "absorbed_power_reduction"),
        "Reduction of the driver's absorbed power against the passive vehicle.",
    )
    by_case: dict = {}
    for r in runs:
        by_case.setdefault((r.road, r.speed), []).append(r)
    for k, ((road, speed), group) in enumerate(by_case.items()):
        if k >= 2:
            break
        tag = f"{road.split('@')[0]}_{3.6 * speed:.0f}kmh"
        s.figure(
            f"active_history_{tag}",
            plot_pitch_acc_history(group, title=f"{road} at {3.6 * speed:.0f} km/h"),
            f"Pitch acceleration on {road} at {3.6 * speed:.0f} km/h, controllers against passive.",
        )
        s.figure(
            f"active_psd_{tag}",
            plot_pitch_acc_psd(
                {r.controller: pitch_acc_psd(r) for r in group},
                title=f"{road} at {3.6 * speed:.0f} km/h",
            ),
            f"PSD of pitch acceleration on {road} at {3.6 * speed:.0f} km/h.",
        )
    ctx.progress("  active: ride-limited speed (6 W) with LQR and MPC")
    classes = (
        ("E",) if ctx.quick else ("D", "E")
    )  # C is not ride-limited with LQR/MPC below 90 km/h
    rs = active_ride_speeds(
        ctx.design,
        road_classes=classes,
        duration=12.0 if ctx.quick else 15.0,
        settle=3.0,
        n_grid=5,
        xtol=0.5,
        executor="process",  # one class per core: the searches are independent
    )
    s.table(
        "active_ride_speed",
        rs,
        "Ride-limited speed (6 W absorbed power at the driver over 15 s drives, to 0.5 m/s; nonlinear "
        "plant, time domain): how much faster the vehicle may drive with LQR and MPC. Indicative: "
        "with unsprung wheels (one-sided contact, undamped wheel hop at the stations without "
        "dampers) the absorbed power of a short drive is not smooth in speed, so the first "
        "crossing found moves with drive length and road seed; the passive figures are robust.",
        floatfmt="{:.3g}",
    )
    s.figure(
        "active_ride_speed",
        plot_ride_speeds(rs),
        "Ride-limited speed per ISO 8608 class, passive against LQR and MPC (hatched: not "
        "reached in the searched range).",
    )
    ctx.metrics["active"] = {
        "comparison": table.to_dict(orient="records"),
        "ride_speed": rs.to_dict(orient="records"),
    }
    return s
