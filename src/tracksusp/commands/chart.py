"""``tracksusp chart``: resonance speeds, forbidden/admissible speed bands and the avoidance chart."""

from __future__ import annotations

import math

from tracksusp.commands._common import (
    VALUES_HELP,
    add_command,
    add_design_argument,
    add_removed_flag,
    figure_file,
    json_document,
    load_vehicle,
    parse_values,
    print_json,
)
from tracksusp.errors import DesignError, check_positive
from tracksusp.fileio import atomic_path
from tracksusp.linear.cases import as_model
from tracksusp.linear.charts import avoidance_chart_data, avoidance_chart_maps
from tracksusp.linear.outputs import output_names
from tracksusp.plots.frequency import plot_avoidance_chart

EXAMPLES = (
    """  tracksusp chart --height 0.1 --limit-pitch-deg 3 -o chart.png
  tracksusp chart --height 0.1 --limit-pitch-deg 3 --limit-acc 2.5 --wavelength 2:40 --max-speed-kmh 70
  tracksusp chart designs/m113_soft.toml --height 0.15 --wavelength 5,10,20 --json
  tracksusp chart --model roll+unsprung --height 0.1 --limit-travel 0.8

"""
    + VALUES_HELP
    + "\n"
)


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
        "--wavelength",
        default="2:40",
        metavar="RANGE",
        help="wavelengths in m listed (and spanned by the chart): 'a,b,c' or 'start:stop[:n]' "
        "(default 2:40)",
    )
    add_removed_flag(p, "--wavelengths", "--wavelength")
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
    p.add_argument(
        "-o",
        "--output",
        metavar="FILE",
        default=None,
        type=figure_file,
        help="write the chart (PNG...)",
    )
    p.add_argument("--json", action="store_true", help="machine-readable output")


def _fmt_bands(pairs) -> str:
    if not pairs:
        return "none"
    return ", ".join(f"{3.6 * lo:.1f}–{3.6 * hi:.1f}" for lo, hi in pairs) + " km/h"


def run(args) -> int:
    vehicle = load_vehicle(args)
    model = as_model(args.model)
    h = check_positive("--height", args.height, "m")
    vmax = check_positive("--max-speed-kmh", args.max_speed_kmh, "km/h") / 3.6
    lam = parse_values(args.wavelength, "--wavelength")
    limits = {"pitch": math.radians(check_positive("--limit-pitch-deg", args.limit_pitch_deg))}
    names = output_names(vehicle, model)
    if args.limit_acc is not None:
        if "acc_driver" not in names:
            raise DesignError("--limit-acc", args.limit_acc, "a design with a driver crew point")
        limits["acc_driver"] = check_positive("--limit-acc", args.limit_acc, "m/s²")
    if args.limit_travel is not None:
        limits["travel"] = check_positive("--limit-travel", args.limit_travel, "fraction")
    data, bands = avoidance_chart_data(vehicle, lam, h, limits, vmax, model)
    if args.output:
        maps, map_bands = avoidance_chart_maps(vehicle, lam, h, limits, vmax, model, bands)
        fig = plot_avoidance_chart(maps, map_bands)
        with atomic_path(args.output) as tmp:
            fig.savefig(tmp, dpi=120)
    if args.json:
        if args.output:
            data["chart"] = str(args.output)
        rows = data.pop("wavelengths")
        data.pop("design", None)
        print_json(json_document("chart", vehicle.name, rows, **data))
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
