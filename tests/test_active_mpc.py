"""MPC: the unconstrained first move is the (preview) LQR's, force bounds hold, soft stroke
limits hold whenever they can, a failed solve falls back to the LQR and is counted."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.optimize
from hypothesis import given, settings
from hypothesis import strategies as st

from tracksusp.active.lqr import LQR
from tracksusp.active.mpc import MPC
from tracksusp.active.mpc_qp import _defl_rows, _prediction
from tracksusp.active.qp_solvers import QPResult
from tracksusp.controller import ActuatorSpec, Measurement

ACT = ActuatorSpec((1, 2, 3, 4, 5), 10e3, 10.0, replaces_damper=True)
V = 8.0


def _small_state(m, rng, scale=0.1):
    X = np.zeros(m.n_x)
    typical = {"z": 0.01, "phi": 0.005, "z_dot": 0.05, "phi_dot": 0.03}
    for i, s in enumerate(m.states):
        X[i] = rng.standard_normal() * scale * typical.get(s.split("[")[0], 0.0)
    return X


@pytest.fixture(scope="module")
def lqr(vehicle):
    return LQR(vehicle, ACT, preview=3.0)


@pytest.mark.parametrize("solver", ["dual", "qpoases", "osqp", "daqp"])
def test_unconstrained_first_move_equals_dlqr(vehicle, lqr, solver):
    """No road, no active constraint: the MPC with the Riccati terminal cost moves like dlqr."""
    mpc = MPC(vehicle, ACT, preview=3.0, solver=solver, horizon=30)
    rng = np.random.default_rng(1)
    X = _small_state(mpc.model, rng)
    n_xi = mpc.road_terms(V).preview.n_xi
    U, res = mpc.plan(X, np.zeros(n_xi), V)
    u_lqr = -lqr.K @ X
    assert res.ok
    assert np.max(np.abs(U[0] - u_lqr)) <= 1e-6 * np.max(np.abs(u_lqr))
    assert np.max(np.abs(U)) < ACT.force_limit  # nothing active


@pytest.mark.parametrize("solver", ["dual", "osqp"])  # condensed and sparse layouts
def test_unconstrained_first_move_with_preview_equals_preview_lqr(vehicle, lqr, solver):
    """With a known road ahead, the MPC (road terms, terminal preview term) moves like the
    preview LQR with feed-forward."""
    mpc = MPC(vehicle, ACT, preview=3.0, solver=solver, horizon=30)
    rng = np.random.default_rng(2)
    X = _small_state(mpc.model, rng)
    n_xi = mpc.road_terms(V).preview.n_xi
    xi = 0.003 * np.sin(np.linspace(0, 6, n_xi)) + 0.001 * rng.standard_normal(n_xi)
    U, res = mpc.plan(X, xi, V)
    u_lqr = lqr.command(X, xi, V)
    assert res.ok
    assert np.max(np.abs(U)) < ACT.force_limit
    assert np.max(np.abs(U[0] - u_lqr)) <= 1e-6 * np.max(np.abs(u_lqr))


@settings(max_examples=8, deadline=None)
@given(st.integers(0, 10_000))
def test_force_bound_holds_and_dual_solver_is_optimal(vehicle, seed):
    """Large disturbances saturate the actuators: every planned force is within the limit,
    and the dual active-set solution has the same cost as DAQP's."""
    act = ActuatorSpec((1, 2, 3, 4, 5), 4e3, 10.0, replaces_damper=True)
    rng = np.random.default_rng(seed)
    res = {}
    for solver in ("dual", "daqp"):
        mpc = _mpc_cache(vehicle, act, solver)
        n_xi = mpc.road_terms(V).preview.n_xi
        r2 = np.random.default_rng(seed)
        X = _small_state(mpc.model, r2, scale=30.0)
        xi = np.cumsum(r2.standard_normal(n_xi)) * 0.01
        U, out = mpc.plan(X, xi, V)
        assert out.ok
        assert np.max(np.abs(U)) <= act.force_limit * (1 + 1e-9)
        d = mpc.qp_data(X, xi, V)
        H = mpc.layout.H.toarray()
        res[solver] = (U, 0.5 * out.z @ H @ out.z + d["g"] @ out.z)
    del rng
    assert np.max(np.abs(res["dual"][0])) > 0.99 * act.force_limit  # the bound is active
    assert res["dual"][1] == pytest.approx(res["daqp"][1], rel=1e-8, abs=1e-10)


_CACHE: dict = {}


def _mpc_cache(vehicle, act, solver, **kw):
    key = (act, solver, tuple(sorted(kw.items())))
    if key not in _CACHE:
        _CACHE[key] = MPC(vehicle, act, preview=3.0, solver=solver, horizon=25, **kw)
    return _CACHE[key]


def _predicted_deflections(mpc, X, xi, U):
    """Deflections at X_1..X_N from the prediction matrices (independent of the QP layout)."""
    m = mpc.model
    N = mpc.horizon
    pred = _prediction(m, N)
    rt = mpc.road_terms(V)
    rp = rt.preview
    from tracksusp.active.lqr import road_cost_terms

    E_xi, _ = road_cost_terms(m, mpc.cost, rp)
    Cd, _, Dwd = _defl_rows(m)
    Xs = pred["Tx"] @ X + pred["Tu"] @ U.ravel()
    Xs = Xs.reshape(N + 1, m.n_x)
    # road contribution to the states
    Xr = np.zeros((N + 1, m.n_x))
    Sk = np.eye(rp.n_xi)
    for k in range(N):
        Xr[k + 1] = m.Phi @ Xr[k] + E_xi @ Sk @ xi
        Sk = rp.S @ Sk
    out = []
    Sk = rp.S.copy()
    for k in range(1, N + 1):
        out.append(Cd @ (Xs[k] + Xr[k]) + Dwd @ rp.L0 @ Sk @ xi)
        Sk = rp.S @ Sk
    return np.array(out)


