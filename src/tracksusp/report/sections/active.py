"""Section 5 of the report: passive, skyhook, LQR, LQG and MPC on the same roads and metrics.

Everything said about a run is read from what was run: each controller's own
:class:`~tracksusp.controller.ActuatorSpec` (stations, force limit, bandwidth) and design model,
and the plant (model and wheels) passed to :func:`tracksusp.study.compare.run_comparison` and
:func:`tracksusp.study.active_speed.active_ride_speeds`. Warnings the comparison raises
(``Comparison.warnings``, e.g. a controller worse than passive) are shown in a box.
"""

from __future__ import annotations

import math

import pandas as pd

from tracksusp.active.spec import controllers_for, default_wheels
from tracksusp.plots.active import (
    plot_pitch_acc_history,
    plot_pitch_acc_psd,
    plot_reductions,
    plot_ride_speeds,
)
from tracksusp.report.blocks import ReportContext, Section
from tracksusp.study.active_speed import active_ride_speeds
from tracksusp.study.compare import comparison_table, pitch_acc_psd, run_comparison

__all__ = ["active_section", "PLANT_MODEL", "RIDE_SPEED_RANGE"]

#: The simulated plant of every run of this section.
PLANT_MODEL = "nonlinear"
#: Length of the time histories shown (s): the end of each drive, after its start transient.
HISTORY_WINDOW_S = 6.0
#: Speeds searched for the active ride-limited speed (m/s).
RIDE_SPEED_RANGE = (1.0, 25.0)

_DOF_NAMES = {"bounce": "bounce", "pitch": "pitch", "roll": "roll"}


def _preview(c) -> str:
    p = getattr(c, "preview", None)
    if p is None and getattr(c, "lqr", None) is not None:
        p = getattr(c.lqr, "preview", None)
    if p is None or p is False:
        return "none"
    if isinstance(p, str):
        return "wheelbase (front to rear)" if p == "wheelbase" else p
    try:
        return f"{float(p):g} m look-ahead"
    except (TypeError, ValueError):
        return str(p)


def _bandwidth(hz: float) -> str:
    return "ideal (no lag)" if math.isinf(hz) else f"{hz:g} Hz"


def plant_text(model: str, wheels: str) -> str:
    """``"nonlinear plant, unsprung wheels"`` (what a caption says about the simulated plant)."""
    return f"{model} plant, {wheels} wheels"


def controller_table(ctrls: dict) -> pd.DataFrame:
    """One row per controller: its name (and class when the name differs), design model,
    sample time, actuators (from its own :class:`~tracksusp.controller.ActuatorSpec`) and
    preview."""
    rows = []
    for name, c in ctrls.items():
        act = getattr(c, "actuator", None)
        dofs = "–".join(_DOF_NAMES.get(d, d) for d in getattr(c, "dofs", ()))
        rows.append(
            {
                "controller": name
                if name == type(c).__name__.lower()
                else f"{name} ({type(c).__name__})",
                "design model": "–" if act is None else f"{dofs}, {c.wheels} wheels",
                "sample time (ms)": "–" if act is None else f"{1e3 * c.dt:g}",
                "stations (both sides)": "none"
                if act is None
                else ", ".join(map(str, act.stations)),
                "force limit (kN)": "–" if act is None else f"{act.force_limit / 1e3:.3g}",
                "bandwidth": "–" if act is None else _bandwidth(act.bandwidth_hz),
                "passive dampers there": "kept"
                if act is None or not act.replaces_damper
                else "replaced",
                "preview": "–" if act is None else _preview(c),
            }
        )
    return pd.DataFrame(rows)


def _speed_text(v: float, status: str, lo: float, hi: float) -> str:
    if status == "found" and math.isfinite(v):
        return f"{v:.1f}"
    if status == "exceeded":
        return f"exceeded at {lo:.0f}"
    return f"not reached up to {hi:.0f}"


def _gain_text(g: float, status: str) -> str:
    if status == "not_reached":
        return "not reached"
    if status == "exceeded" or not math.isfinite(g):
        return "–"
    return f"× {g:.2f}"


