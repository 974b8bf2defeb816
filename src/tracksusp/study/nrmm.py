"""The NRMM ride and shock tests of a tracked vehicle on measured terrain.

The two classic tests of the NATO Reference Mobility Model for tracked vehicles, on the
OpenCRG courses of ``../shared/terrain`` (Keweenaw Research Center ride courses and
half-round obstacles, from Project Chrono):

* **ride-limited speed**: on each RMS course, the lowest speed at which the driver's
  absorbed power over the undulated section (u = 100 m to 404.8 m) reaches 6 W; charted
  against the course's RMS roughness;
* **shock-limited speed**: over each half-round, the lowest speed at which the driver's peak
  vertical acceleration, low-passed at 30 Hz, reaches 2.5 g; charted against the obstacle
  height.

Both are :func:`tracksusp.study.limits.first_crossing` of a simulated metric against speed
(the one definition of a limiting speed), searched to ``tol`` (0.25 km/h by default). The
drives use the full model ladder the design has data for: the nonlinear model with the road
wheels on the course's wheel envelope (:func:`tracksusp.road.envelope.wheel_envelope`), the
track when the design has one, and, when the
design has road-wheel masses, unsprung wheels.

A drive starts with the front road wheel ``LEAD_IN`` m before the section (obstacle) on the
flat lead-in, so the start transient is over before the metric is taken.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib.resources
import math
import os
import re
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.signal import butter, sosfilt

from tracksusp.design import as_design
from tracksusp.errors import AttitudeError, DesignError, check_positive
from tracksusp.metrics import absorbed_power
from tracksusp.road.crg import CrgRoad
from tracksusp.sim import simulate as _simulate
from tracksusp.study.executors import process_pool, resolve_executor, run_map, stop_pool
from tracksusp.study.limits import SpeedLimit, crossing_grid, first_crossing
from tracksusp.vehicle import GRAVITY, Vehicle

__all__ = [
    "RIDE_LIMIT_W",
    "SHOCK_LIMIT_G",
    "SHOCK_FILTER_HZ",
    "NrmmCourse",
    "NrmmResult",
    "RIDE_COLUMNS",
    "SHOCK_COLUMNS",
    "terrain_courses",
    "default_terrain_folder",
    "ride_course_power",
    "obstacle_shock",
    "nrmm",
    "nrmm_searches",
    "SCHEDULES",
]

#: The NRMM ride limit: 6 W absorbed power at the driver.
RIDE_LIMIT_W = 6.0
#: The NRMM shock limit: 2.5 g peak vertical acceleration at the driver.
SHOCK_LIMIT_G = 2.5
#: Low-pass corner applied to the driver's acceleration before the shock peak (Hz).
SHOCK_FILTER_HZ = 30.0
#: The undulated section of the KRC ride courses (m of the reference line).
RIDE_SECTION = (100.0, 404.8)
#: Flat road ahead of the front wheel at the start of a drive (m).
LEAD_IN = 5.0
INCH = 0.0254


@dataclass(frozen=True)
class NrmmCourse:
    """One course of the NRMM tests.

    Attributes
    ----------
    name : str
        File stem (``detrended_rms_course_2in``, ``halfround_8in``).
    kind : {"ride", "shock"}
    path : pathlib.Path
    size : float
        RMS roughness of the ride section (m, measured on the file) or the obstacle height (m).
    section : (float, float)
        Road positions of the undulated section / the obstacle (m).
    """

    name: str
    kind: str
    path: Path
    size: float
    section: tuple[float, float]
    road: CrgRoad = field(repr=False, compare=False)


def default_terrain_folder() -> Path:
    """Where the NRMM terrain files are: ``$TRACKSUSP_TERRAIN``, the copy shipped with the
    package (``tracksusp/terrain``), or ``../shared/terrain`` beside the working folder."""
    env = os.environ.get("TRACKSUSP_TERRAIN")
    if env:
        return Path(env)
    packaged = Path(str(importlib.resources.files("tracksusp") / "terrain"))
    if packaged.is_dir() and any(packaged.glob("*.crg")):
        return packaged
    return Path.cwd().parent / "shared" / "terrain"


def terrain_courses(folder: str | os.PathLike | None = None) -> list[NrmmCourse]:
    """Every ride course (``*rms_course_*.crg``) and half-round (``halfround_*.crg``) in
    ``folder`` (default :func:`default_terrain_folder`), ride courses first, by size."""
    folder = Path(folder) if folder is not None else default_terrain_folder()
    if not folder.is_dir():
        raise DesignError(
            "terrain", str(folder), "a folder with OpenCRG ride courses and half-rounds"
        )
    courses = []
    for path in sorted(folder.glob("*.crg")):
        stem = path.stem
        if re.search(r"rms_course", stem):
            road = CrgRoad(path)
            lo, hi = RIDE_SECTION
            sel = (road.x >= lo) & (road.x <= hi)
            courses.append(
                NrmmCourse(stem, "ride", path, float(np.std(road.h[sel])), RIDE_SECTION, road)
            )
        elif stem.startswith("halfround"):
            road = CrgRoad(path)
            bump = road.x[road.h > 0]
            if bump.size == 0:
                raise DesignError("terrain", str(path), "a half-round obstacle (the file is flat)")
            courses.append(NrmmCourse(stem, "shock", path, float(road.h.max()),
                                      (float(bump[0]) - road.grid_spacing, float(bump[-1]) + road.grid_spacing), road))  # fmt: skip
    if not courses:
        raise DesignError(
            "terrain", str(folder), "a folder with *rms_course*.crg / halfround_*.crg files"
        )
    courses.sort(key=lambda c: (c.kind != "ride", c.size))
    return courses


def _wheels(vehicle: Vehicle, wheels: str | None) -> str:
    if wheels is not None:
        return wheels
    ok = all(s.unsprung_mass > 0 and s.contact_stiffness > 0 for s in vehicle.stations)
    return "unsprung" if ok else "rigid"


def _options(vehicle: Vehicle, wheels: str | None, envelope: bool, track: bool | None) -> dict:
    """Model options of a drive: nonlinear, the wheels, the wheel envelope and the track (the
    full ladder where the design has the data)."""
    use_track = (vehicle.track is not None) if track is None else bool(track)
    return {
        "model": "nonlinear",
        "wheels": _wheels(vehicle, wheels),
        "envelope": bool(envelope and vehicle.wheel_radius > 0),
        "track": use_track,
    }


def _drive(vehicle, course, speed, duration, dt, start, options):
    """One drive over ``course``; a hull that flips (beyond ±45°) still gives its record, whose
    metric is then far above any limit (the search reads it as exceeded)."""
    try:
        return _simulate(vehicle, course.road, speed, duration, dt=dt, start=start, **options)
    except AttitudeError as exc:
        return exc.trajectory


def ride_course_power(
    vehicle: Vehicle,
    course: NrmmCourse,
    speed: float,
    *,
    wheels: str | None = None,
    envelope: bool = True,
    track: bool | None = None,
    dt: float = 2.0e-3,
) -> float:
    """Absorbed power at the driver (W) over a ride course's undulated section at ``speed``.

    The drive runs from ``LEAD_IN`` m before the section until the driver leaves it; the
    power is the mean square of the filtered driver acceleration while the driver is over the
    section (the filter runs from the start).
    """
    speed = check_positive("speed", speed, "m/s")
    x = vehicle.x
    u0, u1 = course.section
    start = u0 - LEAD_IN - float(x.max())
    driver_x = vehicle.driver.x
    t_in = (u0 - start - driver_x) / speed
    duration = (u1 - start - driver_x) / speed
    duration = math.ceil(duration / dt) * dt
    traj = _drive(
        vehicle, course, speed, duration, dt, start, _options(vehicle, wheels, envelope, track)
    )
    return absorbed_power(traj.t, traj[f"acc_{vehicle.driver.name}"], settle=t_in)


def obstacle_shock(
    vehicle: Vehicle,
    course: NrmmCourse,
    speed: float,
    *,
    wheels: str | None = None,
    envelope: bool = True,
    track: bool | None = None,
    dt: float = 1.0e-3,
) -> float:
    """Peak vertical acceleration at the driver (g) over an obstacle at ``speed``, after a
    2nd-order Butterworth low-pass at :data:`SHOCK_FILTER_HZ`."""
    speed = check_positive("speed", speed, "m/s")
    x = vehicle.x
    a, b = course.section
    start = a - 2.0 - float(x.max())
    duration = (b + 2.0 - float(x.min()) - start) / speed + 0.5
    duration = math.ceil(duration / dt) * dt
    traj = _drive(
        vehicle, course, speed, duration, dt, start, _options(vehicle, wheels, envelope, track)
    )
    sos = butter(2, SHOCK_FILTER_HZ, fs=1.0 / dt, output="sos")
    acc = sosfilt(sos, traj[f"acc_{vehicle.driver.name}"])
    return float(np.max(np.abs(acc)) / GRAVITY)


#: Columns of :attr:`NrmmResult.ride`.
RIDE_COLUMNS = ("course", "rms_m", "rms_in", "rms_mm", "status", "speed_kmh", "speed_min_kmh",
                "speed_max_kmh", "evaluations", "power_w")  # fmt: skip
#: Columns of :attr:`NrmmResult.shock`.
SHOCK_COLUMNS = ("course", "height_m", "height_in", "height_mm", "status", "speed_kmh",
                 "speed_min_kmh", "speed_max_kmh", "evaluations", "peak_g")  # fmt: skip


@dataclass(frozen=True)
class NrmmResult:
    """Ride- and shock-limited speeds of one vehicle on every course.

    Attributes
    ----------
    vehicle : str
    ride : pandas.DataFrame
        One row per ride course (:data:`RIDE_COLUMNS`): ``course``, ``rms_m``, ``rms_in``,
        ``rms_mm``, ``status`` (found / exceeded / not_reached), ``speed_kmh`` (NaN unless
        found), ``speed_min_kmh`` and ``speed_max_kmh`` (the searched range), ``evaluations``
        (drives), ``power_w`` (the limit when found, the power at the lowest speed when
        exceeded, the largest seen on the grid when not reached).
    shock : pandas.DataFrame
        One row per obstacle (:data:`SHOCK_COLUMNS`): ``course``, ``height_m``,
        ``height_in``, ``height_mm``, then as ``ride`` with ``peak_g`` for ``power_w``.
    model : str
        What the drives used ("nonlinear, unsprung wheels, wheel envelope r = 0.305 m").
    speed_range_kmh : (float, float)
        The searched speeds (km/h).
    tol_kmh : float
        Speed tolerance of the searches (km/h).
    """

    vehicle: str
    ride: pd.DataFrame
    shock: pd.DataFrame
    model: str
    speed_range_kmh: tuple[float, float] = (2.0, 100.0)
    tol_kmh: float = 0.25

    def frame(self) -> pd.DataFrame:
        """Both tables in one (CSV): ``test`` (ride / shock), ``course``, ``size_m`` (RMS
        roughness or obstacle height), ``size_in``, ``size_mm``, ``criterion``, ``status``,
        ``speed_kmh``, ``speed_min_kmh``, ``speed_max_kmh``, ``value`` (W or g),
        ``evaluations``, ``model``."""
        parts = []
        for test, df, key, value, crit in (
            ("ride", self.ride, "rms", "power_w", f"{RIDE_LIMIT_W:g} W absorbed power"),
            ("shock", self.shock, "height", "peak_g", f"{SHOCK_LIMIT_G:g} g peak"),
        ):
            parts.append(pd.DataFrame({
                "test": test, "course": df["course"], "size_m": df[f"{key}_m"],
                "size_in": df[f"{key}_in"], "size_mm": df[f"{key}_mm"], "criterion": crit,
                "status": df["status"], "speed_kmh": df["speed_kmh"],
                "speed_min_kmh": df["speed_min_kmh"], "speed_max_kmh": df["speed_max_kmh"],
                "value": df[value], "evaluations": df["evaluations"], "model": self.model,
            }))  # fmt: skip
        return pd.concat(parts, ignore_index=True)

    def to_dict(self) -> dict:
        """JSON-ready dict (``speed_kmh`` null when not found, with the searched range)."""

        def rows(df):
            out = []
            for rec in df.to_dict("records"):
                rec = {
                    k: (None if isinstance(v, float) and math.isnan(v) else v)
                    for k, v in rec.items()
                }
                out.append(rec)
            return out

        return {"vehicle": self.vehicle, "model": self.model, "ride_limit_w": RIDE_LIMIT_W,
                "shock_limit_g": SHOCK_LIMIT_G, "speed_range_kmh": list(self.speed_range_kmh),
                "tol_kmh": self.tol_kmh, "ride": rows(self.ride), "shock": rows(self.shock)}  # fmt: skip


def _metric(course: NrmmCourse):
    return ride_course_power if course.kind == "ride" else obstacle_shock


def _limit(course: NrmmCourse) -> float:
    return RIDE_LIMIT_W if course.kind == "ride" else SHOCK_LIMIT_G


def _drive_cost(vehicle: Vehicle, course: NrmmCourse, speed: float) -> float:
    """Simulated time of one drive (s): what a drive costs, to order the work longest-first."""
    a, b = course.section
    span = float(vehicle.x.max() - vehicle.x.min())
    return (b - a + span + LEAD_IN + 4.0) / speed


def _evaluate(job) -> float:
    """One drive: ``(vehicle, course, speed, options) -> metric`` (a picklable work item)."""
    vehicle, course, speed, options = job
    return _metric(course)(vehicle, course, speed, **options)


def _search(job) -> SpeedLimit:
    """One course's :func:`first_crossing`, its grid values given (a picklable work item)."""
    vehicle, course, speed_range, xtol, n_grid, options, known = job
    metric = functools.partial(_metric(course), vehicle, course, **options)
    return first_crossing(
        metric, _limit(course), speed_range, n_grid=n_grid, xtol=xtol, known=known
    )


