"""Time simulation: a vehicle driving over a road at constant speed, passive or controlled.

:func:`simulate` checks its arguments, samples the road under every corner
(:mod:`tracksusp.sim.excitation`), builds a runner (:mod:`tracksusp.sim.runners`: the exact
linear recursion or the compiled nonlinear RK4) and runs it: in one call for the passive
vehicle, or through the closed loop (:class:`tracksusp.sim.loop.ClosedLoop`) with a
controller. :func:`closed_loop` hands that loop to the caller instead.
"""

from __future__ import annotations

import inspect
import math
import time as _time
from dataclasses import dataclass

import numpy as np

from tracksusp.controller import Controller, Passive
from tracksusp.errors import AttitudeError, DesignError, LiftOffError, check_choice, check_positive
from tracksusp.geometry import hull_geometry
from tracksusp.road import corner_excitation
from tracksusp.signals import canonical
from tracksusp.sim.excitation import (
    check_point_contact,
    check_road_interpolation,
    default_start,
    road_name,
    road_profile,
    running_gear_road,
)
from tracksusp.sim.loop import ClosedLoop, check_finite_states
from tracksusp.sim.plant import build_plant
from tracksusp.sim.rk4 import DEFAULT_BLOCK
from tracksusp.sim.runners import LinearRunner, NonlinearRunner, substeps
from tracksusp.sim.trajectory import Trajectory
from tracksusp.track import with_track_tension
from tracksusp.vehicle import Vehicle

__all__ = [
    "simulate",
    "closed_loop",
    "MODELS",
    "MAX_AIRBORNE_S",
    "longest_airborne",
    "check_ground_contact",
]

#: The two models a run can use.
MODELS = ("linear", "nonlinear")


