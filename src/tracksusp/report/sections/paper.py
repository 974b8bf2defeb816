"""Section 2 of the report: the seed paper reproduced (:mod:`tracksusp.paper`) beside the exact models."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from tracksusp.linear.modes import modes
from tracksusp.paper import analytic
from tracksusp.paper import figures as pf
from tracksusp.paper.study import paper_figure
from tracksusp.plots.study import plot_paper_figure
from tracksusp.plots.time import plot_characteristics_effect, plot_pitch_comparison
from tracksusp.report.blocks import ReportContext, Section

__all__ = ["paper_section"]

HZ = 1 / (2 * math.pi)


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
    _paper_figures(ctx, s)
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
            for m in mm.values()
        },
        "decrement_to_mu": {str(d): analytic.damping_from_decrement(v, d) for d in deltas},
        "decrement_of_design": d_now,
        **ctx.metrics.get("paper", {}),
    }
    return s


def _paper_figures(ctx: ReportContext, s: Section) -> None:
    """Figs. 7, 10, 12 (analytic against simulation), 13–16 (parametric study), differences."""
    v = ctx.vehicle
    m: dict = {}
    ctx.progress("  Fig. 7 (free damped pitch)")
    f7 = pf.free_decay_data(v)
    s.figure(
        "fig07_free_decay",
        plot_pitch_comparison(f7),
        "Paper Fig. 7: damped free pitch from φ0 = 3°: the paper's closed form against the "
        "coupled linear model and the nonlinear simulation model.",
    )
    ctx.progress("  Fig. 10 (forced pitch)")
    f10 = pf.forced_response_data(v)
    s.figure(
        "fig10_forced",
        plot_pitch_comparison(f10),
        f"Paper Fig. 10: forced pitch on the sine road (h = {f10.params['height']} m, a = "
        f"{f10.params['wavelength']} m) at {f10.params['speed_kmh']:.0f} km/h from rest: the free "
        "transient (ω_d) dies away and the forced oscillation at q = 2πV/a remains.",
    )
    ctx.progress("  Fig. 12 (real characteristics)")
    real, borrowed = pf.real_characteristics_vehicle(v)
    f12 = pf.real_characteristics_data(real)
    s.figure(
        "fig12_real_characteristics",
        plot_pitch_comparison(f12),
        "Paper Fig. 12: simulation with the real characteristics (spline spring, asymmetric "
        "damper, stops, lift-off) against the analytic solution"
        + (
            " — spring table borrowed from m113_real (assumption), scaled to this design's C."
            if borrowed
            else "."
        ),
    )
    speeds_eff = (15.0, 20.0, 30.0, 45.0) if not ctx.quick else (20.0, 30.0)
    effects = pf.real_characteristics_effect(real, speeds_kmh=speeds_eff)
    s.figure(
        "fig12_effects",
        plot_characteristics_effect(effects),
        "The Fig. 12 question in numbers: steady-state pitch amplitude of each model over the "
        "paper's analytic amplitude, by speed, separating the spline spring and the asymmetric damper.",
    )
    rows = []
    for e in effects:
        for label, r in e.rows.items():
            rows.append(
                {
                    "speed (km/h)": e.speed_kmh,
                    "model": label,
                    "amplitude / analytic": r["amplitude_ratio"],
                    "phase shift (deg)": r["phase_shift_deg"],
                    "mean pitch offset (deg)": r["mean_offset_deg"],
                    "steady r.m.s. difference / analytic amp.": r["steady_rms_difference_rel"],
                    "lift-off fraction": r["liftoff_fraction"],
                }
            )
    s.table(
        "fig12_effects",
        pd.DataFrame(rows),
        "How far the exact and nonlinear models move the "
        "pitch response from the paper's analytic solution (sine road h = "
        f"{pf.FIG_HEIGHT} m, a = {pf.FIG_WAVELENGTH} m).",
        floatfmt="{:.3f}",
    )
    m["fig12_effects"] = [
        {"speed_kmh": e.speed_kmh, "analytic_amplitude": e.analytic_amplitude, "rows": e.rows}
        for e in effects
    ]
    # differences: paper approximations against the exact models
    diff = [
        {
            "speed (km/h)": r.speed_kmh,
            "paper √(M²+N²) (deg)": np.degrees(r.paper),
            "1-DOF pitch, all forcing terms (deg)": np.degrees(r.one_dof),
            "coupled bounce–pitch (deg)": np.degrees(r.coupled),
            "paper error vs coupled (%)": 100 * r.paper_error,
        }
        for r in pf.paper_against_exact(v, speeds_eff, pf.FIG_WAVELENGTH, pf.FIG_HEIGHT)
    ]
    s.table(
        "paper_vs_exact",
        pd.DataFrame(diff),
        "Where the paper's approximations differ from the "
        "exact models: forced pitch amplitude on the sine road. The paper's E and D drop the "
        "terms that vanish only for a layout symmetric about the CG, and its pitch equation "
        "ignores the bounce coupling b.",
        floatfmt="{:.3f}",
    )
    m["paper_vs_exact"] = diff
    # Figs. 13-16: the parametric study
    figs = {}
    for fig in (13, 14, 15, 16):
        ctx.progress(f"  Fig. {fig} (parametric study)")
        data = paper_figure(v, fig)
        s.figure(
            f"fig{fig}_study",
            plot_paper_figure(data),
            f"Paper Fig. {fig}: effect of {data.label} — time histories of the nonlinear "
            "simulation model (left) and steady-state amplitude against the parameter (right).",
        )
        figs[str(fig)] = {
            "parameter": data.parameter,
            "unit": data.unit,
            "values": list(data.values),
            "steady_pitch_amp": list(data.steady["pitch_amp"]),
            "steady_frequency_hz": list(data.steady["frequency_hz"]),
        }
    case = data.case
    s.text(
        "Figs. 13–16 use the paper-like case of `tracksusp.paper.study.PAPER_CASE` "
        f"({case}); the paper prints no numbers for its case. Findings checked by the tests: "
        "softer springs give a smaller amplitude above the pitch resonance (not below it); "
        "more damping lowers the resonant amplitude (but raises it in the isolation range); "
        "the amplitude grows linearly with road height in the linear model; the response "
        "oscillates at the excitation frequency V/a, which rises with speed."
    )
    m["parametric"] = figs
    ctx.metrics["paper"] = m
