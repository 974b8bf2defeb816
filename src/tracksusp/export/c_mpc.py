"""C99 source of the MPC (:class:`tracksusp.active.mpc.MPC`) at one speed: the QP data and a
dual active-set solver with an iteration cap.

What is precomputed (:func:`mpc_qp_data`). The condensed, scaled QP of
:mod:`tracksusp.active.mpc_qp` is ``min ½zᵀHz + gᵀz`` s.t. ``lbx ≤ z ≤ ubx``,
``lba ≤ Az + shift ≤ uba`` with constant ``H``, ``A`` and bounds, and ``g``, ``shift`` affine in
the parameter ``p = (1, X, ξ)`` (design state, preview heights)::

    g = [g0 Gx Gxi] p          shift = [0 Ax Axi] p

so the unconstrained minimiser and the constraint values there are affine in ``p`` too::

    z_u = Z p,   Z = −H⁻¹ [g0 Gx Gxi]          v = A z_u + shift = V p,   V = A Z + [0 Ax Axi]

Every finite bound is a row ``σ (c_rᵀ z − d_r) ≤ 0`` (``c_r`` a unit vector or a row of ``A``,
``σ = +1`` for an upper, ``−1`` for a lower bound); ``H⁻¹ c_r`` is stored for each row, and
``A`` as one dense segment per row (the slack columns are moved in front of the forces, so
the segments of the horizon's lower-triangular prediction rows are tight); the two sides of a
stroke limit differ only in the sign of their slack, so the second half of ``A`` (and of
``V``) is stored as the first plus one entry per row.

Per step (C): ``z_u = Z p``, ``v = V p`` — one matrix–vector product each, which is the whole
step when no bound binds — then, if a row is violated, the same Lawson–Hanson iteration on the
dual ``min ½λᵀMλ − λᵀb, λ ≥ 0`` (``M = C H⁻¹ Cᵀ`` on the active rows) as
:class:`tracksusp.active.qp_solvers.DualActiveSetQP`: add the most violated row (violation
relative to ``√M_rr`` above 1e-9), solve on the active rows (an ``LDLᵀ`` factor of
``M_PP``, extended by one row per addition, updated in O(|P|²) after a removal), step back
to keep ``λ ≥ 0``; warm-started from the previous step's active set and its factor (``M``
does not depend on the state), retried cold when the warm start does not converge. The result is the QP's unique optimum to rounding, so the first move equals the
Python MPC's.

The iteration cap (``c->max_iter``, default ``4 n_z`` as in Python): when it is hit,
``ctrl_step`` returns ``CTRL_ITER_LIMIT`` and the current iterate's first move clipped to the
force limit (the dual iterates are the optimum of the problem with only the active rows, a
relaxation, so this move satisfies the force bound but perhaps not every stroke row). The
Python MPC hands such a sample to DAQP; a controller board can do the same with its own QP
solver, or apply the clipped move. A new row that depends on the active ones (a degenerate
vertex: a stroke row all of whose forces are at their bounds) is exchanged for the active row
whose multiplier reaches zero first (Goldfarb–Idnani's dual step, which leaves ``z`` as it is);
only when no row can leave does ``ctrl_step`` return ``CTRL_SINGULAR``, with the same move.
Whatever the path, the solver stops only at a point that satisfies the optimality conditions
(every row feasible to the tolerance, ``λ > 0`` on the active rows, which are tight), so the
optimum reached is the QP's unique one.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from tracksusp.active.mpc import MPC
from tracksusp.active.mpc_qp import build_layout, road_terms
from tracksusp.errors import DesignError, NumericalError, check_positive
from tracksusp.export.api import Interface, header_text, interface, interface_source
from tracksusp.export.emit import c_array, c_double, c_int_array

__all__ = ["mpc_qp_data", "mpc_sources", "FEAS_TOL", "PIVOT_TOL", "MAX_CONSTANTS"]

#: Feasibility tolerance of a row, relative to ``√M_rr`` (the Python dual solver's default).
FEAS_TOL = 1e-9

#: Most numbers in ``H⁻¹`` and ``H⁻¹Aᵀ`` of an exported MPC (about 50 MB of C source; the
#: M113's N = 50 needs 0.19 M).
MAX_CONSTANTS = 2_000_000

#: A row enters the active set's factor only if its pivot exceeds this fraction of ``M_rr``
#: (the squared sine of its angle to the active rows, in the ``H⁻¹`` metric); below it the row
#: counts as dependent and is exchanged (see the module docstring).
PIVOT_TOL = 1e-10


def mpc_qp_data(mpc: MPC, speed: float) -> dict:
    """The QP data the C solver uses, for ``mpc`` at ``speed`` (m/s) (see the module docstring).

    Returns
    -------
    dict
        ``Z`` (n_z, n_p), ``V`` (n_a, n_p), ``Hinv`` (n_z, n_z), ``HinvA`` (n_a, n_z), ``A``
        (n_a, n_z), row data ``row_ref``, ``row_general``, ``row_sign``, ``row_bound``,
        ``row_tol``, ``row_opp`` (n_r,), ``u0`` (positions of the first move in ``z``) and
        ``u0_scale`` (N per unit), ``perm`` (the variable order: ``z_c = z[perm]``),
        ``preview`` (the RoadPreview), ``layout``, ``n_p = 1 + n_x + n_xi``.
    """
    if not isinstance(mpc, MPC):
        raise DesignError("controller", type(mpc).__name__, "an MPC")
    speed = check_positive("speed", speed, "m/s")
    m = mpc.model
    if mpc.layout.kind == "condensed":
        layout = mpc.layout
        rt = mpc.road_terms(speed)
    else:
        layout = build_layout(m, mpc.cost, mpc.P, mpc.horizon, "condensed", mpc.stroke)
        rp = mpc.road_terms(speed).preview
        rt = road_terms(layout, m, mpc.cost, rp, mpc.K, mpc.P)
    n_z, n_a = layout.n_z, layout.n_a
    if n_z * n_z + n_a * n_z > MAX_CONSTANTS:
        raise DesignError(
            "horizon",
            mpc.horizon,
            f"a horizon whose QP data fit an exported controller (H⁻¹ and H⁻¹Aᵀ: "
            f"{n_z * n_z + n_a * n_z:,} numbers here, at most {MAX_CONSTANTS:,})",
        )
    H = layout.H.toarray()
    try:
        fac = scipy.linalg.cho_factor(H)
    except np.linalg.LinAlgError:
        raise NumericalError("the MPC's QP Hessian is not positive definite") from None
    Hinv = scipy.linalg.cho_solve(fac, np.eye(n_z))
    Hinv = 0.5 * (Hinv + Hinv.T)
    A = layout.A.toarray()
    n_x, n_xi = m.n_x, rt.preview.n_xi
    G = np.hstack([layout.g0[:, None], layout.Gx, rt.Gxi])  # g = G p
    S = np.hstack([np.zeros((n_a, 1)), layout.Ax, rt.Axi])  # shift = S p
    Z = -Hinv @ G
    V = A @ Z + S
    # variable order for C: everything that is not a force (the slacks) first
    u_cols = layout.u_index.ravel()
    others = np.setdiff1d(np.arange(n_z), u_cols)
    perm = np.concatenate([others, u_cols]).astype(int)
    inv = np.empty(n_z, dtype=int)
    inv[perm] = np.arange(n_z)
    Zc, Hc, Ac = Z[perm], Hinv[np.ix_(perm, perm)], A[:, perm]
    HinvA = Ac @ Hc  # row i: (H⁻¹ a_i)ᵀ (H⁻¹ symmetric)
    lbx, ubx = layout.lbx[perm], layout.ubx[perm]
    lba, uba = layout.lba, layout.uba
    # rows in the Python solver's order: x upper, x lower, A upper, A lower (finite ones)
    ref, gen, sign, bound, scale, key = [], [], [], [], [], []
    box_scale = np.sqrt(np.maximum(np.diag(Hc), 1e-300))
    gen_scale = np.sqrt(np.maximum(np.einsum("ij,ij->i", HinvA, Ac), 1e-300))
    for general, sgn, bnd, sc in (
        (0, 1.0, ubx, box_scale),
        (0, -1.0, lbx, box_scale),
        (1, 1.0, uba, gen_scale),
        (1, -1.0, lba, gen_scale),
    ):
        for j in np.flatnonzero(np.isfinite(bnd)):
            ref.append(int(j))
            gen.append(general)
            sign.append(sgn)
            bound.append(float(bnd[j]))
            scale.append(float(sc[j]))
            key.append((general, int(j), sgn))
    index = {k: r for r, k in enumerate(key)}
    opp = [index.get((g_, j, -s), -1) for g_, j, s in key]
    u0 = inv[layout.u_index[0]]
    return {
        "Z": Zc,
        "V": V,
        "Hinv": Hc,
        "HinvA": HinvA,
        "A": Ac,
        "row_ref": np.array(ref, dtype=int),
        "row_general": np.array(gen, dtype=int),
        "row_sign": np.array(sign),
        "row_bound": np.array(bound),
        "row_tol": FEAS_TOL * np.array(scale),
        "row_opp": np.array(opp, dtype=int),
        "u0": u0,
        "u0_scale": layout.zscale[layout.u_index[0]],
        "perm": perm,
        "preview": rt.preview,
        "layout": layout,
        "n_p": 1 + n_x + n_xi,
    }


def _paired_rows(A: np.ndarray):
    """``(n_base, pos, val)`` when the second half of ``A``'s rows repeats the first half but
    for one entry each (``a_{n_base+i} = a_i + val_i e_{pos_i}``: the two sides of a stroke
    limit differ only in the sign of their slack), else ``(n_a, [], [])``."""
    n_a = A.shape[0]
    h = n_a // 2
    if n_a == 0 or n_a % 2:
        return n_a, np.zeros(0, int), np.zeros(0)
    pos, val = [], []
    for i in range(h):
        diff = A[h + i] - A[i]
        nz = np.flatnonzero(diff)
        if nz.size > 1:
            return n_a, np.zeros(0, int), np.zeros(0)
        j = int(nz[0]) if nz.size else 0
        pos.append(j)
        val.append(float(diff[j]))
    return h, np.array(pos, dtype=int), np.array(val)


def _segments(A: np.ndarray):
    """One dense segment per row of ``A``: (start column, length, offset, values)."""
    lo, ln, off, vals = [], [], [], []
    pos = 0
    for row in A:
        nz = np.flatnonzero(row)
        if nz.size == 0:
            a, b = 0, 0
        else:
            a, b = int(nz[0]), int(nz[-1]) + 1
        lo.append(a)
        ln.append(b - a)
        off.append(pos)
        vals.append(row[a:b])
        pos += b - a
    flat = np.concatenate(vals) if vals else np.zeros(0)
    return np.array(lo), np.array(ln), np.array(off), flat


_STRUCT = """\
    /* MPC workspace */
    double zu[CTRL_NZ];        /* unconstrained minimiser z_u = Z p */
    double v[CTRL_NA];         /* A z_u + shift = V p */
    double b[CTRL_NR];         /* row residuals at z_u */
    double delta[CTRL_NZ];     /* z_u - z = sum lambda_r H^-1 c_r */
    double ad[CTRL_NA];        /* A delta */
    double lam[CTRL_MAXP];     /* multipliers of the active rows */
    double s[CTRL_MAXP];
    double w[CTRL_MAXP];
    double dl[CTRL_MAXP];      /* D of the LDL' factor of M on the active rows */
    double mrow[CTRL_MAXP];    /* M = C H^-1 C' between an entering row and the active ones */
    double L[CTRL_MAXP][CTRL_MAXP];
    int act[CTRL_MAXP];        /* active rows */
    int n_act;
    int warm;                  /* act, L, dl hold the last optimal step's active set */
    unsigned char in_act[CTRL_NR];
