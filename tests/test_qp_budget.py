"""The dual active-set QP (Goldfarb–Idnani with an updated Cholesky factor): KKT conditions
checked independently on random strictly convex QPs and on the MPC's own QPs; the iteration
cap, the time budget and a stall hand the sample to DAQP, which then gives DAQP's answer, and
the handovers are counted in the MPC's stats, the trajectory and the comparison table."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from tracksusp.active.mpc import MPC
from tracksusp.active.mpc_qp import QPLayout
from tracksusp.active.qp_solvers import CasadiQP, DualActiveSetQP, make_solver
from tracksusp.controller import ActuatorSpec
from tracksusp.design import load_design
from tracksusp.errors import DesignError
from tracksusp.road import HalfRound
from tracksusp.sim import simulate

EPS = np.finfo(float).eps
#: The solver's feasibility tolerance (relative to a row's scale sqrt(c H⁻¹ cᵀ)).
SOLVER_TOL = 1e-9


def _layout(H, A, lbx, ubx, lba, uba) -> QPLayout:
    n = H.shape[0]
    return QPLayout(
        kind="condensed",
        N=1,
        H=sp.csc_matrix(H),
        A=sp.csc_matrix(A.reshape(-1, n)),
        lbx=lbx,
        ubx=ubx,
        lba=lba,
        uba=uba,
        g0=np.zeros(n),
        u_index=np.arange(n).reshape(1, n),
        x0_index=np.zeros(0, dtype=int),
        Gx=np.zeros((n, 0)),
        Ax=np.zeros((A.shape[0], 0)),
        structure={},
        rho=(0.0, 0.0),
        zscale=np.ones(n),
        rscale=np.ones(A.shape[0]),
        cscale=1.0,
    )


def assert_kkt(H, g, A, lbx, ubx, lba, uba, z, lam_x, lam_a, cond):
    """KKT conditions of ``min ½zᵀHz + gᵀz, lbx ≤ z ≤ ubx, lba ≤ Az ≤ uba`` (CasADi's
    multiplier signs: positive at an upper bound, negative at a lower one), computed here.

    Tolerances: primal feasibility and complementarity the solver's stated row tolerance
    (SOLVER_TOL·sqrt(c H⁻¹ cᵀ)) plus rounding of the row product; stationarity rounding of
    ``H·H⁻¹`` (the solver forms ``z = −H⁻¹(g + Cᵀλ)``), i.e. ``cond(H)·ε`` times the terms' size.
    """
    A = A.reshape(-1, H.shape[0])
    Hinv = np.linalg.inv(H)
    Az = A @ z
    scale_x = np.sqrt(np.diag(Hinv))
    scale_a = np.sqrt(np.einsum("ij,jk,ik->i", A, Hinv, A)) if A.size else np.zeros(0)
    mag = np.abs(z).max() + 1.0
    ftol_x = 10 * SOLVER_TOL * scale_x + 1e3 * EPS * mag
    ftol_a = 10 * SOLVER_TOL * scale_a + 1e3 * EPS * (np.abs(A).sum(axis=1) * mag + 1.0)
    # primal feasibility
    assert np.all(z <= ubx + ftol_x) and np.all(z >= lbx - ftol_x)
    assert np.all(Az <= uba + ftol_a) and np.all(Az >= lba - ftol_a)
    # dual feasibility and complementarity: a multiplier only on a finite bound it sits at
    big = max(np.abs(lam_x).max(initial=0.0), np.abs(lam_a).max(initial=0.0), 1.0)
    tiny = 1e3 * EPS * cond * big
    for lam, v, lo, hi, tol in ((lam_x, z, lbx, ubx, ftol_x), (lam_a, Az, lba, uba, ftol_a)):
        up = lam > tiny
        dn = lam < -tiny
        assert np.all(np.isfinite(hi[up])) and np.all(np.isfinite(lo[dn]))
        assert np.all(np.abs(v[up] - hi[up]) <= tol[up])
        assert np.all(np.abs(v[dn] - lo[dn]) <= tol[dn])
    # stationarity
    grad = H @ z + g + lam_x + A.T @ lam_a
    size = (
        np.abs(H).max() * mag + np.abs(g).max() + big * (1.0 + np.abs(A).sum(axis=0).max(initial=0))
    )
    assert np.abs(grad).max() <= 1e2 * cond * EPS * size


@st.composite
def convex_qps(draw):
    """A strictly convex QP with cond(H) ≤ 100, feasible by construction (bounds around a
    point), some bounds infinite, and optionally degenerate rows (an A row repeated, or equal
    to a box row)."""
    seed = draw(st.integers(0, 2**31 - 1))
    n = draw(st.integers(2, 9))
    na = draw(st.integers(0, 8))
    degenerate = draw(st.booleans())
    push = draw(st.sampled_from([0.1, 3.0, 30.0]))
    rng = np.random.default_rng(seed)
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    eig = np.exp(rng.uniform(np.log(0.1), np.log(10.0), n))
    H = (Q * eig) @ Q.T
    H = 0.5 * (H + H.T)
    A = rng.standard_normal((na, n))
    if degenerate and na >= 2:
        A[1] = A[0]
    if degenerate and na >= 3:
        A[2] = 0.0
        A[2, 0] = 1.0  # the same row as the upper bound on z_0
    z_f = rng.standard_normal(n)
    lbx = z_f - rng.uniform(0.05, 1.0, n)
    ubx = z_f + rng.uniform(0.05, 1.0, n)
    lbx[rng.random(n) < 0.2] = -np.inf
    ubx[rng.random(n) < 0.2] = np.inf
    Azf = A @ z_f
    lba = Azf - rng.uniform(0.0, 1.0, na)
    uba = Azf + rng.uniform(0.0, 1.0, na)
    lba[rng.random(na) < 0.3] = -np.inf
    uba[rng.random(na) < 0.3] = np.inf
    g = push * rng.standard_normal(n) * eig.max()
    return H, g, A, lbx, ubx, lba, uba, float(eig.max() / eig.min())


@settings(max_examples=150, deadline=None)
@given(convex_qps(), st.sampled_from([(5, 2), (0, 2), (5, 1)]))
def test_random_strictly_convex_qps_satisfy_kkt(qp, block):
    """Every random strictly convex QP is solved by the dual iteration itself (no fallback
    needed) to its KKT conditions, and a second, perturbed solve from the warm start too;
    with and without the block rounds after the warm start (``block_rounds, block_min``)."""
    H, g, A, lbx, ubx, lba, uba, cond = qp
    solver = DualActiveSetQP(
        _layout(H, A, lbx, ubx, lba, uba), fallback=None, block_rounds=block[0], block_min=block[1]
    )
    for gg in (g, 0.7 * g + 0.3 * np.roll(g, 1)):
        res = solver.solve(gg, lba, uba, lbx, ubx)
        assert res.ok, res.status
        assert res.handover == ""
        assert_kkt(H, gg, A, lbx, ubx, lba, uba, res.z, res.lam_x, res.lam_a, cond)


@pytest.fixture(scope="module")
def marder_mpc():
    """The Marder's MPC with a 10 kN actuator (the saturated case of issue 12), N = 20."""
    v = load_design("marder").vehicle
    act = ActuatorSpec(tuple(range(1, 7)), 10e3, 10.0, True)
    return MPC(v, act, preview=3.0, horizon=20, wheels="unsprung")


