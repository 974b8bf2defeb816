"""Robustness: every controller of a design over load cases and imperfect sensors and actuators.

The controllers of a design (:func:`tracksusp.active.spec.controllers_for`: whatever its
``[controllers]`` names, passive always included) are designed once, on the empty vehicle and
ideal sensors, and then driven -- unchanged -- over the full factorial of

=========================== =================================================================
axis                        values
=========================== =================================================================
``load_case``               ``"nominal"`` and the design's ``[[load_cases]]``
                            (:func:`tracksusp.loadcase.apply_load_case`: the plant carries it)
``road`` × ``speed``        road cases (default the design's rough random road) at speeds
``bandwidth_hz``            the plant's actuator bandwidth (Hz; NaN: as designed)
``sensor_noise``            level × :data:`tracksusp.active.faults.REFERENCE_NOISE`
``sensor_bias``             level × :data:`tracksusp.active.faults.REFERENCE_BIAS`
``preview_height_noise``    white noise on the previewed road heights (m)
``preview_distance_error``  the look-ahead sensor's distance error (m)
``failure``                 ``"none"``, ``"zero@i"`` (station i's actuators give no force),
                            ``"stuck@i"`` (they hold their command from the failure time on)
=========================== =================================================================

through :class:`tracksusp.active.faults.Perturbed` on the nonlinear plant, one
:func:`tracksusp.simulate` per row, on the executors of :mod:`tracksusp.study.executors`
(serial, process pool, Dask; the same table from each). Every axis's nominal value is always
part of the grid (added if missing), so each row has a nominal reference: the run of the same
controller on the same road at the same speed, empty, with ideal sensors and actuators.

Table (:func:`robustness_table`, one row per run, columns :data:`COLUMNS`): the axes; the
metrics ``pitch_acc_rms`` (rad/s²), ``driver_acc_rms`` (m/s²), ``absorbed_power`` (W, driver),
``absorbed_power_max`` (W, the largest over the crew points, a load case's seats included),
``force_rms`` (N, per actuator), ``travel_max`` (largest deflection over the travel to its stop,
1 = on the stop), ``saturated_fraction``, ``liftoff_fraction``; ``status`` (``"ok"``, or
``"diverged"`` / ``"attitude"`` when the run failed numerically or the hull pitched beyond 45°:
metrics NaN, ``message`` says why); the linear checks of :func:`linear_checks`
(``cl_stable``, ``cl_spectral_radius``); and the ratios to the nominal reference
``pitch_acc_ratio``, ``absorbed_power_ratio``, ``force_rms_ratio``. :func:`worst_case` gives the
worst row of each controller, :func:`axis_effects` the worst ratio at each level of each axis.

A run whose perturbation cannot reach its controller is computed once and shared: the passive
vehicle under any sensor, preview or actuator error, and a failure at a station the controller
does not drive (the wrapper passes such runs through unchanged, bit for bit).

Seeds: every noise generator starts from ``grid.seed`` in every run (common random numbers
across controllers and cases), so the table is reproducible and independent of the executor.
"""

from __future__ import annotations

import copy
import itertools
import math
import os
import threading
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from tracksusp.active.faults import ActuatorFailure, Perturbed, PreviewError, sensor_error
from tracksusp.active.margins import closed_loop_stability, loop_margins
from tracksusp.active.model import DesignModel, design_model
from tracksusp.active.spec import SEMI_ACTIVE_LAWS, controllers_for, default_wheels
from tracksusp.active.systems import has_system
from tracksusp.controller import Controller
from tracksusp.design import Design, as_design
from tracksusp.errors import AttitudeError, DesignError, NumericalError, check_positive
from tracksusp.geometry import hull_geometry
from tracksusp.loadcase import NOMINAL, LoadCase, apply_load_case
from tracksusp.ride import ride_metrics
from tracksusp.road import RoadCase
from tracksusp.semi_active_damper import is_semi_active
from tracksusp.sim import simulate
from tracksusp.study.compare import default_cases
from tracksusp.study.executors import run_map

__all__ = [
    "AXES",
    "COLUMNS",
    "METRICS",
    "RobustnessGrid",
    "QUICK_GRID",
    "robustness_table",
    "linear_checks",
    "margin_table",
    "level_text",
    "feedback_loop",
    "worst_case",
    "axis_effects",
    "grid_size",
    "PERTURBATIONS",
]

