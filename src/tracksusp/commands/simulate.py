"""``tracksusp simulate``: drive a design over a road and summarise (or export) the run."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from tracksusp.commands._common import (
    add_command,
    add_design_argument,
    check_run_memory,
    figure_file,
    json_document,
    load_design_arg,
    parse_one,
    print_json,
)
from tracksusp.design import Design, as_design
from tracksusp.errors import check_finite, check_positive
from tracksusp.fileio import atomic_path
from tracksusp.plots.time import plot_trajectory
from tracksusp.road import ROAD_SPEC_HELP, RoadCase, parse_road
from tracksusp.sim import simulate
from tracksusp.sim.simulate import check_ground_contact

EXAMPLES = (
    """  tracksusp simulate --road sine:h=0.1,a=8 --speed-kmh 30 --duration 10
  tracksusp simulate --road iso:C --speed-kmh 54 --duration 60 --model nonlinear --json
  tracksusp simulate designs/m113_real.toml --road sine_8m --model nonlinear --plot run.png
  tracksusp simulate --road bump:h=0.15 --speed-kmh 20 --duration 5 --model nonlinear \\
      --wheels unsprung --csv bump.csv
  tracksusp simulate --road flat --phi0-deg 3 --duration 4 --model nonlinear
  tracksusp simulate --road crg:../shared/terrain/halfround_8in.crg --speed-kmh 10 --duration 20 \\
      --model nonlinear --wheels unsprung

A run whose hull pitches or rolls beyond ±45°, or whose road wheels all leave the ground for
longer than 0.2 s, is reported as a numerical failure (exit 3), not as numbers.

"""
    + ROAD_SPEC_HELP
)


def register(sub) -> None:
    p = add_command(
        sub,
        "simulate",
        "time simulation over a road (linear or nonlinear model): summary, CSV, plot",
        EXAMPLES,
        run,
    )
    add_design_argument(p)
    p.add_argument(
        "--road",
        default=None,
        metavar="SPEC",
        help="road: a design road name or a road spec (see 'road specs' below; default: the "
        "design's first road, else sine:h=0.1,a=8)",
    )
    p.add_argument(
        "--speed-kmh",
        default=None,
        metavar="V",
        help="speed in km/h, one value (default: the road case's first speed, else 20)",
    )
    p.add_argument("--duration", type=float, default=10.0, metavar="T", help="s (default 10)")
    p.add_argument(
        "--model", choices=("linear", "nonlinear"), default="linear", help="default linear"
    )
    p.add_argument("--wheels", choices=("rigid", "unsprung"), default="rigid", help="default rigid")
    p.add_argument("--roll", action="store_true", help="include roll (bounce, pitch, roll)")
    p.add_argument("--dt", type=float, default=1e-3, metavar="DT", help="output step, s")
    p.add_argument(
        "--phi0-deg", type=float, default=None, metavar="DEG", help="initial pitch (degrees)"
    )
    p.add_argument("--csv", metavar="FILE", default=None, help="write every signal as CSV")
    p.add_argument(
        "--plot",
        metavar="FILE",
        default=None,
        type=figure_file,
        help="write pitch/bounce/driver figure",
    )
    p.add_argument("--json", action="store_true", help="machine-readable summary")


#: Road-wheel radius (m) a ``bump:`` spec assumes when the vehicle has none: the M113's (Chrono).
#: Kept here until ``Vehicle.wheel_radius`` exists; then the vehicle's value is used.
_FALLBACK_WHEEL_RADIUS = 0.305


def vehicle_wheel_radius(vehicle) -> float:
    """The road-wheel radius (m) ``bump:`` specs use: ``vehicle.wheel_radius``, else the M113's."""
    return getattr(vehicle, "wheel_radius", None) or _FALLBACK_WHEEL_RADIUS


def road_case(spec: str | None, design, speed: float | None, duration: float) -> RoadCase:
    """The road case of ``--road`` (:func:`tracksusp.road.parse_road`), its speed resolved.

    ``design`` is a :class:`~tracksusp.design.Design` (or a bare Vehicle: no road cases).
    ``spec`` None: the design's first road case, else ``sine:h=0.1,a=8``. ``speed`` (m/s) None:
    a design road case's first speed, else 20 km/h. The returned case has one speed.
    """
    design: Design = as_design(design)
    vehicle, cases = design.vehicle, design.roads
    if spec is None:
        spec = next(iter(cases)) if cases else "sine:h=0.1,a=8"
    if speed is None and spec.strip() not in cases:
        speed = 20 / 3.6
    case = parse_road(
        spec,
        design_roads=cases,
        speed=speed,
        duration=duration,
        vehicle=vehicle,
        wheel_radius=vehicle_wheel_radius(vehicle),
    )
    if not case.speeds:
        case = dataclasses.replace(case, speeds=(20 / 3.6,))
    return case


