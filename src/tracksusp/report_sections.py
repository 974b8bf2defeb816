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
    sources = v.extras.get("sources", {})
    assumed = v.extras.get("assumptions", {})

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


def real_characteristics_vehicle(vehicle):
    """The vehicle with "real" characteristics for the paper's Fig. 12.

    A design with its own spring table is used as it is. Otherwise the quasi-linear spring
    table of the bundled ``m113_real`` design (an assumption: the paper's Fig. 1 data are not
    public) is applied, its forces scaled by C_i / 133 kN/m so the average rate is the design's.
    The design's own (asymmetric) dampers are kept.
    """
    import dataclasses

    from tracksusp.design import load_design

    if all(st.spring_force is not None for st in vehicle.stations):
        return vehicle, False
    ref = load_design("m113_real")
    table = ref.stations[0]
    stations = tuple(
        dataclasses.replace(
            st,
            spring_deflection=table.spring_deflection,
            spring_force=tuple(f * st.stiffness / table.stiffness for f in table.spring_force),
        )
        for st in vehicle.stations
    )
    return dataclasses.replace(vehicle, stations=stations), True


def _paper_figures(ctx: ReportContext, s: Section) -> None:
    """Figs. 7, 10, 12 (analytic against simulation), 13–16 (parametric study), differences."""
    import numpy as np

    from tracksusp import paper_figures as pf
    from tracksusp.frequency import road_response
    from tracksusp.lti import pitch_model
    from tracksusp.plots.study import plot_paper_figure
    from tracksusp.plots.time import plot_characteristics_effect, plot_pitch_comparison
    from tracksusp.study.paper import paper_figure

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
    real, borrowed = real_characteristics_vehicle(v)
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
    lam, h = pf.FIG_WAVELENGTH, pf.FIG_HEIGHT
    diff = []
    pm = pitch_model(v)
    n = v.n_stations
    for kmh in speeds_eff:
        V = kmh / 3.6
        q = 2 * np.pi * V / lam
        paper_amp = analytic.forced_pitch_amplitude(v, V, lam, h)
        H = pm(1j * q)[0]
        W = 0.5 * h * np.exp(1j * 2 * np.pi * v.x / lam)
        one_dof = abs(np.sum(H[:n] * W) + np.sum(H[n:] * 1j * q * W))
        coupled = abs(road_response(v, V, lam, "pitch")) * h / 2
        diff.append(
            {
                "speed (km/h)": kmh,
                "paper √(M²+N²) (deg)": np.degrees(paper_amp),
                "1-DOF pitch, all forcing terms (deg)": np.degrees(one_dof),
                "coupled bounce–pitch (deg)": np.degrees(coupled),
                "paper error vs coupled (%)": 100 * (paper_amp / coupled - 1),
            }
        )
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
        "Figs. 13–16 use the paper-like case of `tracksusp.study.paper.PAPER_CASE` "
        f"({case}); the paper prints no numbers for its case. Findings checked by the tests: "
        "softer springs give a smaller amplitude above the pitch resonance (not below it); "
        "more damping lowers the resonant amplitude (but raises it in the isolation range); "
        "the amplitude grows linearly with road height in the linear model; the response "
        "oscillates at the excitation frequency V/a, which rises with speed."
    )
    m["parametric"] = figs
    ctx.metrics["paper"] = m


#: Limits used by the avoidance charts of the report.
PITCH_LIMIT_DEG = 3.0  # the paper: 3°–5° is the usual maximum pitch amplitude
DRIVER_ACC_LIMIT = 0.3 * 9.80665  # m/s², 0.3 g steady-state amplitude at the driver (report choice)


def _kmh_bands(bands) -> str:
    return ", ".join(f"{3.6 * a:.1f}–{3.6 * b:.1f}" for a, b in bands) or "none"