#: The axes of the factorial, in table order.
AXES = (
    "controller",
    "load_case",
    "road",
    "speed",
    "bandwidth_hz",
    "sensor_noise",
    "sensor_bias",
    "preview_height_noise",
    "preview_distance_error",
    "failure",
)

#: The perturbation axes (those with a nominal value).
PERTURBATIONS = AXES[4:]

#: Metrics of each run.
METRICS = (
    "pitch_acc_rms",
    "driver_acc_rms",
    "absorbed_power",
    "absorbed_power_max",
    "force_rms",
    "travel_max",
    "saturated_fraction",
    "liftoff_fraction",
)

#: Ratios to the nominal reference: ratio column -> metric.
RATIOS = {
    "pitch_acc_ratio": "pitch_acc_rms",
    "absorbed_power_ratio": "absorbed_power",
    "force_rms_ratio": "force_rms",
}

#: Columns of :func:`robustness_table`.
COLUMNS = (
    AXES[:4]
    + ("speed_kmh",)
    + AXES[4:]
    + METRICS
    + ("status", "message", "cl_stable", "cl_spectral_radius")
    + tuple(RATIOS)
)


@dataclass(frozen=True)
class RobustnessGrid:
    """The axes of a robustness study (see the module docstring).

    Parameters
    ----------
    load_cases : tuple of str, optional
        Names of the design's load cases (``"nominal"`` always added); default all.
    roads : tuple, optional
        Road case names of the design or :class:`~tracksusp.road.RoadCase` objects; default
        the design's roughest random road of :func:`tracksusp.study.compare.default_cases`.
    speeds : tuple of float, optional
        Speeds (m/s) for every road; default each road's own.
    bandwidths_hz : tuple of float
        Plant actuator bandwidths (Hz, ``inf`` ideal); NaN (or None) = as designed.
    sensor_noise, sensor_bias : tuple of float
        Levels of :func:`tracksusp.active.faults.sensor_error`.
    preview_height_noise, preview_distance_error : tuple of float
        Preview errors (m).
    failures : tuple of ActuatorFailure or None
        None = no failure.
    duration : float, optional
        Drive time (s); default the road case's (quick drives when ``quick``).
    quick : bool
        Short drives.
    seed : int
        Seed of every noise generator.
    """

    load_cases: tuple | None = None
    roads: tuple | None = None
    speeds: tuple | None = None
    bandwidths_hz: tuple = (math.nan, 3.0)
    sensor_noise: tuple = (0.0, 1.0)
    sensor_bias: tuple = (0.0, 1.0)
    preview_height_noise: tuple = (0.0, 0.01)
    preview_distance_error: tuple = (0.0, 0.5)
    failures: tuple = (None, ActuatorFailure(1, "zero"), ActuatorFailure(1, "stuck", 2.0))
    duration: float | None = None
    quick: bool = False
    seed: int = 0


#: The report's grid: one rough road at one speed, load cases × sensor noise × preview
#: distance error × a failed front actuator, 6 s drives.
QUICK_GRID = RobustnessGrid(
    speeds=(30 / 3.6,),
    bandwidths_hz=(math.nan,),
    sensor_noise=(0.0, 1.0),
    sensor_bias=(0.0,),
    preview_height_noise=(0.0,),
    preview_distance_error=(0.0, 0.5),
    failures=(None, ActuatorFailure(1, "zero")),
    duration=6.0,
    quick=True,
)


# ---------------------------------------------------------------------------------------------
# the grid
# ---------------------------------------------------------------------------------------------
def _with_nominal(values, nominal, name: str, check=None) -> tuple:
    vals = []
    for v in tuple(values):
        v = _norm(v)
        if check is not None:
            check(name, v)
        if not any(_same(v, w) for w in vals):
            vals.append(v)
    if not any(_same(nominal, w) for w in vals):
        vals.insert(0, nominal)
    return tuple(vals)


def _norm(v):
    if v is None:
        return math.nan
    if isinstance(v, ActuatorFailure):
        return v
    if isinstance(v, bool) or not isinstance(v, int | float | np.floating | np.integer):
        return v
    return float(v)


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def _level(name, v):
    if not isinstance(v, float) or not math.isfinite(v) or v < 0:
        raise DesignError(name, v, "levels >= 0")