def _hard_feasible(mpc, X, xi, limit):
    """Is there a U with |U| <= u_max and |defl| <= limit everywhere (no slack)? (LP)"""
    N, n_u = mpc.horizon, mpc.model.n_u
    d0 = _predicted_deflections(mpc, X, xi, np.zeros((N, n_u))).ravel()
    cols = []
    for j in range(N * n_u):
        e = np.zeros(N * n_u)
        e[j] = 1.0
        cols.append(_predicted_deflections(mpc, X, xi, e.reshape(N, n_u)).ravel() - d0)
    G = np.array(cols).T
    A_ub = np.vstack([G, -G])
    b_ub = np.concatenate([limit - d0, limit + d0])
    lim = mpc.actuator.force_limit
    r = scipy.optimize.linprog(
        np.zeros(N * n_u), A_ub=A_ub, b_ub=b_ub, bounds=[(-lim, lim)] * (N * n_u), method="highs"
    )
    return r.status == 0


@pytest.mark.parametrize("bump", [0.01, 0.03, 0.12])
def test_stroke_limit_holds_wherever_feasible(vehicle, bump):
    """A step in the road ahead and a tight stroke limit: when some force plan keeps every
    predicted deflection within the limit (an LP, independent of the MPC), the MPC's plan
    does; when none does, the plan is still computed (soft limit) and exceeds the limit."""
    limit = 0.02
    mpc = _mpc_cache(vehicle, ACT, "dual", stroke=limit)
    rp = mpc.road_terms(V).preview
    X = np.zeros(mpc.model.n_x)
    xi = np.where(rp.points > 2.0, bump, 0.0)  # a step up 2 m ahead of the CG
    U, res = mpc.plan(X, xi, V)
    assert res.ok
    defl = _predicted_deflections(mpc, X, xi, U)
    feasible = _hard_feasible(mpc, X, xi, limit)
    if feasible:
        assert np.max(np.abs(defl)) <= limit + 1e-6
    else:
        assert np.max(np.abs(defl)) > limit
    assert np.max(np.abs(U)) <= ACT.force_limit * (1 + 1e-9)
    if bump == 0.03:  # the case where the limit matters: feasible, and binding
        assert feasible
        free = _mpc_cache(vehicle, ACT, "dual")
        U2, _ = free.plan(X, xi, V)
        assert np.max(np.abs(_predicted_deflections(free, X, xi, U2))) > limit + 1e-3
    if bump == 0.12:
        assert not feasible


def _measurement(mpc, X, xi_len, t=0.0):
    m = mpc.model
    n_w = m.n_w

    def preview(tau):
        tau = np.atleast_1d(tau)
        return np.zeros((tau.size, n_w)), np.zeros((tau.size, n_w))

    return Measurement(
        t=t,
        x=X[: m.n_hull],
        w=np.zeros(n_w),
        wdot=np.zeros(n_w),
        defl=np.zeros(n_w),
        defl_dot=np.zeros(n_w),
        hull_acc=np.zeros(2),
        force=X[m.n_hull :],
        preview=preview,
        speed=V,
    )


def test_failed_solve_falls_back_to_lqr_and_is_counted(vehicle):
    mpc = MPC(vehicle, ACT, preview=3.0, horizon=20)
    rng = np.random.default_rng(5)
    X = _small_state(mpc.model, rng, scale=3.0)
    meas = _measurement(mpc, X, 0)
    n_z = mpc.layout.n_z

    calls = {"n": 0}

    def failing(*args, **kw):
        calls["n"] += 1
        if calls["n"] == 1:
            return QPResult(np.full(n_z, np.nan), None, None, False, 0, "failed")
        raise RuntimeError("solver crashed")

    mpc.qp.solve = failing
    rt = mpc.road_terms(V)
    u_lqr = np.clip(-mpc.K @ X - rt.K_xi @ np.zeros(rt.preview.n_xi), -1e4, 1e4)
    for k in range(2):
        u = mpc.force(_measurement(mpc, X, 0, t=0.02 * k))
        assert np.allclose(u, u_lqr)
    st_ = mpc.stats()
    assert st_["fallbacks"] == 2
    assert st_["fallback_times"] == [0.0, 0.02]
    del meas


def test_closed_loop_respects_the_force_limit(vehicle):
    """A bump with a low force limit on the linear plant: the MPC's plans saturate and never
    exceed the bound. (The plans are checked, not ``u_cmd``: MPC.force and simulate both clip,
    so the delivered command is within the limit whatever the QP returns.)"""
    from tracksusp.road import HalfRound
    from tracksusp.sim import simulate

    act = ActuatorSpec((1, 2, 3, 4, 5), 2.5e3, 10.0, replaces_damper=True)
    mpc = MPC(vehicle, act, preview=3.0, horizon=25)
    plans = []
    plan = mpc.plan

    def recording_plan(*args, **kwargs):
        U, res = plan(*args, **kwargs)
        plans.append(np.array(U))
        return U, res

    mpc.plan = recording_plan
    traj = simulate(
        vehicle, HalfRound(0.1, 4.0, wheel_radius=0.305), 5.0, 3.0, controller=mpc, dt=2e-3
    )
    assert len(plans) == traj.meta["controller_calls"] == 150
    peak = max(float(np.max(np.abs(U))) for U in plans)
    assert act.force_limit * 0.999 <= peak <= act.force_limit * (1 + 1e-9)
    assert mpc.stats()["force_bound_active_steps"] > 0  # the applied first move saturates too
    assert traj.meta["controller_saturated_calls"] == 0
    assert mpc.stats()["fallbacks"] == 0
