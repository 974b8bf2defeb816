"""QP solvers for the MPC: CasADi's conic interfaces, and a dual active-set solver that exploits
the constant Hessian.

Each solver is built once for a :class:`~tracksusp.active.mpc_qp.QPLayout` (constant ``H``
and ``A``) and then called with the per-step data ``g, lba, uba, lbx, ubx`` and a warm start.
:meth:`solve` returns a :class:`QPResult`; it never raises on a failed solve (``ok`` False).

Solvers and the layout they use (``SOLVERS``):

=============  ==========  ==============================================================
name           layout      notes
=============  ==========  ==============================================================
``hpipm``      sparse      interior point on the OCP structure (Riccati recursion)
``osqp``       sparse      ADMM; tolerances tightened to 1e-8 (at its default 1e-3 the
                           closed-loop cost is far off)
``qpoases``    condensed   online active set; ``initialStatusBounds="inactive"`` (else it
                           restarts a box-only QP from scratch every call)
``daqp``       condensed   dual active set (refactorises H every call)
``proxqp``     sparse      proximal augmented Lagrangian
``piqp``       sparse      proximal interior point
``qrqp``       sparse      CasADi's own active-set solver
``highs``      sparse      HiGHS' QP solver
``dual``       condensed   dual active set (Goldfarb–Idnani) on the precomputed inverse
                           Hessian with an updated packed Cholesky factor of the active
                           block and block rounds after the warm start (numpy/BLAS;
                           exact); hands a sample over to DAQP past its iteration cap or
                           time budget, or on a stall (counted)
=============  ==========  ==============================================================
"""

from __future__ import annotations

import contextlib
import math
import os
import time
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.linalg.blas
import scipy.linalg.lapack

from tracksusp.active.mpc_qp import QPLayout
from tracksusp.errors import DesignError

__all__ = [
    "QPResult",
    "SOLVERS",
    "HANDOVER_REASONS",
    "make_solver",
    "CasadiQP",
    "DualActiveSetQP",
]

#: Solver name -> layout it needs.
SOLVERS = {
    "hpipm": "sparse",
    "osqp": "sparse",
    "qpoases": "condensed",
    "daqp": "condensed",
    "proxqp": "sparse",
    "piqp": "sparse",
    "qrqp": "sparse",
    "highs": "sparse",
    "dual": "condensed",
}


@dataclass
class QPResult:
    """One QP solve: primal ``z``, multipliers, success flag and iteration count."""

    z: np.ndarray
    lam_x: np.ndarray | None
    lam_a: np.ndarray | None
    ok: bool
    iterations: int
    status: str = ""
    #: Why the dual active-set solver handed this sample to its fallback (one of
    #: :data:`HANDOVER_REASONS`), "" when it did not.
    handover: str = ""


def _default_options(name: str, layout: QPLayout) -> dict:
    if name == "hpipm":
        s = layout.structure
        return {
            "N": s["N"],
            "nx": s["nx"],
            "nu": s["nu"],
            "ng": s["ng"],
            "hpipm": {
                "mode": "balance",
                "iter_max": 100,
                "res_g_max": 1e-9,
                "res_b_max": 1e-9,
                "res_d_max": 1e-9,
                "res_m_max": 1e-9,
                "warm_start": 0,
            },
        }
    if name == "osqp":
        return {
            "osqp": {
                "eps_abs": 1e-8,
                "eps_rel": 1e-8,
                "max_iter": 40000,
                "verbose": False,
                "polish": True,
            },
            "warm_start_primal": True,
            "warm_start_dual": True,
        }
    if name == "qpoases":
        return {
            "printLevel": "none",
            "sparse": False,
            "initialStatusBounds": "inactive",
            "nWSR": 2000,
            "enableRegularisation": False,
        }
    if name == "proxqp":
        return {"proxqp": {"eps_abs": 1e-9, "max_iter": 10000}, "warm_start_primal": True}
    if name == "piqp":
        return {"piqp": {"eps_abs": 1e-9, "eps_rel": 1e-10}}
    if name == "qrqp":
        return {"print_iter": False, "print_header": False, "print_info": False, "max_iter": 2000}
    if name == "highs":
        return {"highs": {"output_flag": False}}
    return {}


@contextlib.contextmanager
def _quiet_stdout():
    """Silence C-level stdout (some plugins print banners or debug lines at construction)."""
    try:
        fd = os.dup(1)
    except OSError:
        yield
        return
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            yield
    finally:
        os.dup2(fd, 1)
        os.close(fd)


