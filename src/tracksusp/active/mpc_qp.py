"""The MPC's quadratic program, built once: constant Hessian and constraint matrix, road and
state as parameters.

Problem (horizon ``N``, design model of :mod:`tracksusp.active.model`, road model of
:mod:`tracksusp.active.preview`, stage cost of :mod:`tracksusp.active.cost`)::

    min  Σ_{k<N} (y_kᵀ W y_k + u_kᵀ R u_k) + X_Nᵀ P X_N + 2 X_Nᵀ P₁₂ S^N ξ + slack penalty
    s.t. X_{k+1} = Φ X_k + Γ u_k + E_ξ S^k ξ,       X_0 = X (measured)
         y_k = C X_k + D u_k + D_ξ S^k ξ
         |u_k| ≤ u_max
         |defl(X_{k+1}, w_{k+1})| ≤ stroke + s,  s ≥ 0   (soft: always feasible)

``P`` (discrete Riccati) and ``P₁₂`` (preview block) make the terminal cost the exact
infinite-horizon cost-to-go of the unconstrained problem, so when no constraint is active the
first move is the preview LQR's (:mod:`tracksusp.active.lqr`). The Hessian and constraint
matrix do not depend on the speed, the state or the road; the speed changes only the
matrices that map ξ into the linear term and the bounds (numpy, per speed).

Two layouts:

``"sparse"`` (OCP structure, for HPIPM, OSQP, ...)
    Variables ``(X_0, v_0, X_1, v_1, ..., X_N)`` with ``v_k = (u_k, s_k)``: one slack per
    corner and stage, penalised ``ρ₁ s + ρ₂ s²``; constraints ordered ``(gap_0, stroke_0,
    gap_1, stroke_1, ...)`` as CasADi's HPIPM interface requires.
``"condensed"`` (dense, for qpOASES, DAQP, the dual active-set solver)
    Variables ``(u_0, ..., u_{N-1}, s)`` with one slack per corner over the horizon (the
    largest violation, same penalty); the states eliminated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from tracksusp.active.cost import CostMatrices
from tracksusp.active.lqr import preview_gain, road_cost_terms
from tracksusp.active.model import DesignModel
from tracksusp.active.preview import RoadPreview

__all__ = ["QPLayout", "RoadTerms", "build_layout", "road_terms"]


@dataclass(frozen=True, eq=False)
class QPLayout:
    """Constant part of the MPC's QP: ``min ½zᵀHz + gᵀz`` s.t. ``lba ≤ Az ≤ uba``, ``lbx ≤ z ≤ ubx``.

    Attributes
    ----------
    kind : str
        ``"sparse"`` or ``"condensed"``.
    N : int
        Horizon (samples).
    H : scipy.sparse.csc_matrix, shape (n_z, n_z)
    A : scipy.sparse.csc_matrix, shape (n_a, n_z)
    lbx, ubx : ndarray, shape (n_z,)
        Variable bounds (the ``X_0`` entries of the sparse layout are set per solve).
    lba, uba : ndarray, shape (n_a,)
        Constant parts of the constraint bounds.
    g0 : ndarray, shape (n_z,)
        Constant part of the linear term (the slack penalty ρ₁).
    u_index : ndarray of int, shape (N, n_u)
        Position of ``u_k`` in ``z``.
    x0_index : ndarray of int
        Position of ``X_0`` in ``z`` (sparse layout; empty for condensed).
    Gx, Ax : ndarray
        Condensed layout: linear term and constraint-bound offsets per unit ``X_0``
        (``g += Gx X_0``, bounds ``-= Ax X_0``); zero-size for sparse.
    structure : dict
        ``N, nx, nu, ng`` of the sparse layout (HPIPM options).
    rho : tuple of float
        Slack penalty ``(ρ₁, ρ₂)``.
    zscale, rscale, cscale
        Scaling (all matrices and bounds above are of the *scaled* problem): the variables
        are ``z = zscale·z̃`` (forces per force limit, states per typical amplitude, slack per
        stroke), constraint rows are multiplied by ``rscale`` and the cost divided by
        ``cscale``. Per-step data must be scaled the same way (:meth:`scale_data`).
    """

    kind: str
    N: int
    H: sp.csc_matrix
    A: sp.csc_matrix
    lbx: np.ndarray
    ubx: np.ndarray
    lba: np.ndarray
    uba: np.ndarray
    g0: np.ndarray
    u_index: np.ndarray
    x0_index: np.ndarray
    Gx: np.ndarray
    Ax: np.ndarray
    structure: dict
    rho: tuple[float, float]
    zscale: np.ndarray
    rscale: np.ndarray
    cscale: float

    @property
    def n_z(self) -> int:
        return self.H.shape[0]

    @property
    def n_a(self) -> int:
        return self.A.shape[0]

    def scale_data(self, g, lba, uba, lbx, ubx) -> tuple:
        """Scale physical per-step QP data (linear term, bounds) to the solver's problem."""
        zs, rs = self.zscale, self.rscale
        return g * zs / self.cscale, lba * rs, uba * rs, lbx / zs, ubx / zs