def active_section(ctx: ReportContext) -> Section:
    """Section 5: passive, skyhook, LQR, LQG and MPC on the same roads and metrics."""
    s = Section("Active suspension")
    wheels = default_wheels(ctx.vehicle)
    plant = plant_text(PLANT_MODEL, wheels)
    ctrls = controllers_for(ctx.design)
    source = (
        "the design's [active] table"
        if ctx.design.actuators is not None
        else "tracksusp's default actuators (the design has no [active] table: "
        "tracksusp.active.spec.default_actuator, sized from the static station load)"
    )
    s.text(
        "Controllers are designed on the LTI hull model and run on the "
        f"**{plant}** (model mismatch as in a vehicle): skyhook (semi-active, can only "
        "dissipate), LQR with preview, LQG (Kalman filter on pitch rate, accelerations and "
        "deflections with noise), MPC (QP with the force bound and soft stroke limits, LQR "
        f"fallback). The active controllers' actuators come from {source}; each controller's "
        "own actuators are in the table below (the skyhook drives its own semi-active dampers)."
    )
    s.table(
        "controllers",
        controller_table(ctrls),
        "Each controller as it was run: the LTI model it was designed on, its sample time and "
        "its own actuators (stations, force limit and first-order-lag bandwidth per actuator)",
    )
    ctx.progress("  active: comparison runs")
    runs = run_comparison(
        ctx.design, controllers=ctrls, model=PLANT_MODEL, wheels=wheels, quick=ctx.quick
    )
    warnings = [str(w) for w in (getattr(runs, "warnings", None) or [])]
    for w in warnings:
        s.warning(w)
    table = comparison_table(runs)
    ident = {
        "road": table["road"].str.replace("@", " at ", regex=False),
        "speed (km/h)": table["speed_kmh"].round(1),
        "controller": table["controller"],
    }
    ride = pd.DataFrame(
        {
            **ident,
            "pitch acc. reduction (%)": 100 * table["pitch_acc_reduction"],
            "absorbed power reduction (%)": 100 * table["absorbed_power_reduction"],
            "pitch acc. r.m.s. (rad/s²)": table["pitch_acc_rms"],
            "driver acc. r.m.s. (m/s²)": table["driver_acc_rms"],
            "a_w driver, Wk (m/s²)": table["aw_driver"],
            "absorbed power (W)": table["absorbed_power"],
            "peak pitch (deg)": table["pitch_peak"].map(math.degrees),
        }
    )
    s.table(
        "comparison",
        ride,
        f"Ride on the same roads ({plant}); reductions are 1 − value/passive on the same road "
        "and speed (positive: better than passive).",
        floatfmt="{:.3g}",
        data=table,
        keys=3,
    )
    effort = pd.DataFrame(
        {
            **ident,
            "stroke use (peak / travel)": table["stroke_use"],
            "bump-stop contacts": table["bumpstop_count"].astype(int),
            "force r.m.s. (kN)": table["force_rms"] / 1e3,
            "force peak (kN)": table["force_peak"] / 1e3,
            "mean actuator power (kW)": table["power_mean"] / 1e3,
            "time at force limit (%)": 100 * table["saturated_fraction"],
            "MPC fallbacks": table["fallbacks"].astype(int),
        }
    )
    s.table(
        "comparison_effort",
        effort,
        f"What the controllers spend ({plant}): force per actuator, mean mechanical power "
        "the actuators deliver (both sides; negative: they dissipate), the time any command is "
        "at its force limit, MPC steps that fell back to the LQR.",
        floatfmt="{:.3g}",
        data=table,
        keys=3,
    )
    s.figure(
        "active_reductions_pitch",
        plot_reductions(table, "pitch_acc_reduction"),
        f"Reduction of pitch-acceleration r.m.s. against the passive vehicle ({plant}).",
    )
    s.figure(
        "active_reductions_power",
        plot_reductions(table, "absorbed_power_reduction"),
        f"Reduction of the driver's absorbed power against the passive vehicle ({plant}).",
    )
    by_case: dict = {}
    for r in runs:
        by_case.setdefault((r.road, r.speed), []).append(r)
    for k, ((road, speed), group) in enumerate(by_case.items()):
        if k >= 2:
            break
        tag = f"{road.split('@')[0]}_{3.6 * speed:.0f}kmh"
        where = f"{road.replace('@', ' at ')}, {3.6 * speed:.0f} km/h"
        names = {r.controller for r in group}
        overlay = (
            " The MPC is dashed with markers over the wide pale LQR: where they coincide the "
            "MPC's force bound is inactive."
            if {"lqr", "mpc"} <= names
            else ""
        )
        t_end = float(group[0].t[-1])
        window = (max(group[0].settle, t_end - HISTORY_WINDOW_S), t_end)
        s.figure(
            f"active_history_{tag}",
            plot_pitch_acc_history(group, title=where, t_window=window),
            f"Pitch acceleration on {where}, controllers against passive ({plant}), the last "
            f"{window[1] - window[0]:.0f} s of the drive.{overlay}",
        )
        s.figure(
            f"active_psd_{tag}",
            plot_pitch_acc_psd({r.controller: pitch_acc_psd(r) for r in group}, title=where),
            f"PSD of pitch acceleration on {where} ({plant}).",
        )
    ctx.progress("  active: ride-limited speed (6 W) with LQR and MPC")
    classes = (
        ("E",) if ctx.quick else ("D", "E")
    )  # C is not ride-limited with LQR/MPC below 90 km/h
    duration = 12.0 if ctx.quick else 15.0
    rs = active_ride_speeds(
        ctx.design,
        road_classes=classes,
        duration=duration,
        settle=3.0,
        n_grid=5,
        xtol=0.5,
        model=PLANT_MODEL,
        wheels=wheels,
        speed_range=RIDE_SPEED_RANGE,
        executor="process",  # one class per core: the searches are independent
    )
    lo, hi = (3.6 * v for v in RIDE_SPEED_RANGE)
    shown = pd.DataFrame(
        {
            "ISO 8608 class": rs["road_class"],
            "controller": rs["controller"],
            "6 W speed (km/h)": [
                _speed_text(v, st, lo, hi)
                for v, st in zip(rs["speed_kmh"], rs["status"], strict=True)
            ],
            "speed / passive": [
                _gain_text(g, st) for g, st in zip(rs["speed_gain"], rs["status"], strict=True)
            ],
        }
    )
    hop = (
        " Indicative: with unsprung wheels (one-sided contact, undamped wheel hop at the "
        "stations without dampers) the absorbed power of a short drive is not smooth in speed, "
        "so the first crossing found moves with drive length and road seed; the passive "
        "figures are robust."
        if wheels == "unsprung"
        else ""
    )
    s.table(
        "active_ride_speed",
        shown,
        f"Ride-limited speed (6 W absorbed power at the driver over {duration:g} s drives, "
        f"to 0.5 m/s, searched {lo:.1f}–{hi:.0f} km/h; {plant}, time domain): how much faster "
        "the vehicle may drive with LQR and MPC." + hop,
        data=rs,
        keys=2,
    )
    s.figure(
        "active_ride_speed",
        plot_ride_speeds(rs, speed_range_kmh=(lo, hi)),
        f"Ride-limited speed per ISO 8608 class, passive against LQR and MPC ({plant}). "
        f"Hatched pale bars: the limit was not reached up to the top of the searched range "
        f"({hi:.0f} km/h, dotted line).",
    )
    ctx.metrics["active"] = {
        "plant": {"model": PLANT_MODEL, "wheels": wheels},
        "controllers": controller_table(ctrls).to_dict(orient="records"),
        "actuators": {
            n: None
            if c.actuator is None
            else {
                "stations": list(c.actuator.stations),
                "force_limit": c.actuator.force_limit,
                "bandwidth_hz": c.actuator.bandwidth_hz,
                "replaces_damper": c.actuator.replaces_damper,
            }
            for n, c in ctrls.items()
        },
        "warnings": warnings,
        "comparison": table.to_dict(orient="records"),
        "ride_speed": rs.to_dict(orient="records"),
        "ride_speed_range_kmh": [lo, hi],
    }
    return s
