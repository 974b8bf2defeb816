"""Exported C controllers (issue 13 item 4): compiled with the system cc, run in closed loop.

The plant is the design model's own exactly sampled LTI model driven by an ISO 8608 class D
road (``X⁺ = Φ X + Γ u + E0 w_k + E1 w_{k+1}``), closed by the C controller's force. At every
one of 500 steps the Python controller gets the same state as a :class:`Measurement` (its road
preview through ``Measurement.preview``), while the C controller gets the road heights at the
points the export publishes (``ctrl_preview_x``): the forces must agree to 1e-9 relative.

Absolute floors, derived: both QP solvers accept a row violated by up to ``FEAS_TOL·√M_rr``;
relaxing one row by that much moves the optimum's first move by at most
``FEAS_TOL·√(H⁻¹)_kk`` in scaled units (Cauchy–Schwarz in the ``H⁻¹`` inner product), i.e.
``FEAS_TOL·u_max·√(H⁻¹)_kk`` newtons. The LQR has no solver; its floor is 1e-9 of the force
limit (the force scale).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tracksusp.active.lqr import LQR
from tracksusp.active.mpc import MPC
from tracksusp.cli import main
from tracksusp.controller import ActuatorSpec
from tracksusp.design import m113
from tracksusp.errors import DesignError, NumericalError
from tracksusp.export import STATUS, c_mpc, write_controller
from tracksusp.export.c_mpc import FEAS_TOL, mpc_qp_data
from tracksusp.export.ctypes_wrapper import (
    CController,
    compile_shared,
    find_cc,
    replay_measurement,
)
from tracksusp.export.emit import c_double
from tracksusp.road import Iso8608Road

pytestmark = pytest.mark.skipif(
    find_cc() is None, reason="no C compiler (cc, gcc, clang or $CC) on this machine"
)

SPEED = 30 / 3.6
N_STEPS = 500
FORCE_LIMIT = 1.5e3  # small on purpose: the MPC's force bound binds on a quarter of the steps
RTOL = 1e-9


@pytest.fixture(scope="module")
def vehicle():
    return m113()


@pytest.fixture(scope="module")
def actuator():
    return ActuatorSpec((1, 2, 3, 4, 5), FORCE_LIMIT, 10.0, replaces_damper=True)


@pytest.fixture(scope="module")
def road():
    return Iso8608Road("D", length=800.0, seed=2)


def _exported(controller, folder):
    write_controller(controller, SPEED, folder)
    return CController(compile_shared(folder))


@pytest.fixture(scope="module")
def lqr_pair(vehicle, actuator, tmp_path_factory):
    lqr = LQR(vehicle, actuator, preview=3.0, wheels="rigid")
    return lqr, _exported(lqr, tmp_path_factory.mktemp("lqr") / "c")


@pytest.fixture(scope="module")
def mpc_pair(vehicle, actuator, tmp_path_factory):
    mpc = MPC(vehicle, actuator, preview=3.0, horizon=50, wheels="rigid")
    return mpc, _exported(mpc, tmp_path_factory.mktemp("mpc") / "c")


def closed_loop(py, cc: CController, road, n_steps=N_STEPS):
    """Drive the sampled design-model plant with the C force; ask Python at every state.

    Returns
    -------
    dict
        ``c`` and ``py`` forces (n_steps, n_u), C ``status`` and ``n_active`` per step, the
        states ``X`` and C inputs ``xi``.
    """
    m = py.model
    py.reset()
    cc.init()

    def height(x):
        return road.height_and_slope(np.asarray(x, dtype=float))[0]

    x0 = 10.0 - float(np.min(m.corner_x))
    dx = SPEED * m.dt
    X = np.zeros(m.n_x)
    out = {k: [] for k in ("c", "py", "status", "n_active", "n_general", "X", "xi")}
    for k in range(n_steps):
        xcg = x0 + k * dx

        meas = replay_measurement(m, X, k, xcg, height, SPEED)
        w0 = height(xcg + m.corner_x)
        xi = height(xcg + cc.preview_x)
        u, status = cc.step(X, xi)
        out["c"].append(u)
        out["py"].append(np.asarray(py.step(meas), dtype=float))
        out["status"].append(status)
        stats = cc.stats()
        out["n_active"].append(stats["n_active"])
        out["n_general"].append(stats["n_general"])
        out["X"].append(X.copy())
        out["xi"].append(xi)
        w1 = height(xcg + dx + m.corner_x)
        X = m.Phi @ X + m.Gamma @ u + m.E0 @ w0 + m.E1 @ w1
    return {k: np.array(v) for k, v in out.items()}


def _assert_match(res, atol):
    err = np.abs(res["c"] - res["py"])
    bound = RTOL * np.abs(res["py"]) + atol
    bad = np.argwhere(err > bound)
    assert bad.size == 0, (
        f"{len(bad)} force entries differ; first at step {bad[0][0]}: "
        f"C {res['c'][bad[0][0]]} vs Python {res['py'][bad[0][0]]}"
    )


def test_lqr_with_preview_matches_python_in_closed_loop(lqr_pair, road):
    lqr, cc = lqr_pair
    res = closed_loop(lqr, cc, road)
    assert np.all(res["status"] == STATUS["OK"])
    # the loop is not trivial: forces of the order of the limit, some clipped
    assert np.max(np.abs(res["py"])) == FORCE_LIMIT
    assert np.sqrt(np.mean(res["py"] ** 2)) > 0.1 * FORCE_LIMIT
    _assert_match(res, 1e-9 * FORCE_LIMIT)
    assert cc.stats()["saturated"] == lqr.stats()["saturated_steps"]


def test_mpc_matches_python_in_closed_loop_with_active_constraints(mpc_pair, road):
    mpc, cc = mpc_pair
    res = closed_loop(mpc, cc, road)
    assert np.all(res["status"] == STATUS["OK"])
    st_py = mpc.stats()
    assert st_py["fallbacks"] == 0
    # the QP binds: the force bound on many steps, several rows at once beyond the slacks'
    # lower bounds (always active: the linear slack penalty pushes them below zero)
    d = mpc_qp_data(mpc, SPEED)
    n_slack = d["layout"].n_z - d["layout"].u_index.size
    assert st_py["force_bound_active_steps"] >= 50
    assert np.count_nonzero(res["n_active"] > n_slack) >= 50
    assert res["n_active"].max() >= n_slack + 3
    H_inv, u0 = d["Hinv"], d["u0"]
    atol = FEAS_TOL * FORCE_LIMIT * float(np.sqrt(np.max(np.diag(H_inv)[u0])))
    _assert_match(res, atol)
    assert cc.stats()["saturated"] == st_py["force_bound_active_steps"]


@pytest.fixture(scope="module")
def mpc_stroke_pair(vehicle, actuator, tmp_path_factory):
    """A 1 cm stroke limit with the 1.5 kN force bound: stroke rows bind together with force
    bounds, including degenerate vertices (a stroke row whose forces all sit at a bound)."""
    mpc = MPC(vehicle, actuator, preview=3.0, horizon=50, wheels="rigid", stroke=0.01)
    return mpc, _exported(mpc, tmp_path_factory.mktemp("mpc_stroke") / "c")


def test_mpc_matches_python_when_stroke_limits_and_force_bounds_bind(mpc_stroke_pair, road):
    mpc, cc = mpc_stroke_pair
    res = closed_loop(mpc, cc, road, n_steps=300)
    assert np.all(res["status"] == STATUS["OK"])
    assert mpc.stats()["fallbacks"] == 0
    assert np.count_nonzero(res["n_general"]) >= 100  # stroke rows active
    assert mpc.stats()["force_bound_active_steps"] >= 100
    d = mpc_qp_data(mpc, SPEED)
    atol = FEAS_TOL * FORCE_LIMIT * float(np.sqrt(np.max(np.diag(d["Hinv"])[d["u0"]])))
    _assert_match(res, atol)


def test_mpc_unconstrained_move_equals_the_lqr_move(mpc_pair, lqr_pair):
    """With no bound active the MPC's terminal cost makes its first move the preview LQR's."""
    mpc, cc = mpc_pair
    lqr, _ = lqr_pair
    rng = np.random.default_rng(3)
    rp, K_xi = lqr.road_model(SPEED)
    X = 1e-4 * rng.standard_normal(mpc.model.n_x)
    xi = 1e-4 * rng.standard_normal(rp.n_xi)
    cc.init()
    u, status = cc.step(X, xi)
    L = mpc.layout
    n_slack = L.n_z - L.u_index.size  # only the slacks' lower bounds (z_s >= 0) are active
    assert status == STATUS["OK"] and cc.stats()["n_active"] == n_slack
    expected = -lqr.K @ X - K_xi @ xi
    assert np.all(np.abs(expected) < FORCE_LIMIT)
    # the LQR's gain is a Riccati solution (dlqr) against the QP's inverse Hessian: 1e-6
    np.testing.assert_allclose(u, expected, rtol=1e-6, atol=1e-6 * np.abs(expected).max())


def test_mpc_iteration_cap_returns_the_status_and_the_clipped_unconstrained_move(mpc_pair, road):
    mpc, cc = mpc_pair
    res = closed_loop(mpc, cc, road, n_steps=120)
    k = int(np.argmax(res["n_active"]))  # a step whose optimum has active rows
    X, xi = res["X"][k], res["xi"][k]
    cc.init()  # no warm start: the cap stops at the unconstrained minimiser
    cc.max_iter = 0
    u, status = cc.step(X, xi)
    assert status == STATUS["ITER_LIMIT"]
    assert cc.stats()["limit_hits"] == 1
    data = mpc.qp_data(X, xi, SPEED)
    d = mpc_qp_data(mpc, SPEED)
    L = d["layout"]
    z_u = -np.linalg.solve(L.H.toarray(), data["g"])
    move = z_u[L.u_index[0]] * L.zscale[L.u_index[0]]
    np.testing.assert_allclose(u, np.clip(move, -FORCE_LIMIT, FORCE_LIMIT), rtol=1e-9, atol=1e-6)
    cc.init()
    u_opt, status = cc.step(X, xi)
    assert status == STATUS["OK"]
    np.testing.assert_allclose(u_opt, res["c"][k], rtol=1e-12, atol=1e-9)


def test_lqr_gains_round_trip_bit_for_bit(lqr_pair):
    """A unit state (scaled by a power of two) returns minus a gain column exactly."""
    lqr, cc = lqr_pair
    scale = 2.0**-40
    _, K_xi = lqr.road_model(SPEED)
    for j in range(lqr.model.n_x):
        x = np.zeros(lqr.model.n_x)
        x[j] = scale
        u, _ = cc.step(x, np.zeros(cc.n_xi))
        assert np.array_equal(u, -lqr.K[:, j] * scale)
    for j in (0, cc.n_xi // 2, cc.n_xi - 1):
        xi = np.zeros(cc.n_xi)
        xi[j] = scale
        u, _ = cc.step(np.zeros(lqr.model.n_x), xi)
        assert np.array_equal(u, -K_xi[:, j] * scale)


@pytest.mark.parametrize("which", ["lqr", "mpc"])
def test_a_nan_input_gives_zero_force_and_a_status(which, lqr_pair, mpc_pair):
    _, cc = {"lqr": lqr_pair, "mpc": mpc_pair}[which]
    x = np.zeros(cc.n_x)
    x[1] = np.nan
    u, status = cc.step(x, np.zeros(cc.n_xi))
    assert status == STATUS["BAD_INPUT"] and np.all(u == 0.0)


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_constants_round_trip(value):
    assert float(c_double(value)) == value


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_constants_are_refused(value):
    with pytest.raises(NumericalError):
        c_double(value)


def test_cli_writes_compilable_c_and_refuses_foreign_folders(tmp_path, capsys):
    out = tmp_path / "lqr"
    assert main(["export-controller", "--controller", "lqr", "-o", str(out)]) == 0
    assert {p.name for p in out.iterdir()} >= {"controller.h", "controller.c"}
    cc = CController(compile_shared(out))
    assert cc.n_u == 5 and cc.stats()["steps"] == 0
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    capsys.readouterr()
    assert main(["export-controller", "--controller", "lqr", "-o", str(foreign)]) == 2
    assert "--output" in capsys.readouterr().err
    assert [p.name for p in foreign.iterdir()] == ["notes.txt"]
    assert main(["export-controller", "--controller", "lqg", "-o", str(tmp_path / "x")]) == 2
    assert not (tmp_path / "x").exists()


def test_an_mpc_too_large_to_export_is_refused_before_its_data_are_built(mpc_pair, monkeypatch):
    mpc, _ = mpc_pair
    monkeypatch.setattr(c_mpc, "MAX_CONSTANTS", 1000)
    with pytest.raises(DesignError, match="horizon"):
        c_mpc.mpc_sources(mpc, SPEED)