def simulate(
    vehicle: Vehicle,
    road,
    speed: float,
    duration: float,
    model: str = "linear",
    controller: Controller | None = None,
    *,
    dofs=None,
    wheels: str | None = None,
    dt: float = 1.0e-3,
    step: float | None = None,
    initial=None,
    phi0: float | None = None,
    z0: float | None = None,
    start: float | None = None,
    geometry: str = "exact",
    bump_stops: bool = True,
    lift_off: bool = True,
    stop_stiffness: float | None = None,
    stop_progression: float | None = None,
    block: int = DEFAULT_BLOCK,
    envelope: bool = False,
    track: bool = False,
) -> Trajectory:
    """Drive ``vehicle`` over ``road`` at constant ``speed`` for ``duration`` seconds.

    Parameters
    ----------
    vehicle : Vehicle
    road : Profile, TwoTrackRoad, RoadCase or None
        The road (:mod:`tracksusp.road`); ``None`` is a flat road (free motion from
        ``initial``/``phi0``). A bounce–pitch model on a two-track road sees the mean of the
        tracks under each station.
    speed : float
        V (m/s), > 0.
    duration : float
        Simulated time (s), > 0; a multiple of ``dt``.
    model : {"linear", "nonlinear"}
    controller : Controller, optional
        Active/semi-active controller (:class:`tracksusp.controller.Controller`), called every
        ``controller.dt`` (a multiple of ``dt``) through :class:`~tracksusp.sim.ClosedLoop`;
        the command is limited to ``±force_limit`` and held until the next call. ``None`` or
        ``Passive`` for the passive vehicle (one compiled call per ``block`` RK4 steps).
    dofs : tuple of str, optional
        ``("bounce", "pitch")`` or ``("bounce", "pitch", "roll")``; default the controller's
        ``dofs`` or ``("bounce", "pitch")``.
    wheels : {"rigid", "unsprung"}, optional
        Default the controller's ``wheels`` or ``"rigid"``.
    dt : float
        Output step (s), default 1 ms.
    step : float, optional
        RK4 step of the nonlinear model (s); must divide ``dt``. Default: the largest of
        ``dt/n`` not above :data:`~tracksusp.sim.runners.RIGID_STEP` (1 ms) /
        :data:`~tracksusp.sim.runners.UNSPRUNG_STEP` (0.5 ms); a step beyond RK4's stability
        limit is rejected.
    initial : dict or array_like, optional
        Initial state as deviations from static equilibrium: ``{"phi": 0.05, "z_dot": 0.1}``
        (aliases of :mod:`tracksusp.signals` accepted: ``pitch``, ``bounce``...) or a full
        vector in the model's state order.
    phi0, z0 : float, optional
        Shortcuts for the initial pitch (rad) and bounce (m) deviations.
    start : float, optional
        Road position of the CG at t = 0 (m). Default 0, or for a road starting at x_a the
        position putting the rear station on x_a.
    geometry, bump_stops, lift_off, stop_stiffness, stop_progression
        Nonlinear-model options (:func:`tracksusp.sim.plant.build_plant`).
    block : int
        RK4 steps per compiled call (passive runs).
    envelope : bool, default False
        Drive every station on the wheel envelope of the road
        (:func:`tracksusp.road.wheel_envelope` with ``vehicle.wheel_radius``; two-track roads
        per track), computed once per run on the envelope grid over the stretch the stations
        cover. Needs a positive ``vehicle.wheel_radius``. (A :class:`~tracksusp.road.HalfRound`
        given a ``wheel_radius`` is already a wheel-centre path: do not envelope it twice.)
    track : bool, default False
        Model the track (:mod:`tracksusp.track`): the static belt tension and the runs'
        geometric stiffness at the end stations (:func:`tracksusp.track.with_track_tension`)
        and the bridging of the shoes (``vehicle.track.shoe_pitch``, a running maximum of the
        profile over one shoe, taken on the envelope grid before the wheel envelope). Needs
        ``vehicle.track``.

    Returns
    -------
    Trajectory
        ``t`` (s) and signals (SI; hull coordinates, deflections and forces as deviations from
        static equilibrium): ``z, phi[, psi]`` (aliases ``bounce``, ``pitch``, ``roll``),
        ``z_dot``..., ``z_acc, phi_acc[, psi_acc]``, ``acc_<crew>``; per corner ``defl[i]``,
        ``defl_dot[i]``, ``force[i]`` (dynamic station force on the hull, per side),
        ``force_total[i]``, ``lift_off[i]`` (1 when the wheel is off the ground; the linear
        model only flags it), ``w[i]``, ``wdot[i]``, and with a controller ``u[i]`` (delivered
        actuator force) and ``u_cmd[i]`` (limited command). The nonlinear model adds
        ``spring_force[i]``, ``damper_force[i]``, ``stop_force[i]``, ``contact[i]``,
        ``contact_total[i]`` and ``bump_stop[i]`` (+1 on the bump stop, −1 on the rebound
        stop, 0 between); unsprung wheels add ``y[i]``, ``y_dot[i]``. (The element forces are
        the spring/damper/stop laws at the current deflection; while a rigid wheel is off the
        ground the force acting on the hull, ``force_total``, is 0.) ``meta`` records the
        model, road, speed, integration step, static equilibrium, wall time and controller
        statistics.

    See Also
    --------
    closed_loop : the same run, stepped one controller sample at a time by your own loop.

    Examples
    --------
    >>> import tracksusp
    >>> from tracksusp.road import SineRoad
    >>> traj = tracksusp.simulate(tracksusp.m113(), SineRoad(0.1, 8.0), 8.0, 5.0)
    >>> traj.to_pandas(["pitch", "z"]).attrs["units"]["phi"]
    'rad'

    Raises
    ------
    DesignError
        Bad arguments (non-positive speed or duration, a step too large for stability, a road
        shorter than the drive, NaN in the road...), each naming the argument; ``road`` with
        a bare :class:`~tracksusp.road.HalfRound` (``wheel_radius = 0``: unbounded slope)
        without ``envelope``, or road samples whose interpolating cubic leaves the profile
        (:mod:`tracksusp.sim.excitation`).
    NumericalError
        The integration produced NaN/inf (with the time it happened), or no static
        equilibrium exists.
    """
    t_wall = _time.perf_counter()
    run = _prepare(
        vehicle,
        road,
        speed,
        duration,
        model,
        controller,
        dofs=dofs,
        wheels=wheels,
        dt=dt,
        step=step,
        initial=initial,
        phi0=phi0,
        z0=z0,
        start=start,
        geometry=geometry,
        bump_stops=bump_stops,
        lift_off=lift_off,
        stop_stiffness=stop_stiffness,
        stop_progression=stop_progression,
        block=block,
        envelope=envelope,
        track=track,
    )
    if not run.passive:
        return check_attitude(run.loop(t_wall).run())
    runner, N = run.runner, run.n_samples
    X = np.empty((runner.n_x, N + 1), order="F")
    X[:, 0] = run.x0
    X[:, 1:] = runner.advance(run.x0, 0, N, np.zeros(0))
    check_finite_states(X[:, 1:], 0.0, run.dt)
    Y = runner.outputs(X, np.zeros((0, N + 1)))
    meta = dict(run.meta)
    if controller is not None:
        meta["controller_stats"] = controller.stats()
    meta.update(runner.meta())
    meta["wall_time"] = _time.perf_counter() - t_wall
    meta["real_time_factor"] = N * run.dt / max(meta["wall_time"], 1e-12)
    return check_attitude(Trajectory(np.arange(N + 1) * run.dt, runner.all_names, Y, meta))