def frequency_section(ctx: ReportContext) -> Section:
    """Section 3: Bode plots, transmissibility, the resonance-speed avoidance chart and bands."""
    import numpy as np

    from tracksusp import frequency as fr
    from tracksusp.plots.frequency import plot_avoidance_chart, plot_bode, plot_transmissibility

    v = ctx.vehicle
    s = Section("Frequency response")
    s.text(
        "Exact steady-state response to a sine road under both tracks (coupled bounce–pitch "
        "model, rigid wheels, average damper coefficients). Each station sees the road with "
        "its own delay x_i/V (the wheelbase filter), as an exact phase: no Padé approximation."
    )
    f = np.geomspace(0.2, 8.0, 300 if ctx.quick else 600)
    omega = 2 * np.pi * f
    bode = [fr.station_frequency_response(v, i, omega, output="pitch") for i in (1, v.n_stations)]
    speed_bode = 30 / 3.6
    whole = fr.transmissibility(v, speed_bode, frequency=f, output="pitch").frd()
    s.figure(
        "bode_pitch",
        plot_bode(
            bode + [whole],
            labels=[
                "road at station 1 only",
                f"road at station {v.n_stations} only",
                "whole vehicle at 30 km/h (wheelbase filter)",
            ],
            title="Pitch per unit road height (rad/m)",
        ),
        "Bode plot of pitch per unit road height: single-station inputs (python-control "
        "FrequencyResponseData) and the whole vehicle at 30 km/h.",
    )
    speeds_kmh = (10.0, 20.0, 40.0, 60.0)
    for out, label in (
        ("pitch", "pitch per unit road amplitude"),
        ("bounce", "bounce per unit road amplitude"),
        ("acc_driver", "driver vertical acceleration per unit road amplitude"),
    ):
        curves = [fr.transmissibility(v, sk / 3.6, frequency=f, output=out) for sk in speeds_kmh]
        s.figure(
            f"transmissibility_{out}",
            plot_transmissibility(curves, phase=out == "pitch", title=f"Transmissibility: {label}"),
            f"Transmissibility of {label} against road excitation frequency f = V/λ at "
            f"{', '.join(f'{x:g}' for x in speeds_kmh)} km/h: the wheelbase filter moves "
            "the peaks and nulls with speed.",
        )
    # avoidance chart
    lam = np.linspace(2.0, 40.0, 60 if ctx.quick else 160)
    vmax = 70 / 3.6
    speeds = np.linspace(0.0, vmax, 60 if ctx.quick else 160)
    h = 0.1
    pitch_map = fr.response_map(
        v, speeds, lam, h, output="pitch", limit=np.radians(PITCH_LIMIT_DEG)
    )
    acc_map = fr.response_map(v, speeds, lam, h, output="acc_driver", limit=DRIVER_ACC_LIMIT)
    lam_b = np.arange(2.0, 41.0, 2.0 if ctx.quick else 1.0)
    pb = fr.critical_speed_bands(v, lam_b, h, np.radians(PITCH_LIMIT_DEG), "pitch", max_speed=vmax)
    ab = fr.critical_speed_bands(v, lam_b, h, DRIVER_ACC_LIMIT, "acc_driver", max_speed=vmax)
    s.figure(
        "avoidance_chart",
        plot_avoidance_chart(
            [pitch_map, acc_map],
            [pb, ab],
            title=f"{v.name}: resonance-speed avoidance chart, sine road h = {h} m",
        ),
        f"Resonance-speed avoidance chart for a sine road of full height h = {h} m: colour = "
        f"steady-state amplitude, lines = resonance speeds V = f_n·λ of the coupled modes "
        f"(dotted: damped), white contour = limit ({PITCH_LIMIT_DEG:g}° pitch; "
        f"{DRIVER_ACC_LIMIT:.2f} m/s² at the driver), bars = forbidden speed bands.",
    )
    rs = fr.resonance_speeds(v, lam_b)
    rows = []
    for k, lam_k in enumerate(lam_b):
        row = {"λ (m)": float(lam_k)}
        for r in rs:
            row[f"{r.mode} V=f_n·λ (km/h)"] = 3.6 * float(np.atleast_1d(r.speed)[k])
        row[f"forbidden, pitch > {PITCH_LIMIT_DEG:g}° (km/h)"] = _kmh_bands(pb[k].forbidden)
        row[f"forbidden, driver > {DRIVER_ACC_LIMIT:.2f} m/s² (km/h)"] = _kmh_bands(ab[k].forbidden)
        row["peak pitch (deg)"] = float(np.degrees(pb[k].peak_amplitude))
        rows.append(row)
    s.table(
        "speed_bands",
        pd.DataFrame(rows),
        f"Resonance speeds and forbidden speed bands, "
        f"0–{3.6 * vmax:.0f} km/h, sine road h = {h} m (edges to 1e-3 m/s).",
        floatfmt="{:.2f}",
    )
    # the design's own sine road cases
    cases = {}
    for name, case in v.extras.get("roads", {}).items():
        road = case.road
        if type(road).__name__ == "SineRoad":
            b = fr.critical_speed_bands(
                v, road.wavelength, road.h, np.radians(PITCH_LIMIT_DEG), "pitch", max_speed=vmax
            )
            cases[name] = {
                "wavelength": road.wavelength,
                "height": road.h,
                "forbidden_kmh": [[3.6 * a, 3.6 * c] for a, c in b.forbidden],
                "admissible_kmh": [[3.6 * a, 3.6 * c] for a, c in b.admissible],
                "peak_pitch_deg": float(np.degrees(b.peak_amplitude)),
                "peak_speed_kmh": 3.6 * b.peak_speed,
            }
            s.text(
                f"Design road case **{name}** (sine, h = {road.h} m, a = {road.wavelength} m): pitch "
                f"exceeds {PITCH_LIMIT_DEG:g}° at {_kmh_bands(b.forbidden)} km/h; admissible "
                f"{_kmh_bands(b.admissible)} km/h; peak {np.degrees(b.peak_amplitude):.2f}° at "
                f"{3.6 * b.peak_speed:.1f} km/h."
            )
    ctx.metrics["frequency"] = {
        "resonance_speeds_kmh": {
            r.mode: {
                "natural_frequency_hz": r.natural_frequency_hz,
                "speed_kmh": list(3.6 * np.atleast_1d(r.speed)),
            }
            for r in rs
        },
        "band_wavelengths": list(lam_b),
        "pitch_forbidden_kmh": [[[3.6 * a, 3.6 * c] for a, c in b.forbidden] for b in pb],
        "driver_acc_forbidden_kmh": [[[3.6 * a, 3.6 * c] for a, c in b.forbidden] for b in ab],
        "pitch_limit_deg": PITCH_LIMIT_DEG,
        "driver_acc_limit": DRIVER_ACC_LIMIT,
        "height": h,
        "road_cases": cases,
    }
    return s


