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
``dual``       condensed   dual active set on the precomputed inverse Hessian (numpy;
                           exact; no per-call factorisation)
=============  ==========  ==============================================================
"""

from __future__ import annotations

import contextlib
import os
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from tracksusp.active.mpc_qp import QPLayout
from tracksusp.errors import DesignError

__all__ = ["QPResult", "SOLVERS", "make_solver", "CasadiQP", "DualActiveSetQP"]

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


class DualActiveSetQP:
    """Exact dual active-set solver for the condensed MPC QP with a constant Hessian.

    Solves ``min ½zᵀHz + gᵀz`` s.t. ``lbx ≤ z ≤ ubx``, ``lba ≤ Az ≤ uba`` (``H`` positive
    definite, the same every call) through its dual. Every finite bound and constraint side
    is a row ``c_iᵀz ≤ d_i``; with ``z(λ) = z_u − H⁻¹Cᵀλ`` (``z_u = −H⁻¹g`` the unconstrained
    minimiser) the dual is ``min ½λᵀMλ − λᵀb`` over ``λ ≥ 0``, ``M = C H⁻¹ Cᵀ``,
    ``b = C z_u − d``, whose gradient is minus the primal constraint residual. ``H⁻¹``,
    ``H⁻¹Cᵀ`` and ``M`` are formed once. A solve costs one matrix–vector product when the
    unconstrained minimiser is feasible; otherwise a Lawson–Hanson active-set iteration
    (add the most violated row, solve the small system on the active rows, step back to keep
    ``λ ≥ 0`` and drop rows whose multiplier reaches zero) runs on the active rows only,
    warm-started from the previous active set. The result is the exact QP solution (to
    rounding) in a finite number of steps.

    Parameters
    ----------
    layout : QPLayout
        A ``"condensed"`` layout.
    tol : float
        Feasibility tolerance on the rows, relative to each row's scale ``sqrt(M_ii)``.
    max_iter : int, optional
        Active-set changes before giving up (default 4 × the number of variables).
    fallback : str or None
        CasADi solver used for a sample on which the iteration stalls or cycles (a degenerate
        active set, e.g. nearly every force at its bound); ``None`` flags the result not ok
        instead. Counted in :attr:`n_fallback`.
    """

    name = "dual"

    def __init__(
        self,
        layout: QPLayout,
        tol: float = 1e-9,
        max_iter: int | None = None,
        fallback: str | None = "daqp",
    ):
        if layout.kind != "condensed":
            raise DesignError("solver", "dual", "a condensed QP layout")
        self.layout = layout
        H = layout.H.toarray()
        n = H.shape[0]
        fac = scipy.linalg.cho_factor(H)
        Hinv = scipy.linalg.cho_solve(fac, np.eye(n))
        self._Hinv = 0.5 * (Hinv + Hinv.T)
        A = layout.A.toarray()
        self._A = A
        C = np.vstack([np.eye(n), -np.eye(n), A, -A])
        self._C = C
        self._HinvCt = self._Hinv @ C.T  # (n, m)
        self._M = C @ self._HinvCt  # (m, m)
        self._scale = np.sqrt(np.maximum(np.diag(self._M), 1e-300))
        self.tol = float(tol)
        self._tolv = self.tol * np.maximum(self._scale, 1e-300)
        self.max_iter = int(max_iter) if max_iter is not None else 4 * n
        self.fallback = fallback
        self._fallback_solver = None
        self.n_fallback = 0
        self._n = n
        self._na = A.shape[0]
        self._active = np.zeros(0, dtype=int)
        self._warm_used = False

    def _residual(self, z, d, out):
        """``C z − d`` into ``out`` without forming ``C z`` densely (box rows are ±z)."""
        n, na = self._n, self._na
        Az = self._A @ z
        np.subtract(z, d[:n], out=out[:n])
        np.subtract(-z, d[n : 2 * n], out=out[n : 2 * n])
        np.subtract(Az, d[2 * n : 2 * n + na], out=out[2 * n : 2 * n + na])
        np.subtract(-Az, d[2 * n + na :], out=out[2 * n + na :])
        return out

    def _opposite(self, j: int) -> int:
        n, na = self._n, self._na
        if j < 2 * n:
            return j + n if j < n else j - n
        k = j - 2 * n
        return 2 * n + (k + na if k < na else k - na)

    def solve(self, g, lba, uba, lbx, ubx, z0=None, lam_x0=None, lam_a0=None) -> QPResult:
        res = self._solve(g, lba, uba, lbx, ubx, warm=True)
        if not res.ok and self._warm_used:  # a stale warm start can stall: retry cold
            res2 = self._solve(g, lba, uba, lbx, ubx, warm=False)
            res2.iterations += res.iterations
            res = res2
        if not res.ok and self.fallback:
            # degenerate active sets (more active rows than the dual can tell apart) can make
            # the iteration cycle: solve this sample with a general active-set solver
            if self._fallback_solver is None:
                self._fallback_solver = CasadiQP(self.layout, self.fallback)
            res2 = self._fallback_solver.solve(g, lba, uba, lbx, ubx)
            res2.iterations += res.iterations
            res2.status = f"{self.fallback} (dual stalled: {res.status})"
            self.n_fallback += 1
            if res2.ok:
                d = np.concatenate([ubx, -lbx, uba, -lba])
                r = np.full(d.size, -np.inf)
                fin = np.isfinite(d)
                r[fin] = self._residual(res2.z, np.where(fin, d, 0.0), np.empty(d.size))[fin]
                self._active = np.flatnonzero(r >= -self._tolv)
            return res2
        return res

    def _solve(self, g, lba, uba, lbx, ubx, warm: bool) -> QPResult:
        d = np.concatenate([ubx, -lbx, uba, -lba])
        infinite = ~np.isfinite(d)
        d[infinite] = 0.0
        z_u = -self._Hinv @ g
        M, HinvCt, C = self._M, self._HinvCt, self._C
        tol = self._tolv
        r = np.empty(d.size)
        # warm start from the previous active set: rows whose multiplier stays positive
        P = [int(i) for i in self._active if not infinite[i]] if warm else []
        self._warm_used = bool(P)
        lam = np.zeros(0)
        for _ in range(2):
            if not P:
                break
            a = np.array(P)
            bP = C[a] @ z_u - d[a]
            lam = _solve_small(M[np.ix_(a, a)], bP)
            if np.all(lam > 0.0):
                break
            P = [p for p, li in zip(P, lam, strict=True) if li > 0.0]
            lam = np.zeros(0)
        else:
            P, lam = [], np.zeros(0)
        if P and lam.size != len(P):
            P, lam = [], np.zeros(0)
        it = 0
        seen: set = set()
        while True:
            key = frozenset(P)
            if key in seen:  # cycling: give up on this sample
                break
            seen.add(key)
            if P:
                a = np.array(P)
                z = z_u - HinvCt[:, a] @ lam
            else:
                z = z_u
            self._residual(z, d, r)
            r[infinite] = -np.inf
            if P:
                r[a] = -np.inf
            ratio = r / tol
            j = int(np.argmax(ratio))
            if ratio[j] <= 1.0:
                self._active = np.array(P, dtype=int)
                return QPResult(z, None, None, True, it, "optimal")
            if it >= self.max_iter:
                break
            opp = self._opposite(j)
            if opp in P:  # a row cannot be active with its opposite side
                k = P.index(opp)
                P.pop(k)
                lam = np.delete(lam, k)
            P.append(j)
            lam = np.append(lam, 0.0)
            # inner loop (Lawson–Hanson): towards the solution on P, keeping lam >= 0
            while it < self.max_iter:
                it += 1
                a = np.array(P)
                s_ = _solve_small(M[np.ix_(a, a)], C[a] @ z_u - d[a])
                if np.all(s_ > 0.0):
                    lam = s_
                    break
                neg = s_ <= 0.0
                alpha = float(np.min(lam[neg] / (lam[neg] - s_[neg])))
                lam = lam + alpha * (s_ - lam)
                keep = lam > 1e-14 * max(1.0, float(np.abs(lam).max()))
                keep &= ~(neg & (lam <= 1e-300))
                P = [p for p, kk in zip(P, keep, strict=True) if kk]
                lam = lam[keep]
                if not P:
                    break
        self._active = np.zeros(0, dtype=int)
        return QPResult(z, None, None, False, it, "stalled")

    def reset(self) -> None:
        """Forget the warm-start active set."""
        self._active = np.zeros(0, dtype=int)


def _solve_small(Maa: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    try:
        return np.linalg.solve(Maa, rhs)
    except np.linalg.LinAlgError:
        return np.linalg.lstsq(Maa, rhs, rcond=None)[0]


def make_solver(layout: QPLayout, name: str, options: dict | None = None):
    """The solver ``name`` for ``layout`` (see :data:`SOLVERS`)."""
    if name not in SOLVERS:
        raise DesignError("solver", name, "one of " + ", ".join(SOLVERS))
    if SOLVERS[name] != layout.kind:
        raise DesignError("solver", name, f"a {layout.kind} layout solver")
    if name == "dual":
        return DualActiveSetQP(layout, **(options or {}))
    return CasadiQP(layout, name, options)
