"""``tracksusp chart``: resonance speeds, forbidden/admissible speed bands and the avoidance chart."""

from __future__ import annotations

import math

import numpy as np

from tracksusp.bands import critical_speed_bands, resonance_speeds, response_map
from tracksusp.commands._common import (
    add_command,
    add_design_argument,
    load_vehicle,
    parse_range,
    print_json,
)
from tracksusp.errors import DesignError, check_positive
from tracksusp.fileio import atomic_path
from tracksusp.frequency import as_model, output_names
from tracksusp.modal import modes

EXAMPLES = """  tracksusp chart --height 0.1 --limit-pitch-deg 3 -o chart.png
  tracksusp chart --height 0.1 --limit-pitch-deg 3 --limit-acc 2.5 --wavelengths 2:40 --max-speed-kmh 70
  tracksusp chart designs/m113_soft.toml --height 0.15 --wavelengths 5,10,20 --json
  tracksusp chart --model roll+unsprung --height 0.1 --limit-travel 0.8
"""


def register(sub) -> None:
    p = add_command(
        sub,
        "chart",
        "resonance speeds and the speed bands to avoid on sine roads; avoidance chart",
        EXAMPLES,
        run,
    )
    add_design_argument(p)
    p.add_argument(
        "--height",
        type=float,
        default=0.1,
        metavar="H",
        help="full (peak-to-peak) road height h in m (default 0.1)",
    )
    p.add_argument(
        "--limit-pitch-deg",
        type=float,
        default=3.0,
        metavar="DEG",
        help="pitch amplitude limit in degrees (default 3; the paper: 3-5 is the usual maximum)",
    )
    p.add_argument(
        "--limit-acc",
        type=float,
        default=None,
        metavar="M_S2",
        help="driver vertical acceleration amplitude limit in m/s² (optional)",
    )
    p.add_argument(
        "--limit-travel",
        type=float,
        default=None,
        metavar="FRACTION",
        help="suspension travel limit as a fraction of the available travel to the nearer "
        "stop (worst station; optional)",
    )
    p.add_argument(
        "--wavelengths",
        default="2:40",
        metavar="RANGE",
        help="wavelengths in m listed (and spanned by the chart): 'a,b,c' or 'start:stop[:n]' "
        "(default 2:40)",
    )
    p.add_argument(
        "--max-speed-kmh",
        type=float,
        default=70.0,
        metavar="KMH",
        help="upper end of the speed range in km/h (default 70)",
    )
    p.add_argument(
        "--model",
        default="rigid",
        help="hull model and road case, '+'-joined: rigid|unsprung, roll, same|anti|left|right",
    )
    p.add_argument("-o", "--output", metavar="FILE", default=None, help="write the chart (PNG...)")
    p.add_argument("--json", action="store_true", help="machine-readable output")


def _mode_keys(names) -> list[str]:
    """Unique keys: ``pitch``, ``bounce``; repeated names numbered (``wheel_hop1``...)."""
    seen: dict[str, int] = {}
    keys = []
    for n in names:
        seen[n] = seen.get(n, 0) + 1
        keys.append(n if names.count(n) == 1 else f"{n}{seen[n]}")
    return keys


def _kmh(pairs):
    return [[3.6 * lo, 3.6 * hi] for lo, hi in pairs]


def chart_data(
    vehicle,
    wavelengths,
    height,
    limits: dict,
    max_speed,
    model,
) -> dict:
    """Resonance speeds and speed bands per wavelength (the numbers ``tracksusp chart`` prints).

    ``limits`` maps output names (``"pitch"``, ``"acc_driver"``, ``"travel"``) to SI limits.
    """
    res = resonance_speeds(vehicle, wavelengths, model)
    bands = {
        out: critical_speed_bands(vehicle, wavelengths, height, lim, out, max_speed, model)
        for out, lim in limits.items()
    }
    keys = _mode_keys([r.mode for r in res])
    rows = []
    for j, lam in enumerate(wavelengths):
        row = {
            "wavelength_m": float(lam),
            "resonance_speeds_kmh": {
                key: 3.6 * float(np.atleast_1d(r.speed)[j])
                for key, r in zip(keys, res, strict=True)
            },
            "damped_resonance_speeds_kmh": {
                key: 3.6 * float(np.atleast_1d(r.damped_speed)[j])
                for key, r in zip(keys, res, strict=True)
            },
        }
        for out, bl in bands.items():
            b = bl[j]
            row[out] = {
                "limit": b.limit,
                "unit": b.unit,
                "forbidden_kmh": _kmh(b.forbidden),
                "admissible_kmh": _kmh(b.admissible),
                "forbidden_m_s": [list(x) for x in b.forbidden],
                "admissible_m_s": [list(x) for x in b.admissible],
                "peak_amplitude": b.peak_amplitude,
                "peak_speed_kmh": 3.6 * b.peak_speed,
            }
        rows.append(row)
    return {
        "design": vehicle.name,
        "model": model.label,
        "height_m": height,
        "road_amplitude_m": height / 2,
        "max_speed_kmh": 3.6 * max_speed,
        "limits": limits,
        "modes": [
            {
                "mode": m.name,
                "natural_frequency_hz": m.frequency_hz,
                "damped_frequency_hz": m.damped_frequency_hz,
                "damping_ratio": m.damping_ratio,
            }
            for m in modes(vehicle, model.dofs, model.wheels)
        ],
        "resonance_speed_note": "V = f_n·λ with f_n the undamped natural frequency |λ_i|/2π of "
        "the coupled model; damped_resonance_speeds use f_d = Im λ_i/2π",
        "wavelengths": rows,
    }, bands


