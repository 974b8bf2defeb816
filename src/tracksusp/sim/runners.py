"""The two runners of a time simulation: the exact linear recursion and the compiled
nonlinear RK4.

A runner advances one model over the road samples of a run and evaluates its named outputs;
:func:`tracksusp.sim.simulate` and :class:`tracksusp.sim.ClosedLoop` drive either through the
same small interface (``states``, ``n_x``, ``n_u``, ``actuated``, ``geo``, ``all_names``,
``x_init(dev)``, ``advance(x, k0, k1, u)``, ``outputs(X, U)``, ``output_one(x, k, u)``,
``meta()``):

:class:`LinearRunner`
    The :func:`tracksusp.linear.linear_model` state space, discretised exactly on the output
    grid for a road that is the cubic Hermite interpolant of its sampled heights and velocities
    (``x_{k+1} = Φ x_k + Σ_j Ψ_j c_j``, Ψ_j from one augmented matrix exponential; actuator
    command held, zero-order). The recursion is run mode by mode (``scipy.signal.lfilter`` on
    the eigen-coordinates of Φ), so it is vectorised.
:class:`NonlinearRunner`
    The model of :mod:`tracksusp.sim.plant`, integrated by fixed-step RK4 compiled to C
    (:mod:`tracksusp.sim.rk4`, :mod:`tracksusp.sim.jit`) on the same piecewise-cubic road.

Integration step (nonlinear): at most :data:`RIGID_STEP` = 1 ms for rigid wheels (the fastest
dynamics are the 2 Hz bounce and the bump-stop contact, |λ| ≈ 120 1/s: λh ≈ 0.12, far inside
RK4's stability limit 2.8, and RK4's error (λh)⁴/120 is below 1e-6 per step for the hull modes)
and :data:`UNSPRUNG_STEP` for unsprung wheels (wheel hop at 16 Hz, |λ| ≈ 250 1/s with the
stops engaged). The dampers' stroke kink (μ1 ≠ μ2), lift-off and the stops make the
right-hand side non-smooth, so RK4 is between first and fourth order there: on the benchmark's
class C road at 54 km/h the pitch differs from a 0.0625 ms reference by 1.8e-4 (1 ms),
9e-5 (0.5 ms), 1.5e-5 (0.25 ms) of its peak (``benchmarks/RESULTS.md``). The output step
``dt`` is split into ``ceil(dt/step)`` RK4 steps. A step larger than ``2.5/|λ|max`` (|λ|max
from the linearisation with every bump stop engaged) is rejected with a
:class:`~tracksusp.errors.DesignError`.
"""

from __future__ import annotations

import math
import time as _time

import numpy as np
import scipy.linalg
import scipy.signal

from tracksusp.controller import ActuatorSpec
from tracksusp.errors import DesignError, check_positive
from tracksusp.linear.model import linear_model
from tracksusp.road.hermite import hermite_coefficients, hermite_fractions
from tracksusp.semi_active_damper import is_semi_active
from tracksusp.sim.plant import NonlinearPlant, effective_vehicle
from tracksusp.sim.rk4 import BlockIntegrator

__all__ = [
    "RIGID_STEP",
    "UNSPRUNG_STEP",
    "STABILITY_LIMIT",
    "LinearRunner",
    "NonlinearRunner",
    "cubic_hold_matrices",
    "substeps",
]

#: Largest default RK4 step for rigid wheels (s).
RIGID_STEP = 1.0e-3
#: Largest default RK4 step for unsprung wheels (s).
UNSPRUNG_STEP = 5.0e-4
#: Largest accepted |λ|max·h for RK4 (its stability boundary is 2.78 on the real axis and
#: 2.83 on the imaginary axis).
STABILITY_LIMIT = 2.5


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