#: Largest hull attitude a result may show (rad): beyond it the hull has flipped or the
#: small-travel suspension model no longer describes it, and numbers would mislead.
MAX_ATTITUDE = math.pi / 4


def check_attitude(traj: Trajectory) -> Trajectory:
    """Return ``traj``, or raise when its pitch or roll goes beyond ±45° (:data:`MAX_ATTITUDE`).

    Raises
    ------
    AttitudeError
        A :class:`~tracksusp.errors.NumericalError` with the angle reached, the time and the
        trajectory, instead of printing numbers of a hull that flipped
        (the speed, roughness or initial state is outside what the model describes).
    """
    for name, what in (("phi", "pitched"), ("psi", "rolled")):
        if name in traj.signals:
            a = np.abs(np.asarray(traj[name]))
            k = int(np.argmax(a))
            if a[k] > MAX_ATTITUDE:
                raise AttitudeError(
                    f"the hull {what} {math.degrees(a[k]):.3g}° (beyond ±45°)",
                    time=float(traj.t[k]),
                    trajectory=traj,
                )
    return traj


#: Longest time (s) every road wheel may be off the ground at once. Beyond it the run is a
#: jump, not a ride: after 0.2 s of free flight the hull lands at g·t/2 ≈ 1 m/s from
#: g·t²/8 ≈ 5 cm, and its ride numbers would describe the landing, not the road.
MAX_AIRBORNE_S = 0.2


def longest_airborne(traj: Trajectory) -> tuple[float, float]:
    """The longest stretch during which every road wheel was off the ground at once.

    Returns
    -------
    (duration, start) : tuple of float
        Seconds; ``(0.0, nan)`` for a run that never left the ground or has no lift-off
        signals (the linear model).
    """
    names = traj.names_like("lift_off")
    if not names or traj.t.size < 2:
        return 0.0, math.nan
    up = np.all(traj.stack("lift_off") > 0.5, axis=1)
    if not up.any():
        return 0.0, math.nan
    edges = np.flatnonzero(np.diff(np.concatenate(([0], up.astype(np.int8), [0]))))
    starts, ends = edges[::2], edges[1::2]
    k = int(np.argmax(ends - starts))
    return float((ends[k] - starts[k]) * traj.dt), float(traj.t[starts[k]])


def check_ground_contact(traj: Trajectory, max_airborne: float = MAX_AIRBORNE_S) -> Trajectory:
    """Return ``traj``, or raise :class:`~tracksusp.errors.LiftOffError` when every road wheel
    was off the ground (its ``lift_off[...]`` signal set) for longer than ``max_airborne``
    seconds at a stretch (:func:`longest_airborne`). A run without lift-off signals (the
    linear model) passes. Studies that drive many cases record the stretch instead
    (:func:`tracksusp.study.compare.run_comparison` warns)."""
    airborne, start = longest_airborne(traj)
    if airborne > max_airborne:
        raise LiftOffError(
            f"every road wheel left the ground for {airborne:.3g} s (longer than "
            f"{max_airborne:g} s): the vehicle jumped; slower, or a smaller obstacle",
            time=start,
            airborne=airborne,
            trajectory=traj,
        )
    return traj


