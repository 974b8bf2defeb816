"""Linear-quadratic regulators on the design model, with optional road preview.

The sampled LQR minimises ``Σ_k yₖᵀ W yₖ + uₖᵀ R uₖ`` (:mod:`tracksusp.active.cost`) for
``X_{k+1} = Φ X_k + Γ u_k + E_ξ ξ_k``, ``ξ_{k+1} = S ξ_k`` (the road the controller knows,
:mod:`tracksusp.active.preview`), ``y_k = C X_k + D u_k + D_ξ ξ_k``. The road is not
controllable, so the optimal law splits into feedback and feed-forward::

    u_k = −K X_k − K_ξ ξ_k

``K`` is the plain discrete LQR gain (``control.dlqr`` with the cross term ``N = CᵀWD``);
``K_ξ = G⁻¹ (Γᵀ(P E_ξ + P₁₂ S) + DᵀW D_ξ)`` with ``G = R̃ + ΓᵀPΓ`` and ``P₁₂`` the
road–state block of the augmented Riccati solution, which solves the Stein equation
``P₁₂ = A_clᵀ (P E_ξ + P₁₂ S) + (C − DK)ᵀ W D_ξ`` (``A_cl = Φ − ΓK``). It is solved by Smith's
doubling, so the preview costs O(log) matrix products instead of a Riccati equation of the
size of the preview (the tests check it against ``control.dlqr`` on the augmented system).
This is the classic preview-control result (Tomizuka 1975; for suspensions Hać 1992).
"""

from __future__ import annotations

import control
import numpy as np

from tracksusp.active.cost import CostMatrices, CostWeights, cost_matrices
from tracksusp.active.model import DesignModel, design_model
from tracksusp.active.preview import RoadPreview, preview_kind, road_preview
from tracksusp.controller import ActuatorSpec, Controller, Measurement
from tracksusp.errors import NumericalError, check_positive
from tracksusp.vehicle import Vehicle

__all__ = [
    "dlqr_gain",
    "lqr_continuous",
    "stein_solve",
    "preview_gain",
    "road_cost_terms",
    "LQR",
]


def dlqr_gain(Phi, Gamma, Q, R, N=None) -> tuple[np.ndarray, np.ndarray]:
    """Discrete LQR gain and Riccati solution (``control.dlqr`` with cross term).

    Returns
    -------
    K : ndarray, shape (n_u, n_x)
        ``u = −K x`` minimises ``Σ xᵀQx + 2xᵀNu + uᵀRu``.
    P : ndarray, shape (n_x, n_x)
        Stabilising solution of the discrete algebraic Riccati equation.
    """
    N = np.zeros((Phi.shape[0], Gamma.shape[1])) if N is None else N
    try:
        K, P, _ = control.dlqr(Phi, Gamma, Q, R, N)
    except (ValueError, np.linalg.LinAlgError, control.ControlArgument) as exc:
        raise NumericalError(f"discrete Riccati equation failed: {exc}") from None
    return np.asarray(K), np.asarray(P)


def lqr_continuous(model: DesignModel, weights: CostWeights | None = None):
    """Continuous-time LQR of the design model (no preview): ``control.lqr`` with cross term.

    Minimises ``∫ yᵀWy + uᵀRu dt`` for ``Ẋ = A X + Bu u`` (road zero).

    Returns
    -------
    K : ndarray, shape (n_u, n_x)
    P : ndarray, shape (n_x, n_x)
    poles : ndarray
        Closed-loop eigenvalues (rad/s).
    """
    cm = cost_matrices(model, weights)
    K, P, E = control.lqr(model.A, model.Bu, cm.Q, cm.Rt, cm.N)
    return np.asarray(K), np.asarray(P), np.asarray(E)


def stein_solve(A: np.ndarray, B: np.ndarray, C: np.ndarray, tol: float = 1e-14) -> np.ndarray:
    """Solve ``X = A X B + C`` by Smith's doubling (needs ρ(A)·ρ(B) < 1).

    Parameters
    ----------
    A : ndarray, shape (n, n)
    B : ndarray, shape (m, m)
    C : ndarray, shape (n, m)

    Returns
    -------
    X : ndarray, shape (n, m)
        ``Σ_j A^j C B^j``.
    """
    X = C.copy()
    Ak, Bk = A.copy(), B.copy()
    scale = max(np.abs(C).max(), 1e-300)
    for _ in range(64):
        step = Ak @ X @ Bk
        X = X + step
        if np.abs(step).max() <= tol * scale:
            return X
        Ak = Ak @ Ak
        Bk = Bk @ Bk
        if not (np.all(np.isfinite(Ak)) and np.all(np.isfinite(Bk))):
            break
    raise NumericalError("preview Stein equation did not converge (closed loop not stable?)")


def road_cost_terms(model: DesignModel, cm: CostMatrices, rp: RoadPreview):
    """How the known road ξ enters dynamics and cost: ``(E_ξ, D_ξ)``.

    ``E_ξ = E0 L0 + E1 L1`` (shape (n_x, n_ξ)) and ``D_ξ = Dw L0 + Dwd (L1 − L0)/dt``
    (shape (n_y, n_ξ)), the road velocity being the slope of the height ramp.
    """
    E_xi = model.E0 @ rp.L0 + model.E1 @ rp.L1
    D_xi = cm.Dw @ rp.L0 + cm.Dwd @ (rp.L1 - rp.L0) / model.dt
    return E_xi, D_xi