#: How :func:`nrmm_searches` spreads the drives over the workers.
SCHEDULES = ("drives", "grid", "courses")


_WORKER: dict = {}


def _init_drive_worker(vehicle, courses, options) -> None:  # pragma: no cover - in workers
    """Pool initializer of the ``"drives"`` schedule: the vehicle and courses are sent once
    per worker (a vehicle pickles to megabytes), the drives then only name a course and a
    speed."""
    _WORKER.update(vehicle=vehicle, courses=courses, options=options)


def _worker_drive(i: int, speed: float) -> float:  # pragma: no cover - in workers
    w = _WORKER
    return _evaluate((w["vehicle"], w["courses"][i], speed, w["options"]))


def _drive_pool_searches(vehicle, courses, speed_range, xtol, n_grid, options, workers):
    """The ``"drives"`` schedule: one search thread per course, drives on a process pool."""
    order = sorted(range(len(courses)),
                   key=lambda i: -_drive_cost(vehicle, courses[i], speed_range[0]))  # fmt: skip
    pool = process_pool(workers, _init_drive_worker, (vehicle, list(courses), options))
    with pool:

        def search(i: int) -> SpeedLimit:
            def metric(speed: float) -> float:
                return pool.submit(_worker_drive, i, speed).result()

            return first_crossing(metric, _limit(courses[i]), speed_range, n_grid=n_grid,
                                  xtol=xtol)  # fmt: skip

        with ThreadPoolExecutor(max_workers=len(courses)) as threads:
            futures = {i: threads.submit(search, i) for i in order}
            try:
                return [futures[i].result() for i in range(len(courses))]
            except BaseException:
                for f in futures.values():
                    f.cancel()
                stop_pool(pool)
                raise


