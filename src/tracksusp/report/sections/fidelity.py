"""Section of the report: the model ladder (what each modelled element changes), with the
6 W ride-limited speed of every rung beside the linear frequency-domain route."""

from __future__ import annotations

import math

import pandas as pd

from tracksusp.report.blocks import ReportContext, Section
from tracksusp.report.render import format_number
from tracksusp.study.fidelity import POINT_CONTACT_FRACTION, available_rungs, fidelity_ladder

__all__ = ["fidelity_section"]


def _pct(x) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return ""
    return "0.0 %" if round(x, 1) == 0 else f"{x:+.1f} %"


def _speed_text(speed: float, status: str, searched: str) -> str:
    """The 6 W speed cell: the speed, or why there is none."""
    if not math.isnan(speed):
        return f"{speed:.1f}"
    if status == "not_reached":
        return f"not reached up to {searched.split('-')[1]}"
    if str(status).startswith("diverged"):
        return str(status)
    return f"exceeded at {searched.split('-')[0]}"


def fidelity_section(ctx: ReportContext) -> Section:
    """The model ladder on the sine road, classes C-E and the obstacle, and the 6 W speed."""
    v = ctx.vehicle
    s = Section("Model fidelity: what each element changes")
    rungs = available_rungs(v)
    s.text(
        "The same vehicle on the same roads, one modelled element added per row: "
        + "; ".join(f"**{r.name}**: {r.adds}" for r in rungs)
        + ". Each row's change is against the row above it. The linear model is what the "
        "frequency-domain charts of this report use; the ride-limited speed below is found "
        "with the one definition of a limiting speed (the lowest speed at which the metric "
        "reaches its limit) on each model. Where the routes differ, the reason is the element "
        "the row adds: lift-off and stops cut the response of the linear model at resonance; "
        "unsprung wheels add the wheel-hop band; the envelope and the track filter the short "
        "wavelengths (the envelope row against the row above it is the envelope's effect: on the "
        "sine road and the random roads small, because their wavelengths are long against the "
        "wheel; over the obstacle large). Over the obstacle the rows without the envelope "
        f"follow the half-round as a contact of {POINT_CONTACT_FRACTION:g} of the wheel's "
        "radius would: a point on the bare half-round meets a vertical tangent at its edges, "
        "where the damper force c·V·slope has no limit as the time step goes to zero. The "
        "time route's 6 W speed comes from one road "
        "realisation driven for a finite time, so it scatters by a few km/h about the "
        "stationary (frequency-route) value even for the linear model."
    )
    ctx.progress("  fidelity: the model ladder (5 models x 5 roads, 6 W searches)")
    table = fidelity_ladder(ctx.design, quick=ctx.quick, ride_speed=True)
    ctx.metrics["fidelity"] = table.to_dict("records")
    runs = table[table["road"].str.startswith("6 W") == False]  # noqa: E712
    shown = pd.DataFrame(
        {
            "road": runs["road"],
            "model": runs["model"],
            "pitch r.m.s. (deg)": runs["pitch_rms_deg"].map(lambda x: format_number(x, decimals=3)),
            "Δ pitch": runs["d_pitch_pct"].map(_pct),
            "driver acc. r.m.s. (m/s²)": runs["acc_driver_rms"].map(
                lambda x: format_number(x, decimals=3)
            ),
            "Δ acc.": runs["d_acc_pct"].map(_pct),
            "absorbed power (W)": runs["absorbed_power_w"].map(lambda x: format_number(x, 3)),
            "Δ power": runs["d_power_pct"].map(_pct),
            "lift-off (%)": runs["liftoff_fraction"].map(
                lambda x: format_number(100 * x, decimals=1)
            ),
            "status": runs["status"],
        }
    )
    diverged = runs[runs["status"] != "ok"]
    if len(diverged):
        s.warning(
            "Some models failed numerically on some roads; their rows say why and carry no "
            "numbers: "
            + "; ".join(f"{m} on {r}" for m, r in zip(diverged["model"], diverged["road"], strict=True))
            + "."
        )  # fmt: skip
    s.table(
        "fidelity_ladder",
        shown,
        "Ride metrics on each rung of the model ladder (Δ: the change against the row above)",
        data=runs,
        keys=2,
    )
    speeds = table[table["road"].str.startswith("6 W")]
    if len(speeds):
        sp = pd.DataFrame(
            {
                "model": speeds["model"],
                "route": speeds["adds"],
                "6 W speed (km/h)": [
                    _speed_text(x, st, r)
                    for x, st, r in zip(speeds["speed_kmh"], speeds["status"], speeds["range_kmh"], strict=True)
                ],
                "searched (km/h)": speeds["range_kmh"],
            }
        )  # fmt: skip
        s.table(
            "fidelity_ride_speed",
            sp,
            f"6 W ride-limited speed on {speeds['road'].iloc[0].split(', ')[1]} for each model "
            "(one definition; the model named beside each number)",
        )
    return s
