"""Time simulation: a vehicle driving over a road at constant speed, passive or controlled.

:func:`simulate` runs either model on the same road input and returns a
:class:`~tracksusp.trajectory.Trajectory`:

``model="linear"``
    The :func:`tracksusp.lti.hull_model` state space, discretised exactly on the output grid
    for a road that is the cubic Hermite interpolant of its sampled heights and velocities
    (``x_{k+1} = Φ x_k + Σ_j Ψ_j c_j``, Ψ_j from one augmented matrix exponential; actuator
    command held, zero-order). The recursion is run mode by mode (``scipy.signal.lfilter`` on
    the eigen-coordinates of Φ), so it is vectorised.
``model="nonlinear"``
    The model of :mod:`tracksusp.plant` (spring tables, asymmetric dampers, stops, lift-off,
    exact angles, optional unsprung wheels), integrated by fixed-step RK4 compiled to C
    (:mod:`tracksusp.rk4`, :mod:`tracksusp.jit`) on the same piecewise-cubic road.

Integration step (nonlinear): at most :data:`RIGID_STEP` = 1 ms for rigid wheels (the fastest
dynamics are the 2 Hz bounce and the bump-stop contact, |λ| ≈ 120 1/s: λh ≈ 0.12, far inside
RK4's stability limit 2.8, and RK4's error (λh)⁴/120 is below 1e-6 per step for the hull modes)
and :data:`UNSPRUNG_STEP` for unsprung wheels (wheel hop at 16 Hz, |λ| ≈ 250 1/s with the
stops engaged). The dampers' stroke kink (μ1 ≠ μ2), lift-off and the stops make the
right-hand side non-smooth, so RK4 is between first and fourth order there: on the benchmark's
class C road at 54 km/h the pitch differs from a 0.0625 ms reference by 1.8e-4 (1 ms),
9e-5 (0.5 ms), 1.5e-5 (0.25 ms) of its peak (``benchmarks/RESULTS.md``); pass ``step`` for
more. The output step ``dt`` is split into ``ceil(dt/step)`` RK4 steps. A step
larger than ``2.5/|λ|max`` (|λ|max from the linearisation with every bump stop engaged) is
rejected with a :class:`~tracksusp.errors.DesignError`.

Controllers (:class:`tracksusp.active.base.Controller`) are called every ``controller.dt``
(a multiple of ``dt``) with a :class:`~tracksusp.active.base.Measurement`; the command is
limited to ``±force_limit`` and held (zero-order) until the next call; a finite actuator
bandwidth is a first-order lag, simulated as plant states. ``None`` or
:class:`~tracksusp.active.base.Passive` take the passive fast path (one compiled call per block
of 2000 steps).
"""

from __future__ import annotations

import math
import sys
import time as _time
import types

import numpy as np
import scipy.linalg
import scipy.signal

from tracksusp.active.base import ActuatorSpec, Controller, Measurement, Passive
from tracksusp.errors import DesignError, NumericalError, check_choice, check_positive
from tracksusp.geometry import HullGeometry, hull_geometry
from tracksusp.lti import hull_matrices, hull_model
from tracksusp.plant import NonlinearPlant, build_plant, effective_vehicle
from tracksusp.rk4 import DEFAULT_BLOCK, BlockIntegrator, hermite
from tracksusp.road import Flat, Profile, TwoTrackRoad
from tracksusp.trajectory import ALIASES, Trajectory
from tracksusp.vehicle import GRAVITY, Vehicle

__all__ = [
    "simulate",
    "RIGID_STEP",
    "UNSPRUNG_STEP",
    "STABILITY_LIMIT",
    "corner_road",
    "cubic_hold_matrices",
]

#: Largest default RK4 step for rigid wheels (s).
RIGID_STEP = 1.0e-3
#: Largest default RK4 step for unsprung wheels (s).
UNSPRUNG_STEP = 5.0e-4
#: Largest accepted |λ|max·h for RK4 (its stability boundary is 2.78 on the real axis and
#: 2.83 on the imaginary axis).
STABILITY_LIMIT = 2.5

MODELS = ("linear", "nonlinear")