class CasadiQP:
    """A CasADi conic solver for a fixed layout (``casadi.conic``, built once).

    Parameters
    ----------
    layout : QPLayout
    name : str
        CasADi conic plugin (``"hpipm"``, ``"osqp"``, ``"qpoases"``, ...).
    options : dict, optional
        Plugin options merged over the defaults of :data:`SOLVERS`' notes.
    """

    def __init__(self, layout: QPLayout, name: str, options: dict | None = None):
        import casadi as ca

        if not ca.has_conic(name):
            raise DesignError("solver", name, "a QP solver this CasADi build has")
        self.layout = layout
        self.name = name
        H = ca.DM(layout.H)
        A = ca.DM(layout.A)
        opts = {**_default_options(name, layout), **(options or {})}
        opts.setdefault("error_on_fail", False)
        with _quiet_stdout():
            self._f = ca.conic("mpc_qp", name, {"h": H.sparsity(), "a": A.sparsity()}, opts)
        self._H = H
        self._A = A
        self._lbx_inf = 1e20 if name in ("qpoases", "daqp") else np.inf

    def solve(self, g, lba, uba, lbx, ubx, z0=None, lam_x0=None, lam_a0=None) -> QPResult:
        args = {"h": self._H, "a": self._A, "g": g, "lba": lba, "uba": uba, "lbx": lbx, "ubx": ubx}
        if z0 is not None:
            args["x0"] = z0
        if lam_x0 is not None:
            args["lam_x0"] = lam_x0
        if lam_a0 is not None:
            args["lam_a0"] = lam_a0
        try:
            r = self._f(**args)
            st = self._f.stats()
        except RuntimeError as exc:  # a plugin that raises despite error_on_fail=False
            return QPResult(np.full(self.layout.n_z, np.nan), None, None, False, 0, str(exc))
        z = np.asarray(r["x"]).ravel()
        ok = bool(st.get("success", False)) and bool(np.all(np.isfinite(z)))
        it = st.get("iter_count", st.get("n_iter", -1))
        try:
            it = int(it)
        except (TypeError, ValueError):
            it = -1
        return QPResult(
            z,
            np.asarray(r["lam_x"]).ravel(),
            np.asarray(r["lam_a"]).ravel(),
            ok,
            it,
            str(st.get("return_status", "")),
        )


#: Default iteration cap of the dual active-set solver per variable of the QP (active-set
#: changes per solve; the saturated 6-wheel MPC of benchmarks/bench_mpc_saturated.py needs
#: about 0.03 per variable warm-started and 0.3 from a cold start).
DEFAULT_ITER_PER_VARIABLE = 1.0

#: Default wall-clock budget of one dual active-set solve (s): 2.5 samples at 50 Hz, about what
#: DAQP itself takes on the saturated 6-wheel QP (so a pathological sample costs at most about
#: twice DAQP's time). A handover costs a DAQP solve (about 40 ms there), so a budget that trips
#: is worse than finishing: the slowest dual solve of benchmarks/bench_mpc_saturated.py takes
#: about 10 ms on a busy machine, well inside it; a tighter budget would only trip under load.
DEFAULT_TIME_BUDGET = 0.05

#: Reasons for which the dual active-set solver hands a sample over to its fallback solver.
HANDOVER_REASONS = ("iterations", "time", "stall")