def _scaled(layout_args: dict, zscale, rscale) -> dict:
    """Apply variable, row and cost scaling to physical QP data (see :class:`QPLayout`)."""
    H = layout_args["H"]
    T = sp.diags(zscale)
    Hs = T @ H @ T
    cscale = float(np.max(np.abs(Hs.diagonal()))) or 1.0
    out = dict(layout_args)
    out["H"] = sp.csc_matrix(Hs / cscale)
    out["A"] = sp.csc_matrix(sp.diags(rscale) @ layout_args["A"] @ T)
    out["g0"] = layout_args["g0"] * zscale / cscale
    out["lbx"] = layout_args["lbx"] / zscale
    out["ubx"] = layout_args["ubx"] / zscale
    out["lba"] = layout_args["lba"] * rscale
    out["uba"] = layout_args["uba"] * rscale
    out["Gx"] = (
        (layout_args["Gx"] * zscale[:, None] / cscale)
        if layout_args["Gx"].size
        else (layout_args["Gx"])
    )
    out["Ax"] = (
        (layout_args["Ax"] * rscale[:, None]) if layout_args["Ax"].size else (layout_args["Ax"])
    )
    out["zscale"] = np.asarray(zscale, float)
    out["rscale"] = np.asarray(rscale, float)
    out["cscale"] = cscale
    return out


def state_scale(model: DesignModel) -> np.ndarray:
    """Typical amplitude of each design state (m, rad, m/s, rad/s, N) used to scale the QP."""
    out = []
    for name in model.states:
        base = name.split("[")[0]
        out.append(
            {"z": 0.05, "phi": 0.02, "psi": 0.02, "z_dot": 0.2, "phi_dot": 0.1, "psi_dot": 0.1}.get(
                base, model.actuator.force_limit if base == "f" else 0.05
            )
        )
    return np.array(out)


@dataclass(frozen=True, eq=False)
class RoadTerms:
    """Speed-dependent maps from the known road ξ into the QP (``g += Gxi ξ``, bounds ``-= Axi ξ``)."""

    preview: RoadPreview
    Gxi: np.ndarray
    Axi: np.ndarray
    K_xi: np.ndarray


def _defl_rows(model: DesignModel):
    names = [o for o in model.hull.output_labels if o.startswith("defl") and "dot" not in o]
    Cd, Dd, Dwd, _ = model.outputs(names)
    return Cd, Dd, Dwd


def slack_penalty(cm: CostMatrices, model: DesignModel) -> tuple[float, float]:
    """Slack penalty ``(ρ₁, ρ₂)`` per metre of stroke violation.

    ``ρ₂`` is 1000 times the largest stage weight of a deflection at its allowed value and
    ``ρ₁`` makes the penalty exact (no violation unless the constraint cannot be met) for
    violations above 1 mm.
    """
    scale = float(np.max(np.diag(cm.W))) if cm.W.size else 1.0
    stroke = (
        float(np.min(model.stroke[np.isfinite(model.stroke)]))
        if np.any(np.isfinite(model.stroke))
        else 0.1
    )
    rho2 = 1e3 * scale
    rho1 = 2.0 * rho2 * 1e-3 + 1e3 * scale * stroke
    return rho1, rho2


