"""``tracksusp robustness``: every controller over load cases and imperfect sensors, preview
and actuators (:mod:`tracksusp.study.robustness`)."""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from pathlib import Path

from tracksusp.commands._common import (
    add_command,
    add_design_argument,
    add_removed_flag,
    figure_file,
    json_document,
    load_design_arg,
    parse_range,
    print_json,
    unit_keys,
)
from tracksusp.errors import DesignError
from tracksusp.fileio import atomic_path
from tracksusp.plots.robustness import plot_axis_effects, plot_worst_case
from tracksusp.study.robustness import (
    QUICK_GRID,
    RobustnessGrid,
    axis_effects,
    robustness_table,
    worst_case,
)

EXAMPLES = """  tracksusp robustness m113_active --quick              the report's grid (about 100 runs)
  tracksusp robustness m113_active --csv robust.csv      the full grid, one row per run
  tracksusp robustness m113_active --controllers lqr,mpc --speed-kmh 20,40 --json
  tracksusp robustness m113_active --quick --plot robust.png   (and robust_axes.png)

Axes: load cases (nominal and the design's [[load_cases]]) x roads x speeds x actuator
bandwidth x sensor noise and bias x preview height noise and distance error x one failed
actuator (none, zero, stuck). Ratios are against the same controller's nominal run on the same
road and speed. SI units in --csv and --json.
"""


def register(sub) -> None:
    p = add_command(
        sub,
        "robustness",
        "robustness study: controllers over load cases, sensor/preview errors, actuator failure",
        EXAMPLES,
        run,
    )
    add_design_argument(p)
    p.add_argument("--quick", action="store_true", help="the report's small grid, 6 s drives")
    p.add_argument("--json", action="store_true", help="print rows and worst cases as JSON")
    p.add_argument("--csv", default=None, metavar="FILE", help="write the table (one row per run)")
    p.add_argument(
        "--plot",
        default=None,
        metavar="FILE",
        type=figure_file,
        help="worst case per controller (and FILE_axes: the worst ratio per axis level)",
    )
    p.add_argument(
        "--controllers", default=None, metavar="NAMES", help="controllers of the design, a,b,c"
    )
    p.add_argument(
        "--road",
        action="append",
        default=[],
        metavar="NAME",
        help="a road case of the design; repeatable (default: the comparison's roads)",
    )
    add_removed_flag(p, "--roads", "--road NAME (repeat it for several roads)")
    p.add_argument(
        "--speed-kmh", default=None, metavar="V", help="speeds for every road (km/h): a,b,c"
    )
    p.add_argument(
        "--load-cases", default=None, metavar="NAMES", help="load cases of the design (all)"
    )
    p.add_argument("--model", choices=("nonlinear", "linear"), default="nonlinear")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: all)")


def _names(text):
    return None if text is None else tuple(s.strip() for s in text.split(",") if s.strip())


class _Progress:
    """One line on stderr every few seconds (long grids)."""

    def __init__(self):
        self.last = time.monotonic()

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        if now - self.last > 5.0 or done == total:
            self.last = now
            sys.stderr.write(f"robustness: {done}/{total} runs\n")


def run(args) -> int:
    design = load_design_arg(args)
    grid = QUICK_GRID if args.quick else RobustnessGrid()
    changes = {}
    if args.speed_kmh is not None:
        changes["speeds"] = tuple(
            float(v) for v in parse_range(args.speed_kmh, "--speed-kmh") / 3.6
        )
    if args.road:
        unknown = [r for r in args.road if r not in design.roads]
        if unknown:
            raise DesignError(
                "--road", unknown[0], "a road of the design: " + ", ".join(design.roads)
            )
        changes["roads"] = tuple(dict.fromkeys(args.road))
    if args.load_cases is not None:
        changes["load_cases"] = _names(args.load_cases)
    if changes:
        grid = dataclasses.replace(grid, **changes)
    if args.workers is not None and args.workers < 1:
        raise DesignError("--workers", args.workers, "a positive number of worker processes")
    controllers = _names(args.controllers)
    table = robustness_table(
        design,
        grid,
        controllers,
        model=args.model,
        executor="serial" if args.workers == 1 else "process",
        workers=args.workers,
        progress=_Progress(),
    )
    worst = worst_case(table, "pitch_acc_ratio")
    if args.csv:
        with atomic_path(args.csv) as tmp:
            table.to_csv(tmp, index=False)
    if args.plot:
        path = Path(args.plot)
        with atomic_path(path) as tmp:
            plot_worst_case(worst).savefig(tmp, dpi=110, format=path.suffix[1:])
        effects = axis_effects(table, "pitch_acc_ratio")
        if len(effects):
            axes_path = path.with_name(f"{path.stem}_axes{path.suffix}")
            with atomic_path(axes_path) as tmp:
                plot_axis_effects(effects).savefig(tmp, dpi=110, format=path.suffix[1:])
    if args.json:
        print_json(
            json_document(
                "robustness",
                design.name,
                table,
                worst_case=[unit_keys(r) for r in worst.to_dict(orient="records")],
            )
        )
        return 0
    _print(design.name, table, worst)
    return 0


def _print(name, table, worst) -> None:
    print(f"design: {name}   {len(table)} runs; ratios against each controller's nominal run")
    head = (
        f"{'controller':<15s}{'nominal':>9s}{'worst':>8s}{'(value)':>9s}  {'failed':>6s} "
        f"{'unstable':>8s}  worst case"
    )
    print(head)
    print("-" * len(head))
    for _, r in worst.iterrows():
        parts = [f"{a}={r[a]}" for a in ("load_case", "failure") if r[a] not in ("nominal", "none")]
        for a in ("sensor_noise", "sensor_bias", "preview_height_noise", "preview_distance_error"):
            if isinstance(r[a], float) and r[a] != 0.0:
                parts.append(f"{a}={r[a]:g}")
        if isinstance(r["bandwidth_hz"], float) and not math.isnan(r["bandwidth_hz"]):
            parts.append(f"bandwidth_hz={r['bandwidth_hz']:g}")
        if r["speed"] is not None:
            parts.append(f"{r['road']} {3.6 * r['speed']:.0f} km/h")
        print(
            f"{r['controller'][:14]:<15s}{r['nominal']:9.3f}{r['worst']:8.2f}"
            f"{r['worst_value']:9.3f}  "
            f"{r['failed_runs']:6d} {r['unstable_loops']:8d}  " + ", ".join(parts)
        )
    print("nominal: pitch acc. r.m.s. (rad/s²) of the nominal run; worst: largest ratio to it")
    print("(value: the pitch acc. r.m.s. of that run);")
    print("failed: runs that diverged or pitched beyond 45°; unstable: linear loops Φ − ΓK")
    print("(LQR/MPC) with a pole outside the unit circle.")