def _saturating_data(mpc, seed, scale=20.0):
    """QP data of one sample with a large state and a rough road ahead (forces saturate)."""
    rng = np.random.default_rng(seed)
    m = mpc.model
    typical = {"z": 0.01, "phi": 0.005, "z_dot": 0.05, "phi_dot": 0.03, "y": 0.005}
    X = np.array([scale * typical.get(s.split("[")[0], 0.0) for s in m.states])
    X *= rng.standard_normal(m.n_x)
    n_xi = mpc.road_terms(8.0).preview.n_xi
    xi = np.cumsum(rng.standard_normal(n_xi)) * 0.01
    return mpc.qp_data(X, xi, 8.0)


def test_mpc_qps_satisfy_kkt_and_match_daqp(marder_mpc):
    """The MPC's own (scaled) QPs, warm-started along a sequence: KKT conditions hold, forces
    sit at their bounds, and the optimal value equals DAQP's (a strictly convex QP has one
    optimum; DAQP's tolerance is its own, so only the objective is compared)."""
    L = marder_mpc.layout
    H = L.H.toarray()
    A = L.A.toarray()
    ev = np.linalg.eigvalsh(H)
    cond = float(ev.max() / ev.min())
    dual = DualActiveSetQP(L, fallback=None, time_budget=np.inf)  # exactness, not speed
    daqp = CasadiQP(L, "daqp")
    n_bound = 0
    for seed in range(6):
        dat = _saturating_data(marder_mpc, seed)
        res = dual.solve(**dat)
        assert res.ok and res.handover == ""
        assert_kkt(H, dat["g"], A, dat["lbx"], dat["ubx"], dat["lba"], dat["uba"],
                   res.z, res.lam_x, res.lam_a, cond)  # fmt: skip
        n_bound += int(np.sum(np.abs(res.z[L.u_index]) >= 1 - 1e-9))
        ref = daqp.solve(**dat)

        def f(z, dat=dat):
            return 0.5 * z @ H @ z + dat["g"] @ z

        assert f(res.z) <= f(ref.z) + 1e-9 * max(1.0, abs(f(ref.z)))
    assert n_bound > 6 * 20  # saturated: on average more than one force per stage at a bound


