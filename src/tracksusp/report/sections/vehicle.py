"""Section 1 of the report: the vehicle's parameters with their sources, and its layout."""

from __future__ import annotations

import pandas as pd

from tracksusp.plots.layout import plot_layout
from tracksusp.report.blocks import ReportContext, Section

__all__ = ["vehicle_section"]


def vehicle_section(ctx: ReportContext) -> Section:
    """Section 1: the vehicle — parameters with sources, layout to scale."""
    v = ctx.vehicle
    s = Section("The vehicle")
    s.text(
        f"{ctx.design.description or v.name}. Per-station values are per station per side; "
        "positions from the CG, positive ahead. SI units."
    )
    sources = ctx.design.sources
    assumed = ctx.design.assumptions

    def source(key: str) -> str:
        if key in assumed:
            return "assumption: " + assumed[key]
        return sources.get(key, "not stated in the design file")

    d0 = next((st.damper for st in v.stations if st.damper), None)
    s0 = v.stations[0]
    rows = [
        ("sprung mass m_s", v.sprung_mass, "kg", source("vehicle.sprung_mass")),
        ("pitch inertia J_y", v.pitch_inertia, "kg·m²", source("vehicle.pitch_inertia")),
        ("roll inertia J_x", v.roll_inertia, "kg·m²", source("vehicle.roll_inertia")),
        ("track centre distance B", v.track_width, "m", source("vehicle.track_width")),
        (
            "wheel rate C (mean)",
            float(v.stiffness.mean()),
            "N/m",
            source("vehicle.station_defaults.stiffness"),
        ),
        (
            "station positions x_i",
            ", ".join(f"{x:+.4g}" for x in v.x),
            "m",
            source("vehicle.stations.x"),
        ),
        (
            "damper stations",
            ", ".join(map(str, v.damper_stations)) or "none",
            "",
            source("vehicle.dampers.stations"),
        ),
        (
            "damper compression μ1",
            d0.compression if d0 else 0.0,
            "N·s/m",
            source("vehicle.dampers.compression"),
        ),
        (
            "damper rebound μ2",
            d0.rebound if d0 else 0.0,
            "N·s/m",
            source("vehicle.dampers.rebound"),
        ),
        (
            "unsprung mass per station",
            s0.unsprung_mass,
            "kg",
            source("vehicle.station_defaults.unsprung_mass"),
        ),
        (
            "contact stiffness",
            s0.contact_stiffness,
            "N/m",
            source("vehicle.station_defaults.contact_stiffness"),
        ),
        ("jounce travel", s0.jounce_travel, "m", source("vehicle.station_defaults.jounce_travel")),
        (
            "rebound travel",
            s0.rebound_travel,
            "m",
            source("vehicle.station_defaults.rebound_travel"),
        ),
        ("static deflection m_s·g/(2ΣC)", v.static_deflection, "m", "computed"),
    ]
    for c in v.crew:
        rows.append(
            (
                f"crew point {c.name} (x, y, z)",
                f"{c.x:g}, {c.y:g}, {c.z:g}",
                "m",
                source(f"vehicle.crew.{c.name}"),
            )
        )
    s.table(
        "vehicle",
        pd.DataFrame(rows, columns=["quantity", "value", "unit", "source"]),
        "Vehicle parameters and where each comes from (the design file's [sources] and "
        "[assumptions])",
    )
    st = pd.DataFrame(
        [
            {
                "station": i,
                "x (m)": st.x,
                "C (kN/m)": st.stiffness / 1e3,
                "μ1 compression (kN·s/m)": st.damper.compression / 1e3 if st.damper else 0.0,
                "μ2 rebound (kN·s/m)": st.damper.rebound / 1e3 if st.damper else 0.0,
                "unsprung mass (kg)": st.unsprung_mass,
                "contact stiffness (kN/m)": st.contact_stiffness / 1e3,
                "jounce travel (m)": st.jounce_travel,
                "rebound travel (m)": st.rebound_travel,
            }
            for i, st in enumerate(v.stations, 1)
        ]
    )
    s.table("stations", st, "Road-wheel stations (per side)")
    s.figure(
        "layout",
        plot_layout(v),
        "Station layout to scale: stations with dampers in red, crew points in green.",
    )
    ctx.metrics["vehicle"] = {
        "sprung_mass": v.sprung_mass,
        "pitch_inertia": v.pitch_inertia,
        "roll_inertia": v.roll_inertia,
        "track_width": v.track_width,
        "static_deflection": v.static_deflection,
        "stations_x": list(v.x),
        "damper_stations": list(v.damper_stations),
    }
    return s
