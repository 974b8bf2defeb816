"""``tracksusp response``: the exact steady-state response on sine roads (speed × wavelength)."""

from __future__ import annotations

import csv
import io

from tracksusp.commands._common import (
    VALUES_HELP,
    add_command,
    add_design_argument,
    figure_file,
    json_document,
    load_vehicle,
    parse_values,
    print_json,
)
from tracksusp.errors import check_memory, check_positive
from tracksusp.fileio import atomic_path, atomic_write_text
from tracksusp.linear.cases import as_model
from tracksusp.linear.transmissibility import response_table, speed_sweep, transmissibility
from tracksusp.plots.frequency import plot_transmissibility

EXAMPLES = (
    """  tracksusp response --speed-kmh 20 --wavelength 2:40
  tracksusp response --speed-kmh 10,30,50 --wavelength 2:40:200 --plot pitch.png
  tracksusp response --speed-kmh 5:70 --wavelength 6 --output acc_driver --height 0.1 --json
  tracksusp response designs/m113_soft.toml --output defl[3] --csv defl3.csv
  tracksusp response --model roll+unsprung+anti --output roll --speed-kmh 30 --wavelength 3:20

"""
    + VALUES_HELP
    + "\n"
)


def register(sub) -> None:
    p = add_command(
        sub,
        "response",
        "steady-state response to sine roads: magnitude and phase per unit road amplitude",
        EXAMPLES,
        run,
    )
    add_design_argument(p)
    p.add_argument(
        "--speed-kmh",
        default="20",
        metavar="RANGE",
        help="speeds in km/h: 'v', 'a,b,c', 'start:stop[:count]' (default 20)",
    )
    p.add_argument(
        "--wavelength",
        default="2:40",
        metavar="RANGE",
        help="road wavelengths in m, same forms (default 2:40)",
    )
    p.add_argument(
        "--output",
        default="pitch",
        help="pitch, bounce, pitch_acc, bounce_acc, acc_driver, defl[3], travel[3], ... "
        "(default pitch)",
    )
    p.add_argument(
        "--model",
        default="rigid",
        help="hull model and road case, '+'-joined: rigid|unsprung, roll, "
        "same|anti|left|right (default rigid)",
    )
    p.add_argument(
        "--height",
        type=float,
        default=None,
        metavar="H",
        help="full road height h in m: also print the amplitude for this road",
    )
    out = p.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="machine-readable output")
    out.add_argument("--csv", metavar="FILE", default=None, help="write the table as CSV")
    out.add_argument(
        "--plot",
        metavar="FILE",
        default=None,
        type=figure_file,
        help="write a figure (PNG, PDF, SVG)",
    )


#: Memory (bytes) one row of the response table holds (a dict of ~10 numbers and its share
#: of the complex response over the stations), generously.
_ROW_BYTES = 2048


def _csv_text(table) -> str:
    buf = io.StringIO()
    rows = table["rows"]
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    return buf.getvalue()


def run(args) -> int:
    vehicle = load_vehicle(args)
    speeds = parse_values(args.speed_kmh, "--speed-kmh")
    lam = parse_values(args.wavelength, "--wavelength")
    cells = len(speeds) * len(lam)
    check_memory(
        "--speed-kmh x --wavelength",
        f"{len(speeds):,} x {len(lam):,}",
        cells * _ROW_BYTES,
        f"{cells:,} rows x {_ROW_BYTES} bytes",
    )
    model = as_model(args.model)
    height = None if args.height is None else check_positive("--height", args.height, "m")
    table = response_table(vehicle, speeds, lam, args.output, model, height)
    if args.json:
        extra = {k: v for k, v in table.items() if k not in ("rows", "design")}
        print_json(json_document("response", vehicle.name, table["rows"], **extra))
        return 0
    if args.csv:
        atomic_write_text(args.csv, _csv_text(table))
        print(f"wrote {args.csv} ({len(table['rows'])} rows)")
        return 0
    if args.plot:
        if len(lam) > 1:
            curves = [
                transmissibility(vehicle, s / 3.6, wavelength=lam, output=args.output, model=model)
                for s in speeds
            ]
        else:
            curves = [speed_sweep(vehicle, lam[0], speeds / 3.6, args.output, model)]
        fig = plot_transmissibility(curves)
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=120)
        print(f"wrote {args.plot}")
        return 0
    print(
        f"design: {vehicle.name}   output: {args.output} ({table['unit']} of road amplitude)   "
        f"model: {model.label}"
    )
    print("phase relative to the road under the CG: y(t) = A·|H|·sin(ωt + phase)")
    head = f"{'speed km/h':>10} {'λ (m)':>8} {'f (Hz)':>8} {'|H|':>12} {'phase°':>8}"
    extra = height is not None
    if extra:
        unit = table["amplitude_unit"]
        head += f" {'amp (' + ('deg' if unit == 'rad' else unit) + ')':>12}"
    print(head)
    for r in table["rows"]:
        line = (
            f"{r['speed_kmh']:10.4g} {r['wavelength_m']:8.4g} {r['frequency_hz']:8.4g} "
            f"{r['magnitude']:12.5g} {r['phase_deg']:8.2f}"
        )
        if extra:
            line += f" {r.get('amplitude_deg', r['amplitude']):12.5g}"
        print(line)
    return 0
