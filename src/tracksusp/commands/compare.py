"""``tracksusp compare``: passive, skyhook, LQR, LQG and MPC on the same roads and metrics."""

from __future__ import annotations

import math
from pathlib import Path

from tracksusp.commands._common import (
    VALUES_HELP,
    add_command,
    add_design_argument,
    add_removed_flag,
    check_run_memory,
    json_document,
    load_design_arg,
    parse_values,
    print_json,
)
from tracksusp.commands.simulate import vehicle_wheel_radius
from tracksusp.errors import DesignError, check_positive
from tracksusp.fileio import atomic_path
from tracksusp.plots.active import (
    plot_pitch_acc_history,
    plot_pitch_acc_psd,
    plot_reductions,
    plot_ride_speeds,
)
from tracksusp.road import COMPARISON_DRIVE, ROAD_SPEC_HELP, parse_road
from tracksusp.study.active_speed import active_ride_speeds
from tracksusp.study.compare import comparison_table, pitch_acc_psd, run_comparison

EXAMPLES = (
    """  tracksusp compare                      the M113 with the default actuators and controllers
  tracksusp compare m113_active --quick   the active-suspension design, short drives
  tracksusp compare m113_active --json > table.json
  tracksusp compare m113_active --road class_c --road bump --controllers lqr,mpc
  tracksusp compare m113_active --road iso:D,seed=3 --speed-kmh 30 --quick
  tracksusp compare m113_active --speed-kmh 20,40 --figures figs/ --csv table.csv
  tracksusp compare m113_active --ride-speed D,E,F   ride-limited speed (6 W) per class

The table has one row per road, speed and controller (SI in --json and --csv; km/h and degrees
in the printed table). Reductions are against the passive vehicle on the same road and speed.
A road that is not one of the design's needs --speed-kmh.

"""
    + ROAD_SPEC_HELP
    + "\n"
    + VALUES_HELP
    + "\n"
)


def register(sub) -> None:
    p = add_command(
        sub,
        "compare",
        "active vs passive suspension: ride metrics for passive, skyhook, LQR, LQG, MPC",
        EXAMPLES,
        run,
    )
    add_design_argument(p)
    p.add_argument("--json", action="store_true", help="machine-readable output (one object)")
    p.add_argument("--quick", action="store_true", help="short drives (8 s)")
    p.add_argument(
        "--road",
        action="append",
        default=[],
        metavar="SPEC",
        help="a design road name or a road spec (see 'road specs' below); repeatable "
        "(default: the design's comparison roads)",
    )
    p.add_argument(
        "--speed-kmh",
        default=None,
        metavar="VALUES",
        help="speeds for every road (km/h): 'a,b,c' or 'start:stop[:count]'",
    )
    add_removed_flag(p, "--speeds-kmh", "--speed-kmh")
    add_removed_flag(p, "--roads", "--road NAME (repeat it for several roads)")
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


def _roads(specs, design, speeds, duration, quick):
    """The ``--road`` cases (:func:`tracksusp.road.parse_road`), None for the design's own.

    A random road is made long enough for the fastest drive (``duration``, else the
    comparison's steady drive, :data:`tracksusp.road.COMPARISON_DRIVE`)."""
    if not specs:
        return None
    vehicle, out = design.vehicle, []
    drive = duration or (COMPARISON_DRIVE.steady_quick if quick else COMPARISON_DRIVE.steady)
    for text in specs:
        case = parse_road(
            text,
            design_roads=design.roads,
            speed=None if speeds is None else float(max(speeds)),
            duration=drive,
            vehicle=vehicle,
            wheel_radius=vehicle_wheel_radius(vehicle),
        )
        if not case.speeds and speeds is None:
            raise DesignError("--speed-kmh", None, f"speeds (km/h) for the road {text!r}")
        out.append(case)
    return out


def _classes(text):
    """The ISO 8608 classes of ``--ride-speed`` (checked before anything is computed)."""
    if text is None:
        return None
    out = []
    for c in _names(text) or [""]:
        case = parse_road(c, flag="--ride-speed")
        if not case.is_spectral or ":" in c:
            raise DesignError("--ride-speed", text, "ISO 8608 class letters A..H, e.g. D,E,F")
        out.append(c.upper())
    return out


def run(args) -> int:
    speeds = None
    if args.speed_kmh is not None:
        speeds = parse_values(args.speed_kmh, "--speed-kmh") / 3.6
    duration = None
    if args.duration is not None:
        duration = check_positive("--duration", args.duration, "s")
    design = load_design_arg(args)
    if duration is not None:
        check_run_memory("--duration", duration, 2e-3, design.vehicle)
    classes = _classes(args.ride_speed)
    runs = run_comparison(
        design,
        roads=_roads(args.road, design, speeds, duration, args.quick),
        speeds=speeds,
        controllers=_names(args.controllers),
        model=args.model,
        wheels=args.wheels,
        duration=duration,
        quick=args.quick,
    )
    table = comparison_table(runs)
    ride = None
    if args.ride_speed:
        ctrl = [c for c in (_names(args.controllers) or ["lqr", "mpc"]) if c != "passive"]
        ride = active_ride_speeds(
            design,
            classes,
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
        extra = {}
        if ride is not None:
            extra["ride_speed"] = json_document("compare --ride-speed", design.name, ride)["rows"]
        print_json(json_document("compare", design.name, table, **extra))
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