def test_block_rounds_give_the_plain_dual_iterations_optimum(marder_mpc):
    """Along a warm-started sequence of saturated MPC QPs, the solver with block rounds and the
    plain Goldfarb–Idnani iteration (``block_rounds=0``) reach the same optimum (one optimum of
    a strictly convex QP: the objectives agree to the row tolerance's effect, the solutions to
    the tolerance times cond(H)), and the block rounds need fewer dual steps in total."""
    L = marder_mpc.layout
    H = L.H.toarray()
    ev = np.linalg.eigvalsh(H)
    cond = float(ev.max() / ev.min())
    plain = DualActiveSetQP(L, fallback=None, time_budget=np.inf, block_rounds=0)
    block = DualActiveSetQP(L, fallback=None, time_budget=np.inf)
    it_plain = it_block = 0
    for seed in range(8):
        dat = _saturating_data(marder_mpc, 100 + seed, scale=10.0 + 3 * seed)
        a, b = plain.solve(**dat), block.solve(**dat)
        assert a.ok and b.ok
        it_plain += a.iterations
        it_block += b.iterations

        def f(z, dat=dat):
            return 0.5 * z @ H @ z + dat["g"] @ z

        assert f(b.z) == pytest.approx(f(a.z), rel=1e-9, abs=1e-12)
        # both meet every row to SOLVER_TOL (rows of unit scale): z within that times cond(H)
        assert np.max(np.abs(b.z - a.z)) <= 10 * SOLVER_TOL * cond
    assert it_block < it_plain


