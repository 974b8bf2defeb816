"""The closed loop: a sampled controller on a simulated plant, one step at a time.

:class:`ControllerView` turns the plant's outputs into the controller's
:class:`~tracksusp.controller.Measurement` (in the controller's own model: its state order,
corners and actuators) and the controller's forces back into plant inputs.
:class:`ClosedLoop` is the public one-step API in the spirit of do-mpc's ``make_step``:
``y = loop.make_step(controller.step(y))`` until ``loop.done``. Controllers are called every
``controller.dt`` (a multiple of the output step); the command is limited to
``±force_limit`` and held (zero-order) until the next call; a finite actuator bandwidth is a
first-order lag, simulated as plant states. A semi-active controller
(:class:`~tracksusp.semi_active_damper.SemiActiveSpec`) commands damping coefficients
instead: they are clipped to ``[c_min, c_max]`` and held, and the plant turns them into the
force ``−c·ḋ`` at every integration step (trajectory signals ``c_cmd[i]``, ``c_damper[i]``,
``damper_power[i]``; ``u[i]`` is the damper's force).
"""

from __future__ import annotations

import math
import time as _time

import numpy as np

from tracksusp.controller import Controller, Measurement
from tracksusp.errors import DesignError, NumericalError
from tracksusp.geometry import HullGeometry, hull_geometry
from tracksusp.linear.model import linear_model
from tracksusp.road import corner_excitation
from tracksusp.semi_active_damper import is_semi_active
from tracksusp.sim.trajectory import Trajectory
from tracksusp.vehicle import Vehicle

__all__ = ["ClosedLoop", "ControllerView", "check_finite_states"]


