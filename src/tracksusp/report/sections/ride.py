"""Section 4 of the report: ISO 2631-1 and absorbed power on the design's roads; ride-limited speed."""

from __future__ import annotations

import math

import pandas as pd

from tracksusp.plots.study import plot_ride_speed
from tracksusp.report.blocks import ReportContext, Section
from tracksusp.ride import ride_metrics
from tracksusp.sim import simulate
from tracksusp.study.ride_speed import ride_speed_table

__all__ = ["ride_section"]


def _case_duration(case, speed: float, quick: bool) -> float:
    """Simulated time for a road case: the obstacle passed, or a steady random/sine record."""
    road = case.road
    position = getattr(road, "position", None)  # obstacles: pass it, then 15 m of settling
    if position is not None:
        return float(min(30.0, (position + 15.0) / speed))
    return 10.0 if quick else 40.0


def ride_section(ctx: ReportContext) -> Section:
    """Section 4: ISO 2631-1 and absorbed power on the design's roads; ride-limited speed."""
    v = ctx.vehicle
    s = Section("Ride quality")
    rows = []
    for name, case in ctx.design.roads.items():
        for speed in case.speeds or (10.0,):
            dur = _case_duration(case, speed, ctx.quick)
            ctx.progress(f"  ride: {name} at {3.6 * speed:.0f} km/h ({dur:.0f} s, nonlinear)")
            traj = simulate(v, case.road, speed, dur, "nonlinear", dt=2e-3)
            r = ride_metrics(traj, v, settle=min(2.0, 0.2 * dur))
            rows.append(
                {
                    "road": name,
                    "speed (km/h)": 3.6 * speed,
                    "a_w driver, Wk (m/s²)": r["aw_driver"],
                    "VDV driver (m/s^1.75)": r["vdv_driver"],
                    "absorbed power driver (W)": r["absorbed_power_driver"],
                    "pitch r.m.s. (deg)": math.degrees(r["pitch_rms"]),
                    "peak pitch (deg)": math.degrees(r["pitch_peak"]),
                    "pitch acc. r.m.s. (rad/s²)": r["pitch_acc_rms"],
                    "stroke use (peak / travel)": r["stroke_use"],
                    "bump-stop contacts": r["bumpstop_count"],
                    "lift-off fraction": r["liftoff_fraction"],
                }
            )
    if rows:
        s.text(
            "Passive design on its road cases, nonlinear simulation model (spring and damper "
            "characteristics, stops, lift-off). a_w: ISO 2631-1 Wk-weighted r.m.s. vertical "
            "acceleration at the driver; absorbed power: the US Army WES/NRMM method (6 W is "
            "the ride limit)."
        )
        s.table(
            "ride_cases",
            pd.DataFrame(rows),
            "Ride metrics on the design's road cases",
            floatfmt="{:.3g}",
        )
    ctx.progress("  ride-limited speed against roughness")
    table = ride_speed_table(v, speed_range=(0.5, 30.0))
    s.figure(
        "ride_limited_speed",
        plot_ride_speed(table, max_speed_kmh=108.0),
        "Ride-limited speed against ISO 8608 roughness: the speed at which the driver's "
        "absorbed power reaches 6 W and ISO 2631-1 a_w reaches 0.315, 0.63 and 1.0 m/s² "
        "(model: linear, rigid wheels, frequency-domain route; open markers at the top: not "
        "reached in the searched range, at the bottom: exceeded at its lowest speed). The "
        "nonlinear models' 6 W speeds on class D are in the model-fidelity section, the NRMM "
        "courses' in the NRMM section: they differ from this route by the lift-off, stops, "
        "wheel masses, envelope and track the linear model leaves out.",
    )
    lo, hi = 3.6 * 0.5, 3.6 * 30.0
    shown = table.assign(
        speed_kmh=[
            "not reached"
            if st == "not_reached"
            else f"exceeded at {lo:.1f}"
            if st == "exceeded"
            else f"{sp:.1f}"
            for st, sp in zip(table["status"], table["speed_kmh"], strict=True)
        ]
    )
    pivot = shown.pivot_table(
        index="road_class", columns="criterion", values="speed_kmh", aggfunc="first"
    )
    pivot = pivot.reset_index().rename(columns={"road_class": "ISO 8608 class"})
    s.table(
        "ride_limited_speed",
        pivot,
        f"Ride-limited speed (km/h) searched over {lo:.1f}–{hi:.0f} km/h: 'not reached' up to "
        f"{hi:.0f} km/h, 'exceeded' already at the lowest speed",
    )
    ctx.metrics["ride"] = {
        "cases": rows,
        "ride_limited_speed_model": "linear, rigid wheels, frequency-domain route",
        "ride_limited_speed_kmh": {
            f"{r.road_class}|{r.criterion}": r.speed_kmh for r in table.itertuples()
        },
        "ride_limited_speed_status": {
            f"{r.road_class}|{r.criterion}": r.status for r in table.itertuples()
        },
        "speed_range_kmh": [lo, hi],
    }
    return s