class LinearRunner:
    """The LTI hull model on the output grid, exact for the cubic-Hermite road.

    Parameters
    ----------
    vehicle : Vehicle
    dofs : tuple of str
    wheels : {"rigid", "unsprung"}
    actuator : ActuatorSpec or None
        Force actuators (a finite bandwidth adds one lag state per actuated corner).
    dt : float
        Output step (s).
    W, WD : ndarray, shape (n_t, n_corners)
        Road height and velocity under each corner on the output grid (m, m/s).

    Notes
    -----
    Matrices, input split and static equilibrium come from the cached
    :func:`tracksusp.linear.linear_model`; one matrix exponential per run gives
    ``x_{k+1} = Φ x_k + Σ_j Ψ_j c_j`` (:func:`cubic_hold_matrices`).
    """

    def __init__(self, vehicle, dofs, wheels, actuator: ActuatorSpec | None, dt, W, WD):
        if is_semi_active(actuator):
            raise DesignError(
                "model",
                "linear",
                "'nonlinear' for a semi-active damper (its force −c(t)·ḋ is bilinear; the "
                "nonlinear plant with geometry='linear', bump_stops=False, lift_off=False is "
                "the linear vehicle with it)",
            )
        veh = effective_vehicle(vehicle, actuator)
        act = tuple(actuator.stations) if actuator is not None else False
        lm = linear_model(veh, dofs, wheels, act)
        sys, hm, split = lm.system, lm.matrices, lm.input_split
        geo = hm.geometry
        self.geo = geo
        nc = geo.n_corners
        rigid = wheels == "rigid"
        A, C = np.asarray(sys.A), np.asarray(sys.C)
        nx0 = A.shape[0]
        Bw, Bwd, Bu = split["Bw"], split["Bwd"], split["Bu"]
        Dw, Dwd, Du = split["Dw"], split["Dwd"], split["Du"]
        n_u = Bu.shape[1]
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
        base_names = list(lm.output_labels) + [f"u{suffix[c]}" for c in hm.actuated]
        self.n_x = A.shape[0]
        self.n_u = n_u
        self.states = tuple(states)
        self.dt = dt
        self.W, self.WD = W, WD
        self.Phi, Psi = cubic_hold_matrices(A, dt)
        self.Psi = Psi
        self.rec = _ModalRecursion(self.Phi)
        # static equilibrium of the linear model (for the absolute forces and flags)
        self.static = lm.static_equilibrium()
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
        self._contact0 = self.static.contact_force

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
        a = hermite_coefficients(W[k0:k1], WD[k0:k1], W[k0 + 1 : k1 + 1], WD[k0 + 1 : k1 + 1], h)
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
        F = Y[self._force_rows] + self.static.force[:, None]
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
            "static": _static_meta(self.geo, self.static.q, self.static.force),
        }


class NonlinearRunner:
    """The nonlinear plant, fixed-step RK4 compiled in blocks.

    Parameters
    ----------
    plant : NonlinearPlant
    dt : float
        Output step (s).
    n_sub : int
        RK4 steps per output step (:func:`substeps`).
    W, WD : ndarray, shape (n_t, n_corners)
        Road height and velocity under each corner on the output grid (m, m/s); between
        samples the road is their cubic Hermite interpolant.
    block : int
        RK4 steps per compiled call.
    """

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
            wi, wdi = hermite_fractions(W[:-1], WD[:-1], W[1:], WD[1:], dt, theta)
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
        # hanging-wheel states start on the road under the initial hull position
        return self.plant.on_road(self.plant.x_static + dev, self.W[0])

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


def substeps(plant: NonlinearPlant, wheels: str, dt: float, step) -> int:
    """RK4 steps per output step, checked against the stability limit.

    Parameters
    ----------
    plant : NonlinearPlant
    wheels : {"rigid", "unsprung"}
    dt : float
        Output step (s).
    step : float or None
        Requested RK4 step (s), dividing ``dt``; ``None``: the largest ``dt/n`` not above
        :data:`RIGID_STEP` / :data:`UNSPRUNG_STEP`.

    Returns
    -------
    int

    Raises
    ------
    DesignError
        ``step`` does not divide ``dt``, or ``|λ|max·h`` exceeds :data:`STABILITY_LIMIT`.
    """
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
