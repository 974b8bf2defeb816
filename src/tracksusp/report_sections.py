"""Section builders of the design report; each takes a ReportContext and returns a Section.

Each builder computes with the public API, records the numbers it shows in ``ctx.metrics``
(so a test can check them against the API) and adds text, tables and figures.
"""

from __future__ import annotations

import math

import pandas as pd

from tracksusp import analytic
from tracksusp.modal import modes
from tracksusp.plots.layout import plot_layout
from tracksusp.report import ReportContext, Section

__all__ = ["SECTIONS"]

HZ = 1 / (2 * math.pi)


def vehicle_section(ctx: ReportContext) -> Section:
    """Section 1: the vehicle — parameters with sources, layout to scale."""
    v = ctx.vehicle
    s = Section("The vehicle")
    s.text(
        f"{v.extras.get('description', v.name)}. Per-station values are per station per side; "
        "positions from the CG, positive ahead. SI units."
    )
    rows = [
        ("sprung mass m_s", v.sprung_mass, "kg"),
        ("pitch inertia J_y", v.pitch_inertia, "kg·m²"),
        ("roll inertia J_x", v.roll_inertia, "kg·m²"),
        ("track centre distance B", v.track_width, "m"),
        ("static deflection m_s·g/(2ΣC)", v.static_deflection, "m"),
    ]
    s.table("vehicle", pd.DataFrame(rows, columns=["quantity", "value", "unit"]), "Hull parameters")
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
    if v.crew:
        s.table(
            "crew",
            pd.DataFrame(
                [{"crew point": c.name, "x (m)": c.x, "y (m)": c.y, "z (m)": c.z} for c in v.crew]
            ),
            "Crew points (from the CG)",
        )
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


def paper_section(ctx: ReportContext) -> Section:
    """Section 2: the paper reproduced — frequencies and damping, decrement, figures, differences."""
    v = ctx.vehicle
    s = Section("The paper reproduced")
    k = analytic.coefficients(v)
    w_phi = analytic.pitch_natural_frequency(v)
    w_z = analytic.bounce_natural_frequency(v)
    n = analytic.pitch_damping_rate(v)
    lo, hi = analytic.coupled_natural_frequencies(v)
    mm = {m.name: m for m in modes(v)}
    s.text(
        f"The paper's constructional coefficients (§3): a = {k.a:.4g} 1/s², b = {k.b:.4g} m/s² "
        f"(the coupling; zero only for a layout symmetric about the CG), e = {k.e:.4g} m²/s², "
        f"ρ_y² = {k.rho_y2:.4g} m²."
    )
    rows = [
        {
            "mode": "pitch",
            "paper f (Hz)": w_phi * HZ,
            "coupled undamped f (Hz)": lo * HZ,
            "coupled damped-model f_n (Hz)": mm["pitch"].frequency_hz,
            "coupled f_d (Hz)": mm["pitch"].damped_frequency_hz,
            "paper ζ = n/ω_φ": n / w_phi,
            "coupled ζ": mm["pitch"].damping_ratio,
        },
        {
            "mode": "bounce",
            "paper f (Hz)": w_z * HZ,
            "coupled undamped f (Hz)": hi * HZ,
            "coupled damped-model f_n (Hz)": mm["bounce"].frequency_hz,
            "coupled f_d (Hz)": mm["bounce"].damped_frequency_hz,
            "paper ζ = n/ω_φ": float("nan"),
            "coupled ζ": mm["bounce"].damping_ratio,
        },
    ]
    s.table(
        "natural_frequencies",
        pd.DataFrame(rows),
        "Natural frequencies and damping: the paper's decoupled formulas beside the coupled "
        "bounce–pitch model (rigid wheels, average damper coefficients).",
    )
    deltas = [2.0, 3.0, 4.0, 6.0]
    dec = pd.DataFrame(
        [
            {
                "decrement δ = φ1/φ2": d,
                "μ per damper (kN·s/m)": analytic.damping_from_decrement(v, d) / 1e3,
            }
            for d in deltas
        ]
    )
    s.table(
        "decrement",
        dec,
        f"The paper's damper formula (§2): μ for a required decrement per damped "
        f"period, with dampers at stations {', '.join(map(str, v.damper_stations))}.",
    )
    d_now = (
        analytic.decrement_from_damping(v, float(v.damping[v.damping > 0].mean()))
        if v.damper_stations
        else float("nan")
    )
    s.text(
        f"With the design's average coefficient the pitch oscillation decays by δ = {d_now:.3g} per damped period."
    )
    ctx.metrics["paper"] = {
        "a": k.a,
        "b": k.b,
        "e": k.e,
        "rho_y2": k.rho_y2,
        "pitch_natural_frequency_hz": w_phi * HZ,
        "bounce_natural_frequency_hz": w_z * HZ,
        "pitch_damping_rate": n,
        "pitch_damping_ratio": n / w_phi,
        "coupled_undamped_hz": [lo * HZ, hi * HZ],
        "coupled_modes": {
            m.name: {
                "f_n_hz": m.frequency_hz,
                "f_d_hz": m.damped_frequency_hz,
                "zeta": m.damping_ratio,
            }
            for m in modes(v)
        },
        "decrement_to_mu": {str(d): analytic.damping_from_decrement(v, d) for d in deltas},
        "decrement_of_design": d_now,
    }
    return s


def assumptions_section(ctx: ReportContext) -> Section:
    """Section 6: every value that is an assumption rather than a sourced number."""
    v = ctx.vehicle
    s = Section("Assumptions")
    a = v.extras.get("assumptions", {})
    if a:
        s.table(
            "assumptions",
            pd.DataFrame([{"value": k, "why it is assumed": t} for k, t in a.items()]),
            "Values in the design file that are assumptions (from its [assumptions] table)",
        )
    else:
        s.text("The design file declares no assumed values.")
    s.text(
        "Modelling assumptions: both tracks identical (station positions are the mean of the two "
        "sides); small angles in the linear models; linear models use the average damper "
        "coefficient (μ1 + μ2)/2 as the paper's Table 1 does; the road wheel follows the road "
        "(rigid wheels) unless the unsprung model is named."
    )
    ctx.metrics["assumptions"] = a
    return s


#: Section builders in report order.
SECTIONS = {
    "vehicle": vehicle_section,
    "paper": paper_section,
    "assumptions": assumptions_section,
}