def _bias(name, v):
    if not isinstance(v, float) or not math.isfinite(v):
        raise DesignError(name, v, "finite levels")


def _bandwidth(name, v):
    if not isinstance(v, float) or not (math.isnan(v) or v > 0):
        raise DesignError(name, v, "bandwidths > 0 (Hz), inf, or NaN for the design's")


def _failure(name, v):
    if not (isinstance(v, float) and math.isnan(v)) and not isinstance(v, ActuatorFailure):
        raise DesignError(name, v, "ActuatorFailure objects or None")


def _axes(design: Design, grid: RobustnessGrid, wheels: str) -> dict:
    """The normalised axes: name -> tuple of values (nominal first where it was missing)."""
    by_name = {c.name: c for c in design.load_cases}
    names = list(by_name) if grid.load_cases is None else list(grid.load_cases)
    loads = [NOMINAL]
    for n in names:
        if n == "nominal":
            continue
        if isinstance(n, LoadCase):
            loads.append(n)
        elif n in by_name:
            loads.append(by_name[n])
        else:
            raise DesignError(
                "load_cases",
                n,
                "a load case of the design (" + ", ".join(by_name or ["none"]) + ")",
            )
    roads = _roads(design, grid, wheels)
    failures = _with_nominal(grid.failures, math.nan, "failures", _failure)
    return {
        "load_case": tuple(loads),
        "road": roads,
        "bandwidth_hz": _with_nominal(grid.bandwidths_hz, math.nan, "bandwidths_hz", _bandwidth),
        "sensor_noise": _with_nominal(grid.sensor_noise, 0.0, "sensor_noise", _level),
        "sensor_bias": _with_nominal(grid.sensor_bias, 0.0, "sensor_bias", _bias),
        "preview_height_noise": _with_nominal(
            grid.preview_height_noise, 0.0, "preview_height_noise", _level
        ),
        "preview_distance_error": _with_nominal(
            grid.preview_distance_error, 0.0, "preview_distance_error", _bias
        ),
        "failure": tuple(None if isinstance(f, float) else f for f in failures),
    }


def _roads(design: Design, grid: RobustnessGrid, wheels: str) -> tuple[RoadCase, ...]:
    if grid.roads is None:
        cases = [c for c in default_cases(design, wheels) if c.is_spectral]
        if not cases:
            raise DesignError("roads", None, "road cases (the design has no random road)")
        cases = [max(cases, key=lambda c: "ABCDEFGH".index(c.road_class or "A"))]
    else:
        cases = []
        for j, r in enumerate(grid.roads):
            if isinstance(r, str):
                if r not in design.roads:
                    raise DesignError(
                        "roads", r, "a road case of the design (" + ", ".join(design.roads) + ")"
                    )
                r = design.roads[r]
            if not isinstance(r, RoadCase):
                raise DesignError(f"roads[{j}]", r, "a RoadCase or the name of one")
            cases.append(r)
    if grid.speeds is not None:
        sp = tuple(check_positive("speeds", float(v), "m/s") for v in grid.speeds)
        if not sp:
            raise DesignError("speeds", grid.speeds, "at least one speed (m/s)")
        cases = [replace(c, speeds=sp) for c in cases]
    for c in cases:
        if not c.speeds:
            raise DesignError("speeds", None, f"speeds (m/s) for road {c.name!r}")
    return tuple(cases)


def grid_size(design, grid: RobustnessGrid | None = None, controllers=None) -> int:
    """Rows of :func:`robustness_table` for ``design`` and ``grid`` (the full factorial; builds
    the controllers to count them)."""
    design = as_design(design)
    grid = grid or RobustnessGrid()
    ax = _axes(design, grid, default_wheels(design.vehicle))
    n_ctrl = len(_studied(design, controllers))
    n = n_ctrl * sum(len(r.speeds) for r in ax["road"])
    for k, v in ax.items():
        if k != "road":
            n *= len(v)
    return n


