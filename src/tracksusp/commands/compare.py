"""``tracksusp compare``: passive, skyhook, LQR, LQG and MPC on the same roads and metrics."""

from __future__ import annotations

import math
from pathlib import Path

from tracksusp.commands._common import (
    add_command,
    add_design_argument,
    load_design_arg,
    parse_range,
    print_json,
)
from tracksusp.fileio import atomic_path
from tracksusp.plots.active import (
    plot_pitch_acc_history,
    plot_pitch_acc_psd,
    plot_reductions,
    plot_ride_speeds,
)
from tracksusp.study.active_speed import active_ride_speeds
from tracksusp.study.compare import comparison_table, pitch_acc_psd, run_comparison

EXAMPLES = """  tracksusp compare                      the M113 with the default actuators and controllers
  tracksusp compare m113_active --quick   the active-suspension design, short drives
  tracksusp compare m113_active --json > table.json
  tracksusp compare m113_active --roads class_c,bump --controllers lqr,mpc
  tracksusp compare m113_active --speeds-kmh 20,40 --figures figs/ --csv table.csv
  tracksusp compare m113_active --ride-speed D,E,F   ride-limited speed (6 W) per class

The table has one row per road, speed and controller (SI in --json and --csv; km/h and degrees
in the printed table). Reductions are against the passive vehicle on the same road and speed.
"""


def register(sub) -> None:
    p = add_command(
        sub,
        "compare",
        "active vs passive suspension: ride metrics for passive, skyhook, LQR, LQG, MPC",
        EXAMPLES,
        run,
    )
    add_design_argument(p)
    p.add_argument("--json", action="store_true", help="print the rows as a JSON list")
    p.add_argument("--quick", action="store_true", help="short drives (8 s)")
    p.add_argument(
        "--roads", default=None, metavar="NAMES", help="road cases of the design, comma-separated"
    )
    p.add_argument(
        "--speeds-kmh", default=None, metavar="V", help="speeds for every road (km/h): a,b,c"
    )
    p.add_argument(
        "--controllers", default=None, metavar="NAMES", help="controllers of the design, a,b,c"
    )
    p.add_argument("--model", choices=("nonlinear", "linear"), default="nonlinear")
    p.add_argument("--wheels", choices=("rigid", "unsprung"), default=None)
    p.add_argument("--duration", type=float, default=None, metavar="T", help="drive time, s")
    p.add_argument("--csv", default=None, metavar="FILE", help="write the table as CSV")
    p.add_argument(
        "--figures", default=None, metavar="DIR", help="write pitch-acceleration figures (PNG)"
    )
    p.add_argument(
        "--ride-speed",
        default=None,
        metavar="CLASSES",
        help="also the 6 W ride-limited speed per ISO 8608 class (e.g. D,E,F)",
    )


def _names(text):
    return None if text is None else [s.strip() for s in text.split(",") if s.strip()]


def run(args) -> int:
    design = load_design_arg(args)
    speeds = None
    if args.speeds_kmh is not None:
        speeds = parse_range(args.speeds_kmh, "--speeds-kmh") / 3.6
    runs = run_comparison(
        design,
        roads=_names(args.roads),
        speeds=speeds,
        controllers=_names(args.controllers),
        model=args.model,
        wheels=args.wheels,
        duration=args.duration,
        quick=args.quick,
    )
    table = comparison_table(runs)
    ride = None
    if args.ride_speed:
        ctrl = [c for c in (_names(args.controllers) or ["lqr", "mpc"]) if c != "passive"]
        ride = active_ride_speeds(
            design,
            _names(args.ride_speed),
            ctrl,
            model=args.model,
            wheels=args.wheels,
            duration=10.0 if args.quick else 30.0,
        )
    if args.csv:
        with atomic_path(args.csv) as tmp:
            table.to_csv(tmp, index=False)
    if args.figures:
        _figures(runs, table, ride, Path(args.figures))
    if args.json:
        rows = table.to_dict(orient="records")
        if ride is not None:
            print_json({"comparison": rows, "ride_speed": ride.to_dict(orient="records")})
        else:
            print_json(rows)
        return 0
    _print_table(design.name, table)
    for w in runs.warnings:
        print(f"warning: {w}")
    if ride is not None:
        print("\nride-limited speed (6 W absorbed power at the driver):")
        for _, r in ride.iterrows():
            v = "not reached" if not math.isfinite(r.speed_kmh) else f"{r.speed_kmh:6.1f} km/h"
            g = "" if not math.isfinite(r.speed_gain) else f"  x{r.speed_gain:.2f}"
            print(f"  class {r.road_class}  {r.controller:<14s} {v}{g}")
    return 0


def _print_table(name, table) -> None:
    print(f"design: {name}   (reductions against passive on the same road and speed)")
    head = (
        f"{'road':<26s}{'km/h':>6s} {'controller':<14s}{'pitch acc':>10s}{'red.':>7s}"
        f"{'AP (W)':>9s}{'red.':>7s}{'a_w':>7s}{'pitch°':>8s}{'stroke':>7s}{'stops':>6s}"
        f"{'F rms':>8s}{'F peak':>8s}{'P mean':>9s}"
    )
    print(head)
    print("-" * len(head))
    for _, r in table.iterrows():
        print(
            f"{r.road[:25]:<26s}{r.speed_kmh:6.1f} {r.controller[:13]:<14s}"
            f"{r.pitch_acc_rms:10.3f}{100 * r.pitch_acc_reduction:6.0f}%"
            f"{r.absorbed_power:9.3f}{100 * r.absorbed_power_reduction:6.0f}%"
            f"{r.aw_driver:7.2f}{math.degrees(r.pitch_peak):8.2f}{r.stroke_use:7.2f}"
            f"{int(r.bumpstop_count):6d}{r.force_rms / 1e3:7.2f}k{r.force_peak / 1e3:7.2f}k"
            f"{r.power_mean / 1e3:8.2f}k"
        )
    print("pitch acc: r.m.s. rad/s²; AP: absorbed power at the driver; a_w: ISO 2631-1 Wk m/s²;")
    print("stroke: peak deflection / travel; F: actuator force per actuator (N); P: mean power")
    print("the actuators deliver (W, both sides; negative = dissipated).")


def _figures(runs, table, ride, folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    groups: dict = {}
    for r in runs:
        groups.setdefault((r.road, r.speed), []).append(r)
    for (road, speed), rs in groups.items():
        stem = f"{road}_{3.6 * speed:.0f}kmh".replace("@", "_at_")
        fig = plot_pitch_acc_history(rs)
        with atomic_path(folder / f"pitch_acc_{stem}.png") as tmp:
            fig.savefig(tmp, dpi=110)
        psds = {r.controller: pitch_acc_psd(r) for r in rs}
        fig = plot_pitch_acc_psd(psds, title=f"{road}, {3.6 * speed:.0f} km/h")
        with atomic_path(folder / f"pitch_acc_psd_{stem}.png") as tmp:
            fig.savefig(tmp, dpi=110)
    for metric in ("pitch_acc_reduction", "absorbed_power_reduction"):
        fig = plot_reductions(table, metric)
        with atomic_path(folder / f"{metric}.png") as tmp:
            fig.savefig(tmp, dpi=110)
    if ride is not None:
        fig = plot_ride_speeds(ride)
        with atomic_path(folder / "ride_speed.png") as tmp:
            fig.savefig(tmp, dpi=110)