def nrmm_searches(
    vehicle: Vehicle,
    courses: list[NrmmCourse],
    speed_range: tuple[float, float],
    xtol: float,
    n_grid: int,
    options: dict,
    *,
    executor: str | None = None,
    workers: int | None = None,
    schedule: str = "drives",
) -> list[SpeedLimit]:
    """:func:`first_crossing` of every course, the drives spread over the workers.

    Every schedule runs the same :func:`first_crossing` per course and gives the same answers;
    they differ in how the drives reach the workers:

    ``"drives"`` (default)
        One thread per course in this process runs its search; each drive the search asks for
        is a task on a shared process pool, served first come first served. The drives are
        exactly those of a serial scan (none wasted) and the pool is never idle while a
        search can go on; the ride searches (long low-speed drives) start first. With a
        serial executor (or ``"dask"``), the ``"courses"`` schedule is used.
    ``"grid"``
        Two rounds: (1) every course's grid speeds
        (:func:`~tracksusp.study.limits.crossing_grid`) as independent drives, the longest
        first; (2) the root refinement of each course whose grid brackets a crossing, one task
        per course; the grid speeds above a course's first crossing are extra drives.
    ``"courses"``
        One task per course (the plain scan when serial).

    Returns
    -------
    list of SpeedLimit
        In the order of ``courses``.
    """
    if schedule not in SCHEDULES:
        raise DesignError("schedule", schedule, "one of " + ", ".join(map(repr, SCHEDULES)))
    name, n_workers, _ = resolve_executor(executor, workers, None, len(courses))
    if schedule == "drives" and name == "process":
        return _drive_pool_searches(vehicle, courses, speed_range, xtol, n_grid, options,
                                    n_workers)  # fmt: skip
    if schedule != "grid":
        jobs = [(vehicle, c, speed_range, xtol, n_grid, options, None) for c in courses]
        order = sorted(
            range(len(jobs)), key=lambda i: -_drive_cost(vehicle, courses[i], speed_range[0])
        )
        out: list[SpeedLimit | None] = [None] * len(jobs)
        for pos, res in run_map(_search, [jobs[i] for i in order], executor=executor,
                                workers=workers, chunksize=1):  # fmt: skip
            out[order[pos]] = res
        return out  # type: ignore[return-value]
    grid = crossing_grid(speed_range, n_grid)
    drives = [(i, float(v)) for i in range(len(courses)) for v in grid]
    drives.sort(key=lambda d: -_drive_cost(vehicle, courses[d[0]], d[1]))
    items = [(vehicle, courses[i], v, options) for i, v in drives]
    known: list[dict[float, float]] = [{} for _ in courses]
    for pos, value in run_map(_evaluate, items, executor=executor, workers=workers, chunksize=1):
        i, v = drives[pos]
        known[i][v] = value
    jobs = [
        (vehicle, c, speed_range, xtol, n_grid, options, known[i]) for i, c in enumerate(courses)
    ]
    # which searches still need drives: those whose grid brackets a crossing
    limits = [_limit(c) for c in courses]
    pending = []
    for i in range(len(courses)):
        values = [known[i][float(v)] for v in grid]
        above = [k for k, val in enumerate(values) if val >= limits[i]]
        if above and above[0] > 0:
            pending.append((i, float(grid[above[0]])))
    out = [None] * len(courses)
    for i in range(len(courses)):
        if i not in {p for p, _ in pending}:
            out[i] = _search(jobs[i])  # no drive: exceeded or not reached on the grid
    pending.sort(key=lambda p: -_drive_cost(vehicle, courses[p[0]], p[1]))
    for pos, res in run_map(_search, [jobs[i] for i, _ in pending], executor=executor,
                            workers=workers, chunksize=1):  # fmt: skip
        out[pending[pos][0]] = res
    # count the grid drives too
    return [
        dataclasses.replace(r, evaluations=r.evaluations + len(k))
        for r, k in zip(out, known, strict=True)
    ]  # type: ignore[return-value]


