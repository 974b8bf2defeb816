"""``tracksusp sweep``: a parameter sweep to CSV (serial, process pool or Dask), written as it goes."""

from __future__ import annotations

import dataclasses
import re
import sys

from tracksusp.commands._common import (
    VALUES_HELP,
    add_command,
    add_design_argument,
    check_run_memory,
    figure_file,
    json_document,
    load_design_arg,
    parse_values,
    print_json,
)
from tracksusp.commands.simulate import vehicle_wheel_radius
from tracksusp.design import Design
from tracksusp.errors import DesignError, NumericalError, check_memory
from tracksusp.fileio import atomic_path
from tracksusp.plots.study import plot_sweep
from tracksusp.road import ROAD_SPEC_HELP, parse_road
from tracksusp.study import SweepInterrupted, evaluate_case, sweep, sweep_cases
from tracksusp.study.cases import select_metrics
from tracksusp.study.parameters import parameter

EXAMPLES = (
    """  tracksusp sweep --param stiffness_scale=0.5:1.5:11 --speed-kmh 10:60:11 --road C -o results.csv
  tracksusp sweep --param damping=5e3:40e3:8 --road sine:h=0.05,a=5 --speed-kmh 5:70:27 \\
      --metrics pitch_amp,stroke_use -o damping.csv --plot damping.png
  tracksusp sweep --param road_class=B,C,D --speed-kmh 20,40 --domain time --duration 30 \\
      --model nonlinear --workers 2 -o time.csv
  tracksusp sweep --param damper_stations=1+2+5,1+2+4+5,1+2+3+4+5 --road D --speed-kmh 30 -o d.csv
  tracksusp sweep ... --dask tcp://scheduler:8786     (run the cases on a Dask cluster)
  tracksusp sweep ... -o results.csv --resume         (after an interruption: finish the rest)

"""
    + ROAD_SPEC_HELP
    + "  (random roads are drawn per case: no seed=/length= here)\n\n"
    + VALUES_HELP
    + "\n"
)


def register(sub) -> None:
    p = add_command(
        sub, "sweep", "sweep design/road parameters and speeds; one CSV row per case", EXAMPLES, run
    )
    add_design_argument(p)
    p.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=VALUES",
        help="a parameter and its values: 'a:b:n' (n points), 'a,b,c' or 'a'; repeat to cross "
        "several (names: stiffness_scale, damping, damping_scale, compression, rebound, "
        "damper_stations, sprung_mass, pitch_inertia, mass_scale, jounce_travel, road_height, "
        "road_amplitude, wavelength, road_class, gd_n0, ...)",
    )
    p.add_argument(
        "--speed-kmh", default=None, metavar="VALUES", help="speeds in km/h ('10:60:11', '20,40')"
    )
    p.add_argument(
        "--road",
        action="append",
        default=[],
        metavar="SPEC",
        help="a design road name or a road spec (see 'road specs' below: C, iso:C, "
        "sine:h=0.05,a=5, bump:h=0.15, csv:PATH, flat); repeatable",
    )
    p.add_argument(
        "--metrics",
        default=None,
        help="comma-separated metric names or globs (default: all); a name or glob that "
        "matches no metric of the sweep is refused, listing the valid ones",
    )
    p.add_argument("--domain", choices=("frequency", "time"), default="frequency")
    p.add_argument(
        "--model", choices=("linear", "nonlinear"), default="linear", help="time-domain model"
    )
    p.add_argument("--duration", type=float, default=30.0, help="time-domain drive (s)")
    p.add_argument(
        "--settle", type=float, default=5.0, help="time-domain start transient left out (s)"
    )
    p.add_argument("--seed", type=int, default=0, help="base seed of the random roads")
    p.add_argument(
        "--seed-by", choices=("road", "case"), default="road", help="what a case's seed depends on"
    )
    p.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="CSV",
        help="results file (written as the sweep runs)",
    )
    p.add_argument(
        "--resume", action="store_true", help="keep the finished rows of --output, run the rest"
    )
    p.add_argument(
        "--plot",
        default=None,
        metavar="FILE",
        type=figure_file,
        help="also draw the first metric against speed (or the first parameter)",
    )
    ex = p.add_mutually_exclusive_group()
    ex.add_argument(
        "--workers",
        type=int,
        default=None,
        help="worker processes (default: all cores; 1 = serial)",
    )
    ex.add_argument(
        "--dask", default=None, metavar="ADDRESS", help="Dask scheduler address (tcp://host:8786)"
    )
    p.add_argument(
        "--progress", action="store_true", default=None, help="force the progress bar on"
    )
    p.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar")
    p.add_argument("--json", action="store_true", help="print the rows as JSON records")