def build_layout(
    model: DesignModel,
    cm: CostMatrices,
    P: np.ndarray,
    N: int,
    kind: str = "sparse",
    stroke: np.ndarray | None = None,
) -> QPLayout:
    """The constant QP data of the MPC (see the module docstring).

    Parameters
    ----------
    model : DesignModel
    cm : CostMatrices
    P : ndarray, shape (n_x, n_x)
        Terminal weight (discrete Riccati solution).
    N : int
        Horizon in samples.
    kind : {"sparse", "condensed"}
    stroke : ndarray, shape (n_w,) or (2, n_w), optional
        Stroke limit per corner (m), the same both ways, or ``(jounce, rebound)`` rows
        (compression and extension allowed from static); default the model's
        ``min(jounce, rebound)`` both ways. ``inf`` drops a limit (its row stays, unbounded).
    """
    n_x, n_u = model.n_x, model.n_u
    Phi, Gam = model.Phi, model.Gamma
    umax = model.actuator.force_limit
    stroke = model.stroke if stroke is None else np.asarray(stroke, float)
    if stroke.ndim == 1:
        stroke = np.vstack([stroke, stroke])
    s_lo = np.where(np.isfinite(stroke[0]), stroke[0], 1e8)  # compression (defl < 0)
    s_up = np.where(np.isfinite(stroke[1]), stroke[1], 1e8)  # extension (defl > 0)
    smax = np.minimum(s_lo, s_up)
    Cd, _, _ = _defl_rows(model)
    n_s = Cd.shape[0]
    rho1, rho2 = slack_penalty(cm, model)
    Q, Nc, Rt = cm.Q, cm.N, cm.Rt
    if kind == "sparse":
        nv = n_u + n_s
        n_z = N * (n_x + nv) + n_x
        xi = lambda k: k * (n_x + nv)  # noqa: E731
        H = sp.lil_matrix((n_z, n_z))
        g0 = np.zeros(n_z)
        for k in range(N):
            a = xi(k)
            blk = np.zeros((n_x + nv, n_x + nv))
            blk[:n_x, :n_x] = 2 * Q
            blk[:n_x, n_x : n_x + n_u] = 2 * Nc
            blk[n_x : n_x + n_u, :n_x] = 2 * Nc.T
            blk[n_x : n_x + n_u, n_x : n_x + n_u] = 2 * Rt
            blk[n_x + n_u :, n_x + n_u :] = 2 * rho2 * np.eye(n_s)
            H[a : a + n_x + nv, a : a + n_x + nv] = blk
            g0[a + n_x + n_u : a + n_x + nv] = rho1
        a = xi(N)
        H[a : a + n_x, a : a + n_x] = 2 * P
        lba, uba = [], []
        r = 0
        A = sp.lil_matrix((N * (n_x + 2 * n_s), n_z))
        for k in range(N):
            a = xi(k)
            # gap: Phi x_k + Gam u_k - x_{k+1} = -b_k
            A[r : r + n_x, a : a + n_x] = Phi
            A[r : r + n_x, a + n_x : a + n_x + n_u] = Gam
            A[r : r + n_x, xi(k + 1) : xi(k + 1) + n_x] = -np.eye(n_x)
            lba.append(np.zeros(n_x))
            uba.append(np.zeros(n_x))
            r += n_x
            # stroke at k+1: Cd(Phi x + Gam u) -/+ s within +-smax (offsets per solve)
            CdPhi, CdGam = Cd @ Phi, Cd @ Gam
            A[r : r + n_s, a : a + n_x] = CdPhi
            A[r : r + n_s, a + n_x : a + n_x + n_u] = CdGam
            A[r : r + n_s, a + n_x + n_u : a + n_x + nv] = -np.eye(n_s)
            lba.append(np.full(n_s, -np.inf))
            uba.append(s_up.copy())
            r += n_s
            A[r : r + n_s, a : a + n_x] = CdPhi
            A[r : r + n_s, a + n_x : a + n_x + n_u] = CdGam
            A[r : r + n_s, a + n_x + n_u : a + n_x + nv] = np.eye(n_s)
            lba.append(-s_lo.copy())
            uba.append(np.full(n_s, np.inf))
            r += n_s
        lbx = np.full(n_z, -np.inf)
        ubx = np.full(n_z, np.inf)
        u_index = np.zeros((N, n_u), dtype=int)
        for k in range(N):
            a = xi(k) + n_x
            u_index[k] = np.arange(a, a + n_u)
            lbx[a : a + n_u] = -umax
            ubx[a : a + n_u] = umax
            lbx[a + n_u : a + nv] = 0.0
        structure = {
            "N": N,
            "nx": [n_x] * (N + 1),
            "nu": [nv] * N + [0],
            "ng": [2 * n_s] * N + [0],
        }
        xs = state_scale(model)
        sscale = float(np.min(smax)) if np.all(np.isfinite(stroke)) else 0.1
        zscale = np.concatenate(
            [np.concatenate([xs, np.full(n_u, umax), np.full(n_s, sscale)])] * N + [xs]
        )
        rscale = np.concatenate([np.concatenate([1.0 / xs, np.full(2 * n_s, 1.0 / sscale)])] * N)
        args = dict(
            H=sp.csc_matrix(H),
            A=sp.csc_matrix(A),
            lbx=lbx,
            ubx=ubx,
            lba=np.concatenate(lba),
            uba=np.concatenate(uba),
            g0=g0,
            Gx=np.zeros((0, n_x)),
            Ax=np.zeros((0, n_x)),
        )
        args = _scaled(args, zscale, rscale)
        return QPLayout(
            kind="sparse",
            N=N,
            u_index=u_index,
            x0_index=np.arange(n_x),
            structure=structure,
            rho=(rho1, rho2),
            **args,
        )
    if kind != "condensed":
        raise ValueError(kind)
    pred = _prediction(model, N)
    Tx, Tu = pred["Tx"], pred["Tu"]  # X_0..X_N stacked: (N+1)n_x
    nU = N * n_u
    Wbig = np.kron(np.eye(N), cm.W)
    Cbig = np.kron(np.eye(N), cm.C)
    Dbig = np.kron(np.eye(N), cm.D)
    Rbig = np.kron(np.eye(N), cm.R)
    Yx = Cbig @ Tx[: N * n_x]
    Yu = Cbig @ Tu[: N * n_x] + Dbig
    Nx = Tx[N * n_x :]
    Nu = Tu[N * n_x :]
    HU = 2 * (Yu.T @ Wbig @ Yu + Rbig + Nu.T @ P @ Nu)
    HU = 0.5 * (HU + HU.T)
    GxU = 2 * (Yu.T @ Wbig @ Yx + Nu.T @ P @ Nx)
    n_z = nU + n_s
    H = np.zeros((n_z, n_z))
    H[:nU, :nU] = HU
    H[nU:, nU:] = 2 * rho2 * np.eye(n_s)
    g0 = np.zeros(n_z)
    g0[nU:] = rho1
    Gx = np.zeros((n_z, n_x))
    Gx[:nU] = GxU
    # stroke rows at X_1..X_N
    CdBig = np.kron(np.eye(N), Cd)
    Dx = CdBig @ Tx[n_x:]
    Du = CdBig @ Tu[n_x:]
    ones = np.kron(np.ones((N, 1)), np.eye(n_s))
    A = np.vstack([np.hstack([Du, -ones]), np.hstack([Du, ones])])
    Ax = np.vstack([Dx, Dx])
    lba = np.concatenate([np.full(N * n_s, -np.inf), -np.tile(s_lo, N)])
    uba = np.concatenate([np.tile(s_up, N), np.full(N * n_s, np.inf)])
    lbx = np.concatenate([np.full(nU, -umax), np.zeros(n_s)])
    ubx = np.concatenate([np.full(nU, umax), np.full(n_s, np.inf)])
    u_index = np.arange(nU).reshape(N, n_u)
    sscale = float(np.min(smax)) if np.all(np.isfinite(stroke)) else 0.1
    zscale = np.concatenate([np.full(nU, umax), np.full(n_s, sscale)])
    rscale = np.full(A.shape[0], 1.0 / sscale)
    args = dict(
        H=sp.csc_matrix(H),
        A=sp.csc_matrix(A),
        lbx=lbx,
        ubx=ubx,
        lba=lba,
        uba=uba,
        g0=g0,
        Gx=Gx,
        Ax=Ax,
    )
    args = _scaled(args, zscale, rscale)
    return QPLayout(
        kind="condensed",
        N=N,
        u_index=u_index,
        x0_index=np.zeros(0, dtype=int),
        structure={},
        rho=(rho1, rho2),
        **args,
    )