def _studied(design: Design, controllers) -> dict[str, Controller]:
    """The controllers studied, built, passive first: ``controllers`` (names, active or
    semi-active: :func:`~tracksusp.active.spec.controllers_for` builds both) or every
    controller of the design -- its ``[controllers]`` (else the defaults) and, when the design
    has a ``[semi_active]`` table, every semi-active law
    (:data:`tracksusp.active.spec.SEMI_ACTIVE_LAWS`) -- so a new kind of controller needs no
    change here."""
    if controllers is None:
        built = controllers_for(design)
        if getattr(design, "semi_active", None) is not None:
            built.update(controllers_for(design, SEMI_ACTIVE_LAWS))
    else:
        names = [str(c) for c in controllers]
        built = controllers_for(design, list(dict.fromkeys(["passive", *names])))
    passive = built.pop("passive")
    return {"passive": passive, **built}


# ---------------------------------------------------------------------------------------------
# one run
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Run:
    token: str
    design: Design = field(repr=False)
    names: tuple
    controller: str
    load_case: LoadCase
    road: RoadCase
    speed: float
    bandwidth_hz: float
    sensor_noise: float
    sensor_bias: float
    preview_height_noise: float
    preview_distance_error: float
    failure: ActuatorFailure | None
    duration: float
    settle: float
    dt: float
    seed: int
    model: str
    wheels: str


#: Controllers built in this thread, per study (token): each is designed once per worker.
#: Thread-local: controllers keep state within a run, so two threads (a Dask worker with
#: threads) must never share one.
_LOCAL = threading.local()


def _built() -> dict[str, dict[str, Controller]]:
    if not hasattr(_LOCAL, "built"):
        _LOCAL.built = {}
    return _LOCAL.built


def _controllers(token: str, design: Design, names) -> dict[str, Controller]:
    built = _built()
    if token not in built:
        built.clear()  # one study at a time per thread
        built[token] = _studied(design, names)
    return built[token]


def _perturbed(run: _Run, base: Controller, vehicle) -> Perturbed:
    bw = None if math.isnan(run.bandwidth_hz) else run.bandwidth_hz
    return Perturbed(
        base,
        vehicle,
        sensor=sensor_error(run.sensor_noise, run.sensor_bias, run.seed),
        preview=PreviewError(run.preview_height_noise, run.preview_distance_error, run.seed + 1),
        failure=run.failure,
        bandwidth_hz=bw,
    )


def _run_one(run: _Run) -> dict:
    """Simulate one row: metrics and status (module level: picklable for process pools)."""
    base = _controllers(run.token, run.design, list(run.names))[run.controller]
    vehicle = apply_load_case(run.design.vehicle, run.load_case)
    ctrl = _perturbed(run, base, vehicle)
    out = {m: math.nan for m in METRICS}
    try:
        traj = simulate(
            vehicle,
            run.road.road,
            run.speed,
            run.duration,
            model=run.model,
            controller=ctrl,
            wheels=run.wheels,
            dt=run.dt,
        )
    except AttitudeError as exc:
        return {**out, "status": "attitude", "message": str(exc)}
    except NumericalError as exc:
        return {**out, "status": "diverged", "message": str(exc)}
    met = ride_metrics(traj, vehicle, settle=run.settle)
    act = ctrl.actuator
    sat = 0.0
    cmds = [n for n in traj.signals if n.startswith("u_cmd")]
    if act is not None and cmds:
        u = np.abs(np.stack([traj[n] for n in cmds]))
        sat = float(np.mean(np.any(u >= act.force_limit * (1 - 1e-6), axis=0)))
    out.update(
        {
            "pitch_acc_rms": met.get("pitch_acc_rms", math.nan),
            "driver_acc_rms": met.get("acc_driver_rms", math.nan),
            "absorbed_power": met.get("absorbed_power_driver", math.nan),
            "absorbed_power_max": max(
                (
                    met[f"absorbed_power_{c.name}"]
                    for c in vehicle.crew
                    if f"absorbed_power_{c.name}" in met
                ),
                default=math.nan,
            ),
            "force_rms": met.get("actuator_force_rms", 0.0),
            "travel_max": met.get("stroke_use", math.nan),
            "saturated_fraction": sat,
            "liftoff_fraction": met.get("liftoff_fraction", 0.0),
        }
    )
    return {**out, "status": "ok", "message": ""}