"""

_SOLVER = r"""
/* ---- rows: sigma_r (c_r' z - d_r) <= 0; c_r a unit vector (box) or a row of A ---------- */
static const double *hrow(int r)
{
    return ROW_GEN[r] ? HINVA[ROW_REF[r]] : HINV[ROW_REF[r]];
}

/* a' b over n entries, four partial sums (no serial dependence on one accumulator) */
static double dot(const double *a, const double *b, int n)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int j = 0;
    for (; j + 4 <= n; j += 4) {
        s0 += a[j] * b[j];
        s1 += a[j + 1] * b[j + 1];
        s2 += a[j + 2] * b[j + 2];
        s3 += a[j + 3] * b[j + 3];
    }
    for (; j < n; ++j) s0 += a[j] * b[j];
    return (s0 + s1) + (s2 + s3);
}

/* a_i' h (rows from CTRL_NAB on repeat row i - CTRL_NAB but for one entry) */
static double adot(int i, const double *h)
{
    if (i >= CTRL_NAB) {
        int k = i - CTRL_NAB;
        return dot(AVAL + AOFF[k], h + ALO[k], ALEN[k]) + DVAL[k] * h[DPOS[k]];
    }
    return dot(AVAL + AOFF[i], h + ALO[i], ALEN[i]);
}

