"""MPC step time: tracksusp's MPC (every QP solver) against do-mpc's default (IPOPT).

Problem (issue 6): the M113 bounce–pitch hull with rigid wheels, 5 actuators (both sides) with
a 10 Hz lag (9 states), N = 50 at dt = 0.02 s, preview 3 m ahead of the front road wheel,
Bryson-weighted ride cost, discrete-Riccati terminal cost, |u| ≤ 1.5 kN (low on purpose, so
that the bound is active part of the time), soft stroke limits. Closed loop of 500 steps
(10 s) on an ISO 8608 class D road at 30 km/h; the plant is the exactly sampled LTI model with
the true road under the stations (the same for every controller, so the closed-loop costs are
comparable). Timed: the whole controller step, ``MPC.plan(X, ξ)`` (set the QP's parameters
from state and road, solve, read the move) against do-mpc's ``make_step(X)`` including its
time-varying-parameter callback that fills in the road over the horizon.

    python benchmarks/bench_mpc.py            # everything (about 1–2 min)
    python benchmarks/bench_mpc.py --quick    # 100 steps, fewer solvers

Reports per controller: median / p95 / max step time, the share of steps with a force at the
bound, fallbacks, and the closed-loop cost relative to the reference (the ``dual`` solver's).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import warnings

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))

from tracksusp.active.lqr import preview_gain  # noqa: E402
from tracksusp.active.mpc import MPC  # noqa: E402
from tracksusp.controller import ActuatorSpec  # noqa: E402
from tracksusp.design import m113  # noqa: E402
from tracksusp.road import Iso8608Road  # noqa: E402

SPEED = 30 / 3.6
N_STEPS = 500
FORCE_LIMIT = 1.5e3
PREVIEW = 3.0


def problem(solver="dual", **kw):
    v = m113()
    act = ActuatorSpec((1, 2, 3, 4, 5), FORCE_LIMIT, 10.0, replaces_damper=True)
    return v, MPC(v, act, preview=PREVIEW, horizon=50, solver=solver, wheels="rigid", **kw)


def closed_loop(step, mpc, road, n_steps):
    """Run ``u = step(X, xi)`` on the sampled plant; returns (times, cost, bound share, U)."""
    m, cm = mpc.model, mpc.cost
    rp = mpc.road_terms(SPEED).preview
    x0 = -float(np.min(m.corner_x)) + 1.0
    dx = SPEED * m.dt

    def height(x):
        return road.height_and_slope(np.asarray(x, dtype=float))[0]

    X = np.zeros(m.n_x)
    times, U = [], []
    cost = 0.0
    n_bound = 0
    for k in range(n_steps):
        xcg = x0 + k * dx
        xi = rp.from_profile(height, xcg)
        t0 = time.perf_counter()
        u = np.asarray(step(X, xi), dtype=float).ravel()
        times.append(time.perf_counter() - t0)
        u = np.clip(u, -FORCE_LIMIT, FORCE_LIMIT)
        w0 = height(xcg + m.corner_x)
        w1 = height(xcg + dx + m.corner_x)
        y = cm.C @ X + cm.D @ u + cm.Dw @ w0 + cm.Dwd @ (w1 - w0) / m.dt
        cost += float(y @ cm.W @ y + u @ cm.R @ u)
        n_bound += bool(np.any(np.abs(u) >= FORCE_LIMIT * (1 - 1e-6)))
        X = m.Phi @ X + m.Gamma @ u + m.E0 @ w0 + m.E1 @ w1
        U.append(u)
    return np.array(times), cost, n_bound / n_steps, np.array(U)


def tracksusp_step(mpc):
    def step(X, xi):
        U, res = mpc.plan(X, xi, SPEED)
        if not res.ok:  # as in MPC.force: the preview-LQR move
            step.fallbacks += 1
            return mpc.K @ -X - mpc.road_terms(SPEED).K_xi @ xi
        return U[0]

    step.fallbacks = 0
    return step


def dompc_step(mpc):
    """The same QP as an OCP in do-mpc (discrete model), default settings (IPOPT)."""
    import casadi as ca

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import do_mpc

    m, cm = mpc.model, mpc.cost
    rt = mpc.road_terms(SPEED)
    rp = rt.preview
    _, P12 = preview_gain(m, cm, rp, mpc.K, mpc.P)
    N = mpc.horizon
    n_x, n_u, n_w = m.n_x, m.n_u, m.n_w
    model = do_mpc.model.Model("discrete")
    x = model.set_variable("_x", "x", shape=(n_x, 1))
    u = model.set_variable("_u", "u", shape=(n_u, 1))
    w0 = model.set_variable("_tvp", "w0", shape=(n_w, 1))
    w1 = model.set_variable("_tvp", "w1", shape=(n_w, 1))
    pN = model.set_variable("_tvp", "pN", shape=(n_x, 1))
    model.set_rhs("x", ca.DM(m.Phi) @ x + ca.DM(m.Gamma) @ u + ca.DM(m.E0) @ w0 + ca.DM(m.E1) @ w1)
    model.setup()
    ctl = do_mpc.controller.MPC(model)
    ctl.set_param(n_horizon=N, t_step=m.dt, n_robust=0, store_full_solution=False)
    ctl.settings.supress_ipopt_output()  # printing only; the solver settings stay default
    y = ca.DM(cm.C) @ x + ca.DM(cm.D) @ u + ca.DM(cm.Dw) @ w0 + ca.DM(cm.Dwd) @ (w1 - w0) / m.dt
    lterm = y.T @ ca.DM(cm.W) @ y + u.T @ ca.DM(cm.R) @ u
    mterm = x.T @ ca.DM(mpc.P) @ x + 2 * pN.T @ x
    ctl.set_objective(mterm=mterm, lterm=lterm)
    ctl.set_rterm(u=0.0)
    ctl.bounds["lower", "_u", "u"] = -FORCE_LIMIT * np.ones(n_u)
    ctl.bounds["upper", "_u", "u"] = FORCE_LIMIT * np.ones(n_u)
    from tracksusp.active.mpc_qp import _defl_rows

    Cd, _, Dwd_defl = _defl_rows(m)
    defl = ca.DM(Cd) @ x + ca.DM(Dwd_defl) @ w0
    rho1, _ = mpc.layout.rho
    ctl.set_nl_cons("defl_up", defl, ub=mpc.stroke[1], soft_constraint=True, penalty_term_cons=rho1)
    ctl.set_nl_cons(
        "defl_lo", -defl, ub=mpc.stroke[0], soft_constraint=True, penalty_term_cons=rho1
    )
    tvp = ctl.get_tvp_template()
    Hs = rp.heights(N + 1)  # (N+2, n_w, n_xi)
    SN = np.linalg.matrix_power(rp.S, N)
    state = {"xi": np.zeros(rp.n_xi)}

    def tvp_fun(t_now):
        xi = state["xi"]
        w = Hs @ xi  # (N+2, n_w): heights at k..k+N+1
        p = P12 @ SN @ xi
        for k in range(N + 1):
            tvp["_tvp", k, "w0"] = w[k]
            tvp["_tvp", k, "w1"] = w[k + 1]
            tvp["_tvp", k, "pN"] = p
        return tvp

    ctl.set_tvp_fun(tvp_fun)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ctl.setup()
    ctl.x0 = np.zeros(n_x)
    ctl.set_initial_guess()

    def step(X, xi):
        state["xi"] = xi
        return np.asarray(ctl.make_step(X.reshape(-1, 1))).ravel()

    step.fallbacks = 0
    return step


def summarise(name, times, cost, bound, ref_cost, fallbacks, steps, note=""):
    t = np.asarray(times) * 1e3
    return {
        "name": name,
        "median_ms": float(np.median(t)),
        "p95_ms": float(np.percentile(t, 95)),
        "max_ms": float(np.max(t)),
        "bound": bound,
        "cost_rel": cost / ref_cost - 1.0 if ref_cost else 0.0,
        "fallbacks": fallbacks,
        "steps": steps,
        "note": note,
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    n_steps = 100 if args.quick else N_STEPS
    road = Iso8608Road("D", 400.0, seed=2)
    rows = []

    # reference: the default solver, three repeats (median of the medians)
    _, ref = problem("dual")
    reps = []
    for _ in range(1 if args.quick else 3):
        ref.reset()
        step = tracksusp_step(ref)
        times, cost, bound, U_ref = closed_loop(step, ref, road, n_steps)
        reps.append((np.median(times), times, cost, bound, step.fallbacks))
    reps.sort(key=lambda r: r[0])
    _, times, ref_cost, bound, fb = reps[len(reps) // 2]
    rows.append(
        summarise(
            "tracksusp MPC, dual (default)",
            times,
            ref_cost,
            bound,
            ref_cost,
            fb,
            n_steps,
            f"median of {len(reps)} runs",
        )
    )
    print(
        f"reference closed-loop cost {ref_cost:.6g}, force bound active {100 * bound:.0f} % "
        f"of the steps; dual solver: {ref.qp.n_fallback} samples handed to DAQP, QP "
        f"iterations median {np.median(ref._iters) if ref._iters else 0:g}",
        flush=True,
    )

    solvers = [
        (
            "hpipm",
            {"hpipm": {"res_g_max": 1e-6, "res_b_max": 1e-8, "res_d_max": 1e-8, "res_m_max": 1e-8}},
            n_steps,
            "res_g 1e-6 (at 1e-9 it stalls)",
        ),
        ("qpoases", None, n_steps, "initialStatusBounds=inactive"),
        ("osqp", None, n_steps, "eps 1e-8, polish"),
        ("daqp", None, n_steps, ""),
        ("osqp", {"osqp": {"verbose": False}}, n_steps, "default tolerances (1e-3)"),
    ]
    if not args.quick:
        solvers += [
            ("piqp", None, 100, "first 100 steps"),
            ("proxqp", None, 50, "first 50 steps"),
            ("qrqp", None, 20, "first 20 steps"),
        ]
    for name, opts, n, note in solvers:
        try:
            _, mpc = problem(name, solver_options=opts)
        except Exception as exc:  # a plugin missing in this build
            print(f"{name}: not available ({exc})")
            continue
        step = tracksusp_step(mpc)
        times, cost, bnd, _ = closed_loop(step, mpc, road, n)
        if n < n_steps:  # cost over the same first n steps of the reference
            _, c_ref, _, _ = closed_loop(tracksusp_step(problem("dual")[1]), ref, road, n)
        else:
            c_ref = ref_cost
        label = f"tracksusp MPC, {name}" + (" (default tol.)" if "default" in note else "")
        rows.append(summarise(label, times, cost, bnd, c_ref, step.fallbacks, n, note))
        print(rows[-1], flush=True)

    # do-mpc, default settings (IPOPT)
    _, mpc_d = problem("dual")
    step = dompc_step(mpc_d)
    times, cost, bnd, _ = closed_loop(step, mpc_d, road, n_steps)
    rows.append(
        summarise(
            "do-mpc default (IPOPT)",
            times,
            cost,
            bnd,
            ref_cost,
            0,
            n_steps,
            "make_step incl. tvp callback",
        )
    )
    dompc_median = rows[-1]["median_ms"]

    print()
    print(
        f"M113 2-DOF, 5 actuators (10 Hz lag, 9 states), N = 50, dt = 0.02 s, |u| <= "
        f"{FORCE_LIMIT / 1e3:g} kN, class D at 30 km/h, {n_steps}-step closed loop"
    )
    print(
        "| controller step | median | p95 | max | force bound active | closed-loop cost "
        "vs reference | fallbacks | speed-up vs do-mpc (median) | note |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['name']} | {r['median_ms']:.3f} ms | {r['p95_ms']:.3f} ms | {r['max_ms']:.2f} ms"
            f" | {100 * r['bound']:.0f} % | {100 * r['cost_rel']:+.3f} % | {r['fallbacks']} | "
            f"{dompc_median / r['median_ms']:.0f}× | {r['steps']} steps; {r['note']} |"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