def nrmm(
    vehicle: Vehicle,
    terrain: str | os.PathLike | None = None,
    *,
    speed_range_kmh: tuple[float, float] = (2.0, 100.0),
    tol_kmh: float = 0.25,
    n_grid: int = 8,
    wheels: str | None = None,
    envelope: bool = True,
    track: bool | None = None,
    executor: str | None = None,
    workers: int | None = None,
    schedule: str = "drives",
) -> NrmmResult:
    """The NRMM ride- and shock-limited speeds of ``vehicle`` on every course in ``terrain``.

    Parameters
    ----------
    vehicle : Vehicle
    terrain : path, optional
        Folder of OpenCRG files (default :func:`default_terrain_folder`).
    speed_range_kmh : (float, float)
        Searched speeds (km/h).
    tol_kmh : float
        Speed tolerance of each search (km/h).
    n_grid : int
        Log-spaced grid speeds bracketing each first crossing.
    wheels : {"rigid", "unsprung"}, optional
        Default: unsprung when every station has a road-wheel mass and contact stiffness.
    envelope : bool
        Drive the wheels on the wheel envelope (radius ``vehicle.wheel_radius``).
    track : bool, optional
        Apply the track (belt tension, shoe bridging); default: when the design has one.
    executor, workers
        As :func:`tracksusp.study.executors.run_map`.
    schedule : {"drives", "grid", "courses"}
        How the drives are spread over the workers (:func:`nrmm_searches`; same answers).

    Returns
    -------
    NrmmResult
    """
    lo, hi = (check_positive("speed_range_kmh", s, "km/h") for s in speed_range_kmh)
    tol = check_positive("tol_kmh", tol_kmh, "km/h")
    courses = terrain_courses(terrain)
    vehicle = as_design(vehicle).vehicle  # a Design or a Vehicle
    w = _wheels(vehicle, wheels)
    options = {"wheels": w, "envelope": envelope, "track": track}
    results = nrmm_searches(
        vehicle, courses, (lo / 3.6, hi / 3.6), tol / 3.6, n_grid, options,
        executor=executor, workers=workers, schedule=schedule,
    )  # fmt: skip
    ride_rows, shock_rows = [], []
    for c, r in zip(courses, results, strict=True):
        base = {"status": r.status,
                "speed_kmh": math.nan if r.speed is None else 3.6 * r.speed,
                "speed_min_kmh": 3.6 * r.speed_range[0], "speed_max_kmh": 3.6 * r.speed_range[1],
                "evaluations": r.evaluations}  # fmt: skip
        if c.kind == "ride":
            ride_rows.append({"course": c.name, "rms_m": c.size, "rms_in": c.size / INCH,
                              "rms_mm": 1e3 * c.size, **base, "power_w": r.value})  # fmt: skip
        else:
            shock_rows.append({"course": c.name, "height_m": c.size, "height_in": c.size / INCH,
                               "height_mm": 1e3 * c.size, **base, "peak_g": r.value})  # fmt: skip
    env = (
        f", wheel envelope r = {vehicle.wheel_radius:g} m"
        if envelope and vehicle.wheel_radius > 0
        else ""
    )
    use_track = (vehicle.track is not None) if track is None else bool(track)
    model = f"nonlinear, {w} wheels{env}" + (
        ", track (tension, shoe bridging)" if use_track else ""
    )
    return NrmmResult(vehicle.name, pd.DataFrame(ride_rows, columns=RIDE_COLUMNS),
                      pd.DataFrame(shock_rows, columns=SHOCK_COLUMNS), model, (lo, hi), tol)  # fmt: skip