/* c_r' h without the sign */
static double cdot(int r, const double *h)
{
    int i = ROW_REF[r];
    if (!ROW_GEN[r]) return h[i];
    return adot(i, h);
}

/* the LDL' factor gains the last active row, whose M entries are in mrow */
static int ldl_append(ctrl_t *c)
{
    int k = c->n_act - 1, j, l;
    double d = c->mrow[k];
    for (j = 0; j < k; ++j) {
        /* w[l] holds L[k][l] D[l] for l < j */
        double acc = c->mrow[j];
        for (l = 0; l < j; ++l) acc -= c->L[j][l] * c->w[l];
        c->w[j] = acc;
        c->L[k][j] = acc / c->dl[j];
        d -= acc * c->L[k][j];
    }
    if (!(d > PIVOT_TOL * c->mrow[k])) return 0;
    c->dl[k] = d;
    c->L[k][k] = 1.0;
    return 1;
}

/* active row k leaves: close the gap in L and D, then the trailing block takes the rank-1
   term D_k l l' of the removed column l (Gill, Golub, Murray & Saunders 1974, method C1) */
static int ldl_remove(ctrl_t *c, int k)
{
    int n = c->n_act, m = n - 1 - k, r, j;
    double a = c->dl[k];
    for (r = k + 1; r < n; ++r) c->w[r - k - 1] = c->L[r][k];
    for (r = k + 1; r < n; ++r) {
        for (j = 0; j < k; ++j) c->L[r - 1][j] = c->L[r][j];
        for (j = k + 1; j <= r; ++j) c->L[r - 1][j - 1] = c->L[r][j];
        c->dl[r - 1] = c->dl[r];
        c->act[r - 1] = c->act[r];
        c->lam[r - 1] = c->lam[r];
    }
    c->n_act = n - 1;
    for (j = 0; j < m; ++j) {
        double p = c->w[j], dj = c->dl[k + j], dn = dj + a * p * p, b;
        if (!(dn > 0.0)) return 0;
        b = p * a / dn;
        a = dj * a / dn;
        c->dl[k + j] = dn;
        for (r = j + 1; r < m; ++r) {
            c->w[r] -= p * c->L[k + r][k + j];
            c->L[k + r][k + j] += b * c->w[r];
        }
    }
    return 1;
}