def _prediction(model: DesignModel, N: int) -> dict:
    """``X_k = Tx[k] X_0 + Tu[k] U`` for k = 0..N (stacked, shapes ((N+1)n_x, n_x), ((N+1)n_x, N n_u))."""
    n_x, n_u = model.n_x, model.n_u
    Tx = np.zeros(((N + 1) * n_x, n_x))
    Tu = np.zeros(((N + 1) * n_x, N * n_u))
    Tx[:n_x] = np.eye(n_x)
    for k in range(N):
        Tx[(k + 1) * n_x : (k + 2) * n_x] = model.Phi @ Tx[k * n_x : (k + 1) * n_x]
        Tu[(k + 1) * n_x : (k + 2) * n_x] = model.Phi @ Tu[k * n_x : (k + 1) * n_x]
        Tu[(k + 1) * n_x : (k + 2) * n_x, k * n_u : (k + 1) * n_u] = model.Gamma
    return {"Tx": Tx, "Tu": Tu}


def road_terms(
    layout: QPLayout,
    model: DesignModel,
    cm: CostMatrices,
    rp: RoadPreview,
    K: np.ndarray,
    P: np.ndarray,
) -> RoadTerms:
    """Maps of the known road ξ into the linear term and the bounds at one speed."""
    N = layout.N
    n_x, n_u = model.n_x, model.n_u
    n_xi = rp.n_xi
    E_xi, D_xi = road_cost_terms(model, cm, rp)
    K_xi, P12 = preview_gain(model, cm, rp, K, P)
    Cd, _, Dwd_defl = _defl_rows(model)
    n_s = Cd.shape[0]
    Sk = [np.eye(n_xi)]
    for _ in range(N + 1):
        Sk.append(rp.S @ Sk[-1])
    WDxi = cm.W @ D_xi
    q = [2 * cm.C.T @ WDxi @ Sk[k] for k in range(N)]  # d g / d xi for X_k
    r = [2 * cm.D.T @ WDxi @ Sk[k] for k in range(N)]  # for u_k
    b = [E_xi @ Sk[k] for k in range(N)]  # dynamics offset X_{k+1}
    # deflection offset at X_{k+1}: Cd b_k + Dw_defl w_{k+1}
    off = [Cd @ b[k] + Dwd_defl @ rp.L0 @ Sk[k + 1] for k in range(N)]
    pN = 2 * P12 @ Sk[N]
    if layout.kind == "sparse":
        nv = n_u + n_s
        Gxi = np.zeros((layout.n_z, n_xi))
        for k in range(N):
            a = k * (n_x + nv)
            Gxi[a : a + n_x] = q[k]
            Gxi[a + n_x : a + n_x + n_u] = r[k]
        a = N * (n_x + nv)
        Gxi[a : a + n_x] = pN
        # bounds -= Axi ξ: gaps Φx + Γu − x⁺ = −b ξ (Axi = b); stroke rows shift by the offset
        Axi = np.zeros((layout.n_a, n_xi))
        rr = 0
        for k in range(N):
            Axi[rr : rr + n_x] = b[k]
            rr += n_x
            Axi[rr : rr + n_s] = off[k]
            rr += n_s
            Axi[rr : rr + n_s] = off[k]
            rr += n_s
        return _scaled_terms(layout, rp, Gxi, Axi, K_xi)
    # condensed: X_k = Tx X0 + Tu U + Txi xi
    Txi = np.zeros(((N + 1) * n_x, n_xi))
    for k in range(N):
        Txi[(k + 1) * n_x : (k + 2) * n_x] = model.Phi @ Txi[k * n_x : (k + 1) * n_x] + b[k]
    pred = _prediction(model, N)
    Tu = pred["Tu"]
    nU = N * n_u
    # stage outputs y_k = C X_k + D u_k + Dxi S^k xi
    Yxi = np.vstack([cm.C @ Txi[k * n_x : (k + 1) * n_x] + D_xi @ Sk[k] for k in range(N)])
    Wbig = np.kron(np.eye(N), cm.W)
    Yu = np.kron(np.eye(N), cm.C) @ Tu[: N * n_x] + np.kron(np.eye(N), cm.D)
    Nu = Tu[N * n_x :]
    GxiU = 2 * (Yu.T @ Wbig @ Yxi + Nu.T @ P @ Txi[N * n_x :]) + Nu.T @ pN
    Gxi = np.zeros((layout.n_z, n_xi))
    Gxi[:nU] = GxiU
    defl_xi = np.vstack(
        [Cd @ Txi[(k + 1) * n_x : (k + 2) * n_x] + Dwd_defl @ rp.L0 @ Sk[k + 1] for k in range(N)]
    )
    Axi = np.vstack([defl_xi, defl_xi])
    return _scaled_terms(layout, rp, Gxi, Axi, K_xi)


def _scaled_terms(layout: QPLayout, rp, Gxi, Axi, K_xi) -> RoadTerms:
    return RoadTerms(
        rp, Gxi * layout.zscale[:, None] / layout.cscale, Axi * layout.rscale[:, None], K_xi
    )