def _share_key(run: _Run, ctrl: Controller, vehicle) -> tuple:
    """Runs with equal keys are the same simulation (the perturbation cannot reach it)."""
    failure = run.failure
    bw, sn, sb, ph, pd_ = (
        run.bandwidth_hz,
        run.sensor_noise,
        run.sensor_bias,
        run.preview_height_noise,
        run.preview_distance_error,
    )
    if ctrl.actuator is None:  # passive: no actuator, no sensor
        bw, sn, sb, ph, pd_, failure = math.nan, 0.0, 0.0, 0.0, 0.0, None
    elif failure is not None and failure.station not in ctrl.actuator.stations:
        failure = None
    bw_key = "nan" if math.isnan(bw) else bw
    return (run.controller, run.load_case.name, run.road.name, run.speed, bw_key, sn, sb, ph,
            pd_, None if failure is None else (failure.station, failure.mode, failure.time))  # fmt: skip


# ---------------------------------------------------------------------------------------------
# linear checks: the seam for the controllers-as-systems layer
# ---------------------------------------------------------------------------------------------
def linear_checks(controller: Controller, vehicle, failure: ActuatorFailure | None = None) -> dict:
    """Closed-loop stability of a controller on the linear model of ``vehicle``.

    For a controller with a feedback gain ``K`` on a design model (LQR; the MPC, whose law
    is the LQR's while no constraint binds), the loop ``X⁺ = (Φ − Γ K) X`` is formed on the
    sampled design model of ``vehicle`` (the loaded plant) with the plant's actuator
    (``controller.actuator``: a perturbed bandwidth) and a failed actuator's input removed;
    the preview feed-forward does not change stability. The other linear controllers (LQG
    with its estimator, skyhook) are closed as systems by
    :func:`tracksusp.active.margins.closed_loop_stability` on the same loaded plant and
    actuator (with a failed actuator: not computed, None); passive and controllers without a
    linear system give None/NaN. Margins at the actuator inputs: :func:`margin_table`.

    Parameters
    ----------
    controller : Controller or Perturbed
    vehicle : Vehicle
        The simulated (loaded) vehicle.
    failure : ActuatorFailure, optional

    Returns
    -------
    dict
        ``cl_stable`` (bool or None) and ``cl_spectral_radius`` (largest |pole| of the sampled
        loop, < 1 when stable; NaN when not computed).
    """
    loop = feedback_loop(controller, vehicle, failure)
    if loop is not None:
        rho = float(np.max(np.abs(np.linalg.eigvals(loop[0]))))
        return {"cl_stable": bool(rho < 1.0), "cl_spectral_radius": rho}
    inner = controller.inner if isinstance(controller, Perturbed) else controller
    if failure is not None or not has_system(inner):
        return {"cl_stable": None, "cl_spectral_radius": math.nan}
    # the controller as a system (LQG's estimator loop, skyhook) on the loaded plant, with the
    # plant's actuator (a perturbed bandwidth): one shallow copy carries that actuator
    seen = copy.copy(inner)
    seen.actuator = controller.actuator
    stab = closed_loop_stability(seen, vehicle)
    return {"cl_stable": bool(stab.stable), "cl_spectral_radius": float(stab.spectral_radius)}


def feedback_loop(
    controller: Controller, vehicle, failure: ActuatorFailure | None = None
) -> tuple[np.ndarray, tuple[str, ...]] | None:
    """The sampled state-feedback loop of :func:`linear_checks`: ``X_{k+1} = A X_k``.

    Returns
    -------
    (A, states) or None
        ``A = Φ − Γ K`` (shape (n, n)) on the design model of ``vehicle`` with the plant's
        actuator (the controller's gain placed on the plant's states by name; a lag state
        the controller does not know gets no feedback) and the failed actuator's column of Γ
        removed; ``states`` the names of X. None for a controller without a feedback gain.
    """
    inner = controller.inner if isinstance(controller, Perturbed) else controller
    K = getattr(inner, "K", None)
    model = getattr(inner, "model", None)
    act = controller.actuator
    if K is None or not isinstance(model, DesignModel) or act is None:
        return None
    plant = design_model(vehicle, act, inner.dt, inner.dofs, inner.wheels)
    Kp = np.zeros((plant.n_u, plant.n_x))
    for j, s in enumerate(model.states):
        if s in plant.states:
            Kp[:, plant.states.index(s)] = K[:, j]
    G = plant.Gamma.copy()
    if failure is not None:
        station = hull_geometry(plant.vehicle, plant.dofs).station
        for j, c in enumerate(plant.actuated):
            if station[c] + 1 == failure.station:
                G[:, j] = 0.0  # a failed actuator: its command does not reach the hull
    return plant.Phi - G @ Kp, tuple(plant.states)