static void ldl_solve(ctrl_t *c, const double *rhs, double *out)
{
    int i, j, n = c->n_act;
    for (i = 0; i < n; ++i) {
        double acc = rhs[i];
        for (j = 0; j < i; ++j) acc -= c->L[i][j] * out[j];
        out[i] = acc;
    }
    for (i = 0; i < n; ++i) out[i] /= c->dl[i];
    for (i = n - 1; i >= 0; --i) {
        double acc = out[i];
        for (j = i + 1; j < n; ++j) acc -= c->L[j][i] * out[j];
        out[i] = acc;
    }
}

/* append row r to the active set with multiplier 0: its M entries, LDL' row */
static int add_row(ctrl_t *c, int r)
{
    int k = c->n_act, q;
    const double *h = hrow(r);
    double sr = ROW_SIGN[r];
    for (q = 0; q < k; ++q) {
        int rq = c->act[q];
        c->mrow[q] = ROW_SIGN[rq] * sr * cdot(rq, h);
    }
    c->mrow[k] = cdot(r, h);
    c->act[k] = r;
    c->lam[k] = 0.0;
    c->in_act[r] = 1;
    c->n_act = k + 1;
    return ldl_append(c);
}

/* keep the active rows with keep[q] != 0 (in order), downdating the factor */
static int compact(ctrl_t *c, const unsigned char *keep)
{
    int q, ok = 1;
    for (q = c->n_act - 1; q >= 0; --q) {
        if (keep[q]) continue;
        c->in_act[c->act[q]] = 0;
        ok &= ldl_remove(c, q);
    }
    return ok;
}