def closed_loop(
    vehicle: Vehicle,
    road,
    speed: float,
    duration: float,
    model: str = "linear",
    controller: Controller | None = None,
    **options,
) -> ClosedLoop:
    """The run :func:`simulate` would make with ``controller``, as a :class:`ClosedLoop` for
    your own loop (do-mpc's ``make_step`` manner).

    Parameters
    ----------
    vehicle, road, speed, duration, model
        As in :func:`simulate`.
    controller : Controller
        An active controller (with an actuator): the loop takes its measurement model,
        actuators and sample time ``dt`` from it; you call its ``step`` yourself.
    **options
        The keyword options of :func:`simulate` (``dofs``, ``wheels``, ``dt``, ``step``,
        ``initial``, ``phi0``, ``z0``, ``start``, ``geometry``, ``bump_stops``, ``lift_off``,
        ``stop_stiffness``, ``stop_progression``).

    Returns
    -------
    ClosedLoop
        At t = 0: ``y = loop.measurement``, then ``y = loop.make_step(force)`` per
        controller sample until ``loop.done``; ``loop.trajectory()`` is what :func:`simulate`
        returns for the same forces. ``controller.reset()`` has been called.

    Raises
    ------
    DesignError
        As :func:`simulate`, or a passive controller (no actuator to drive).

    Examples
    --------
    >>> loop = closed_loop(v, road, 10.0, 5.0, "nonlinear", controller=lqr)  # doctest: +SKIP
    >>> y = loop.measurement                                                   # doctest: +SKIP
    >>> while not loop.done:                                                   # doctest: +SKIP
    ...     y = loop.make_step(lqr.step(y))
    >>> traj = loop.trajectory()                                               # doctest: +SKIP
    """
    t_wall = _time.perf_counter()
    defaults = _keyword_defaults()
    unknown = sorted(set(options) - set(defaults))
    if unknown:
        raise DesignError(
            unknown[0], options[unknown[0]], "an option of simulate: " + ", ".join(defaults)
        )
    if controller is None or _is_passive(controller):
        raise DesignError("controller", controller, "an active controller with an actuator")
    run = _prepare(vehicle, road, speed, duration, model, controller, **{**defaults, **options})
    controller.reset()
    return run.loop(t_wall)


def _keyword_defaults() -> dict:
    """The keyword-only options of :func:`simulate` and their defaults (one source)."""
    return {
        name: p.default
        for name, p in inspect.signature(simulate).parameters.items()
        if p.kind is inspect.Parameter.KEYWORD_ONLY
    }


@dataclass(frozen=True, eq=False)
class _Run:
    """A checked run: the runner at its initial state and what the loop needs."""

    runner: object
    vehicle: Vehicle
    road: object
    speed: float
    start: float
    controller: Controller | None
    passive: bool
    x0: np.ndarray
    n_samples: int
    per_call: int
    dt: float
    meta: dict

    def loop(self, wall_start: float) -> ClosedLoop:
        return ClosedLoop(
            self.runner,
            self.controller,
            self.vehicle,
            self.road,
            self.speed,
            self.start,
            self.x0,
            self.n_samples,
            self.per_call,
            self.dt,
            self.meta,
            wall_start,
        )