# ---------------------------------------------------------------------------------------------
# the study
# ---------------------------------------------------------------------------------------------
def robustness_table(
    design=None,
    grid: RobustnessGrid | None = None,
    controllers=None,
    *,
    model: str = "nonlinear",
    wheels: str | None = None,
    dt: float = 2.0e-3,
    executor: str | None = None,
    workers: int | None = None,
    client=None,
    progress: Callable[[int, int], None] | None = None,
) -> pd.DataFrame:
    """Every controller of ``design`` over the factorial ``grid`` (see the module docstring).

    Parameters
    ----------
    design : Design, Vehicle, str or path, optional
        Default the bundled M113.
    grid : RobustnessGrid, optional
        Default :class:`RobustnessGrid` ().
    controllers : iterable of str, optional
        Names among the design's controllers (default all; passive always).
    model : {"nonlinear", "linear"}
        The simulated plant.
    wheels : {"rigid", "unsprung"}, optional
        Plant wheels; default unsprung when the design has wheel masses.
    dt : float
        Output step (s).
    executor : {"serial", "process", "dask"}, optional
        As :func:`tracksusp.study.executors.run_map`; default Dask when a ``client`` is
        given, the process pool when ``workers`` is, else serial.
    workers, client
        As :func:`tracksusp.study.executors.run_map`.
    progress : callable, optional
        ``progress(done, total)`` after each simulation.

    Returns
    -------
    pandas.DataFrame
        One row per combination of the axes (:func:`grid_size` rows), columns :data:`COLUMNS`.
    """
    design = as_design(design)
    grid = grid or RobustnessGrid()
    if executor is None and client is None and workers is None:
        executor = "serial"
    wheels = wheels or default_wheels(design.vehicle)
    ax = _axes(design, grid, wheels)
    ctrls = _studied(design, controllers)
    names = list(ctrls)
    token = f"{os.getpid()}-{id(grid)}-{id(design)}"
    _built().clear()
    _built()[token] = ctrls
    span = float(np.max(design.vehicle.x) - np.min(design.vehicle.x))
    runs: list[_Run] = []
    for cname in names:
        for lc, road in itertools.product(ax["load_case"], ax["road"]):
            for v in road.speeds:
                if grid.duration is not None:
                    T = check_positive("duration", grid.duration, "s")
                else:
                    T = road.duration(v, span, grid.quick)
                T = round(T / dt) * dt
                s = road.settle(T)
                for bw, sn, sb, ph, pd_, fl in itertools.product(*(ax[k] for k in PERTURBATIONS)):
                    runs.append(
                        _Run(
                            token,
                            design,
                            tuple(names),
                            cname,
                            lc,
                            road,
                            float(v),
                            bw,
                            sn,
                            sb,
                            ph,
                            pd_,
                            fl,
                            T,
                            s,
                            dt,
                            int(grid.seed),
                            model,
                            wheels,
                        )  # fmt: skip
                    )
    vehicles = {lc.name: apply_load_case(design.vehicle, lc) for lc in ax["load_case"]}
    keys = [_share_key(r, ctrls[r.controller], vehicles[r.load_case.name]) for r in runs]
    unique: dict[tuple, int] = {}
    todo: list[_Run] = []
    for r, k in zip(runs, keys, strict=True):
        if k not in unique:
            unique[k] = len(todo)
            todo.append(r)
    results: list[dict | None] = [None] * len(todo)
    done = 0
    try:
        for i, res in run_map(_run_one, todo, executor=executor, workers=workers, client=client):
            results[i] = res
            done += 1
            if progress is not None:
                progress(done, len(todo))
    finally:
        _built().clear()
    checks: dict[tuple, dict] = {}
    rows = []
    for r, k in zip(runs, keys, strict=True):
        res = results[unique[k]]
        ck = (r.controller, r.load_case.name, "nan" if math.isnan(r.bandwidth_hz) else r.bandwidth_hz,
              None if r.failure is None else r.failure.label)  # fmt: skip
        if ck not in checks:
            c = Perturbed(
                ctrls[r.controller],
                vehicles[r.load_case.name],
                bandwidth_hz=None if math.isnan(r.bandwidth_hz) else r.bandwidth_hz,
            )
            checks[ck] = linear_checks(c, vehicles[r.load_case.name], r.failure)
        rows.append(
            {
                "controller": r.controller,
                "load_case": r.load_case.name,
                "road": r.road.name,
                "speed": r.speed,
                "speed_kmh": 3.6 * r.speed,
                "bandwidth_hz": r.bandwidth_hz,
                "sensor_noise": r.sensor_noise,
                "sensor_bias": r.sensor_bias,
                "preview_height_noise": r.preview_height_noise,
                "preview_distance_error": r.preview_distance_error,
                "failure": "none" if r.failure is None else r.failure.label,
                **res,
                **checks[ck],
            }
        )
    df = pd.DataFrame(rows)
    return _with_ratios(df)[list(COLUMNS)]