static void clear_active(ctrl_t *c)
{
    int q;
    for (q = 0; q < c->n_act; ++q) c->in_act[c->act[q]] = 0;
    c->n_act = 0;
}

/* delta = sum lam_q H^-1 c_q and A delta */
static void update_delta(ctrl_t *c)
{
    int q, j, i;
    for (j = 0; j < CTRL_NZ; ++j) c->delta[j] = 0.0;
    if (c->n_act == 0) {
        for (i = 0; i < CTRL_NA; ++i) c->ad[i] = 0.0;
        return;
    }
    for (q = 0; q < c->n_act; ++q) {
        int r = c->act[q];
        const double *h = hrow(r);
        double f = c->lam[q] * ROW_SIGN[r];
        for (j = 0; j < CTRL_NZ; ++j) c->delta[j] += f * h[j];
    }
    for (i = 0; i < CTRL_NAB; ++i) c->ad[i] = dot(AVAL + AOFF[i], c->delta + ALO[i], ALEN[i]);
    for (i = CTRL_NAB; i < CTRL_NA; ++i) {
        int k = i - CTRL_NAB;
        c->ad[i] = c->ad[k] + DVAL[k] * c->delta[DPOS[k]];
    }
}

/* row r enters the active set. A row (numerically) dependent on the active ones, c_r =
   C_P' y (a degenerate vertex: e.g. every force in a stroke row at its bound), is exchanged
   for the active row whose multiplier reaches zero first along lam_P - t y, lam_r = t, which
   leaves z unchanged (Goldfarb-Idnani); repeated until r enters. Returns 0 when no active
   row can leave (y <= 0: the rows are inconsistent) or the cap is reached. */