# ---------------------------------------------------------------------------------------------
# road under the corners
# ---------------------------------------------------------------------------------------------
def _road_profile(road):
    if road is None:
        return Flat()
    inner = getattr(road, "road", None)  # a RoadCase from a design file
    if inner is not None and not isinstance(road, Profile | TwoTrackRoad):
        road = inner
    if not isinstance(road, Profile | TwoTrackRoad):
        raise DesignError("road", road, "a road Profile, a TwoTrackRoad, a RoadCase or None")
    return road


def _road_name(road) -> str:
    """A short human name for a road (for titles and tables)."""
    name = type(road).__name__
    if name == "SineRoad":
        return f"sine road h = {road.h:g} m, a = {road.wavelength:g} m"
    if name == "Iso8608Road":
        cls = road.road_class or f"G_d(n0) = {road.gd:.3g} m³"
        return f"ISO 8608 class {cls}, {road.length:g} m, seed {road.seed_used}"
    if name == "Flat":
        return "flat road"
    if name == "TwoTrackRoad":
        return f"two tracks ({_road_name(road.left)} | {_road_name(road.right)})"
    return name


def _default_start(road, geo: HullGeometry, xs: np.ndarray) -> float:
    lo = road.domain[0]
    x_min = float(np.min(xs[geo.station]))
    if math.isfinite(lo) and lo > x_min:
        return lo - x_min
    return 0.0