def _fmt_bands(pairs) -> str:
    if not pairs:
        return "none"
    return ", ".join(f"{3.6 * lo:.1f}–{3.6 * hi:.1f}" for lo, hi in pairs) + " km/h"


def run(args) -> int:
    vehicle = load_vehicle(args)
    model = as_model(args.model)
    h = check_positive("--height", args.height, "m")
    vmax = check_positive("--max-speed-kmh", args.max_speed_kmh, "km/h") / 3.6
    lam = parse_range(args.wavelengths, "--wavelengths")
    limits = {"pitch": math.radians(check_positive("--limit-pitch-deg", args.limit_pitch_deg))}
    names = output_names(vehicle, model)
    if args.limit_acc is not None:
        if "acc_driver" not in names:
            raise DesignError("--limit-acc", args.limit_acc, "a design with a driver crew point")
        limits["acc_driver"] = check_positive("--limit-acc", args.limit_acc, "m/s²")
    if args.limit_travel is not None:
        limits["travel"] = check_positive("--limit-travel", args.limit_travel, "fraction")
    data, bands = chart_data(vehicle, lam, h, limits, vmax, model)
    if args.output:
        from tracksusp.plots.frequency import plot_avoidance_chart

        lo, hi = float(lam.min()), float(lam.max())
        if hi <= lo:
            lo, hi = 0.5 * lo, 1.5 * hi
        grid_lam = np.linspace(lo, hi, 241)
        grid_v = np.linspace(0.0, vmax, 241)
        maps, map_bands = [], []
        panel_outputs = ["pitch"] + (["acc_driver"] if "acc_driver" in names else [])
        panel_outputs += [o for o in limits if o not in panel_outputs]
        for out in panel_outputs:
            maps.append(response_map(vehicle, grid_v, grid_lam, h, out, model, limits.get(out)))
            map_bands.append(bands.get(out, ()))
        fig = plot_avoidance_chart(maps, map_bands)
        with atomic_path(args.output) as tmp:
            fig.savefig(tmp, dpi=120)
    if args.json:
        if args.output:
            data["chart"] = str(args.output)
        print_json(data)
        return 0
    print(
        f"design: {vehicle.name}   model: {model.label}   road h = {h:g} m "
        f"(amplitude {h / 2:g} m)   speeds 0–{3.6 * vmax:g} km/h"
    )
    print("modes of the coupled model (resonance speed V = f_n·λ; f_d·λ in the JSON):")
    for m in data["modes"]:
        print(
            f"  {m['mode']:<9} f_n = {m['natural_frequency_hz']:.4f} Hz  "
            f"f_d = {m['damped_frequency_hz']:.4f} Hz  ζ = {m['damping_ratio']:.3f}"
        )
    unit_text = {
        "pitch": f"pitch > {args.limit_pitch_deg:g}°",
        "acc_driver": f"driver acc > {args.limit_acc} m/s²",
        "travel": f"travel > {args.limit_travel} of stroke",
    }
    res_names = list(data["wavelengths"][0]["resonance_speeds_kmh"]) if len(lam) else []
    shown = [n for n in res_names if not n.startswith("wheel_hop")]
    for row in data["wavelengths"]:
        rs = "  ".join(f"{n} {row['resonance_speeds_kmh'][n]:.1f}" for n in shown)
        print(f"λ = {row['wavelength_m']:g} m   resonance speeds (km/h): {rs}")
        for out in limits:
            b = row[out]
            print(
                f"    {unit_text[out]:<26} forbidden: {_fmt_bands(b['forbidden_m_s'])};"
                f"  admissible: {_fmt_bands(b['admissible_m_s'])}"
            )
    if args.output:
        print(f"wrote {args.output}")
    return 0