def summary(traj) -> dict:
    """The numbers ``tracksusp simulate`` prints (SI, plus degrees where named)."""
    deg = 180 / math.pi
    out = {
        "model": traj.meta["model"],
        "speed_kmh": traj.meta["speed_kmh"],
        "duration_s": traj.meta["duration"],
        "road": traj.meta.get("road"),
        "pitch_rms_deg": deg * float(np.sqrt(np.mean(traj["pitch"] ** 2))),
        "pitch_peak_deg": deg * float(np.max(np.abs(traj["pitch"]))),
        "bounce_rms_m": float(np.sqrt(np.mean(traj["bounce"] ** 2))),
        "bounce_peak_m": float(np.max(np.abs(traj["bounce"]))),
    }
    if "acc_driver" in traj:
        a = traj["acc_driver"]
        out["acc_driver_rms"] = float(np.sqrt(np.mean(a**2)))
        out["acc_driver_peak"] = float(np.max(np.abs(a)))
    lift = traj.names_like("lift_off")
    if lift:
        out["liftoff_fraction"] = float(np.mean(traj.stack("lift_off") > 0.5))
    if traj.names_like("bump_stop"):
        out["bumpstop_fraction"] = float(np.mean(np.abs(traj.stack("bump_stop")) > 0.5))
    d = traj.stack("defl")
    out["defl_peak_compression_m"] = float(max(0.0, -d.min()))
    out["defl_peak_extension_m"] = float(max(0.0, d.max()))
    out["wall_time_s"] = traj.meta.get("wall_time")
    out["real_time_factor"] = traj.meta.get("real_time_factor")
    out["integration_step_s"] = traj.meta.get("step")
    return out


def run(args) -> int:
    duration = check_positive("--duration", args.duration, "s")
    dt = check_positive("--dt", args.dt, "s")
    speed = None if args.speed_kmh is None else parse_one(args.speed_kmh, "--speed-kmh") / 3.6
    if args.phi0_deg is not None:
        check_finite("--phi0-deg", args.phi0_deg, "degrees")
    design = load_design_arg(args)
    vehicle = design.vehicle
    check_run_memory("--duration", duration, dt, vehicle)
    case = road_case(args.road, design, speed, duration)
    road, speed, name = case.road, case.speeds[0], case.name
    dofs = ("bounce", "pitch", "roll") if args.roll else ("bounce", "pitch")
    traj = simulate(
        vehicle,
        road,
        speed,
        duration,
        args.model,
        dofs=dofs,
        wheels=args.wheels,
        dt=dt,
        phi0=None if args.phi0_deg is None else math.radians(args.phi0_deg),
    )
    check_ground_contact(traj)
    traj.meta["road"] = name
    if args.csv:
        traj.to_csv(args.csv)
    if args.plot:
        fig = plot_trajectory(traj)
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=120)
    data = summary(traj)
    if args.json:
        extra = {k: v for k, v in (("csv", args.csv), ("plot", args.plot)) if v}
        print_json(json_document("simulate", design.name, [data], **extra))
        return 0
    print(
        f"{vehicle.name}: {data['model']} model, {data['speed_kmh']:.1f} km/h, {name}, "
        f"{data['duration_s']:g} s"
    )
    print(f"  pitch  r.m.s. {data['pitch_rms_deg']:.3f}°, peak {data['pitch_peak_deg']:.3f}°")
    print(
        f"  bounce r.m.s. {1e3 * data['bounce_rms_m']:.2f} mm, peak {1e3 * data['bounce_peak_m']:.2f} mm"
    )
    if "acc_driver_rms" in data:
        print(
            f"  driver acceleration r.m.s. {data['acc_driver_rms']:.3f} m/s², "
            f"peak {data['acc_driver_peak']:.3f} m/s²"
        )
    print(
        f"  deflection peaks: compression {1e3 * data['defl_peak_compression_m']:.1f} mm, "
        f"extension {1e3 * data['defl_peak_extension_m']:.1f} mm"
    )
    if "liftoff_fraction" in data:
        line = f"  wheel off the ground {100 * data['liftoff_fraction']:.2f} % of station-time"
        if "bumpstop_fraction" in data:
            line += f", on a stop {100 * data['bumpstop_fraction']:.2f} %"
        print(line)
    print(
        f"  wall time {data['wall_time_s']:.3f} s (real-time factor {data['real_time_factor']:.0f})"
    )
    if args.csv:
        print(f"  wrote {args.csv}")
    if args.plot:
        print(f"  wrote {args.plot}")
    return 0