def _is_nominal(df: pd.DataFrame) -> pd.Series:
    return (
        (df["load_case"] == "nominal")
        & df["bandwidth_hz"].isna()
        & (df["sensor_noise"] == 0.0)
        & (df["sensor_bias"] == 0.0)
        & (df["preview_height_noise"] == 0.0)
        & (df["preview_distance_error"] == 0.0)
        & (df["failure"] == "none")
    )


def _with_ratios(df: pd.DataFrame) -> pd.DataFrame:
    key = ["controller", "road", "speed"]
    ref = df[_is_nominal(df)].set_index(key)
    for col, metric in RATIOS.items():
        base = ref[metric]
        num = df[metric].to_numpy(dtype=float)
        den = np.array(
            [base.get(k, math.nan) for k in zip(*(df[c] for c in key), strict=True)], dtype=float
        )
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(den > 0, num / np.where(den > 0, den, 1.0), math.nan)
        df[col] = ratio
    return df


def worst_case(table: pd.DataFrame, metric: str = "pitch_acc_ratio") -> pd.DataFrame:
    """The worst run of each controller: the row with the largest ``metric`` among its runs
    that finished, with how many did not and how many linear loops were unstable.

    Returns
    -------
    pandas.DataFrame
        One row per controller (table order): ``controller``, ``nominal`` (the nominal
        reference's value of the ratio's metric, averaged over roads and speeds),
        ``worst`` (the largest ``metric``), ``worst_value`` (the ratio's metric in that run,
        e.g. the pitch acceleration in rad/s²), the axes of that run, ``runs``, ``failed_runs``
        (status not ok), ``unstable_loops`` (``cl_stable`` false).
    """
    if metric not in table.columns:
        raise DesignError("metric", metric, "a column of the robustness table")
    base_metric = RATIOS.get(metric, metric)
    rows = []
    for cname, g in table.groupby("controller", sort=False):
        ok = g[g["status"] == "ok"]
        vals = ok[metric].astype(float)
        row = {"controller": cname}
        row["nominal"] = float(g[_is_nominal(g)][base_metric].mean())
        if vals.notna().any():
            w = ok.loc[vals.idxmax()]
            row["worst"] = float(w[metric])
            row["worst_value"] = float(w[base_metric])
            for a in AXES[1:]:
                row[a] = w[a]
        else:
            row["worst"] = math.nan
            row["worst_value"] = math.nan
            for a in AXES[1:]:
                row[a] = None
        row["runs"] = len(g)
        row["failed_runs"] = int((g["status"] != "ok").sum())
        row["unstable_loops"] = int((g["cl_stable"] == False).sum())  # noqa: E712
        rows.append(row)
    return pd.DataFrame(rows)


#: The nominal value of each perturbation axis as it appears in the table.
_NOMINAL = {
    "load_case": "nominal",
    "bandwidth_hz": math.nan,
    "sensor_noise": 0.0,
    "sensor_bias": 0.0,
    "preview_height_noise": 0.0,
    "preview_distance_error": 0.0,
    "failure": "none",
}


def level_text(value) -> str:
    """An axis level as text: ``"as designed"`` for the NaN bandwidth, numbers with ``%g``."""
    if isinstance(value, float | np.floating):
        return "as designed" if math.isnan(value) else f"{float(value):g}"
    return str(value)


