"""``tracksusp nrmm``: the NRMM ride (6 W) and shock (2.5 g) limited speeds on measured terrain."""

from __future__ import annotations

import math
from pathlib import Path

from tracksusp.commands._common import (
    add_command,
    add_design_argument,
    figure_file,
    json_document,
    load_vehicle,
    print_json,
)
from tracksusp.errors import DesignError
from tracksusp.fileio import atomic_path
from tracksusp.plots.nrmm import plot_nrmm
from tracksusp.study import write_csv
from tracksusp.study.nrmm import RIDE_LIMIT_W, SHOCK_LIMIT_G, nrmm

EXAMPLES = """  tracksusp nrmm                          the bundled M113 on the bundled KRC courses
  tracksusp nrmm marder --plot nrmm.png --csv out/
  tracksusp nrmm m113 --json --tol-kmh 1 --workers 2
  tracksusp nrmm m113 --terrain ../shared/terrain --rigid
"""


def register(sub) -> None:
    p = add_command(
        sub,
        "nrmm",
        "NRMM ride- and shock-limited speeds: 6 W on the KRC RMS courses, 2.5 g over half-rounds",
        EXAMPLES,
        run,
    )
    add_design_argument(p)
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument(
        "--csv",
        default=None,
        metavar="DIR|FILE",
        help="write the tables: FILE.csv (one table) or a folder (nrmm_ride.csv, nrmm_shock.csv)",
    )
    p.add_argument(
        "--plot", default=None, metavar="FILE", type=figure_file, help="the two NRMM charts"
    )
    p.add_argument(
        "--terrain",
        default=None,
        metavar="DIR",
        help="folder of OpenCRG courses (default: the files shipped with tracksusp)",
    )
    p.add_argument(
        "--tol-kmh", type=float, default=0.25, help="speed tolerance (km/h, default 0.25)"
    )
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: all)")
    p.add_argument(
        "--rigid", action="store_true", help="rigid road wheels (default: unsprung when the "
        "design has road-wheel masses and contact stiffness)"
    )  # fmt: skip


def _speed_text(row) -> str:
    if row["status"] == "found":
        return f"{row['speed_kmh']:.1f}"
    if row["status"] == "not_reached":
        return f"> {row['speed_max_kmh']:g}"
    return f"< {row['speed_min_kmh']:g}"


def _write_csv(result, target: str) -> None:
    path = Path(target)
    if path.suffix.lower() == ".csv":
        write_csv(result.frame(), path)
        return
    path.mkdir(parents=True, exist_ok=True)
    write_csv(result.ride, path / "nrmm_ride.csv")
    write_csv(result.shock, path / "nrmm_shock.csv")


def run(args) -> int:
    if not (math.isfinite(args.tol_kmh) and args.tol_kmh > 0):
        raise DesignError("--tol-kmh", args.tol_kmh, "a positive speed tolerance (km/h)")
    if args.workers is not None and args.workers < 1:
        raise DesignError("--workers", args.workers, "a positive number of worker processes")
    if args.terrain is not None and not Path(args.terrain).is_dir():
        raise DesignError("--terrain", args.terrain, "an existing folder of OpenCRG (.crg) files")
    vehicle = load_vehicle(args)
    result = nrmm(
        vehicle,
        args.terrain,
        tol_kmh=args.tol_kmh,
        wheels="rigid" if args.rigid else None,
        workers=args.workers,
    )
    if args.csv:
        _write_csv(result, args.csv)
    if args.plot:
        fig = plot_nrmm(result)
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=120)
    if args.json:
        data = result.to_dict()
        rows = [{"test": "ride", **r} for r in data.pop("ride")]
        rows += [{"test": "shock", **r} for r in data.pop("shock")]
        data.pop("vehicle", None)
        print_json(json_document("nrmm", result.vehicle, rows, **data))
        return 0
    lo, hi = result.speed_range_kmh
    print(f"{result.vehicle}: NRMM tests ({result.model})")
    print(f"speeds searched {lo:g}-{hi:g} km/h to {result.tol_kmh:g} km/h")
    print()
    print(f"ride-limited speed: {RIDE_LIMIT_W:g} W absorbed power at the driver")
    print(f"{'course':<28} {'RMS (in)':>8} {'RMS (mm)':>9} {'speed (km/h)':>13} {'power (W)':>10}")
    for _, r in result.ride.iterrows():
        print(f"{r['course']:<28} {r['rms_in']:>8.2f} {r['rms_mm']:>9.1f} "
              f"{_speed_text(r):>13} {r['power_w']:>10.2f}")  # fmt: skip
    print()
    print(f"shock-limited speed: {SHOCK_LIMIT_G:g} g peak driver acceleration (30 Hz low-pass)")
    print(f"{'course':<28} {'H (in)':>8} {'H (mm)':>9} {'speed (km/h)':>13} {'peak (g)':>10}")
    for _, r in result.shock.iterrows():
        print(f"{r['course']:<28} {r['height_in']:>8.1f} {r['height_mm']:>9.0f} "
              f"{_speed_text(r):>13} {r['peak_g']:>10.2f}")  # fmt: skip
    print()
    print(f"'> {hi:g}': limit not reached in the searched range; "
          f"'< {lo:g}': exceeded already at {lo:g} km/h")  # fmt: skip
    return 0
