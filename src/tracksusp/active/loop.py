"""A closed loop on the LTI hull model: controller design checks without the nonlinear plant.

:func:`simulate_lti` drives the LTI ``hull_model`` (with the controller's actuators, their
first-order lag and force limit) over a road at constant speed, calls the controller every
``controller.dt`` with a :class:`~tracksusp.active.base.Measurement` and holds its command.
The plant is advanced on a fine grid (``substeps`` per controller sample) with the exact
sampled solution for inputs linear between grid points (road height and road velocity each
interpolated linearly, the command held), so the only approximation is that interpolation.

It is the linear counterpart of :func:`tracksusp.simulate` (the nonlinear plant): same
controller interface, same signal names for what both provide.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tracksusp.active.base import ActuatorSpec, Controller, Measurement, Passive
from tracksusp.active.model import design_vehicle, foh_discretise
from tracksusp.errors import DesignError, check_positive
from tracksusp.lti import hull_model
from tracksusp.road import station_excitation
from tracksusp.vehicle import Vehicle

__all__ = ["LTITrajectory", "simulate_lti"]


@dataclass(frozen=True, eq=False)
class LTITrajectory:
    """Result of :func:`simulate_lti`.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Times (s) of the fine grid.
    signals : dict of str to ndarray
        ``z``, ``phi``, ``z_dot``, ``phi_dot``, ``z_acc``, ``phi_acc``, ``acc_<crew>``,
        ``defl[i]``, ``defl_dot[i]``, ``w[i]``, ``wdot[i]`` (every corner), ``u[i]`` (delivered
        actuator force per side, N) and ``u_cmd[i]`` (limited command, N) for every actuated
        corner (the names of :func:`tracksusp.simulate`), and ``pitch`` / ``bounce`` aliases of
        ``phi`` / ``z``. Each shape (n,).
    controller : str
    speed : float
    stats : dict
        The controller's :meth:`~tracksusp.active.base.Controller.stats` after the run.
    actuated : tuple of int
        1-based actuated stations (empty for a passive run).
    multiplicity : float
        Physical actuators per actuator signal (2: both sides).
    """

    t: np.ndarray
    signals: dict = field(repr=False)
    controller: str = ""
    speed: float = 0.0
    stats: dict = field(default_factory=dict)
    actuated: tuple = ()
    multiplicity: float = 2.0

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.signals[name]
        except KeyError:
            raise DesignError("signal", name, "one of " + ", ".join(self.signals)) from None

    def __contains__(self, name: str) -> bool:
        return name in self.signals

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.signals)


def simulate_lti(
    vehicle: Vehicle,
    road,
    speed: float,
    duration: float,
    controller: Controller | None = None,
    substeps: int = 10,
    x0: float | None = None,
    dofs=("bounce", "pitch"),
) -> LTITrajectory:
    """Closed-loop run of ``controller`` on the LTI hull (rigid wheels) over ``road``.

    Parameters
    ----------
    vehicle : Vehicle
        The plant (passive dampers removed where the controller's actuators replace them).
    road : tracksusp.road.Profile
        One road profile (both tracks the same in the bounce–pitch model).
    speed : float
        Constant forward speed (m/s).
    duration : float
        Simulated time (s).
    controller : Controller, optional
        ``None`` or :class:`Passive`: the passive vehicle.
    substeps : int
        Plant grid points per controller sample.
    x0 : float, optional
        Road position of the CG at t = 0 (m); default puts the rear station at x = 0 (so
        roads starting at 0 are covered).

    Returns
    -------
    LTITrajectory
    """
    v = check_positive("speed", speed, "m/s")
    duration = check_positive("duration", duration, "s")
    if controller is None:
        controller = Passive()
    if not isinstance(controller, Controller):
        raise DesignError("controller", controller, "a tracksusp.active Controller")
    if int(substeps) < 1:
        raise DesignError("substeps", substeps, "an integer >= 1")
    substeps = int(substeps)
    act: ActuatorSpec | None = controller.actuator
    if isinstance(controller, Passive):
        act = None
    plant_vehicle = vehicle if act is None else design_vehicle(vehicle, act)
    stations = () if act is None else act.stations
    sys = hull_model(plant_vehicle, dofs, "rigid", actuators=stations)
    A0 = np.asarray(sys.A)
    B0 = np.asarray(sys.B)
    C0 = np.asarray(sys.C)
    D0 = np.asarray(sys.D)
    n_h = A0.shape[0]
    xs = vehicle.x
    n_w = xs.size
    n_u = len(stations)
    if len(tuple(dofs)) != 2:
        raise DesignError("dofs", dofs, "('bounce', 'pitch') for simulate_lti")
    tau = 0.0 if act is None else act.time_constant
    lim = np.inf if act is None else act.force_limit
    # plant state: hull x, then delivered force f when lagged; input vector v = (w, wdot, u)
    lagged = n_u > 0 and tau > 0.0
    n = n_h + (n_u if lagged else 0)
    A = np.zeros((n, n))
    A[:n_h, :n_h] = A0
    Bv = np.zeros((n, 2 * n_w + n_u))
    Bv[:n_h, : 2 * n_w] = B0[:, : 2 * n_w]
    if lagged:
        A[:n_h, n_h:] = B0[:, 2 * n_w :]
        A[n_h:, n_h:] = -np.eye(n_u) / tau
        Bv[n_h:, 2 * n_w :] = np.eye(n_u) / tau
    elif n_u:
        Bv[:n_h, 2 * n_w :] = B0[:, 2 * n_w :]
    dt = controller.dt
    h = dt / substeps
    Phi, G1, G2 = foh_discretise(A, h)
    M0 = G1 @ Bv
    M1 = G2 @ Bv / h
    n_steps = int(round(duration / dt))
    n_t = n_steps * substeps + 1
    t = np.arange(n_t) * h
    if x0 is None:
        x0 = -float(xs.min())
    exc = station_excitation(road, xs, v, t, x0=x0)
    W = exc.w
    Wd = exc.wdot

    now = [0.0]

    def preview(tau_arr):
        tau_arr = np.atleast_1d(np.asarray(tau_arr, dtype=float))
        pos = x0 + v * (now[0] + tau_arr)[:, None] + xs[None, :]
        hh, ss = road.height_and_slope(pos)
        return np.asarray(hh), v * np.asarray(ss)

    X = np.zeros(n)
    u = np.zeros(n_u)
    out = np.zeros((n_t, C0.shape[0]))
    states = np.zeros((n_t, n))
    cmd = np.zeros((n_t, n_u))
    controller.reset()
    hull_acc = np.zeros(2)
    iacc = [sys.output_labels.index("z_acc"), sys.output_labels.index("phi_acc")]
    idefl = [sys.output_labels.index(f"defl[{i + 1}]") for i in range(n_w)]
    irate = [sys.output_labels.index(f"defl_dot[{i + 1}]") for i in range(n_w)]

    def outputs(Xk, k, uk):
        f = Xk[n_h:] if lagged else uk
        vin = np.concatenate([W[k], Wd[k], f])
        return C0 @ Xk[:n_h] + D0 @ vin

    for k in range(n_t - 1):
        if k % substeps == 0:
            f_now = X[n_h:] if lagged else np.clip(u, -lim, lim)
            y = outputs(X, k, f_now)
            now[0] = t[k]
            m = Measurement(
                t=t[k],
                x=X[:n_h].copy(),
                w=W[k].copy(),
                wdot=Wd[k].copy(),
                defl=y[idefl],
                defl_dot=y[irate],
                hull_acc=hull_acc.copy(),
                force=f_now.copy() if n_u else np.zeros(0),
                preview=preview,
                speed=v,
            )
            if n_u:
                u = np.asarray(controller.force(m), dtype=float).reshape(n_u)
                u = np.clip(u, -lim, lim)
        uk = u if n_u else np.zeros(0)
        vk = np.concatenate([W[k], Wd[k], uk])
        vk1 = np.concatenate([W[k + 1], Wd[k + 1], uk])
        states[k] = X
        cmd[k] = uk
        out[k] = outputs(X, k, uk)
        hull_acc = out[k][iacc]
        X = Phi @ X + M0 @ vk + M1 @ (vk1 - vk)
        if not np.all(np.isfinite(X)):
            from tracksusp.errors import NumericalError

            raise NumericalError("LTI closed loop diverged", time=t[k + 1])
    states[-1] = X
    cmd[-1] = u if n_u else np.zeros(0)
    out[-1] = outputs(X, n_t - 1, cmd[-1])
    signals = {name: out[:, i] for i, name in enumerate(sys.output_labels)}
    signals["pitch"] = signals["phi"]
    signals["bounce"] = signals["z"]
    for c in range(n_w):
        signals[f"w[{c + 1}]"] = W[:, c]
        signals[f"wdot[{c + 1}]"] = Wd[:, c]
    for j, st in enumerate(stations):
        signals[f"u_cmd[{st}]"] = cmd[:, j]
        signals[f"u[{st}]"] = states[:, n_h + j] if lagged else np.clip(cmd[:, j], -lim, lim)
    return LTITrajectory(
        t=t,
        signals=signals,
        controller=controller.name,
        speed=v,
        stats=dict(controller.stats()),
        actuated=tuple(stations),
    )
