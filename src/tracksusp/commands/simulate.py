"""``tracksusp simulate``: drive a design over a road and summarise (or export) the run."""

from __future__ import annotations

import math

import numpy as np

from tracksusp.commands._common import add_command, add_design_argument, load_vehicle, print_json
from tracksusp.errors import DesignError, check_positive
from tracksusp.fileio import atomic_path

EXAMPLES = """  tracksusp simulate --road sine:h=0.1,a=8 --speed-kmh 30 --duration 10
  tracksusp simulate --road iso:C --speed-kmh 54 --duration 60 --model nonlinear --json
  tracksusp simulate designs/m113_real.toml --road sine_8m --model nonlinear --plot run.png
  tracksusp simulate --road bump:r=0.15 --speed-kmh 20 --duration 5 --model nonlinear \\
      --wheels unsprung --csv bump.csv
  tracksusp simulate --road flat --phi0-deg 3 --duration 4 --model nonlinear

road specs: a [roads.NAME] table of the design; sine:h=H,a=A (full height, wavelength, m);
iso:CLASS[,length=L,seed=S] (ISO 8608 class A..H; length defaults to the drive);
bump:r=R[,x=X,wheel=RW] (half-round of radius R at X m, default 10; path of a wheel of radius RW,
default 0.305); flat.
"""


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
        help="road: a design road name or sine:/iso:/bump:/flat (default: the design's first "
        "road, else sine:h=0.1,a=8)",
    )
    p.add_argument(
        "--speed-kmh",
        type=float,
        default=None,
        metavar="V",
        help="speed in km/h (default: the road case's first speed, else 20)",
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
    p.add_argument("--plot", metavar="FILE", default=None, help="write pitch/bounce/driver figure")
    p.add_argument("--json", action="store_true", help="machine-readable summary")


def _kv(text: str, spec: str) -> dict[str, float]:
    out = {}
    if not text:
        return out
    for part in text.split(","):
        if "=" not in part:
            raise DesignError("--road", spec, "key=value pairs after the road type")
        k, v = part.split("=", 1)
        try:
            out[k.strip()] = float(v)
        except ValueError:
            raise DesignError("--road", spec, f"a number for {k.strip()!r}") from None
    return out


def parse_road(spec: str | None, vehicle, speed: float | None, duration: float):
    """Turn a road spec into ``(road, speed_m_s, name)``.

    ``speed`` (m/s) may be None: a design road case then supplies its first speed (else
    20 km/h).
    """
    from tracksusp import road as R

    cases = vehicle.extras.get("roads") or {}
    if spec is None:
        spec = next(iter(cases)) if cases else "sine:h=0.1,a=8"
    if spec in cases:
        case = cases[spec]
        if speed is None:
            speed = case.speeds[0] if case.speeds else 20 / 3.6
        return case.road, speed, spec
    if speed is None:
        speed = 20 / 3.6
    kind, _, rest = spec.partition(":")
    kind = kind.strip().lower()
    if kind == "flat":
        return R.Flat(), speed, "flat"
    if kind == "sine":
        a = _kv(rest, spec)
        if "h" not in a or "a" not in a:
            raise DesignError("--road", spec, "sine:h=H,a=A (full height and wavelength, m)")
        return R.SineRoad(a["h"], a["a"]), speed, spec
    if kind == "iso":
        cls, _, more = rest.partition(",")
        a = _kv(more, spec)
        span = float(np.ptp(vehicle.x))
        length = a.get("length", math.ceil(speed * duration + span + 10.0))
        seed = int(a.get("seed", 1))
        return R.Iso8608Road(cls.strip().upper() or "C", length, seed=seed), speed, spec
    if kind == "bump":
        a = _kv(rest, spec)
        if "r" not in a:
            raise DesignError("--road", spec, "bump:r=R[,x=X,wheel=RW] (m)")
        road = R.HalfRound(a["r"], a.get("x", 10.0), wheel_radius=a.get("wheel", 0.305))
        return road, speed, spec
    raise DesignError(
        "--road",
        spec,
        "a design road name ("
        + (", ".join(cases) or "none in this design")
        + ") or sine:h=..,a=.. / iso:C / bump:r=.. / flat",
    )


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
    vehicle = load_vehicle(args)
    duration = check_positive("--duration", args.duration, "s")
    speed = None if args.speed_kmh is None else check_positive("--speed-kmh", args.speed_kmh) / 3.6
    road, speed, name = parse_road(args.road, vehicle, speed, duration)
    from tracksusp.sim import simulate

    dofs = ("bounce", "pitch", "roll") if args.roll else ("bounce", "pitch")
    traj = simulate(
        vehicle,
        road,
        speed,
        duration,
        args.model,
        dofs=dofs,
        wheels=args.wheels,
        dt=args.dt,
        phi0=None if args.phi0_deg is None else math.radians(args.phi0_deg),
    )
    traj.meta["road"] = name
    if args.csv:
        traj.to_csv(args.csv)
    if args.plot:
        from tracksusp.plots.time import plot_trajectory

        fig = plot_trajectory(traj)
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=120)
    data = summary(traj)
    if args.json:
        print_json(data)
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
