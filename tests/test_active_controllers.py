"""Skyhook (dissipative, within the damper's range) and LQG (Kalman gain against scipy's
Riccati solver, stable estimator, a closed loop better than passive)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from tracksusp.active.lqg import LQG, kalman_gains
from tracksusp.active.skyhook import Skyhook, skyhook_force
from tracksusp.controller import ActuatorSpec

ACT = ActuatorSpec((1, 2, 3, 4, 5), 10e3, 10.0, replaces_damper=True)

finite = st.floats(-3.0, 3.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(finite, finite, st.floats(0.0, 8e4), st.floats(0.0, 5e3), st.floats(5e3, 6e4))
def test_skyhook_force_is_dissipative_and_in_range(v, dd, c_sky, c_min, c_max):
    f = float(skyhook_force(v, dd, c_sky, c_min, c_max))
    assert f * dd <= 1e-9  # never delivers power: F·ḋ ≤ 0
    assert c_min * abs(dd) - 1e-9 <= abs(f) <= c_max * abs(dd) + 1e-9
    want = -c_sky * v
    if want * dd < 0 and c_min * abs(dd) <= abs(want) <= c_max * abs(dd):
        assert f == pytest.approx(want, rel=1e-12, abs=1e-9)  # the sky force when possible


def test_skyhook_defaults_to_the_damper_stations(vehicle):
    sk = Skyhook(vehicle)
    assert sk.actuator.stations == vehicle.damper_stations
    assert sk.actuator.replaces_damper


def test_kalman_gain_equals_scipy_riccati():
    rng = np.random.default_rng(0)
    n, p = 6, 3
    A = rng.standard_normal((n, n))
    A *= 0.95 / np.max(np.abs(np.linalg.eigvals(A)))
    C = rng.standard_normal((p, n))
    Q = np.diag(rng.uniform(0.1, 1.0, n))
    R = np.diag(rng.uniform(0.1, 1.0, p))
    L, M, P = kalman_gains(A, C, Q, R)
    P2 = scipy.linalg.solve_discrete_are(A.T, C.T, Q, R)
    M2 = P2 @ C.T @ np.linalg.inv(C @ P2 @ C.T + R)
    assert np.allclose(P, P2, rtol=1e-8)
    assert np.allclose(M, M2, rtol=1e-8)
    assert np.allclose(L, A @ M2, rtol=1e-8)  # predictor gain = A × filter gain


@pytest.mark.parametrize("wheels", ["rigid", "unsprung"])
def test_lqg_estimator_stable(vehicle, wheels):
    c = LQG(vehicle, ACT, wheels=wheels)
    d = c.design(10.0)
    assert np.max(np.abs(np.linalg.eigvals(d["A"] - d["L"] @ d["C"]))) < 1.0
    # the measured signals are the realistic ones: no road, no absolute position
    assert "z" not in c.sensors() and not any(s.startswith("w") for s in c.sensors())


def test_lqg_beats_passive_on_the_linear_plant(vehicle):
    """On a class D road (linear plant, rigid wheels) the LQG, from noisy sensors, gives less
    pitch acceleration than the passive M113."""
    from tracksusp.road import Iso8608Road
    from tracksusp.sim import simulate

    road = Iso8608Road("D", 200.0, seed=3)
    kw = {"dt": 2e-3, "wheels": "rigid"}
    p = simulate(vehicle, road, 10.0, 6.0, **kw)
    a = simulate(vehicle, road, 10.0, 6.0, controller=LQG(vehicle, ACT, wheels="rigid"), **kw)
    s = p.t > 1.0
    rms = lambda x: float(np.sqrt(np.mean(x[s] ** 2)))  # noqa: E731
    assert rms(a["phi_acc"]) < 0.5 * rms(p["phi_acc"])


def test_active_ride_speed_is_where_the_absorbed_power_crosses_6_w(vehicle):
    """The LQR's ride-limited speed brackets the 6 W crossing of an independent simulation.

    Rigid wheels: on the unsprung M113 (undamped wheel hop at stations 3 and 4, one-sided
    contact) the absorbed power of a short drive is not a smooth function of speed.
    """
    from tracksusp.active import LQR
    from tracksusp.active.spec import default_actuator
    from tracksusp.study.active_speed import active_ride_speeds
    from tracksusp.study.ride_speed import time_domain_evaluator

    lqr = LQR(vehicle, default_actuator(vehicle), preview=3.0, wheels="rigid")
    opts = dict(duration=8.0, settle=2.0, seed=0)
    table = active_ride_speeds(
        vehicle, ["F"], {"lqr": lqr}, wheels="rigid", n_grid=4, xtol=0.05, **opts
    )
    rows = {r.controller: r for r in table.itertuples()}
    assert rows["passive"].status == rows["lqr"].status == "found"
    assert rows["lqr"].speed > 2 * rows["passive"].speed  # active suspension lets it drive faster
    ev = time_domain_evaluator(lqr, model="nonlinear", wheels="rigid", dt=2e-3, **opts)
    v = rows["lqr"].speed
    below = ev(vehicle, "F", v - 0.15)["absorbed_power_driver"]
    above = ev(vehicle, "F", v + 0.15)["absorbed_power_driver"]
    assert below < 6.0 < above