@pytest.mark.parametrize(
    "options, reason",
    [({"max_iter": 0}, "iterations"), ({"time_budget": 1e-12}, "time")],
)
def test_cap_and_budget_hand_over_to_daqp(marder_mpc, options, reason):
    """A solve that hits the iteration cap or the time budget returns DAQP's answer, with the
    reason, and the solver counts it; the next sample warm-starts from DAQP's active set and
    is again exact."""
    L = marder_mpc.layout
    dat = _saturating_data(marder_mpc, 11)
    dual = DualActiveSetQP(L, **options)
    res = dual.solve(**dat)
    ref = CasadiQP(L, "daqp").solve(**dat)
    assert res.ok and ref.ok
    assert res.handover == reason
    np.testing.assert_allclose(res.z, ref.z, rtol=0, atol=1e-12)
    assert dual.handovers[reason] == 1 and dual.n_fallback == 1
    # warm start from DAQP's active set: the same QP again needs no more than a few changes
    exact = DualActiveSetQP(L, fallback=None, shift=False, time_budget=np.inf)
    exact._pending = dual._pending
    again = exact.solve(**dat)
    assert again.ok and again.iterations <= 5
    np.testing.assert_allclose(again.z, ref.z, atol=1e-6)


def test_stall_on_an_infeasible_qp_is_handed_over_and_then_fails():
    """Bounds that contradict (z ≤ 0 and z ≥ 1 through two rows) cannot be met: the dual
    stalls (the violated row can enter neither way), hands over, and DAQP fails too (ok False:
    the MPC would apply its LQR move)."""
    H = np.eye(2)
    A = np.array([[1.0, 0.0], [1.0, 0.0]])
    lay = _layout(H, A, np.full(2, -np.inf), np.full(2, np.inf), np.array([-np.inf, 1.0]),
                  np.array([0.0, np.inf]))  # fmt: skip
    dual = DualActiveSetQP(lay, time_budget=np.inf)
    res = dual.solve(np.zeros(2), lay.lba, lay.uba, lay.lbx, lay.ubx)
    assert res.handover == "stall"
    assert not res.ok
    assert dual.handovers == {"iterations": 0, "time": 0, "stall": 1}


def test_handovers_show_in_stats_trajectory_and_match_daqp(marder_mpc):
    """The Marder over a half-round with the 10 kN MPC: with ``max_iter = 0`` every sample with
    an active constraint goes to DAQP; the forces are DAQP's (same run with solver "daqp"),
    the handovers are in the MPC's stats and the trajectory's controller stats, and no sample
    fell back to the LQR."""
    v = marder_mpc.model.vehicle
    act = marder_mpc.actuator
    road = HalfRound(0.15, 3.0, wheel_radius=0.35)
    runs = {}
    for name, kw in (("cap", {"solver_options": {"max_iter": 0}}), ("daqp", {"solver": "daqp"})):
        mpc = MPC(v, act, preview=3.0, horizon=20, wheels="unsprung", name=name, **kw)
        runs[name] = simulate(v, road, 3.0, 0.6, "linear", mpc, wheels="unsprung", dt=0.02)
    st_ = runs["cap"].meta["controller_stats"]
    assert st_["qp_handovers"] == st_["qp_handovers_iterations"] > 0
    assert st_["qp_handovers_time"] == st_["qp_handovers_stall"] == 0
    assert st_["fallbacks"] == 0
    u_cap = np.stack([runs["cap"][n] for n in runs["cap"].signals if n.startswith("u_cmd")])
    u_daqp = np.stack([runs["daqp"][n] for n in runs["daqp"].signals if n.startswith("u_cmd")])
    assert np.max(np.abs(u_cap - u_daqp)) <= 1e-6 * act.force_limit


def test_dual_solver_options_are_checked(marder_mpc):
    L = marder_mpc.layout
    with pytest.raises(DesignError, match="solver_options.max_iters"):
        make_solver(L, "dual", {"max_iters": 3})
    with pytest.raises(DesignError, match="solver_options.time_budget"):
        make_solver(L, "dual", {"time_budget": 0.0})
    with pytest.raises(DesignError, match="solver_options.fallback"):
        make_solver(L, "dual", {"fallback": "osqp"})
    with pytest.raises(DesignError, match="solver_options.block_rounds"):
        make_solver(L, "dual", {"block_rounds": -1})
    with pytest.raises(DesignError, match="solver_options.block_min"):
        make_solver(L, "dual", {"block_min": 1.5})