static int enter(ctrl_t *c, int r, int *it)
{
    unsigned char keep[CTRL_MAXP];
    double lam_r = 0.0;
    int q;
    for (;;) {
        int k = c->n_act, qs = -1;
        double t = 0.0, ymax = 0.0;
        if (k >= CTRL_MAXP) return 0;
        if (add_row(c, r)) break;
        c->n_act = k; /* take r out again; rows 0..k-1 keep their factor */
        c->in_act[r] = 0;
        if (k == 0 || *it >= c->max_iter) return 0;
        ++*it;
        for (q = 0; q < k; ++q) c->w[q] = c->mrow[q];
        ldl_solve(c, c->w, c->s);
        for (q = 0; q < k; ++q) {
            if (c->s[q] > ymax) ymax = c->s[q];
            if (-c->s[q] > ymax) ymax = -c->s[q];
        }
        for (q = 0; q < k; ++q) {
            if (c->s[q] > 1e-12 * ymax) {
                double ratio = c->lam[q] / c->s[q];
                if (qs < 0 || ratio < t) {
                    t = ratio;
                    qs = q;
                }
            }
        }
        if (qs < 0) return 0;
        for (q = 0; q < k; ++q) {
            c->lam[q] -= t * c->s[q];
            if (c->lam[q] < 0.0) c->lam[q] = 0.0;
            keep[q] = q != qs;
        }
        lam_r += t;
        if (!compact(c, keep)) return 0;
    }
    c->lam[c->n_act - 1] = lam_r;
    return 1;
}

/* one solve from the warm set (warm != 0) or cold; *it counts inner iterations */
static int solve(ctrl_t *c, int warm, int *it, int *warm_used)
{
    int q, tries, solved = 1; /* lam solves the active rows' system (they are tight) */
    unsigned char keep[CTRL_MAXP];
    *warm_used = 0;
    if (!(warm && c->warm)) {
        clear_active(c);
    } else {
        /* the workspace still holds the last optimal active set and its factor (M does not
           depend on the state): only the multipliers are new */
        int ok = 1;
        *warm_used = c->n_act > 0;
        for (tries = 0; tries < 2 && ok && c->n_act > 0; ++tries) {
            int allpos = 1;
            for (q = 0; q < c->n_act; ++q) c->w[q] = c->b[c->act[q]];
            ldl_solve(c, c->w, c->s);
            for (q = 0; q < c->n_act; ++q) {
                c->lam[q] = c->s[q];
                keep[q] = c->s[q] > 0.0;
                allpos &= keep[q];
            }
            if (allpos) break;
            ok = compact(c, keep);
            if (tries == 1) ok = 0;
        }
        if (!ok) clear_active(c);
    }
    for (;;) {
        int r, best = -1;
        double ratio = 1.0;
        update_delta(c);
        for (r = 0; r < CTRL_NR; ++r) {
            double res, rr;
            if (c->in_act[r]) continue;
            res = c->b[r] - ROW_SIGN[r] * (ROW_GEN[r] ? c->ad[ROW_REF[r]] : c->delta[ROW_REF[r]]);
            rr = res / ROW_TOL[r];
            if (rr > ratio) {
                ratio = rr;
                best = r;
            }
        }
        if (best < 0) return solved ? CTRL_OK : CTRL_ITER_LIMIT;
        if (*it >= c->max_iter) return CTRL_ITER_LIMIT;
        if (ROW_OPP[best] >= 0 && c->in_act[ROW_OPP[best]]) {
            for (q = 0; q < c->n_act; ++q) keep[q] = c->act[q] != ROW_OPP[best];
            if (!compact(c, keep)) return CTRL_SINGULAR;
        }
        if (!enter(c, best, it)) return CTRL_SINGULAR;
        solved = 0;
        /* inner loop (Lawson-Hanson): towards the solution on the active rows, lam >= 0 */
        while (*it < c->max_iter) {
            int allpos = 1;
            double alpha = 1.0, lmax = 1.0;
            ++*it;
            for (q = 0; q < c->n_act; ++q) c->w[q] = c->b[c->act[q]];
            ldl_solve(c, c->w, c->s);
            for (q = 0; q < c->n_act; ++q) allpos &= c->s[q] > 0.0;
            if (allpos) {
                for (q = 0; q < c->n_act; ++q) c->lam[q] = c->s[q];
                solved = 1;
                break;
            }
            for (q = 0; q < c->n_act; ++q) {
                if (c->s[q] <= 0.0) {
                    double den = c->lam[q] - c->s[q];
                    double a = den > 0.0 ? c->lam[q] / den : 0.0;
                    if (a < alpha) alpha = a;
                }
            }
            for (q = 0; q < c->n_act; ++q) {
                c->lam[q] += alpha * (c->s[q] - c->lam[q]);
                if (c->lam[q] > lmax) lmax = c->lam[q];
                if (-c->lam[q] > lmax) lmax = -c->lam[q];
            }
            for (q = 0; q < c->n_act; ++q) {
                keep[q] = c->lam[q] > 1e-14 * lmax;
            }
            if (!compact(c, keep)) return CTRL_SINGULAR;
            if (c->n_act == 0) {
                solved = 1;
                break;
            }
        }
    }
}

