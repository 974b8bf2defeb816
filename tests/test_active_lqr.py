"""LQR and its building blocks: gains against scipy's Riccati solvers, stability, the preview
feed-forward against a Riccati equation on the augmented system, exact sampling."""

from __future__ import annotations

import control
import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from tracksusp.active.cost import CostWeights, cost_matrices
from tracksusp.active.lqr import (
    LQR,
    dlqr_gain,
    lqr_continuous,
    preview_gain,
    road_cost_terms,
    stein_solve,
)
from tracksusp.active.model import design_model, foh_discretise
from tracksusp.active.preview import road_preview
from tracksusp.controller import ActuatorSpec, Measurement
from tracksusp.lti import hull_model
from tracksusp.road import SineRoad

ACT = ActuatorSpec((1, 2, 3, 4, 5), 10e3, 10.0, replaces_damper=True)
ACT_IDEAL = ActuatorSpec((1, 2, 5), 8e3)


@pytest.fixture(scope="module", params=[("rigid", ACT), ("unsprung", ACT), ("rigid", ACT_IDEAL)])
def design(request, vehicle):
    wheels, act = request.param
    m = design_model(vehicle, act, 0.02, wheels=wheels)
    return m, cost_matrices(m, CostWeights())


def test_dlqr_gain_equals_scipy_dare(design):
    m, cm = design
    K, P = dlqr_gain(m.Phi, m.Gamma, cm.Q, cm.Rt, cm.N)
    P2 = scipy.linalg.solve_discrete_are(m.Phi, m.Gamma, cm.Q, cm.Rt, s=cm.N)
    K2 = np.linalg.solve(cm.Rt + m.Gamma.T @ P2 @ m.Gamma, m.Gamma.T @ P2 @ m.Phi + cm.N.T)
    assert np.allclose(P, P2, rtol=1e-8, atol=1e-10 * np.abs(P2).max())
    assert np.allclose(K, K2, rtol=1e-7, atol=1e-9 * np.abs(K2).max())


def test_discrete_closed_loop_stable(design):
    m, cm = design
    K, _ = dlqr_gain(m.Phi, m.Gamma, cm.Q, cm.Rt, cm.N)
    assert np.max(np.abs(np.linalg.eigvals(m.Phi - m.Gamma @ K))) < 1.0


def test_continuous_lqr_equals_scipy_care(design):
    m, cm = design
    K, P, E = lqr_continuous(m)
    P2 = scipy.linalg.solve_continuous_are(m.A, m.Bu, cm.Q, cm.Rt, s=cm.N)
    K2 = np.linalg.solve(cm.Rt, m.Bu.T @ P2 + cm.N.T)
    assert np.allclose(K, K2, rtol=1e-6, atol=1e-8 * np.abs(K2).max())
    assert np.all(np.real(np.linalg.eigvals(m.A - m.Bu @ K)) < 0.0)
    assert np.all(np.real(E) < 0.0)


def test_design_model_is_hull_model_plus_lag(vehicle):
    """Without the lag the design model is the hull model; with it, ḟ = (u − f)/τ."""
    m0 = design_model(vehicle, ACT_IDEAL, 0.02)
    sys = hull_model(vehicle, actuators=(1, 2, 5))
    assert np.allclose(m0.A, sys.A)
    assert np.allclose(m0.Bu, np.asarray(sys.B)[:, -3:])
    m1 = design_model(vehicle, ACT, 0.02)
    tau = ACT.time_constant
    n_h = m1.n_hull
    assert np.allclose(m1.A[n_h:, n_h:], -np.eye(5) / tau)
    assert np.allclose(m1.Bu[n_h:], np.eye(5) / tau)
    # replaces_damper: the design vehicle has no dampers left at the actuated stations
    assert m1.vehicle.damper_stations == ()
    assert np.allclose(m1.Phi, scipy.linalg.expm(m1.A * 0.02))


def test_first_order_hold_sampling_is_exact_for_ramps(vehicle):
    """x(dt) from Φ, G1, G2 equals a tight numerical integration with a ramp input."""
    A = np.asarray(hull_model(vehicle).A)
    dt = 0.05
    Phi, G1, G2 = foh_discretise(A, dt)
    rng = np.random.default_rng(3)
    x0, v0, v1 = rng.standard_normal((3, A.shape[0]))
    sol = solve_ivp(
        lambda t, x: A @ x + v0 + (v1 - v0) * t / dt, (0, dt), x0, rtol=1e-12, atol=1e-14
    )
    x_exact = sol.y[:, -1]
    x_foh = Phi @ x0 + G1 @ v0 + G2 @ (v1 - v0) / dt
    assert np.allclose(x_foh, x_exact, rtol=1e-9, atol=1e-11)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 6), st.integers(1, 7))