class DualActiveSetQP:
    """Exact dual active-set solver (Goldfarb–Idnani) for the condensed MPC QP with a constant
    Hessian.

    Solves ``min ½zᵀHz + gᵀz`` s.t. ``lbx ≤ z ≤ ubx``, ``lba ≤ Az ≤ uba`` (``H`` positive
    definite, the same every call) through its dual. Every finite bound and constraint side
    is a row ``c_iᵀz ≤ d_i``; with ``z(λ) = z_u − H⁻¹Cᵀλ`` (``z_u = −H⁻¹g`` the unconstrained
    minimiser) the dual is ``min ½λᵀMλ − λᵀb`` over ``λ ≥ 0``, ``M = C H⁻¹ Cᵀ``,
    ``b = C z_u − d``, whose gradient is minus the primal constraint residual. ``H⁻¹``,
    ``H⁻¹Cᵀ`` and ``M`` are formed once.

    A solve costs one matrix–vector product when the unconstrained minimiser is feasible.
    Otherwise Goldfarb and Idnani's dual iteration runs: the most violated row ``j`` (relative
    to its scale ``sqrt(M_jj)``) enters; its multiplier grows along the direction that keeps
    the active rows' residuals at zero, ``Δλ_P = −M_PP⁻¹ M_Pj``, either to the full step (row
    ``j`` satisfied: it joins the active set) or to the partial step at which an active
    multiplier reaches zero (that row leaves, and ``j`` continues). The dual objective never
    falls and rises with every full step (Goldfarb and Idnani 1983), so the iteration ends.
    ``M_PP`` is kept as a Cholesky factor ``L`` in LAPACK's packed storage, updated in place: a
    row joins by appending one row to ``L`` (two packed triangular solves ``dtpsv`` on the
    active block, ``O(k²)``, no copy), a row leaves by deleting its row and column and restoring
    the trailing block by a rank-one update (Givens rotations, :func:`scipy.linalg.qr_insert`).
    The rows ``H⁻¹c_i`` of the active set are kept in the factor's order, so ``z`` costs one
    ``k × n`` product per iteration; the residual of the box rows is ``±z``, that of the general
    rows ``±Az`` (for the MPC's stroke rows from their two blocks). A row that depends on
    the active ones (``M_jj − M_jPM_PP⁻¹M_Pj ≈ 0``) can only take a partial step, which removes
    the dependence.

    Warm start: the previous active set shifted by one stage (``shift``; one packed
    factorisation ``dpptrf`` of the shifted block) or unshifted with its factor unchanged; rows
    whose multiplier would be negative on the new data are dropped. Then up to
    ``block_rounds`` block rounds: while at least ``block_min`` rows are violated, all of them
    join at once (their rows appended to ``L``) and rows with a non-positive multiplier are
    dropped again; a round whose multipliers cannot be made positive is undone. Every such
    set with positive multipliers and zero residuals on its rows is a valid starting point of
    the dual iteration (the minimiser of the QP restricted to those rows), so the answer is the
    same; on the saturated 6-wheel MPC (benchmarks/bench_mpc_saturated.py) the block rounds
    take the iterations per solve (a round counting one) from median 8, max 129 to median 2,
    max 4, the force bounds of many stages changing together from one sample to the next.

    Iteration cap, time budget, stall: a solve that needs more than ``max_iter`` active-set
    changes, runs longer than ``time_budget`` seconds, or stalls (a row that can enter neither
    by a full nor by a partial step: rounding in a degenerate active set) is handed over to
    the ``fallback`` solver (DAQP), the result carries the reason in
    :attr:`QPResult.handover`, and :attr:`handovers` counts it per reason. The next solve is
    warm-started from the fallback's active set.

    Parameters
    ----------
    layout : QPLayout
        A ``"condensed"`` layout.
    tol : float
        Feasibility tolerance on the rows, relative to each row's scale ``sqrt(M_ii)``.
    max_iter : int, optional
        Active-set changes per solve before handing over (default
        :data:`DEFAULT_ITER_PER_VARIABLE` × the number of variables + 50).
    time_budget : float
        Wall-clock time per solve (s) before handing over; default
        :data:`DEFAULT_TIME_BUDGET`; ``inf`` for none.
    fallback : str or None
        CasADi conic solver (condensed layout) that solves a handed-over sample; ``None``
        returns the sample not ok instead (then the MPC applies its LQR move).
    shift : bool
        Warm-start from the previous active set shifted by one stage (the MPC's next sample:
        the rows of ``u_k`` and of the stroke at ``k + 1`` become those of stage ``k − 1``,
        the last stage's are repeated), refactorising ``M_PP`` once; ``False`` reuses the
        previous set and its factor unchanged (the same QP solved again).
    block_rounds : int
        Block rounds after the warm start (0: none, the plain dual iteration); each counts as
        one iteration towards ``max_iter``.
    block_min : int
        Fewest violated rows for a block round (fewer enter one at a time).
    """

    name = "dual"

    def __init__(
        self,
        layout: QPLayout,
        tol: float = 1e-9,
        max_iter: int | None = None,
        time_budget: float = DEFAULT_TIME_BUDGET,
        fallback: str | None = "daqp",
        shift: bool = True,
        block_rounds: int = 5,
        block_min: int = 2,
    ):
        if layout.kind != "condensed":
            raise DesignError("solver", "dual", "a condensed QP layout")
        if max_iter is not None and (
            isinstance(max_iter, bool)
            or not isinstance(max_iter, (int, np.integer))
            or max_iter < 0
        ):
            raise DesignError("solver_options.max_iter", max_iter, "an integer >= 0")
        if (
            isinstance(time_budget, bool)
            or not isinstance(time_budget, (int, float))
            or not time_budget > 0
        ):
            raise DesignError("solver_options.time_budget", time_budget, "a time > 0 (s) or inf")
        if fallback is not None and SOLVERS.get(fallback) != "condensed" or fallback == "dual":
            raise DesignError(
                "solver_options.fallback", fallback, "a condensed-layout CasADi solver or None"
            )
        if not isinstance(tol, (int, float)) or isinstance(tol, bool) or not tol > 0:
            raise DesignError("solver_options.tol", tol, "a tolerance > 0")
        for key, val in (("block_rounds", block_rounds), ("block_min", block_min)):
            if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < 0:
                raise DesignError(f"solver_options.{key}", val, "an integer >= 0")
        self.layout = layout
        H = layout.H.toarray()
        n = H.shape[0]
        fac = scipy.linalg.cho_factor(H)
        Hinv = scipy.linalg.cho_solve(fac, np.eye(n))
        self._Hinv = 0.5 * (Hinv + Hinv.T)
        A = layout.A.toarray()
        self._A = A
        C = np.vstack([np.eye(n), -np.eye(n), A, -A])
        HinvCt = self._Hinv @ C.T  # (n, m)
        # M = C H⁻¹ Cᵀ from its distinct part: row i of C is sign[i] · (I; A)[pos[i]], so
        # M[i, j] = sign[i] sign[j] Mh[pos[i], pos[j]] with Mh = (I; A) H⁻¹ (I; A)ᵀ, a quarter
        # of M's size (read far more often from cache)
        na = A.shape[0]
        self._pos = np.concatenate(
            [np.arange(n), np.arange(n), n + np.arange(na), n + np.arange(na)]
        )
        self._sgn = np.concatenate([np.ones(n), -np.ones(n), np.ones(na), -np.ones(na)])
        Ch = np.vstack([np.eye(n), A])
        Mh = Ch @ self._Hinv @ Ch.T
        self._Mh = 0.5 * (Mh + Mh.T)
        self._Mdiag = np.diag(self._Mh)[self._pos].copy()
        self._scale = np.sqrt(np.maximum(self._Mdiag, 1e-300))
        self.tol = float(tol)
        self._tolv = self.tol * np.maximum(self._scale, 1e-300)
        self.max_iter = (
            int(max_iter) if max_iter is not None else int(DEFAULT_ITER_PER_VARIABLE * n) + 50
        )
        self.time_budget = float(time_budget)
        self.fallback = fallback
        self._fallback_solver = None
        self.handovers = dict.fromkeys(HANDOVER_REASONS, 0)
        self._n = n
        self._na = A.shape[0]
        self._m = C.shape[0]
        # Cholesky factor L of M_PP in packed storage ``ap``: row i of L at
        # ap[i(i+1)/2 : i(i+1)/2 + i + 1] (LAPACK's packed upper triangle of Lᵀ), so that the
        # BLAS triangular solves (dtpsv) and the factorisation (dpptrf) run on the active k × k
        # block without copying it, and a joining row is appended in place
        self._cap = n + 1
        self._ap = np.zeros(self._cap * (self._cap + 1) // 2)
        self._tri = np.tril_indices(self._cap)  # packed position -> (row, column) of L
        self._P = _EMPTY  # active rows, in the factor's order
        self._pending: np.ndarray | None = None  # a warm set still to be factorised
        self._C = C  # (m, n)
        self._HCt = np.ascontiguousarray(HinvCt.T)  # (m, n): row i is H⁻¹c_i
        # rows H⁻¹c_i of the active rows, in the factor's order (z = z_u − λ W without a gather)
        self._W = np.zeros((self._cap, n))
        self.shift = bool(shift)
        self.block_rounds = int(block_rounds)
        self.block_min = int(block_min)
        self._shift_to, self._last = _stage_shift(layout, n, A.shape[0])
        self._inv_tol = 1.0 / self._tolv
        # the condensed MPC's stroke rows come in pairs [Du, -S; Du, S]: A z from Du u and S s
        nU = layout.u_index.size
        h = A.shape[0] // 2
        self._Du = self._S = None
        self._nU = nU
        if (
            A.shape[0] == 2 * h
            and h
            and np.array_equal(A[:h, :nU], A[h:, :nU])
            and np.array_equal(A[:h, nU:], -A[h:, nU:])
        ):
            self._Du = np.ascontiguousarray(A[:h, :nU])
            self._S = np.ascontiguousarray(A[:h, nU:])

    @property
    def n_fallback(self) -> int:
        """Samples handed over to the fallback solver (all reasons)."""
        return int(sum(self.handovers.values()))

    # ---- the factor of M_PP -----------------------------------------------------------------
    def _clear(self) -> None:
        self._P = _EMPTY

    def _forward(self, v: np.ndarray) -> np.ndarray:
        """``L⁻¹ v`` for the active block (``v`` of the active size)."""
        k = v.size
        return _dtpsv(k, self._ap[: k * (k + 1) // 2], v, lower=0, trans=1)

    def _backward(self, v: np.ndarray) -> np.ndarray:
        """``L⁻ᵀ v`` for the active block."""
        k = v.size
        return _dtpsv(k, self._ap[: k * (k + 1) // 2], v, lower=0, trans=0)

    def _append(self, j: int, y: np.ndarray, delta: float) -> None:
        k = self._P.size
        a = k * (k + 1) // 2
        self._ap[a : a + k] = y
        self._ap[a + k] = math.sqrt(delta)
        self._W[k] = self._HCt[j]
        self._P = np.append(self._P, j)

    def _drop(self, q: int) -> None:
        """Remove the ``q``-th active row: delete its row and column of ``L`` and restore the
        trailing block (``T Tᵀ + l lᵀ``, ``l`` the deleted column below the diagonal)."""
        k = self._P.size
        m = k - 1 - q
        if m > 0:
            ap, (ri, ci) = self._ap, self._tri
            # rows q+1 .. k-1 of L, dense
            lo, hi = (q + 1) * (q + 2) // 2, k * (k + 1) // 2
            D = np.zeros((m, k))
            D[ri[lo:hi] - (q + 1), ci[lo:hi]] = ap[lo:hi]
            col = D[:, q].copy()
            T = D[:, q + 1 :]  # (m, m), lower triangular
            _, R = scipy.linalg.qr_insert(
                np.eye(m), np.ascontiguousarray(T.T), col, m, which="row", check_finite=False
            )
            R = R[:m]
            sign = np.where(np.diag(R) < 0.0, -1.0, 1.0)
            D[:, q : k - 1] = (sign[:, None] * R).T  # the new rows q .. k-2 (column q deleted)
            lo, hi = q * (q + 1) // 2, (k - 1) * k // 2
            ap[lo:hi] = D[ri[lo:hi] - q, ci[lo:hi]]
            self._W[q : k - 1] = self._W[q + 1 : k]
        self._P = np.delete(self._P, q)

    def _factorise(self, P) -> None:
        """Factor ``M_PP`` from scratch for the warm set ``P``, leaving out rows that depend on
        the ones before them (LAPACK ``dpptrf``; after three dependent rows, one row at a time)."""
        self._clear()
        a = np.asarray(P, dtype=int)
        srt = np.sort(a)
        if srt.size > 1 and np.any(srt[1:] == srt[:-1]):  # a repeated row: keep the first
            _, first = np.unique(a, return_index=True)
            a = a[np.sort(first)]
        for _ in range(3):
            if not a.size:
                return
            k = a.size
            p = k * (k + 1) // 2
            ri, ci = self._tri[0][:p], self._tri[1][:p]
            pa, sa = self._pos[a], self._sgn[a]
            c, info = _dpptrf(k, self._Mh[pa[ri], pa[ci]] * (sa[ri] * sa[ci]))  # M_PP packed
            if info == 0:
                self._ap[:p] = c
                self._W[:k] = self._HCt[a]
                self._P = a
                return
            if info < 0:
                return
            a = np.delete(a, info - 1)  # the leading minor of this order is singular: dependent
        self._extend(a)

    def _extend(self, rows) -> None:
        """Append ``rows`` to the factorised set one at a time (a row of ``L`` each), leaving
        out those that depend on the rows before them."""
        Md = self._Mdiag
        for j in rows:
            if self._P.size:
                y = self._forward(self._Mrow(j, self._P))
                delta = float(Md[j] - y @ y)
            else:
                y, delta = _EMPTY_F, float(Md[j])
            if delta > _EPS_DEPENDENT * Md[j]:
                self._append(int(j), y, delta)

    def _Mrow(self, j: int, cols: np.ndarray) -> np.ndarray:
        """``M[j, cols]``."""
        return self._Mh[self._pos[j], self._pos[cols]] * (self._sgn[j] * self._sgn[cols])

    def _Mblock(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """``M[rows, cols]`` (index arrays broadcast as in numpy)."""
        return self._Mh[self._pos[rows], self._pos[cols]] * (self._sgn[rows] * self._sgn[cols])

    def _shifted(self, P: np.ndarray) -> np.ndarray:
        """The active rows ``P`` one stage on (see ``shift``)."""
        to = self._shift_to[P]
        return np.concatenate([to[to >= 0], P[self._last[P]]])

    def _z(self, lam: np.ndarray, z_u: np.ndarray) -> np.ndarray:
        """``z_u − H⁻¹C_Pᵀλ`` (``λ`` on the active rows)."""
        k = self._P.size
        if not k:
            return z_u.copy()
        return z_u - lam @ self._W[:k]

    def _Az(self, z: np.ndarray) -> np.ndarray:
        if self._Du is None:
            return self._A @ z
        nU = self._nU
        du = self._Du @ z[:nU]
        ss = self._S @ z[nU:]
        return np.concatenate([du + ss, du - ss])

    def _scaled_residual(self, z, dd, out):
        """``(C z − d)/tol`` into ``out`` from ``dd = d/tol`` (``+inf`` on infinite sides)."""
        n, na = self._n, self._na
        it = self._inv_tol
        y = z * it[:n]
        np.subtract(y, dd[:n], out=out[:n])
        np.add(y, dd[n : 2 * n], out=out[n : 2 * n])
        y = self._Az(z)
        y *= it[2 * n : 2 * n + na]
        np.subtract(y, dd[2 * n : 2 * n + na], out=out[2 * n : 2 * n + na])
        np.add(y, dd[2 * n + na :], out=out[2 * n + na :])
        np.negative(out[n : 2 * n], out=out[n : 2 * n])
        np.negative(out[2 * n + na :], out=out[2 * n + na :])
        return out

    def _violations(self, lam, z_u, dd, r) -> np.ndarray:
        """``z`` of the current set and its rows' scaled residuals into ``r`` (``-inf`` on the
        active rows and infinite sides)."""
        z = self._z(lam, z_u)
        self._scaled_residual(z, dd, r)
        r[self._P] = -np.inf
        return z

    def _row_residual(self, j: int, z: np.ndarray, d: np.ndarray) -> float:
        """``c_jᵀz − d_j`` of one row."""
        n, na = self._n, self._na
        if j < 2 * n:
            v = z[j] if j < n else -z[j - n]
        else:
            i = (j - 2 * n) % na
            v = float(self._A[i] @ z)
            v = v if j < 2 * n + na else -v
        return float(v - d[j])

    def _multipliers(self, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """CasADi's ``lam_x, lam_a`` (positive at an upper bound, negative at a lower one)."""
        n, na = self._n, self._na
        full = np.zeros(self._m)
        if self._P.size:
            full[self._P] = lam
        return full[:n] - full[n : 2 * n], full[2 * n : 2 * n + na] - full[2 * n + na :]

    # ---- solve -----------------------------------------------------------------------------
    def solve(self, g, lba, uba, lbx, ubx, z0=None, lam_x0=None, lam_a0=None) -> QPResult:
        """Solve one sample (``z0`` and the multipliers are not used: the warm start is the
        previous active set)."""
        t0 = time.perf_counter()
        d = np.concatenate([ubx, -lbx, uba, -lba])
        infinite = ~np.isfinite(d)
        d[infinite] = 0.0
        res, reason = self._solve(g, d, infinite, t0)
        if reason is None:
            return res
        self.handovers[reason] += 1
        if not self.fallback:
            self._clear()
            return QPResult(res.z, None, None, False, res.iterations, reason, reason)
        if self._fallback_solver is None:
            self._fallback_solver = CasadiQP(self.layout, self.fallback)
        out = self._fallback_solver.solve(g, lba, uba, lbx, ubx)
        out.iterations = res.iterations + max(out.iterations, 0)
        out.handover = reason
        out.status = f"{self.fallback} (dual: {reason})"
        self._clear()
        if out.ok and out.lam_x is not None and out.lam_a is not None:
            self._pending = self._rows_of(out.lam_x, out.lam_a, infinite)
        return out

    def _rows_of(self, lam_x, lam_a, infinite) -> np.ndarray:
        """The rows a solution's multipliers make active (CasADi signs)."""
        lam = np.concatenate([lam_x, -lam_x, lam_a, -lam_a])
        big = float(np.max(np.abs(lam))) if lam.size else 0.0
        return np.flatnonzero((lam > 1e-12 * max(big, 1e-300)) & ~infinite)

    def _solve(self, g, d, infinite, t0) -> tuple[QPResult, str | None]:
        Md = self._Mdiag
        inv_tol = self._inv_tol
        z_u = -self._Hinv @ g
        r = np.empty(d.size)
        dd = d * inv_tol
        dd[infinite] = np.inf  # an infinite side is never violated
        b = (z_u, d)  # C z_u − d (the dual gradient at λ = 0) on demand, see _gradient
        if self._pending is not None:
            P = self._pending
            self._pending = None
            self._factorise(P[~infinite[P]])
        elif self._P.size and self.shift:
            P = self._shifted(self._P)
            self._factorise(P[~infinite[P]])
        elif self._P.size and np.any(infinite[self._P]):
            self._factorise(self._P[~infinite[self._P]])
        # warm start: the multipliers of the warm set on this sample's data, dropping rows that
        # would need a negative one (a Lawson–Hanson step from λ = 0)
        lam = self._settle(b)
        if lam is None:
            self._clear()
            lam = _EMPTY_F
        # block rounds: all rows the warm solution violates join at once, kept if the
        # multipliers can again be made positive (each round counts as one iteration)
        it = 0
        fresh = False  # z and r are those of the current set
        for _ in range(self.block_rounds):
            z = self._violations(lam, z_u, dd, r)
            V = np.flatnonzero(r > 1.0)
            if V.size < self.block_min:
                fresh = True
                break
            stop = self._stop(it, t0)
            if stop:
                return QPResult(z, None, None, False, it, stop), stop
            it += 1
            good = self._P
            self._extend(V)
            new = self._settle(b)
            if new is None:  # back to the last good set
                self._factorise(good)
                new = self._settle(b)
                if new is None:
                    self._clear()
                    new = _EMPTY_F
                lam = new
                break
            lam = new
        reason = None
        while True:
            if not fresh:
                z = self._violations(lam, z_u, dd, r)
            fresh = False
            j = int(np.argmax(r))
            if r[j] <= 1.0:
                lx, la = self._multipliers(lam)
                return QPResult(z, lx, la, True, it, "optimal"), None
            rj = self._row_residual(j, z, d)
            lam_j = 0.0
            added = False
            while True:  # row j enters: full step, or partial steps dropping active rows
                reason = self._stop(it, t0)
                if reason:
                    break
                it += 1
                P = self._P
                if P.size:
                    y = self._forward(self._Mrow(j, P))
                    delta = float(Md[j] - y @ y)
                    rdir = self._backward(y)
                else:
                    y, rdir = _EMPTY_F, _EMPTY_F
                    delta = float(Md[j])
                t_full = rj / delta if delta > _EPS_DEPENDENT * Md[j] else math.inf
                t_part, q = math.inf, -1
                if rdir.size:
                    cand = np.flatnonzero(rdir > 1e-12 * max(1.0, float(np.max(np.abs(rdir)))))
                    if cand.size:
                        ratios = lam[cand] / rdir[cand]
                        iq = int(np.argmin(ratios))
                        t_part, q = float(ratios[iq]), int(cand[iq])
                if not (math.isfinite(t_full) or math.isfinite(t_part)):
                    reason = "stall"  # row j can enter neither way: rounding in a degenerate set
                    break
                if t_full <= t_part:
                    lam = np.maximum(lam - t_full * rdir, 0.0)
                    self._append(j, y, delta)
                    lam = np.append(lam, lam_j + t_full)
                    added = True
                    break
                lam = np.maximum(lam - t_part * rdir, 0.0)
                lam_j += t_part
                rj -= t_part * delta
                self._drop(q)
                lam = np.delete(lam, q)
            if not added:
                break
            if not np.all(np.isfinite(lam)):
                reason = "stall"
                break
        return QPResult(z, None, None, False, it, reason), reason

    def _stop(self, it: int, t0: float) -> str | None:
        """The handover reason once the iteration cap or the time budget is reached."""
        if it >= self.max_iter:
            return "iterations"
        if time.perf_counter() - t0 > self.time_budget:
            return "time"
        return None

    def _gradient(self, P: np.ndarray, z_u: np.ndarray, d: np.ndarray) -> np.ndarray:
        """``C_P z_u − d_P``: box rows ``±z_u``, general rows ``±A z_u`` (only those in P)."""
        if P.size <= 16:  # a few rows: their rows of C
            return self._C[P] @ z_u - d[P]
        n = self._n
        pos = self._pos[P]
        box = pos < n
        v = np.empty(P.size)
        v[box] = z_u[pos[box]]
        if not box.all():
            v[~box] = self._A[pos[~box] - n] @ z_u
        return self._sgn[P] * v - d[P]

    def _settle(self, b: tuple) -> np.ndarray | None:
        """Multipliers ``M_PP⁻¹ b_P`` of the factorised set, dropping rows whose multiplier is
        not positive (at most three rounds); ``None`` if they are still not all positive."""
        for _ in range(3):
            if not self._P.size:
                return _EMPTY_F
            lam = self._backward(self._forward(self._gradient(self._P, *b)))
            neg = np.flatnonzero(lam <= 0.0)
            if neg.size == 0:
                return lam
            if neg.size > 2:  # many rows leave: refactorise from the first one on
                q0 = int(neg[0])
                rest = np.delete(self._P, neg)[q0:]
                if not self._refactor_from(q0, rest):
                    self._factorise(np.delete(self._P, neg))
            else:
                for q in neg[::-1]:
                    self._drop(int(q))
        return None

    def _refactor_from(self, q0: int, rows: np.ndarray) -> bool:
        """Keep the first ``q0`` rows of the factor (rows of ``L`` depend only on the rows
        before them) and append ``rows`` as one block: ``L₂₁ = M_RK L₁₁⁻ᵀ``, ``L₂₂`` the
        Cholesky factor of ``M_RR − L₂₁L₂₁ᵀ``. False (factor unchanged) if ``q0`` is 0 or the
        block is not positive definite (a dependent row)."""
        if q0 == 0:
            return False
        r = rows.size
        K = self._P[:q0]
        if r:
            U, info = _dtpttr(q0, self._ap[: q0 * (q0 + 1) // 2])  # U = L₁₁ᵀ
            if info != 0:
                return False
            X, info = _dtrtrs(U, self._Mblock(K[:, None], rows[None, :]))  # L₁₁⁻¹ M_KR = L₂₁ᵀ
            if info != 0:
                return False
            L22, info = _dpotrf(self._Mblock(rows[:, None], rows[None, :]) - X.T @ X)
            if info != 0:
                return False
            Z = np.hstack([X.T, L22])  # rows q0 .. q0 + r - 1 of L
            lo, hi = q0 * (q0 + 1) // 2, (q0 + r) * (q0 + r + 1) // 2
            ri, ci = self._tri
            self._ap[lo:hi] = Z[ri[lo:hi] - q0, ci[lo:hi]]
            self._W[q0 : q0 + r] = self._HCt[rows]
        self._P = np.concatenate([K, rows])
        return True

    def reset(self) -> None:
        """Forget the warm-start active set."""
        self._clear()
        self._pending = None


_EMPTY = np.zeros(0, dtype=int)
_EMPTY_F = np.zeros(0)

#: A row whose Schur complement ``M_jj − M_jP M_PP⁻¹ M_Pj`` is below this share of ``M_jj``
#: depends on the active rows.
_EPS_DEPENDENT = 1e-11


def _stage_shift(layout: QPLayout, n: int, na: int) -> tuple[np.ndarray, np.ndarray]:
    """Row maps for the shifted warm start: ``to[i]`` the row of the same kind one stage
    earlier (-1 for stage 0), ``last[i]`` True on the last stage's rows (repeated)."""
    N = layout.N
    n_u = layout.u_index.shape[1] if layout.u_index.ndim == 2 else 0
    m = 2 * n + 2 * na
    to = np.arange(m)
    last = np.zeros(m, dtype=bool)
    n_s = n - N * n_u
    if N < 2 or n_u == 0 or na != 2 * N * n_s:  # not the MPC's structure: no shift
        return to, last
    for base, width, per, stages in (
        (0, n, n_u, N),  # upper bounds on z (u then slacks)
        (n, n, n_u, N),  # lower bounds
        (2 * n, na // 2, n_s, N),  # stroke rows (upper sides), then lower sides ...
        (2 * n + na // 2, na // 2, n_s, N),
        (2 * n + na, na // 2, n_s, N),
        (2 * n + na + na // 2, na // 2, n_s, N),
    ):
        span = per * stages
        idx = np.arange(base, base + span)
        k = (idx - base) // per
        to[idx] = np.where(k >= 1, idx - per, -1)
        last[idx] = k == stages - 1
        del width
    return to, last


def _dtpsv(k, ap, x, lower=0, trans=0):
    return scipy.linalg.blas.dtpsv(k, ap, x, lower=lower, trans=trans)


def _dtpttr(k, ap):
    """Packed upper triangle to a full (Fortran) matrix: ``(U, info)``."""
    return scipy.linalg.lapack.dtpttr(k, ap, uplo="U")


def _dtrtrs(U, B):
    """``U⁻ᵀ B`` for an upper triangular ``U``: ``(X, info)``."""
    return scipy.linalg.lapack.dtrtrs(U, B, lower=0, trans=1)


def _dpotrf(a):
    """Lower Cholesky factor (upper triangle zeroed): ``(L, info)``."""
    return scipy.linalg.lapack.dpotrf(a, lower=1, clean=1)


def _dpptrf(k, ap):
    """Cholesky factor of a packed symmetric matrix (``ap`` the packed upper triangle, column
    by column): ``(U packed, info)`` with ``A = UᵀU``."""
    return scipy.linalg.lapack.dpptrf(k, ap, lower=0, overwrite_ap=1)


#: Options of the ``dual`` solver (:class:`DualActiveSetQP`).
_DUAL_OPTIONS = ("tol", "max_iter", "time_budget", "fallback", "shift", "block_rounds", "block_min")


def make_solver(layout: QPLayout, name: str, options: dict | None = None):
    """The solver ``name`` for ``layout`` (see :data:`SOLVERS`)."""
    if name not in SOLVERS:
        raise DesignError("solver", name, "one of " + ", ".join(SOLVERS))
    if SOLVERS[name] != layout.kind:
        raise DesignError("solver", name, f"a {layout.kind} layout solver")
    if name == "dual":
        options = dict(options or {})
        for k in options:
            if k not in _DUAL_OPTIONS:
                raise DesignError(
                    f"solver_options.{k}", options[k], "one of " + ", ".join(_DUAL_OPTIONS)
                )
        return DualActiveSetQP(layout, **options)
    return CasadiQP(layout, name, options)