class ControllerView:
    """Maps plant outputs to a controller's :class:`~tracksusp.controller.Measurement` and its
    forces back to the plant.

    The controller's model (its ``dofs``, ``wheels`` and actuated stations) and the simulated
    plant may differ (a bounce–pitch LQR on a roll plant, rigid-wheel MPC on unsprung wheels):
    corners are matched by station and side (averaged where one stands for several) and the
    controller's per-corner forces are shared among the plant corners they stand for.

    Parameters
    ----------
    controller : Controller
        With an :class:`~tracksusp.controller.ActuatorSpec`.
    vehicle : Vehicle
    runner : LinearRunner or NonlinearRunner
    road : Profile or TwoTrackRoad
    speed : float
        V (m/s).
    start : float
        Road position of the CG at t = 0 (m).
    """

    def __init__(self, controller: Controller, vehicle: Vehicle, runner, road, speed, start):
        self.c = controller
        act = controller.actuator
        ctrl_model = linear_model(vehicle, controller.dofs, controller.wheels, act.stations)
        self.ctrl_states = tuple(ctrl_model.system.state_labels)
        self.ctrl_geo = hull_geometry(vehicle, controller.dofs)
        self.plant_geo = runner.geo
        names = runner.all_names
        self.index = {n: i for i, n in enumerate(names)}
        self.runner = runner
        self.road, self.speed, self.start = road, speed, start
        self.station_x = vehicle.x
        self.ctrl_act = tuple(
            c
            for c in range(self.ctrl_geo.n_corners)
            if self.ctrl_geo.station[c] + 1 in act.stations
        )
        # corner maps: controller corner -> list of plant corners (averaged)
        self.to_plant = self._corner_map(self.ctrl_geo, self.plant_geo)
        self.to_ctrl = self._corner_map(self.plant_geo, self.ctrl_geo)
        # selection matrices: measurement pieces = S @ (plant outputs)
        ny = len(names)
        self.Sx = np.zeros((len(self.ctrl_states), ny))
        for i, st in enumerate(self.ctrl_states):
            kind, rows = self._state_source(st)
            for r in rows:
                self.Sx[i, r] += 1.0 / len(rows)
        self.Sd = self._corner_selector("defl", ny)
        self.Sdd = self._corner_selector("defl_dot", ny)
        self.Sa = np.zeros((self.ctrl_geo.n_dofs, ny))
        for i, c in enumerate(self.ctrl_geo.coords):
            if f"{c}_acc" in self.index:
                self.Sa[i, self.index[f"{c}_acc"]] = 1.0
        self.force_map = self._force_map(runner.actuated)
        Su = np.zeros((len(runner.actuated), ny))
        for i, c in enumerate(runner.actuated):
            Su[i, self.index["u" + self.plant_geo.suffix[c]]] = 1.0
        self.Sf = np.linalg.pinv(self.force_map) @ Su if Su.size else np.zeros((0, ny))
        self.same_corners = self.ctrl_geo.suffix == self.plant_geo.suffix

    def _corner_selector(self, base: str, ny: int) -> np.ndarray:
        S = np.zeros((self.ctrl_geo.n_corners, ny))
        for c, pcs in enumerate(self.to_ctrl):
            for p in pcs:
                S[c, self.index[base + self.plant_geo.suffix[p]]] += 1.0 / len(pcs)
        return S

    @staticmethod
    def _corner_map(src: HullGeometry, dst: HullGeometry) -> list[list[int]]:
        """For each corner of ``dst``, the corners of ``src`` that stand for it."""
        out = []
        for c in range(dst.n_corners):
            k, side = dst.station[c], dst.side[c]
            match = [
                j
                for j in range(src.n_corners)
                if src.station[j] == k and (side == "both" or src.side[j] in (side, "both"))
            ]
            out.append(match)
        return out

    def _corner_of(self, geo: HullGeometry, suffix: str) -> int:
        return geo.suffix.index(suffix)

    def _state_source(self, name: str):
        if name in self.index:
            return ("row", [self.index[name]])
        base = name.split("[")[0]
        if name in ("psi", "psi_dot"):
            return ("zero", [])
        if base.startswith("y"):
            # wheel coordinate of the controller model
            dot = base.endswith("_dot")
            side_base = base[:-4] if dot else base  # "y", "yL", "yR"
            suffix = side_base[1:] + "[" + name.split("[", 1)[1]
            cc = self._corner_of(self.ctrl_geo, suffix)
            rows = []
            for pc in self.to_ctrl[cc]:
                psfx = self.plant_geo.suffix[pc]
                pname = ("y_dot" if dot else "y") + psfx
                if pname in self.index:
                    rows.append(self.index[pname])
                else:  # rigid plant: the wheel follows the road
                    rows.append(self.index[("wdot" if dot else "w") + psfx])
            return ("mean", rows)
        raise DesignError(
            "controller.dofs", name, "a controller model whose states the plant provides"
        )

    def _force_map(self, plant_actuated) -> np.ndarray:
        """Matrix T (n_plant_act, n_ctrl_act): plant forces = T @ controller forces."""
        T = np.zeros((len(plant_actuated), len(self.ctrl_act)))
        for i, pc in enumerate(plant_actuated):
            k, side = self.plant_geo.station[pc], self.plant_geo.side[pc]
            js = [
                j
                for j, cc in enumerate(self.ctrl_act)
                if self.ctrl_geo.station[cc] == k
                and (side == "both" or self.ctrl_geo.side[cc] in (side, "both"))
            ]
            for j in js:
                T[i, j] = 1.0 / len(js)
        return T

    def measurement(self, t: float, k: int, y: np.ndarray) -> Measurement:
        """The Measurement at output sample ``k`` (time ``t``) from the plant outputs ``y``."""
        if self.same_corners:
            w, wd = self.runner.W[k], self.runner.WD[k]
        else:
            w2, wd2 = corner_excitation(
                self.road, self.ctrl_geo, self.station_x, self.speed, [t], self.start
            )
            w, wd = w2[0], wd2[0]
        road, geo, sx, V, x0 = self.road, self.ctrl_geo, self.station_x, self.speed, self.start
        hi = road.domain[1]

        def preview(tau):
            tau = np.atleast_1d(np.asarray(tau, dtype=float))
            tt = t + np.maximum(tau, 0.0)
            # hold the road's end beyond its extent (a finite road ends somewhere)
            tmax = (hi - x0 - float(np.max(sx))) / V if math.isfinite(hi) else math.inf
            return corner_excitation(road, geo, sx, V, np.minimum(tt, tmax), x0)

        return Measurement(
            t=t,
            x=self.Sx @ y,
            w=np.array(w),
            wdot=np.array(wd),
            defl=self.Sd @ y,
            defl_dot=self.Sdd @ y,
            hull_acc=self.Sa @ y,
            force=self.Sf @ y,
            preview=preview,
            speed=V,
        )