def test_stein_solver_matches_kronecker(seed, n, m):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    A *= 0.9 / max(1e-9, np.max(np.abs(np.linalg.eigvals(A))))
    B = rng.standard_normal((m, m))
    B *= 1.0 / max(1e-9, np.max(np.abs(np.linalg.eigvals(B))))
    C = rng.standard_normal((n, m))
    X = stein_solve(A, B, C)
    # vec(A X B) = (B' ⊗ A) vec(X)  (column-major vec)
    vecX = np.linalg.solve(np.eye(n * m) - np.kron(B.T, A), C.flatten(order="F"))
    assert np.allclose(X, vecX.reshape((n, m), order="F"), atol=1e-9 * (1 + np.abs(vecX).max()))


@pytest.mark.parametrize("preview", ["none", "wheelbase", 1.0])
def test_preview_gain_equals_riccati_on_augmented_system(vehicle, preview):
    """The feed-forward from the Stein equation equals ``control.dlqr`` on the system
    augmented with the road model (made slightly leaky, ρ = 0.97, so that the augmented pair
    is stabilisable and the Riccati solver applies)."""
    m = design_model(vehicle, ACT, 0.02)
    cm = cost_matrices(m, CostWeights())
    rp = road_preview(m.corner_x, 12.0, 0.02, preview)
    rho = 0.97
    import dataclasses

    rp = dataclasses.replace(rp, S=rho * rp.S, L1=rho * rp.L0 @ rp.S)
    K, P = dlqr_gain(m.Phi, m.Gamma, cm.Q, cm.Rt, cm.N)
    K_xi, _ = preview_gain(m, cm, rp, K, P)
    E_xi, D_xi = road_cost_terms(m, cm, rp)
    n, k = m.n_x, rp.n_xi
    Aa = np.block([[m.Phi, E_xi], [np.zeros((k, n)), rp.S]])
    Ba = np.vstack([m.Gamma, np.zeros((k, m.n_u))])
    Ca = np.hstack([cm.C, D_xi])
    Qa = Ca.T @ cm.W @ Ca
    Na = Ca.T @ cm.W @ cm.D
    Ka, _, _ = control.dlqr(Aa, Ba, 0.5 * (Qa + Qa.T), cm.Rt, Na)
    Ka = np.asarray(Ka)
    scale = np.abs(Ka).max()
    assert np.allclose(Ka[:, :n], K, atol=1e-7 * scale)
    assert np.allclose(Ka[:, n:], K_xi, atol=1e-7 * scale)


def test_road_chain_shifts_with_the_vehicle(vehicle):
    """ξ_{k+1} = S ξ_k is the road one sample further on (inside the sensor's reach), and the
    interpolated heights L0 ξ are the road under the stations."""
    road = SineRoad(0.1, 6.0)
    V, dt = 5.0, 0.02
    rp = road_preview(vehicle.x, V, dt, 2.0)
    h = lambda x: road.height_and_slope(np.asarray(x, float))[0]  # noqa: E731
    xi0 = rp.from_profile(h, 10.0)
    xi1 = rp.from_profile(h, 10.0 + V * dt)
    inside = rp.points + V * dt <= rp.reach
    assert np.allclose((rp.S @ xi0)[inside], xi1[inside], atol=1e-12)
    w = h(10.0 + vehicle.x)
    dx = V * dt
    bound = dx**2 / 8 * 0.05 * (2 * np.pi / 6.0) ** 2  # linear interpolation error bound
    assert np.max(np.abs(rp.L0 @ xi0 - w)) <= bound * 1.01


def test_lqr_controller_clips_and_is_stable(vehicle):
    c = LQR(vehicle, ACT, preview="wheelbase")
    assert np.max(np.abs(c.closed_loop_poles())) < 1.0
    rp, K_xi = c.road_model(10.0)
    assert K_xi.shape == (5, rp.n_xi)
    # a large state asks for more than the limit: the command is −K X (unclipped) ...
    m = c.model
    X = np.zeros(m.n_x)
    X[m.states.index("phi")] = 0.5
    u = c.command(X, np.zeros(rp.n_xi), 10.0)
    np.testing.assert_allclose(u, -c.K @ X)
    assert np.max(np.abs(u)) > ACT.force_limit
    # ... and the force the controller returns is that command clipped to ±force_limit
    n_w = m.n_w

    def flat_preview(tau):
        tau = np.atleast_1d(tau)
        return np.zeros((tau.size, n_w)), np.zeros((tau.size, n_w))

    meas = Measurement(
        t=0.0,
        x=X[: m.n_hull],
        w=np.zeros(n_w),
        wdot=np.zeros(n_w),
        defl=np.zeros(n_w),
        defl_dot=np.zeros(n_w),
        hull_acc=np.zeros(2),
        force=X[m.n_hull :],
        preview=flat_preview,
        speed=10.0,
    )
    c.reset()
    f = c.force(meas)
    np.testing.assert_array_equal(f, np.clip(u, -ACT.force_limit, ACT.force_limit))
    assert c.stats() == {"steps": 1, "saturated_steps": 1}