def corner_road(
    road, geo: HullGeometry, station_x: np.ndarray, speed: float, t, start: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Road height and velocity under every corner of ``geo`` at times ``t``.

    Parameters
    ----------
    road : Profile or TwoTrackRoad
    geo : HullGeometry
        Corners (lumped corners of a bounce–pitch model see the mean of the two tracks).
    station_x : ndarray, shape (n_stations,)
        Station positions from the CG (m).
    speed : float
        V (m/s).
    t : array_like, shape (n_t,)
        Times (s).
    start : float
        Road position of the CG at t = 0 (m).

    Returns
    -------
    w, wdot : ndarray, shape (n_t, n_corners)
        m and m/s.

    Raises
    ------
    DesignError
        Road shorter than the drive, or non-finite heights/slopes.
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    pos = start + speed * t[:, None] + np.asarray(station_x, dtype=float)[None, :]
    lo, hi = road.domain
    if pos.size:
        tol = 1e-9 * max(1.0, float(np.max(np.abs(pos))))
        if pos.min() < lo - tol or pos.max() > hi + tol:
            raise DesignError(
                "road",
                f"covering [{lo:.6g}, {hi:.6g}] m",
                f"a road covering the drive [{pos.min():.6g}, {pos.max():.6g}] m (road shorter "
                "than the drive: lengthen the road, shorten the duration, or move the start)",
            )
        pos = np.clip(pos, lo, hi)

    def hs(profile):
        h, s = profile.height_and_slope(pos)
        return np.asarray(h, dtype=float), speed * np.asarray(s, dtype=float)

    if isinstance(road, TwoTrackRoad):
        wl, wdl = hs(road.left)
        wr, wdr = (wl, wdl) if road.right is road.left else hs(road.right)
    else:
        wl, wdl = hs(road)
        wr, wdr = wl, wdl
    cols_w, cols_wd = [], []
    for c in range(geo.n_corners):
        k = geo.station[c]
        side = geo.side[c]
        if side == "left":
            cols_w.append(wl[:, k])
            cols_wd.append(wdl[:, k])
        elif side == "right":
            cols_w.append(wr[:, k])
            cols_wd.append(wdr[:, k])
        else:
            cols_w.append(0.5 * (wl[:, k] + wr[:, k]))
            cols_wd.append(0.5 * (wdl[:, k] + wdr[:, k]))
    w = np.stack(cols_w, axis=1)
    wd = np.stack(cols_wd, axis=1)
    if not (np.all(np.isfinite(w)) and np.all(np.isfinite(wd))):
        bad = np.argwhere(~(np.isfinite(w) & np.isfinite(wd)))[0]
        raise DesignError(
            "road",
            f"non-finite height at t = {t[bad[0]]:.6g} s under corner {geo.suffix[bad[1]]}",
            "finite road heights and slopes along the drive (NaN in the profile?)",
        )
    return w, wd


# ---------------------------------------------------------------------------------------------
# linear model: exact discretisation for a cubic-Hermite road
# ---------------------------------------------------------------------------------------------
def cubic_hold_matrices(A: np.ndarray, h: float) -> tuple[np.ndarray, list[np.ndarray]]:
    """Φ = e^{Ah} and Ψ_j = ∫₀ʰ e^{A(h−τ)} τ^j dτ, j = 0..3.

    For ``ẋ = A x + Σ_j c_j τ^j`` on a step of length ``h``:
    ``x(h) = Φ x(0) + Σ_j Ψ_j c_j`` exactly. Computed from one matrix exponential of the
    block matrix ``[[A, I, 0, 0, 0], [0, 0, I, 0, 0], ..., [0, 0, 0, 0, 0]]·h`` whose block
    ``(0, j+1)`` is ``∫ e^{A(h−τ)} τ^j/j! dτ``.
    """
    n = A.shape[0]
    M = np.zeros((5 * n, 5 * n))
    M[:n, :n] = A
    eye = np.eye(n)
    for j in range(4):
        M[j * n : (j + 1) * n, (j + 1) * n : (j + 2) * n] = eye
    E = scipy.linalg.expm(M * h)
    Phi = E[:n, :n]
    Psi = [math.factorial(j) * E[:n, (j + 1) * n : (j + 2) * n] for j in range(4)]
    return Phi, Psi


class _ModalRecursion:
    """``x_{k+1} = Φ x_k + g_k`` run mode by mode with :func:`scipy.signal.lfilter`."""

    def __init__(self, Phi: np.ndarray):
        self.Phi = Phi
        lam, V = np.linalg.eig(Phi)
        self.modal = np.linalg.cond(V) < 1e8
        if self.modal:
            self.lam, self.V, self.Vinv = lam, V, np.linalg.inv(V)

    def run(self, x0: np.ndarray, g: np.ndarray) -> np.ndarray:
        """States x_1..x_n (shape (n, n_x)) for g of shape (n, n_x)."""
        if not self.modal or g.shape[0] <= 64:  # short runs: the plain loop is cheaper
            out = np.empty_like(g)
            x = x0
            for k in range(g.shape[0]):
                x = self.Phi @ x + g[k]
                out[k] = x
            return out
        xi0 = self.Vinv @ x0
        gm = g @ self.Vinv.T
        xi = np.empty(gm.shape, dtype=complex)
        for i, lam in enumerate(self.lam):
            xi[:, i], _ = scipy.signal.lfilter([1.0], [1.0, -lam], gm[:, i], zi=[lam * xi0[i]])
        return np.real(xi @ self.V.T)


def _hermite_coefficients(w0, wd0, w1, wd1, h):
    """Coefficients a0..a3 of the cubic through (w0, wd0) at 0 and (w1, wd1) at h."""
    a0, a1 = w0, wd0
    a2 = (3 * (w1 - w0) / h - 2 * wd0 - wd1) / h
    a3 = (2 * (w0 - w1) / h + wd0 + wd1) / h**2
    return a0, a1, a2, a3


class _LinearRunner:
    """The LTI hull model on the output grid (exact for the cubic-Hermite road)."""

    def __init__(self, vehicle, dofs, wheels, actuator: ActuatorSpec | None, dt, W, WD):
        veh = effective_vehicle(vehicle, actuator)
        act = tuple(actuator.stations) if actuator is not None else False
        sys = hull_model(veh, dofs, wheels, actuators=act)
        hm = hull_matrices(veh, dofs, wheels, actuators=act)
        geo = hm.geometry
        self.geo = geo
        nc = geo.n_corners
        rigid = wheels == "rigid"
        A, B, C, D = (np.asarray(m) for m in (sys.A, sys.B, sys.C, sys.D))
        nx0 = A.shape[0]
        Bw = B[:, :nc]
        Bwd = B[:, nc : 2 * nc] if rigid else np.zeros((nx0, nc))
        Bu = B[:, (2 if rigid else 1) * nc :]
        n_u = Bu.shape[1]
        Dw, Dwd = D[:, :nc], (D[:, nc : 2 * nc] if rigid else np.zeros((D.shape[0], nc)))
        Du = D[:, (2 if rigid else 1) * nc :]
        tau = actuator.time_constant if actuator is not None else 0.0
        self.has_lag = n_u > 0 and tau > 0
        states = list(sys.state_labels)
        suffix = geo.suffix
        self.actuated = hm.actuated
        if self.has_lag:
            A = np.block([[A, Bu], [np.zeros((n_u, nx0)), -np.eye(n_u) / tau]])
            Bw = np.vstack([Bw, np.zeros((n_u, nc))])
            Bwd = np.vstack([Bwd, np.zeros((n_u, nc))])
            Bcmd = np.vstack([np.zeros((nx0, n_u)), np.eye(n_u) / tau])
            C = np.hstack([C, Du])
            Dcmd = np.zeros_like(Du)
            states += [f"f_act{suffix[c]}" for c in hm.actuated]
            Cu = np.hstack([np.zeros((n_u, nx0)), np.eye(n_u)])
            Dcu = np.zeros((n_u, n_u))
        else:
            Bcmd = Bu
            Dcmd = Du
            Cu = np.zeros((n_u, nx0))
            Dcu = np.eye(n_u)
        self.A, self.Bw, self.Bwd, self.Bcmd = A, Bw, Bwd, Bcmd
        self.C = np.vstack([C, Cu])
        self.Dw = np.vstack([Dw, np.zeros((n_u, nc))])
        self.Dwd = np.vstack([Dwd, np.zeros((n_u, nc))])
        self.Dcmd = np.vstack([Dcmd, Dcu])
        base_names = list(sys.output_labels) + [f"u{suffix[c]}" for c in hm.actuated]
        self.n_x = A.shape[0]
        self.n_u = n_u
        self.states = tuple(states)
        self.dt = dt
        self.W, self.WD = W, WD
        self.Phi, Psi = cubic_hold_matrices(A, dt)
        self.Psi = Psi
        self.rec = _ModalRecursion(self.Phi)
        # static equilibrium of the linear model (for the absolute forces and flags)
        grav = np.zeros(hm.M.shape[0])
        grav[0] = -veh.sprung_mass * GRAVITY
        if not rigid:
            grav[geo.n_dofs :] = -np.diag(hm.M)[geo.n_dofs :] * GRAVITY
        q0 = np.linalg.solve(hm.K, grav)
        s0 = -(hm.Sp @ q0)
        C_c = geo.per_corner(veh.stiffness)
        F0 = C_c * s0
        self.static = {"q": q0, "compression": s0, "force": F0}
        if not rigid:
            mw = geo.per_corner([s.unsprung_mass for s in veh.stations])
            self.static["contact_force"] = F0 + mw * GRAVITY
        self.names = tuple(base_names)
        self._extra(rigid)

    def _extra(self, rigid):
        sfx = self.geo.suffix
        self.extra_names = (
            tuple(f"force_total{s}" for s in sfx)
            + tuple(f"lift_off{s}" for s in sfx)
            + tuple(f"w{s}" for s in sfx)
            + tuple(f"wdot{s}" for s in sfx)
        )
        self._force_rows = [self.names.index(f"force{s}") for s in sfx]
        self._contact_rows = (
            [self.names.index(f"contact{s}") for s in sfx] if not rigid else self._force_rows
        )
        self._contact0 = self.static.get("contact_force", self.static["force"])

    @property
    def all_names(self):
        return self.names + self.extra_names

    def x_init(self, dev: np.ndarray) -> np.ndarray:
        return dev.copy()

    def deviation(self, x: np.ndarray) -> np.ndarray:
        return x

    def advance(self, x: np.ndarray, k0: int, k1: int, u: np.ndarray) -> np.ndarray:
        """States at samples k0+1..k1, shape (n_x, k1 − k0)."""
        h = self.dt
        W, WD = self.W, self.WD
        a = _hermite_coefficients(W[k0:k1], WD[k0:k1], W[k0 + 1 : k1 + 1], WD[k0 + 1 : k1 + 1], h)
        # input polynomial c_j = Bw a_j + (j+1) Bwd a_{j+1}
        g = np.zeros((k1 - k0, self.n_x))
        for j in range(4):
            cj = a[j] @ self.Bw.T
            if j < 3:
                cj = cj + (j + 1) * (a[j + 1] @ self.Bwd.T)
            if j == 0 and self.n_u:
                cj = cj + (self.Bcmd @ u)[None, :]
            g += cj @ self.Psi[j].T
        return self.rec.run(x, g).T

    def outputs(self, X: np.ndarray, U: np.ndarray, k0: int = 0) -> np.ndarray:
        """Outputs at samples k0..k0+n−1: X (n_x, n), U (n_u, n) → (n_all_names, n)."""
        n = X.shape[1]
        W, WD = self.W[k0 : k0 + n].T, self.WD[k0 : k0 + n].T
        Y = self.C @ X + self.Dw @ W + self.Dwd @ WD
        if self.n_u:
            Y = Y + self.Dcmd @ U
        F = Y[self._force_rows] + self.static["force"][:, None]
        N = Y[self._contact_rows] + self._contact0[:, None]
        lifted = (N < 0).astype(float)
        return np.vstack([Y, F, lifted, W, WD])

    def output_one(self, x: np.ndarray, k: int, u: np.ndarray) -> np.ndarray:
        return self.outputs(x[:, None], np.asarray(u, dtype=float)[:, None], k)[:, 0]

    def meta(self) -> dict:
        return {
            "integrator": "exact discretisation (cubic-Hermite road, zero-order-hold command)",
            "step": self.dt,
            "substeps": 1,
            "static": _static_meta(self.geo, self.static["q"], self.static["force"]),
        }


class _NonlinearRunner:
    """The nonlinear plant, fixed-step RK4 compiled in blocks."""

    def __init__(self, plant: NonlinearPlant, dt, n_sub, W, WD, block: int):
        self.plant = plant
        self.geo = plant.geometry_
        self.dt = dt
        self.n_sub = n_sub
        self.h = dt / n_sub
        self.W, self.WD = W, WD
        nc = plant.n_corners
        if n_sub == 1:
            Ws, WDs = W, WD
        else:
            theta = np.arange(n_sub) / n_sub
            wi, wdi = hermite(W[:-1], WD[:-1], W[1:], WD[1:], dt, theta)
            Ws = np.concatenate([wi.reshape(-1, nc), W[-1:]], axis=0)
            WDs = np.concatenate([wdi.reshape(-1, nc), WD[-1:]], axis=0)
        M = Ws.shape[0] - 1
        R = np.empty((4 * nc, M), order="F")
        R[:nc] = Ws[:-1].T
        R[nc : 2 * nc] = WDs[:-1].T
        R[2 * nc : 3 * nc] = Ws[1:].T
        R[3 * nc :] = WDs[1:].T
        self.R = R
        t0 = _time.perf_counter()
        self.bi = BlockIntegrator(plant, block)
        self.setup_time = _time.perf_counter() - t0
        self.names = plant.output_names
        self.all_names = self.names
        self.states = plant.states
        self.n_x = plant.n_x
        self.n_u = plant.n_u
        self.actuated = plant.actuated

    def x_init(self, dev: np.ndarray) -> np.ndarray:
        return self.plant.x_static + dev

    def deviation(self, x: np.ndarray) -> np.ndarray:
        return x - self.plant.x_static

    def advance(self, x: np.ndarray, k0: int, k1: int, u: np.ndarray) -> np.ndarray:
        n = self.n_sub
        Xs = self.bi.run(x, self.R[:, k0 * n : k1 * n], u, self.h)
        return Xs[:, n - 1 :: n]

    def outputs(self, X: np.ndarray, U: np.ndarray) -> np.ndarray:
        return self.bi.outputs(X, self.W.T, self.WD.T, U)

    def output_one(self, x: np.ndarray, k: int, u: np.ndarray) -> np.ndarray:
        return self.bi.output_one(x, self.W[k], self.WD[k], u)

    def meta(self) -> dict:
        pl = self.plant
        return {
            "integrator": "RK4 (fixed step)",
            "step": self.h,
            "substeps": self.n_sub,
            "compiled": self.bi.compiled,
            "compile_time": self.bi.compile_time,
            "jit_fallback_reason": self.bi.fallback_reason,
            "geometry": pl.geometry,
            "bump_stops": pl.bump_stops,
            "lift_off": pl.lift_off,
            "stop_stiffness": pl.stop_stiffness,
            "stop_progression": pl.stop_progression,
            "static": _static_meta(self.geo, pl.static.q, pl.static.force, pl.static.compression),
        }


def _static_meta(geo, q, force, compression=None) -> dict:
    out = {f"{c}0": float(q[i]) for i, c in enumerate(geo.coords)}
    out["force"] = {f"force{s}": float(f) for s, f in zip(geo.suffix, force, strict=True)}
    if compression is not None:
        out["compression"] = {
            f"compression{s}": float(v) for s, v in zip(geo.suffix, compression, strict=True)
        }
    return out


# ---------------------------------------------------------------------------------------------
# controller plumbing
# ---------------------------------------------------------------------------------------------
class _ControllerView:
    """Maps plant outputs to a controller's Measurement and its forces back to the plant."""

    def __init__(self, controller: Controller, vehicle: Vehicle, runner, road, speed, start):
        self.c = controller
        act = controller.actuator
        self.ctrl_states = tuple(
            hull_model(
                vehicle, controller.dofs, controller.wheels, actuators=act.stations
            ).state_labels
        )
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
            w2, wd2 = corner_road(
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
            return corner_road(road, geo, sx, V, np.minimum(tt, tmax), x0)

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
                name = ALIASES.get(key, key)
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


def _check_finite_states(X: np.ndarray, t0: float, dt: float) -> None:
    ok = np.isfinite(X).all(axis=0)
    if not ok.all():
        k = int(np.argmin(ok))
        raise NumericalError(
            "integration failed: the state became NaN/inf (unstable step or diverging model)",
            time=t0 + (k + 1) * dt,
        )


# ---------------------------------------------------------------------------------------------
# simulate
# ---------------------------------------------------------------------------------------------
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
        Active/semi-active controller; ``None`` or ``Passive`` for the passive vehicle.
    dofs : tuple of str, optional
        ``("bounce", "pitch")`` or ``("bounce", "pitch", "roll")``; default the controller's
        ``dofs`` or ``("bounce", "pitch")``.
    wheels : {"rigid", "unsprung"}, optional
        Default the controller's ``wheels`` or ``"rigid"``.
    dt : float
        Output step (s), default 1 ms.
    step : float, optional
        RK4 step of the nonlinear model (s); must divide ``dt``. Default: the largest of
        ``dt/n`` not above :data:`RIGID_STEP` / :data:`UNSPRUNG_STEP`.
    initial : dict or array_like, optional
        Initial state as deviations from static equilibrium: ``{"phi": 0.05, "z_dot": 0.1}``
        (aliases ``pitch``, ``bounce`` accepted) or a full vector in the model's state order.
    phi0, z0 : float, optional
        Shortcuts for the initial pitch (rad) and bounce (m) deviations.
    start : float, optional
        Road position of the CG at t = 0 (m). Default 0, or for a road starting at x_a the
        position putting the rear station on x_a.
    geometry, bump_stops, lift_off, stop_stiffness, stop_progression
        Nonlinear-model options (:func:`tracksusp.plant.build_plant`).
    block : int
        RK4 steps per compiled call (passive runs).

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

    Raises
    ------
    DesignError
        Bad arguments (non-positive speed or duration, a step too large for stability, a road
        shorter than the drive, NaN in the road...), each naming the argument.
    NumericalError
        The integration produced NaN/inf (with the time it happened), or no static
        equilibrium exists.
    """
    t_wall = _time.perf_counter()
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
    road_ = _road_profile(road)
    geo = hull_geometry(vehicle, dofs)
    x0 = _default_start(road_, geo, vehicle.x) if start is None else _finite("start", start)
    t = np.arange(N + 1) * dt
    W, WD = corner_road(road_, geo, vehicle.x, V, t, x0)
    actuator = None if passive else controller.actuator

    if model == "linear":
        runner = _LinearRunner(vehicle, dofs, wheels, actuator, dt, W, WD)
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
        n_sub = _substeps(plant, wheels, dt, step)
        n_block = int(block) if passive else m_ctrl * n_sub
        if n_block < 1:
            raise DesignError("block", block, "a positive number of steps per compiled call")
        runner = _NonlinearRunner(plant, dt, n_sub, W, WD, n_block)
    dev = _initial_deviation(runner.states, initial, phi0, z0)
    x_start = runner.x_init(dev)

    meta = {
        "model": model,
        "speed": V,
        "speed_kmh": V * 3.6,
        "duration": N * dt,
        "dt": dt,
        "road": _road_name(road_),
        "road_repr": repr(road_),
        "road_start": x0,
        "dofs": dofs,
        "wheels": wheels,
        "controller": "passive" if passive else getattr(controller, "name", "controller"),
    }
    Xall = np.empty((runner.n_x, N + 1), order="F")
    Xall[:, 0] = x_start
    extra_names: tuple[str, ...] = ()
    if passive:
        Xall[:, 1:] = runner.advance(x_start, 0, N, np.zeros(0))
        _check_finite_states(Xall[:, 1:], 0.0, dt)
        U = np.zeros((0, N + 1))
        Y = runner.outputs(Xall, U)
        if controller is not None:
            meta["controller_stats"] = controller.stats()
    else:
        U, stats = _control_loop(runner, controller, vehicle, road_, V, x0, Xall, N, m_ctrl, dt)
        meta.update(stats)
        Y = np.vstack([runner.outputs(Xall, U), U])
        extra_names = tuple(f"u_cmd{runner.geo.suffix[c]}" for c in runner.actuated)
    meta.update(runner.meta())
    meta["wall_time"] = _time.perf_counter() - t_wall
    meta["real_time_factor"] = N * dt / max(meta["wall_time"], 1e-12)
    return Trajectory(t, runner.all_names + extra_names, Y, meta)


def _substeps(plant: NonlinearPlant, wheels: str, dt: float, step) -> int:
    """RK4 steps per output step, checked against the stability limit."""
    h_max = RIGID_STEP if wheels == "rigid" else UNSPRUNG_STEP
    if step is None:
        n_sub = max(1, math.ceil(dt / h_max - 1e-9))
    else:
        step = check_positive("step", step, "s")
        n_sub = int(round(dt / step))
        if n_sub < 1 or abs(n_sub * step - dt) > 1e-9 * dt:
            raise DesignError("step", step, f"an integration step dividing dt = {dt:g} s")
    h = dt / n_sub
    lam = plant.max_eigenvalue()
    if lam * h > STABILITY_LIMIT:
        raise DesignError(
            "step" if step is not None else "dt",
            h,
            f"an RK4 step <= {STABILITY_LIMIT / lam:.3g} s (|λ|max = {lam:.4g} 1/s of the "
            "linearisation with the bump stops engaged; larger steps are unstable)",
        )
    return n_sub


def _control_loop(runner, controller, vehicle, road, V, x0, Xall, N, m, dt):
    """Run the sampled controller; fills ``Xall`` and returns (U, stats)."""
    view = _ControllerView(controller, vehicle, runner, road, V, x0)
    limit = controller.actuator.force_limit
    n_ctrl = len(view.ctrl_act)
    controller.reset()
    U = np.zeros((runner.n_u, N + 1))
    u_prev = np.zeros(runner.n_u)
    x = Xall[:, 0].copy()
    n_calls = n_sat = 0
    t_ctrl = 0.0
    for k0 in range(0, N, m):
        k1 = min(k0 + m, N)
        tk = k0 * dt
        y = runner.output_one(x, k0, u_prev)
        meas = view.measurement(tk, k0, y)
        c0 = _time.perf_counter()
        f = controller.force(meas)
        t_ctrl += _time.perf_counter() - c0
        n_calls += 1
        f = np.asarray(f, dtype=float).ravel()
        if f.size != n_ctrl:
            raise DesignError(
                "controller.force", f.shape, f"{n_ctrl} forces (one per actuated corner)"
            )
        if not np.all(np.isfinite(f)):
            raise NumericalError(f"controller {controller.name!r} returned a non-finite force", tk)
        if np.any(np.abs(f) > limit):
            n_sat += 1
        u = view.force_map @ np.clip(f, -limit, limit)
        X = runner.advance(x, k0, k1, u)
        _check_finite_states(X, tk, dt)
        Xall[:, k0 + 1 : k1 + 1] = X
        U[:, k0:k1] = u[:, None]
        x = X[:, -1].copy()
        u_prev = u
    U[:, N] = u_prev
    stats = {
        "controller_stats": controller.stats(),
        "controller_calls": n_calls,
        "controller_saturated_calls": n_sat,
        "controller_time": t_ctrl,
        "controller_dt": controller.dt,
    }
    return U, stats


class _CallableModule(types.ModuleType):
    """The module ``tracksusp.simulate`` is itself callable: ``tracksusp.simulate(...)`` is
    :func:`simulate`, while ``tracksusp.simulate.RIGID_STEP`` and
    ``import tracksusp.simulate as m`` keep working (no shadowing of the module)."""

    def __call__(self, *args, **kwargs) -> Trajectory:
        return simulate(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