def _case_duration(case, speed: float, quick: bool) -> float:
    """Simulated time for a road case: the obstacle passed, or a steady random/sine record."""
    road = case.road
    position = getattr(road, "position", None)  # obstacles: pass it, then 15 m of settling
    if position is not None:
        return float(min(30.0, (position + 15.0) / speed))
    return 10.0 if quick else 40.0


def ride_section(ctx: ReportContext) -> Section:
    """Section 4: ISO 2631-1 and absorbed power on the design's roads; ride-limited speed."""
    from tracksusp.plots.study import plot_ride_speed
    from tracksusp.ride import ride_metrics
    from tracksusp.sim import simulate
    from tracksusp.study.ride_speed import ride_speed_table

    v = ctx.vehicle
    s = Section("Ride quality")
    rows = []
    for name, case in v.extras.get("roads", {}).items():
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
        "(linear model, frequency-domain route).",
    )
    lo, hi = 3.6 * 0.5, 3.6 * 30.0
    shown = table.assign(
        speed_kmh=[
            f"> {hi:.0f}"
            if st == "not_reached"
            else f"< {lo:.1f}"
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
        f"Ride-limited speed (km/h) searched over {lo:.1f}–{hi:.0f} km/h: '> {hi:.0f}' not reached, "
        f"'< {lo:.1f}' exceeded already at the lowest speed",
    )
    ctx.metrics["ride"] = {
        "cases": rows,
        "ride_limited_speed_kmh": {
            f"{r.road_class}|{r.criterion}": r.speed_kmh for r in table.itertuples()
        },
    }
    return s


def active_section(ctx: ReportContext) -> Section:
    """Section 5: passive, skyhook, LQR, LQG and MPC on the same roads and metrics."""
    from tracksusp.active.compare import comparison_table, pitch_acc_psd, run_comparison
    from tracksusp.active.ride_speed import active_ride_speeds
    from tracksusp.active.spec import controllers_for
    from tracksusp.plots.active import (
        plot_pitch_acc_history,
        plot_pitch_acc_psd,
        plot_reductions,
        plot_ride_speeds,
    )

    v = ctx.vehicle
    s = Section("Active suspension")
    ctrls = controllers_for(v)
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
                if "active" in v.extras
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
    runs = run_comparison(v, quick=ctx.quick)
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
        v,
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
    from tracksusp.sim import characteristics
    from tracksusp.sim import runners as simulate  # RIGID_STEP, UNSPRUNG_STEP
    from tracksusp.study.paper import PAPER_CASE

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
            f"progressive element k·p·(1 + p/p_ref), k = {characteristics.STOP_STIFFNESS:g} N/m, "
            f"p_ref = {characteristics.STOP_PROGRESSION:g} m, beyond the travel limits (not published for the M113)",
        ),
        (
            "integration steps",
            f"fixed RK4 {1e3 * simulate.RIGID_STEP:g} ms (rigid wheels), "
            f"{1e3 * simulate.UNSPRUNG_STEP:g} ms (unsprung wheels)",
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
            "one per station, 10 kN, 10 Hz lag, replacing the dampers "
            "(tracksusp.active.spec.default_actuator)",
        ),
    ]
    s.table(
        "model_assumptions",
        pd.DataFrame(model_rows, columns=["modelling choice", "value and why"]),
        "Assumptions made by the models and this report rather than by the design file",
    )
    ctx.metrics["assumptions"] = a
    return s


#: Section builders in report order.
SECTIONS = {
    "vehicle": vehicle_section,
    "paper": paper_section,
    "frequency": frequency_section,
    "ride": ride_section,
    "active": active_section,
    "assumptions": assumptions_section,
}