class ClosedLoop:
    """A plant on a road under a sampled controller, stepped one controller sample at a time.

    The simulator's side of do-mpc's short loop (``u = mpc.make_step(x); y = sim.make_step(u)``):
    :attr:`measurement` is what the controller sees now, :meth:`make_step` applies a force
    command, advances the plant by one controller sample (``controller.dt``, the command held)
    and returns the next measurement. :func:`tracksusp.sim.simulate` runs exactly this loop
    (:meth:`run`); build one for your own loop with :func:`tracksusp.sim.closed_loop`::

        loop = closed_loop(vehicle, road, speed, duration, "nonlinear", controller=c)
        y = loop.measurement
        while not loop.done:
            y = loop.make_step(c.step(y))
        traj = loop.trajectory()

    Parameters
    ----------
    runner : LinearRunner or NonlinearRunner
        The plant (built for the controller's actuators and ``controller.dt``).
    controller : Controller
        Supplies the measurement model (``dofs``, ``wheels``), the actuators and ``dt``; its
        :meth:`~tracksusp.controller.Controller.step` is called only by :meth:`run`.
    vehicle : Vehicle
    road : Profile or TwoTrackRoad
    speed : float
        V (m/s).
    start : float
        Road position of the CG at t = 0 (m).
    x0 : ndarray, shape (n_x,)
        Initial plant state (in the runner's coordinates).
    n_samples : int
        Output samples of the run, N (the run ends at ``t = N·dt``).
    per_call : int
        Output samples per controller sample (``controller.dt / dt``).
    dt : float
        Output step (s).
    meta : dict, optional
        Run description for the trajectory (model, road, speed...).
    wall_start : float, optional
        ``time.perf_counter()`` at the start of the run (for ``meta["wall_time"]``).

    Attributes
    ----------
    k : int
        Current output sample (0..N).
    x : ndarray, shape (n_x,)
        Current plant state.
    force_limit : float
        The actuators' force limit (N); commands are clipped to ``±force_limit``.
    """

    def __init__(
        self,
        runner,
        controller: Controller,
        vehicle: Vehicle,
        road,
        speed: float,
        start: float,
        x0: np.ndarray,
        n_samples: int,
        per_call: int,
        dt: float,
        meta: dict | None = None,
        wall_start: float | None = None,
    ):
        self.runner = runner
        self.controller = controller
        self.view = ControllerView(controller, vehicle, runner, road, speed, start)
        act = controller.actuator
        self.force_limit = act.force_limit
        self.semi_active = is_semi_active(act)
        # command range: forces ±force_limit, or a semi-active valve's [c_min, c_max]
        if self.semi_active:
            self._range = (act.c_min, act.c_max)
        else:
            self._range = (-act.force_limit, act.force_limit)
        self.n_samples, self.per_call, self.dt = int(n_samples), int(per_call), float(dt)
        N = self.n_samples
        self._X = np.empty((runner.n_x, N + 1), order="F")
        self._X[:, 0] = x0
        self._U = np.zeros((runner.n_u, N + 1))
        self._u = np.zeros(runner.n_u)
        self.x = np.array(x0, dtype=float)
        self.k = 0
        self.calls = 0
        self.saturated_calls = 0
        self.controller_time = 0.0
        self.meta = dict(meta or {})
        self._wall = _time.perf_counter() if wall_start is None else wall_start
        self._measurement: Measurement | None = None

    # -- the one-step API ----------------------------------------------------------------
    @property
    def t(self) -> float:
        """Current time (s)."""
        return self.k * self.dt

    @property
    def done(self) -> bool:
        """True once the run has reached its duration."""
        return self.k >= self.n_samples

    @property
    def measurement(self) -> Measurement:
        """What the controller sees at the current sample (plant outputs with the force
        command held so far)."""
        if self._measurement is None:
            y = self.runner.output_one(self.x, self.k, self._u)
            self._measurement = self.view.measurement(self.t, self.k, y)
        return self._measurement

    def make_step(self, force) -> Measurement:
        """Apply a force command for one controller sample and advance the plant.

        Parameters
        ----------
        force : array_like, shape (n_actuated_corners,)
            Per-side force command at the controller's actuated corners (N), clipped to
            ``±force_limit`` and held (zero-order) for ``per_call`` output steps (fewer at the
            end of the run). For a semi-active controller: the damping coefficients
            (N·s/m), clipped to ``[c_min, c_max]``.

        Returns
        -------
        Measurement
            The measurement at the new sample.

        Raises
        ------
        DesignError
            Wrong number of forces, or the run is already over.
        NumericalError
            A non-finite force, or the plant state became NaN/inf.
        """
        if self.done:
            raise DesignError("make_step", self.t, "a step before the end of the run")
        f = np.asarray(force, dtype=float).ravel()
        n_ctrl = len(self.view.ctrl_act)
        if f.size != n_ctrl:
            raise DesignError(
                "controller.force", f.shape, f"{n_ctrl} forces (one per actuated corner)"
            )
        tk = self.t
        if not np.all(np.isfinite(f)):
            raise NumericalError(
                f"controller {self.controller.name!r} returned a non-finite force", tk
            )
        lo, hi = self._range
        self.calls += 1
        if np.any(f > hi) or np.any(f < lo):
            self.saturated_calls += 1
        u = self.view.force_map @ np.clip(f, lo, hi)
        k0 = self.k
        k1 = min(k0 + self.per_call, self.n_samples)
        X = self.runner.advance(self.x, k0, k1, u)
        check_finite_states(X, tk, self.dt)
        self._X[:, k0 + 1 : k1 + 1] = X
        self._U[:, k0:k1] = u[:, None]
        self.x = X[:, -1].copy()
        self._u = u
        self.k = k1
        self._measurement = None
        return self.measurement

    # -- the loop and its result ---------------------------------------------------------
    def run(self) -> Trajectory:
        """Drive the loop to the end with its controller and return the trajectory:
        ``controller.reset()``, then ``y = make_step(controller.step(y))`` every sample."""
        c = self.controller
        c.reset()
        y = self.measurement
        while not self.done:
            c0 = _time.perf_counter()
            f = c.step(y)
            self.controller_time += _time.perf_counter() - c0
            y = self.make_step(f)
        return self.trajectory()

    def trajectory(self) -> Trajectory:
        """The run so far (samples 0..k) as a :class:`~tracksusp.sim.trajectory.Trajectory`.

        Signals: the plant's outputs, the delivered actuator forces ``u[i]`` and the limited
        commands ``u_cmd[i]`` (the command held at the last sample is repeated at it).
        """
        k = self.k
        X = self._X[:, : k + 1]
        U = self._U[:, : k + 1].copy()
        U[:, k] = self._u
        runner = self.runner
        Y = np.vstack([runner.outputs(X, U), U])
        cmd = "c_cmd" if self.semi_active else "u_cmd"
        names = runner.all_names + tuple(f"{cmd}{runner.geo.suffix[c]}" for c in runner.actuated)
        meta = dict(self.meta)
        meta.update(
            {
                "controller_stats": self.controller.stats(),
                "controller_calls": self.calls,
                "controller_saturated_calls": self.saturated_calls,
                "controller_time": self.controller_time,
                "controller_dt": self.controller.dt,
            }
        )
        meta.update(runner.meta())
        meta["wall_time"] = _time.perf_counter() - self._wall
        meta["real_time_factor"] = k * self.dt / max(meta["wall_time"], 1e-12)
        return Trajectory(np.arange(k + 1) * self.dt, names, Y, meta)


def check_finite_states(X: np.ndarray, t0: float, dt: float) -> None:
    """Raise :class:`~tracksusp.errors.NumericalError` (with the time) if a state in ``X``
    (shape (n_x, n), samples after ``t0``) is NaN/inf."""
    ok = np.isfinite(X).all(axis=0)
    if not ok.all():
        k = int(np.argmin(ok))
        raise NumericalError(
            "integration failed: the state became NaN/inf (unstable step or diverging model)",
            time=t0 + (k + 1) * dt,
        )