def preview_gain(
    model: DesignModel, cm: CostMatrices, rp: RoadPreview, K: np.ndarray, P: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Feed-forward gain ``K_ξ`` on the known road and the Riccati block ``P₁₂``.

    Returns
    -------
    K_xi : ndarray, shape (n_u, n_ξ)
    P12 : ndarray, shape (n_x, n_ξ)
    """
    E_xi, D_xi = road_cost_terms(model, cm, rp)
    Acl = model.Phi - model.Gamma @ K
    Ccl = cm.C - cm.D @ K
    # P12 = Acl'(P E + P12 S) + Ccl' W Dxi  ->  P12 = Acl' P12 S + (Acl' P E + Ccl' W Dxi)
    rhs = Acl.T @ P @ E_xi + Ccl.T @ cm.W @ D_xi
    P12 = stein_solve(Acl.T, rp.S, rhs)
    G = cm.Rt + model.Gamma.T @ P @ model.Gamma
    K_xi = np.linalg.solve(G, model.Gamma.T @ (P @ E_xi + P12 @ rp.S) + cm.D.T @ cm.W @ D_xi)
    return K_xi, P12


class LQR(Controller):
    """Sampled LQR with optional road preview (feedback + feed-forward).

    Parameters
    ----------
    vehicle : Vehicle
    actuator : ActuatorSpec
    weights : CostWeights, optional
        Bryson's-rule weights (default: :class:`~tracksusp.active.cost.CostWeights` ()).
    dt : float
        Sample time (s).
    preview : None, "none", "wheelbase" or float
        Road knowledge (:func:`~tracksusp.active.preview.road_preview`): none (the road under
        the stations now only), the wheelbase (the road the front station has run over), or a
        look-ahead sensor reaching this far (m) ahead of the front station.
    dofs, wheels
        The design model (:func:`~tracksusp.active.model.design_model`).
    name : str
        Name in tables.

    Notes
    -----
    The feedback gain ``K`` is computed once; the feed-forward gain depends on the speed
    (the preview model does) and is computed on first use at each speed and cached. The
    command is clipped to the force limit.
    """

    def __init__(
        self,
        vehicle: Vehicle,
        actuator: ActuatorSpec,
        weights: CostWeights | None = None,
        dt: float = 0.02,
        preview="wheelbase",
        dofs=("bounce", "pitch"),
        wheels: str = "rigid",
        name: str = "lqr",
    ):
        self.dt = check_positive("dt", dt, "s")
        self.actuator = actuator
        self.dofs = tuple(dofs)
        self.wheels = wheels
        self.name = name
        self.preview = preview
        preview_kind(preview)  # validate early
        self.weights = weights or CostWeights()
        self.model = design_model(vehicle, actuator, dt, dofs, wheels)
        self.cost = cost_matrices(self.model, self.weights)
        m = self.model
        self.K, self.P = dlqr_gain(m.Phi, m.Gamma, self.cost.Q, self.cost.Rt, self.cost.N)
        self._ff: dict[float, tuple[RoadPreview, np.ndarray]] = {}
        self._clipped = 0
        self._steps = 0

    # ---- design ---------------------------------------------------------------------------
    def closed_loop_poles(self) -> np.ndarray:
        """Eigenvalues of ``Φ − ΓK`` (discrete, inside the unit circle when stable)."""
        return np.linalg.eigvals(self.model.Phi - self.model.Gamma @ self.K)

    def road_model(self, speed: float) -> tuple[RoadPreview, np.ndarray]:
        """The road model and feed-forward gain at ``speed`` (m/s), cached."""
        key = round(float(speed), 9)
        if key not in self._ff:
            track = _corner_track(self.model)
            rp = road_preview(self.model.corner_x, speed, self.dt, self.preview, track)
            K_xi, _ = preview_gain(self.model, self.cost, rp, self.K, self.P)
            self._ff[key] = (rp, K_xi)
        return self._ff[key]

    # ---- Controller interface -------------------------------------------------------------
    def reset(self) -> None:
        self._clipped = 0
        self._steps = 0

    def command(self, X: np.ndarray, xi: np.ndarray, speed: float) -> np.ndarray:
        """Unclipped command ``−K X − K_ξ ξ`` (N) for a design state and known road."""
        _, K_xi = self.road_model(speed)
        return -self.K @ X - K_xi @ xi

    def force(self, m: Measurement) -> np.ndarray:
        rp, K_xi = self.road_model(m.speed)
        X = self.model.state_from(m.x, m.force)
        xi = rp.from_measurement(m)
        u = -self.K @ X - K_xi @ xi
        lim = self.actuator.force_limit
        self._steps += 1
        if np.any(np.abs(u) > lim):
            self._clipped += 1
        return np.clip(u, -lim, lim)

    def stats(self) -> dict:
        return {"steps": self._steps, "saturated_steps": self._clipped}


def _corner_track(model: DesignModel) -> np.ndarray:
    n = model.n_w
    if len(model.dofs) == 2:
        return np.zeros(n, dtype=int)
    return np.repeat([0, 1], n // 2)