def _parse_param(text: str, modifiers=None):
    if "=" not in text:
        raise DesignError("--param", text, "NAME=VALUES, e.g. stiffness_scale=0.5:1.5:11")
    name, spec = (s.strip() for s in text.split("=", 1))
    p = parameter(name, modifiers)
    if p.kind == "run":
        raise DesignError("--param", name, "a design or road parameter (speeds go in --speed-kmh)")
    if not spec:
        raise DesignError(f"--param {name}", spec, "one or more values")
    if p.numeric:
        return name, [float(v) for v in parse_values(spec, f"--param {name}", positive=False)]
    return name, [v.strip() for v in spec.split(",") if v.strip()]


_REALISATION_KEYS = re.compile(r"(^|[,:])\s*(seed|length)\s*=")


def _parse_road(text, design: Design):
    """``(name, RoadCase)`` of one ``--road`` (the one grammar, :func:`tracksusp.road.parse_road`)."""
    if not isinstance(text, str):  # a road object from the design's [study] table
        return str(getattr(text, "name", text)), text
    vehicle, design_roads = design.vehicle, design.roads
    case = parse_road(
        text,
        design_roads=design_roads,
        vehicle=vehicle,
        wheel_radius=vehicle_wheel_radius(vehicle),
    )
    if case.is_spectral and text.strip() not in design_roads and _REALISATION_KEYS.search(text):
        raise DesignError(
            "--road",
            text,
            "no seed=/length= in a sweep: its random roads are drawn per case "
            "(--seed, --seed-by, --duration)",
        )
    return case.name, case


def _workers(args):
    if args.dask:
        return {"client": args.dask}
    if args.workers is not None:
        if args.workers < 1:
            raise DesignError("--workers", args.workers, "a positive number of processes")
        return (
            {"executor": "serial"}
            if args.workers == 1
            else {"executor": "process", "workers": args.workers}
        )
    return {}


def run(args) -> int:
    design = load_design_arg(args)
    vehicle = design.vehicle
    settings = design.study
    params = dict(settings.get("params", {}))
    for text in args.param:
        name, values = _parse_param(text)
        params[name] = values
    if args.speed_kmh is not None:
        speeds = parse_values(args.speed_kmh, "--speed-kmh") / 3.6
    elif "speeds" in settings:
        speeds = settings["speeds"]
    else:
        raise DesignError(
            "--speed-kmh", None, "speeds in km/h, e.g. 10:60:11 (or study.speed_kmh in the design)"
        )
    road_args = args.road or settings.get("roads", [])
    roads = dict(_parse_road(r, design) for r in road_args) or None
    if args.domain == "frequency":
        for name, case in (roads or {}).items():
            if hasattr(case, "is_sine") and not (case.is_sine or case.is_spectral):
                raise DesignError(
                    "--road", name, "a sine or ISO 8608 road with --domain frequency "
                    "(obstacles and measured roads need --domain time)",
                )  # fmt: skip
    metrics = (
        [m.strip() for m in args.metrics.split(",") if m.strip()]
        if args.metrics
        else settings.get("metrics")
    )
    _check_size(params, speeds, roads, args, vehicle)
    progress = "auto" if args.progress is None else args.progress
    try:
        if metrics:
            _check_metrics(design, params, speeds, roads, metrics, args)
        df = sweep(
            vehicle,
            params,
            speeds=speeds,
            roads=roads,
            metrics=metrics,
            domain=args.domain,
            model=args.model,
            duration=args.duration,
            settle=args.settle,
            seed=args.seed,
            seed_by=args.seed_by,
            out=args.output,
            resume=args.resume,
            progress=progress,
            **_workers(args),
        )
    except DesignError as exc:  # the library names its arguments; say which flag
        flag = _FLAGS.get(exc.field)
        if flag is None:
            raise
        raise DesignError(flag, exc.value, exc.expected) from None
    except SweepInterrupted as exc:
        sys.stderr.write(
            f"tracksusp sweep: interrupted: {len(exc.results)} of {exc.total} cases kept in "
            f"{args.output}; run again with --resume to finish\n"
        )
        return 130
    if args.plot:
        _plot(df, params, metrics, args.plot)
    n_err = int(df["error"].notna().sum()) if "error" in df else 0
    if args.json:
        print_json(
            json_document("sweep", design.name, df, output=str(args.output), failed_cases=n_err)
        )
    else:
        print(
            f"{len(df)} cases -> {args.output}"
            + (f" ({n_err} failed: see the 'error' column)" if n_err else "")
        )
        shown = [c for c in df.columns if c not in ("key", "seed")]
        print(df[shown].head(20).to_string(index=False, max_colwidth=30))
        if len(df) > 20:
            print(f"... {len(df) - 20} more rows in {args.output}")
    return 0