def _prepare(
    vehicle,
    road,
    speed,
    duration,
    model,
    controller,
    *,
    dofs,
    wheels,
    dt,
    step,
    initial,
    phi0,
    z0,
    start,
    geometry,
    bump_stops,
    lift_off,
    stop_stiffness,
    stop_progression,
    block,
    envelope=False,
    track=False,
) -> _Run:
    """Check the arguments of :func:`simulate` and build the runner at its initial state."""
    if not isinstance(vehicle, Vehicle):
        raise DesignError("vehicle", vehicle, "a tracksusp Vehicle")
    V = check_positive("speed", speed, "m/s")
    T = check_positive("duration", duration, "s")
    dt = check_positive("dt", dt, "s")
    check_choice("model", model, MODELS)
    if controller is not None and not isinstance(controller, Controller):
        raise DesignError("controller", controller, "a tracksusp.active Controller or None")
    passive = _is_passive(controller)
    if dofs is None:
        dofs = tuple(controller.dofs) if controller is not None else ("bounce", "pitch")
    dofs = tuple(dofs)
    if wheels is None:
        wheels = controller.wheels if controller is not None else "rigid"
    check_choice("wheels", wheels, ("rigid", "unsprung"))
    N = int(round(T / dt))
    if N < 1 or abs(N * dt - T) > 1e-6 * dt:
        raise DesignError("duration", duration, f"a positive multiple of dt = {dt:g} s")
    m_ctrl = 0
    if not passive:
        cdt = check_positive("controller.dt", controller.dt, "s")
        m_ctrl = int(round(cdt / dt))
        if m_ctrl < 1 or abs(m_ctrl * dt - cdt) > 1e-9 * cdt:
            raise DesignError("controller.dt", cdt, f"a multiple of the output step dt = {dt:g} s")
    road_ = road_profile(road)
    check_point_contact(road_, envelope)
    geo = hull_geometry(vehicle, dofs)
    x0 = default_start(road_, geo, vehicle.x) if start is None else _finite("start", start)
    t = np.arange(N + 1) * dt
    road_in = road_
    radius = pitch = 0.0
    if track:
        if vehicle.track is None:
            raise DesignError(
                "track", track, f"a vehicle with a [vehicle.track] table ({vehicle.name} has none)"
            )
        pitch = float(vehicle.track.shoe_pitch)
        vehicle = with_track_tension(vehicle, vehicle.track)
    if envelope:
        radius = float(vehicle.wheel_radius)
        if not radius > 0.0:
            raise DesignError(
                "vehicle.wheel_radius", vehicle.wheel_radius, "a positive radius (m) for envelope"
            )
    if radius > 0.0 or pitch > 0.0:
        xs = np.asarray(vehicle.x, dtype=float)
        extent = (x0 + float(np.min(xs)), x0 + float(np.max(xs)) + V * N * dt)
        road_ = running_gear_road(road_, radius, pitch, extent)
    W, WD = corner_excitation(road_, geo, vehicle.x, V, t, x0)
    check_road_interpolation(road_, geo, vehicle.x, V, t, x0, W, WD)
    actuator = None if passive else controller.actuator

    if model == "linear":
        runner = LinearRunner(vehicle, dofs, wheels, actuator, dt, W, WD)
    else:
        opts = {}
        if stop_stiffness is not None:
            opts["stop_stiffness"] = stop_stiffness
        if stop_progression is not None:
            opts["stop_progression"] = stop_progression
        plant = build_plant(
            vehicle,
            dofs,
            wheels,
            actuator,
            geometry=geometry,
            bump_stops=bump_stops,
            lift_off=lift_off,
            **opts,
        )
        n_sub = substeps(plant, wheels, dt, step)
        n_block = int(block) if passive else m_ctrl * n_sub
        if n_block < 1:
            raise DesignError("block", block, "a positive number of steps per compiled call")
        runner = NonlinearRunner(plant, dt, n_sub, W, WD, n_block)
    dev = _initial_deviation(runner.states, initial, phi0, z0)
    meta = {
        "model": model,
        "speed": V,
        "speed_kmh": V * 3.6,
        "duration": N * dt,
        "dt": dt,
        "road": road_name(road_in),
        "road_repr": repr(road_in),
        "road_start": x0,
        "dofs": dofs,
        "wheels": wheels,
        "controller": "passive" if passive else getattr(controller, "name", "controller"),
        "envelope": bool(envelope),
        "track": bool(track),
        "wheel_radius": radius,
        "shoe_pitch": pitch,
    }
    return _Run(
        runner, vehicle, road_, V, x0, controller, passive, runner.x_init(dev), N, m_ctrl, dt, meta
    )


def _is_passive(controller) -> bool:
    return controller is None or isinstance(controller, Passive) or controller.actuator is None


# ---------------------------------------------------------------------------------------------
# initial conditions
# ---------------------------------------------------------------------------------------------
def _initial_deviation(states, initial, phi0, z0) -> np.ndarray:
    dev = np.zeros(len(states))
    index = {s: i for i, s in enumerate(states)}
    if initial is not None:
        if isinstance(initial, dict):
            for key, val in initial.items():
                name = canonical(key)
                if name not in index:
                    raise DesignError(
                        "initial", key, "state names of the model: " + ", ".join(states)
                    )
                dev[index[name]] = _finite("initial", val)
        else:
            arr = np.asarray(initial, dtype=float).ravel()
            if arr.size != len(states) or not np.all(np.isfinite(arr)):
                raise DesignError(
                    "initial", initial, f"{len(states)} finite values in the order {states}"
                )
            dev[:] = arr
    if phi0 is not None:
        dev[index["phi"]] = _finite("phi0", phi0)
    if z0 is not None:
        dev[index["z"]] = _finite("z0", z0)
    return dev


def _finite(field, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise DesignError(field, value, "a finite number") from None
    if not math.isfinite(v):
        raise DesignError(field, value, "a finite number")
    return v
