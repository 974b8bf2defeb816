"""``tracksusp ride-speed``: ride-limited speeds per ISO 8608 class (6 W, ISO 2631-1 comfort)."""

from __future__ import annotations

import math

from tracksusp.commands._common import (
    add_command,
    add_design_argument,
    add_removed_flag,
    figure_file,
    json_document,
    load_design_arg,
    print_json,
)
from tracksusp.commands.simulate import vehicle_wheel_radius
from tracksusp.design import load_design
from tracksusp.errors import DesignError
from tracksusp.fileio import atomic_path
from tracksusp.plots.study import plot_ride_speed
from tracksusp.road import parse_road
from tracksusp.study import Criterion, ride_speed_table, time_domain_evaluator, write_csv

EXAMPLES = """  tracksusp ride-speed
  tracksusp ride-speed --compare m113_soft m113_stiff m113_all_dampers --plot ride_speed.png
  tracksusp ride-speed --road C --road D --road iso:E --criteria ap=6,aw=0.63 --json
  tracksusp ride-speed --verify          (check the first 6 W speed by a time simulation)

--road takes the road spec of every command; here it must be an ISO 8608 road (iso:C, the
shorthand C, or a design road of that kind), without seed=/length=: the frequency-domain route
uses the road's PSD, not a realisation.
"""


def register(sub) -> None:
    p = add_command(
        sub,
        "ride-speed",
        "ride-limited speed per road class: 6 W absorbed power and ISO 2631-1 comfort levels",
        EXAMPLES,
        run,
    )
    add_design_argument(p)
    p.add_argument(
        "--compare",
        nargs="*",
        default=[],
        metavar="DESIGN",
        help="more designs for the table and chart",
    )
    p.add_argument(
        "--road",
        action="append",
        default=[],
        metavar="SPEC",
        help="an ISO 8608 road: iso:C, C or a design road; repeatable (default: classes A..H)",
    )
    add_removed_flag(p, "--classes", "--road C --road D ... (one --road per class)")
    p.add_argument(
        "--criteria",
        default="ap=6,aw=0.315,aw=0.63,aw=1.0",
        help="limits: ap=W (absorbed power), aw=m/s² (ISO 2631-1 a_w)",
    )
    p.add_argument(
        "--max-speed-kmh",
        type=float,
        default=None,
        help="search up to this speed (default 108 km/h)",
    )
    p.add_argument(
        "--plot",
        default=None,
        metavar="FILE",
        type=figure_file,
        help="chart of speed against roughness",
    )
    p.add_argument("--csv", default=None, metavar="FILE", help="write the table as CSV")
    p.add_argument(
        "--verify", action="store_true", help="time-domain check of the first 6 W speed found"
    )
    p.add_argument("--json", action="store_true", help="machine-readable output")


def run(args) -> int:
    design = load_design_arg(args)
    vehicle = design.vehicle
    settings = design.study
    designs = {vehicle.name: vehicle}
    for d in args.compare:
        v = load_design(d).vehicle
        designs[v.name if v.name not in designs else d] = v
    if args.road:
        classes = [_spectral_road(text, design) for text in args.road]
    else:
        classes = settings.get("classes", list("ABCDEFGH"))
        classes = [c.strip().upper() for c in classes if c.strip()]
    criteria = [Criterion.parse(c) for c in args.criteria.split(",") if c.strip()]
    if not criteria:
        raise DesignError("--criteria", args.criteria, "one or more limits such as ap=6,aw=0.63")
    if args.max_speed_kmh is not None:
        if not (args.max_speed_kmh > 0.5 * 3.6 and math.isfinite(args.max_speed_kmh)):
            raise DesignError("--max-speed-kmh", args.max_speed_kmh, "a speed above 1.8 km/h")
        vmax = args.max_speed_kmh / 3.6
    else:
        vmax = settings.get("max_speed", 30.0)
    table = ride_speed_table(designs, classes, criteria, speed_range=(0.5, vmax))
    # rows: speed and speed_kmh null unless status == "found" (then see speed_min/max_kmh)
    out = json_document("ride-speed", vehicle.name, table, speed_range_kmh=[1.8, 3.6 * vmax])
    if args.verify:
        out["verify"] = _verify(designs, table)
    if args.csv:
        write_csv(table, args.csv)
    if args.plot:
        fig = plot_ride_speed(table, max_speed_kmh=3.6 * vmax)
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=120)
    if args.json:
        print_json(out)
        return 0
    for name in designs:
        sub = table[table.design == name]
        print(
            f"{name}: ride-limited speed (km/h) on ISO 8608 roads (frequency-domain route, linear model)"
        )
        shown = sub.assign(
            speed_text=[
                f"{sp:.1f}" if st == "found" else f"> {hi:g}" if st == "not_reached" else f"< {lo:g}"
                for st, sp, lo, hi in zip(
                    sub["status"], sub["speed_kmh"], sub["speed_min_kmh"], sub["speed_max_kmh"],
                    strict=True,
                )
            ]
        )  # fmt: skip
        text = shown.pivot_table(
            index="road_class", columns="criterion", values="speed_text", aggfunc="first",
            sort=False,
        )[[c.label for c in criteria]]  # fmt: skip
        print(text.to_string())
        print()
    if "verify" in out:
        v = out["verify"]
        if v:
            print(
                f"time-domain check ({v['design']}, class {v['road_class']}, {v['speed_kmh']:.1f} km/h, "
                f"{v['duration_s']:.0f} s linear): absorbed power {v['absorbed_power_time']:.2f} W "
                f"(frequency route {v['absorbed_power_frequency']:.2f} W)"
            )
    return 0


_REALISATION = ("seed=", "length=")


def _spectral_road(text: str, design):
    """The road case of one ``--road`` (:func:`tracksusp.road.parse_road`): an ISO 8608 road."""
    vehicle = design.vehicle
    case = parse_road(
        text, design_roads=design.roads, vehicle=vehicle, wheel_radius=vehicle_wheel_radius(vehicle)
    )
    if not case.is_spectral:
        raise DesignError(
            "--road", text, "an ISO 8608 road (iso:C, C or a design road of that kind)"
        )
    if text.strip() not in design.roads and any(k in text for k in _REALISATION):
        raise DesignError(
            "--road", text, "no seed=/length=: the frequency-domain route uses the road's PSD"
        )
    return case


def _verify(designs, table) -> dict | None:
    found = table[(table.metric.str.startswith("absorbed_power")) & (table.status == "found")]
    if found.empty:
        return None
    row = found.iloc[0]
    duration = 120.0
    ev = time_domain_evaluator(None, duration=duration, settle=5.0, model="linear", seed=1)
    m = ev(designs[row.design], row.road_class, float(row.speed))
    return {
        "design": row.design,
        "road_class": row.road_class,
        "speed_kmh": float(row.speed_kmh),
        "duration_s": duration,
        "absorbed_power_frequency": float(row.limit),
        "absorbed_power_time": float(m["absorbed_power_driver"]),
    }