int ctrl_init(ctrl_t *c)
{
    int r;
    c->steps = 0;
    c->saturated = 0;
    c->limit_hits = 0;
    c->status = CTRL_OK;
    c->iterations = 0;
    c->n_active = 0;
    c->n_general = 0;
    c->max_iter = CTRL_MAX_ITER;
    c->n_act = 0;
    c->warm = 0;
    for (r = 0; r < CTRL_NR; ++r) c->in_act[r] = 0;
    return CTRL_OK;
}

int ctrl_step(ctrl_t *c, const double *x, const double *preview, double *force)
{
    double p[CTRL_NP];
    int i, j, r, status, it = 0, warm_used = 0, sat = 0;
    c->steps++;
    p[0] = 1.0;
    for (j = 0; j < CTRL_NX; ++j) p[1 + j] = x[j];
    for (j = 0; j < CTRL_NXI; ++j) p[1 + CTRL_NX + j] = preview[j];
    for (j = 0; j < CTRL_NP; ++j) {
        if (p[j] != p[j]) {
            for (i = 0; i < CTRL_NU; ++i) force[i] = 0.0;
            c->status = CTRL_BAD_INPUT;
            c->warm = 0;
            return CTRL_BAD_INPUT;
        }
    }
    for (i = 0; i < CTRL_NZ; ++i) c->zu[i] = dot(Z[i], p, CTRL_NP);
    for (i = 0; i < CTRL_NAB; ++i) c->v[i] = dot(V[i], p, CTRL_NP);
    for (i = CTRL_NAB; i < CTRL_NA; ++i) {
        int k = i - CTRL_NAB;
        c->v[i] = c->v[k] + DVAL[k] * c->zu[DPOS[k]];
    }
    for (r = 0; r < CTRL_NR; ++r) {
        double val = ROW_GEN[r] ? c->v[ROW_REF[r]] : c->zu[ROW_REF[r]];
        c->b[r] = ROW_SIGN[r] * (val - ROW_BOUND[r]);
    }
    status = solve(c, 1, &it, &warm_used);
    if (status != CTRL_OK && warm_used) {
        int it2 = 0;
        status = solve(c, 0, &it2, &warm_used);
        it += it2;
    }
    if (status == CTRL_OK) {
        c->warm = 1;
    } else {
        update_delta(c);
        c->warm = 0;
        c->limit_hits++;
    }
    for (i = 0; i < CTRL_NU; ++i) {
        int k = U0[i];
        double u = (c->zu[k] - c->delta[k]) * U0S[i];
        if (u > CTRL_FORCE_LIMIT) u = CTRL_FORCE_LIMIT;
        if (u < -CTRL_FORCE_LIMIT) u = -CTRL_FORCE_LIMIT;
        if (u >= CTRL_FORCE_LIMIT * (1.0 - 1e-6) || u <= -CTRL_FORCE_LIMIT * (1.0 - 1e-6)) sat = 1;
        force[i] = u;
    }
    c->saturated += sat;
    c->status = status;
    c->iterations = it;
    c->n_active = c->n_act;
    c->n_general = 0;
    for (i = 0; i < c->n_act; ++i) c->n_general += ROW_GEN[c->act[i]];
    return status;
}
"""


def mpc_sources(mpc: MPC, speed: float) -> tuple[str, str, Interface]:
    """``(controller.h, controller.c, interface)`` of ``mpc`` at ``speed`` (m/s)."""
    d = mpc_qp_data(mpc, speed)
    itf = interface("mpc", mpc, d["preview"])
    n_z = d["Z"].shape[0]
    n_a = d["A"].shape[0]
    n_r = d["row_ref"].size
    maxp = min(n_z, n_r)
    n_base, dpos, dval = _paired_rows(d["A"])
    lo, ln, off, vals = _segments(d["A"][:n_base])
    if dpos.size == 0:
        dpos, dval = np.zeros(1, int), np.zeros(1)  # C has no empty arrays (unused)
    defines = (
        f"#define CTRL_HORIZON {d['layout'].N}\n"
        f"#define CTRL_NZ {n_z}      /* QP variables */\n"
        f"#define CTRL_NP {d['n_p']}      /* 1 + CTRL_NX + CTRL_NXI */\n"
        f"#define CTRL_NA {n_a}      /* general constraint rows */\n"
        f"#define CTRL_NAB {n_base}      /* rows stored; the rest repeat them but for one entry */\n"
        f"#define CTRL_NR {n_r}      /* finite bounds (rows of the dual) */\n"
        f"#define CTRL_MAXP {maxp}    /* most active rows */\n"
        f"#define CTRL_MAX_ITER {4 * n_z}  /* default iteration cap (4 CTRL_NZ) */\n"
    )
    header = header_text(
        itf,
        f"Linear MPC with road preview (horizon {d['layout'].N} samples): the condensed QP's\n"
        "data and a dual active-set solver with an iteration cap (c->max_iter).",
        _STRUCT,
        defines,
    )
    source = (
        '#include "controller.h"\n\n'
        + f"#define PIVOT_TOL {c_double(PIVOT_TOL)}\n\n"
        + "/* z_u = Z p, p = (1, x, preview); z scaled, slacks first */\n"
        + c_array("Z", d["Z"], "MPC map Z")
        + "/* A z_u + shift = V p */\n"
        + c_array("V", d["V"][:n_base], "MPC map V")
        + "/* H^-1 (symmetric) */\n"
        + c_array("HINV", d["Hinv"], "inverse Hessian")
        + "/* row i: H^-1 a_i */\n"
        + c_array("HINVA", d["HinvA"], "H^-1 A'")
        + "/* A, one dense segment per row: columns ALO[i] .. ALO[i]+ALEN[i]-1 at AVAL+AOFF[i] */\n"
        + c_int_array("ALO", lo)
        + c_int_array("ALEN", ln)
        + c_int_array("AOFF", off)
        + c_array("AVAL", vals if vals.size else np.zeros(1), "constraint matrix")
        + "/* a_i = a_(i - CTRL_NAB) + DVAL e_DPOS for rows i >= CTRL_NAB */\n"
        + c_int_array("DPOS", dpos)
        + c_array("DVAL", dval, "paired-row difference")
        + "/* rows of the dual: box (ROW_GEN 0, variable ROW_REF) or general (A row ROW_REF) */\n"
        + c_int_array("ROW_REF", d["row_ref"])
        + c_int_array("ROW_GEN", d["row_general"], ctype="unsigned char")
        + c_array("ROW_SIGN", d["row_sign"], "row sign")
        + c_array("ROW_BOUND", d["row_bound"], "row bound")
        + c_array("ROW_TOL", d["row_tol"], "row tolerance")
        + c_int_array("ROW_OPP", d["row_opp"])
        + "/* the first move: positions in z and scale (N per unit) */\n"
        + c_int_array("U0", d["u0"])
        + c_array("U0S", d["u0_scale"], "force scale")
        + interface_source(itf)
        + _SOLVER
    )
    return header, source, itf