def _at_nominal(df: pd.DataFrame, axis: str) -> pd.Series:
    if axis == "bandwidth_hz":
        return df[axis].isna()
    return df[axis] == _NOMINAL[axis]


def axis_effects(table: pd.DataFrame, metric: str = "pitch_acc_ratio") -> pd.DataFrame:
    """The effect of each level of each perturbation axis: alone, and at its worst.

    Returns
    -------
    pandas.DataFrame
        Columns ``axis``, ``level`` (as text), ``controller``, ``alone`` (the largest
        ``metric`` over roads and speeds with every other axis at its nominal value: the effect
        of this level by itself), ``worst`` and ``median`` (over all other axes); axes with one
        level are left out.
    """
    axes = ("load_case",) + PERTURBATIONS
    rows = []
    ok = table[table["status"] == "ok"]
    for axis in axes:
        levels = table[axis].map(level_text)
        if levels.nunique() < 2:
            continue
        others = np.ones(len(ok), dtype=bool)
        for a in axes:
            if a != axis:
                others &= _at_nominal(ok, a).to_numpy()
        for (lvl, cname), g in table.assign(_lvl=levels).groupby(
            ["_lvl", "controller"], sort=False
        ):
            vals = g.loc[g["status"] == "ok", metric].astype(float)
            sel = ok[others & (ok[axis].map(level_text) == lvl).to_numpy()]
            alone = sel.loc[sel["controller"] == cname, metric].astype(float)
            rows.append(
                {
                    "axis": axis,
                    "level": lvl,
                    "controller": cname,
                    "alone": float(alone.max()) if len(alone) else math.nan,
                    "worst": float(vals.max()) if len(vals) else math.nan,
                    "median": float(vals.median()) if len(vals) else math.nan,
                }
            )
    return pd.DataFrame(rows, columns=["axis", "level", "controller", "alone", "worst", "median"])


def margin_table(design=None, controllers=None, speed: float = 30 / 3.6) -> pd.DataFrame:
    """Loop-at-a-time margins at the actuator inputs of every linear controller of a design,
    on the nominal vehicle and on every load case (the controller designed once, nominal).

    Parameters
    ----------
    design : Design, path or None
        Default the bundled M113.
    controllers : sequence of str, optional
        Names in the design; default every controller with a linear system
        (:func:`tracksusp.active.systems.has_system`: LQR, LQG, skyhook, MPC in its linear
        region).
    speed : float
        Speed (m/s) of an LQG's filter (the LQR's preview does not change the loop).

    Returns
    -------
    pandas.DataFrame
        One row per controller × load case × broken loop: ``controller``, ``load_case``,
        ``closed_loop_stable``, and the :class:`tracksusp.active.margins.LoopMargin` fields
        (``input``, ``gain_margin_db``, ``phase_margin_deg``, ``disk_margin``,
        ``peak_sensitivity`` ...), from :func:`tracksusp.active.margins.loop_margins`.
    """
    design = as_design(design)
    check_positive("speed", speed, "m/s")
    ctrls = _studied(design, controllers)
    vehicles = {NOMINAL.name: design.vehicle}
    vehicles.update({c.name: apply_load_case(design.vehicle, c) for c in design.load_cases})
    frames = []
    done: dict[tuple, pd.DataFrame] = {}
    for name, ctrl in ctrls.items():
        if not has_system(ctrl) or is_semi_active(ctrl.actuator):
            continue  # no linear system (a semi-active damper's force is bilinear)
        # controllers with the same feedback loop (an LQR with and without preview, the MPC's
        # linear region) have the same margins: computed once
        K = getattr(ctrl, "K", None)
        loop = ("K", np.asarray(K).tobytes(), ctrl.dt, ctrl.actuator) if K is not None else id(ctrl)
        for case, vehicle in vehicles.items():
            if (loop, case) not in done:
                m = loop_margins(ctrl, vehicle, speed=speed)
                f = m.to_frame().drop(columns=["controller", "vehicle"], errors="ignore")
                f["closed_loop_stable"] = m.closed_loop_stable
                done[(loop, case)] = f
            f = done[(loop, case)].copy()
            f.insert(0, "load_case", case)
            f.insert(0, "controller", name)
            frames.append(f)
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
