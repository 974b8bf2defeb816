"""Section 3 of the report: Bode plots, transmissibility, the avoidance chart and speed bands."""

from __future__ import annotations

import numpy as np
import pandas as pd

from tracksusp import frequency as fr
from tracksusp.paper.figures import FIG_HEIGHT, FIG_WAVELENGTH
from tracksusp.plots.frequency import plot_avoidance_chart, plot_bode, plot_transmissibility
from tracksusp.report.blocks import ReportContext, Section
from tracksusp.report.limits import DRIVER_ACC_LIMIT, PITCH_LIMIT_DEG
from tracksusp.road import SineRoad

__all__ = ["frequency_section"]


def _kmh_bands(bands) -> str:
    return ", ".join(f"{3.6 * a:.1f}–{3.6 * b:.1f}" for a, b in bands) or "none"


def frequency_section(ctx: ReportContext) -> Section:
    """Section 3: Bode plots, transmissibility, the resonance-speed avoidance chart and bands."""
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
            title="Pitch per unit road height",
            unit="rad/m",
        ),
        "Bode plot of pitch per unit road height (deg/m): single-station inputs (python-control "
        "FrequencyResponseData) and the whole vehicle at 30 km/h. Phase unwrapped from the "
        "lowest frequency, where it lies in (−180°, 180°]: the road under the rear station "
        "pitches the nose down (±180°), the whole vehicle's pitch follows the road slope (+90°).",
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
        f"0–{3.6 * vmax:.0f} km/h, sine road h = {h} m (edges to 1 mm/s).",
        floatfmt="{:.2f}",
    )
    # the design's own sine road cases
    cases = {}
    for name, case in ctx.design.roads.items():
        road = case.road
        if isinstance(road, SineRoad):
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
    # the paper's sine road (Figs. 10, 12): the summary box quotes its forbidden speeds
    pp = fr.critical_speed_bands(
        v, FIG_WAVELENGTH, FIG_HEIGHT, np.radians(PITCH_LIMIT_DEG), "pitch", max_speed=vmax
    )
    pa = fr.critical_speed_bands(
        v, FIG_WAVELENGTH, FIG_HEIGHT, DRIVER_ACC_LIMIT, "acc_driver", max_speed=vmax
    )
    paper_road = {
        "wavelength": FIG_WAVELENGTH,
        "height": FIG_HEIGHT,
        "max_speed_kmh": 3.6 * vmax,
        "forbidden_kmh": [[3.6 * a, 3.6 * c] for a, c in pp.forbidden],
        "driver_acc_forbidden_kmh": [[3.6 * a, 3.6 * c] for a, c in pa.forbidden],
        "peak_pitch_deg": float(np.degrees(pp.peak_amplitude)),
        "peak_speed_kmh": 3.6 * pp.peak_speed,
    }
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
        "paper_road": paper_road,
    }
    return s