#: Flags of the sweep() arguments a DesignError may name.
_FLAGS = {
    "duration": "--duration",
    "settle": "--settle",
    "seed": "--seed",
    "metrics": "--metrics",
    "out": "--output",
    "domain": "--domain",
    "model": "--model",
}

#: Memory (bytes) one sweep case holds while the sweep runs: its values, its row of metrics
#: (~40 numbers per station) and its bookkeeping, generously.
_CASE_BYTES = 16_384

#: Output step (s) of a time-domain sweep case (:func:`tracksusp.sim.simulate`'s default).
_SWEEP_DT = 1e-3


def _check_size(params, speeds, roads, args, vehicle) -> None:
    """Refuse, from the axis lengths and before any case is built, a sweep whose cases or whose
    time-domain drives would not fit in memory."""
    n = len(speeds) * max(1, len(roads or {}))
    for values in params.values():
        n *= max(1, len(values))
    flag = "--param x --speed-kmh x --road"
    check_memory(flag, f"{n:,} cases", float(n) * _CASE_BYTES, f"{n:,} cases x {_CASE_BYTES} bytes")
    if args.domain == "time":
        check_run_memory("--duration", args.duration, _SWEEP_DT, vehicle)


def _check_metrics(design, params, speeds, roads, metrics, args) -> None:
    """Refuse ``--metrics`` names or globs that match none of the sweep's metrics, listing the
    valid names: they are those of the first case, computed here (frequency domain: at once;
    time domain: a drive of at most 2 s, sine amplitudes over two periods)."""
    ctx, cases = sweep_cases(
        design, params, speeds=speeds, roads=roads, domain=args.domain, model=args.model,
        duration=args.duration, settle=args.settle, seed=args.seed, seed_by=args.seed_by,
    )  # fmt: skip
    first = cases[0]
    if args.domain == "time":
        road = ctx.roads.get(first.values.get("road")) if ctx.roads else None
        period = (
            road.wavelength / first.values["speed"] if road is not None and road.is_sine else 0.0
        )
        probe = min(ctx.duration, max(2.0, 2.5 * period))
        ctx = dataclasses.replace(ctx, duration=probe, settle=min(ctx.settle, 0.2 * probe))
    try:
        names = [k for k in evaluate_case(ctx, first) if k != "error"]
    except NumericalError:
        return  # the first case fails: the sweep records it; nothing to check against
    bad = [m for m in metrics if not select_metrics(dict.fromkeys(names), [m])]
    if bad:
        raise DesignError(
            "--metrics", ",".join(bad), "metric names or globs of this sweep: " + ", ".join(names)
        )


def _plot(df, params, metrics, path):
    skip = {"case", "road", "controller", "speed", "speed_kmh", "seed", "key", "error", *params}
    metric_cols = [c for c in df.columns if c not in skip and df[c].dtype.kind in "fi"]
    if not metric_cols:
        raise DesignError("--plot", path, "a sweep with numeric metrics to draw")
    y = metric_cols[0]
    names = list(params)
    if df["speed"].nunique() > 1:
        x, hue = (
            "speed",
            (
                names[0]
                if names
                else ("road" if "road" in df and df["road"].nunique() > 1 else None)
            ),
        )
    elif names:
        x, hue = names[0], (names[1] if len(names) > 1 else None)
    else:
        x, hue = "speed", None
    sub = df
    for c in [*names, "road"]:  # hold the other axes at their first value
        if c in sub and c not in (x, hue) and sub[c].nunique() > 1:
            sub = sub[sub[c] == sub[c].iloc[0]]
    fig = plot_sweep(sub, x, y, hue)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120)
