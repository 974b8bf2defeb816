"""The nonlinear plant: linearisation = LTI model, static equilibrium, element force laws.

Physics checks: the Jacobian at the computed static equilibrium against the Lagrangian matrices
(an independent derivation), the force and moment balance of the equilibrium against gravity
(and its closed form for linear springs), the PCHIP spline against scipy, and each element's
force law (damper stroke asymmetry and sign, stops, lift-off) at hand-built states.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import symmetric_vehicle
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import PchipInterpolator

from tracksusp.controller import ActuatorSpec
from tracksusp.design import load_design
from tracksusp.errors import DesignError
from tracksusp.lti import hull_matrices, hull_model
from tracksusp.sim.characteristics import (
    STOP_PROGRESSION,
    STOP_STIFFNESS,
    MonotoneTable,
    monotone_table,
    stop_force,
)
from tracksusp.sim.plant import HANG_TAU, build_plant
from tracksusp.vehicle import GRAVITY, Damper, with_damper

DOFS = [("bounce", "pitch"), ("bounce", "pitch", "roll")]


@pytest.fixture(autouse=True)
def _vm(monkeypatch):
    monkeypatch.setenv("TRACKSUSP_JIT", "0")


@pytest.fixture(scope="module")
def sym_damper_m113():
    from tracksusp.design import m113

    return with_damper(m113(), 15.85e3)


# ---------------------------------------------------------------------------------------------
# linearisation
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("dofs", DOFS)
@pytest.mark.parametrize("wheels", ["rigid", "unsprung"])
def test_jacobian_equals_lti_matrices(sym_damper_m113, dofs, wheels):
    """Linear characteristics, symmetric damper, small-angle kinematics: ∂f/∂x at static
    equilibrium is exactly the state matrix of hull_model (and ∂f/∂w, ∂f/∂ẇ, ∂f/∂u its B)."""
    v = sym_damper_m113
    act = ActuatorSpec((1, 3, 5), 5e3)
    plant = build_plant(v, dofs, wheels, act, geometry="linear")
    lin = plant.linearize()
    sys = hull_model(v, dofs, wheels, actuators=act.stations)
    n = len(sys.state_labels)
    assert plant.states[:n] == tuple(sys.state_labels)
    nc = plant.n_corners
    B = np.asarray(sys.B)
    scale_A = np.max(np.abs(sys.A))
    A = lin["A"]
    np.testing.assert_allclose(A[:n, :n], sys.A, rtol=0, atol=1e-12 * scale_A)
    np.testing.assert_allclose(lin["Bw"][:n], B[:, :nc], rtol=0, atol=1e-12 * np.max(np.abs(B)))
    np.testing.assert_allclose(
        lin["Bwd"][:n], B[:, nc : 2 * nc], rtol=0, atol=1e-12 * np.max(np.abs(B))
    )
    np.testing.assert_allclose(lin["Bu"][:n], B[:, 2 * nc :], atol=1e-15)
    _check_hanging_block(plant, A, n)


def _check_hanging_block(plant, A, n):
    """Rigid wheels carry one spring-compression state per damped corner (hanging wheels).
    In contact the hull does not see it (the station force is the road's), and it relaxes onto
    the road compression with the drift time constant: ds/dt = ṡ_road + (s_road − s)/τ."""
    if plant.wheels != "rigid":
        assert plant.n_x == n
        return
    damped = [
        c
        for c in range(plant.n_corners)
        if plant.vehicle.stations[plant.geometry_.station[c]].damper
    ]
    assert plant.hang_corners == tuple(damped) and plant.n_x == n + len(damped)
    assert np.all(A[:n, n:] == 0)
    np.testing.assert_allclose(A[n:, n:], -np.eye(len(damped)) / HANG_TAU, rtol=1e-12)


@pytest.mark.parametrize("dofs", DOFS)
def test_exact_geometry_jacobian_differs_by_static_pitch_only(sym_damper_m113, dofs):
    """With exact angles the Jacobian at φ0 differs from the LTI one by factors cos φ0 (the
    preload's moment vanishes at equilibrium), so by at most ~φ0² relative."""
    plant = build_plant(sym_damper_m113, dofs, "rigid", geometry="exact")
    phi0 = plant.static.q[1]
    assert 1e-4 < abs(phi0) < 1e-2  # the M113 layout is not symmetric: it sits nose up/down
    A_lti = np.asarray(hull_model(sym_damper_m113, dofs).A)
    A = plant.linearize()["A"][: len(A_lti), : len(A_lti)]
    rel = np.max(np.abs(A - A_lti)) / np.max(np.abs(A_lti))
    assert rel < 2 * phi0**2
    assert rel > 0.05 * phi0**2  # ... and the exact kinematics is really in use


def test_asymmetric_damper_linearises_to_compression_coefficient(vehicle):
    """At rest (ṡ = 0) the bilinear damper's slope is the compression coefficient μ1 (the
    branch ṡ ≥ 0): the linearisation is the LTI model built with μ1 on both strokes."""
    plant = build_plant(vehicle, geometry="linear")
    A_mu1 = np.asarray(hull_model(with_damper(vehicle, 11.9e3)).A)
    A = plant.linearize()["A"][: len(A_mu1), : len(A_mu1)]
    np.testing.assert_allclose(A, A_mu1, atol=1e-12 * np.max(np.abs(A_mu1)))


# ---------------------------------------------------------------------------------------------
# static equilibrium
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("wheels", ["rigid", "unsprung"])
@pytest.mark.parametrize("geometry", ["exact", "linear"])
def test_static_equilibrium_balances_gravity(vehicle, wheels, geometry):
    """Σ 2F_i = m g and Σ 2F_i·x_i·cos φ0 = 0 (hull); F_i + m_w g = N_i (each wheel)."""
    plant = build_plant(vehicle, ("bounce", "pitch"), wheels, geometry=geometry)
    st_ = plant.static
    x = vehicle.x
    F = st_.force
    phi0 = st_.q[1]
    arm = x * (math.cos(phi0) if geometry == "exact" else 1.0)
    assert np.sum(2 * F) == pytest.approx(vehicle.sprung_mass * GRAVITY, rel=1e-12)
    assert abs(np.sum(2 * F * arm)) < 1e-9 * vehicle.sprung_mass * GRAVITY
    if wheels == "unsprung":
        mw = np.array([s.unsprung_mass for s in vehicle.stations])
        np.testing.assert_allclose(st_.contact_force, F + mw * GRAVITY, rtol=1e-12)
    else:
        np.testing.assert_allclose(st_.contact_force, F)
    # linear springs: the force is C·s with s the computed compression
    np.testing.assert_allclose(F, vehicle.stiffness * st_.compression, rtol=1e-12)


def test_static_equilibrium_closed_form_for_linear_springs(vehicle):
    """Linear springs and small angles: K q0 = −m g e_z, the LTI stiffness matrix (a linear
    solve, independent of the plant's Newton iteration)."""
    plant = build_plant(vehicle, geometry="linear")
    K = hull_matrices(vehicle).K
    q0 = np.linalg.solve(K, [-vehicle.sprung_mass * GRAVITY, 0.0])
    np.testing.assert_allclose(plant.static.q, q0, rtol=1e-12)
    assert q0[0] == pytest.approx(-vehicle.static_deflection, rel=0.05)


def test_static_equilibrium_with_spring_table():
    """m113_real: each station's preload equals its own spring table at its compression, and the
    equilibrium balances gravity (computed, not assumed: it differs from the linear one)."""
    v = load_design("m113_real").vehicle
    plant = build_plant(v)
    s = plant.static.compression
    table = PchipInterpolator(v.stations[0].spring_deflection, v.stations[0].spring_force)
    np.testing.assert_allclose(plant.static.force, table(s), rtol=1e-10)
    assert np.sum(2 * plant.static.force) == pytest.approx(v.sprung_mass * GRAVITY, rel=1e-12)
    # the table's rate at the mean static load is the paper's 133 kN/m (the file's assumption)
    s_mean = float(np.mean(s))
    assert table.derivative()(s_mean) == pytest.approx(133e3, rel=0.02)
    lin = build_plant(
        dataclasses.replace(
            v,
            stations=tuple(
                dataclasses.replace(st_, spring_deflection=None, spring_force=None)
                for st_ in v.stations
            ),
        )
    )
    assert abs(plant.static.q[0] - lin.static.q[0]) > 1e-3  # the table moves the equilibrium


# ---------------------------------------------------------------------------------------------
# element laws
# ---------------------------------------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(
    steps=st.lists(st.floats(0.01, 0.2), min_size=2, max_size=8),
    # force rises in N: flat segments (0) or at least 1 mN; a subnormal rise only made scipy's
    # own PCHIP overflow (a RuntimeWarning in some runs), it is no spring table
    rises=st.lists(st.just(0.0) | st.floats(1e-3, 5e4), min_size=8, max_size=8),
    probe=st.lists(st.floats(-0.5, 2.0), min_size=5, max_size=5),
)
def test_monotone_table_matches_scipy_pchip(steps, rises, probe):
    """The CasADi spline is scipy's PCHIP inside the table and linear (end slopes) outside."""
    import casadi as ca

    x = np.concatenate([[0.0], np.cumsum(steps)])
    y = np.concatenate([[0.0], np.cumsum(rises[: len(steps)])])
    tab = monotone_table(x, y)
    ref = PchipInterpolator(x, y)
    s = ca.SX.sym("s")
    p = ca.SX.sym("p", tab.parameters().size)
    f = ca.Function("f", [s, p], [MonotoneTable.expression(s, p, tab.n)])
    span = x[-1] - x[0]
    for u in probe:
        xv = x[0] + u * span
        got = float(f(xv, tab.parameters()))
        if x[0] <= xv <= x[-1]:
            want = float(ref(xv))
        elif xv < x[0]:
            want = y[0] + float(ref.derivative()(x[0])) * (xv - x[0])
        else:
            want = y[-1] + float(ref.derivative()(x[-1])) * (xv - x[-1])
        assert got == pytest.approx(want, rel=1e-9, abs=1e-6)
        assert float(tab(xv)) == pytest.approx(want, rel=1e-9, abs=1e-6)


def _state(plant, dq=None, dqd=None):
    x = plant.x_static.copy()
    n = plant.n_p
    if dq is not None:
        x[:n] += dq
    if dqd is not None:
        x[n : 2 * n] += dqd
    return x


def test_damper_compression_and_rebound_coefficients(vehicle):
    """Hull moving down at v (flat road): every damper is in compression (ṡ = v > 0) and pushes
    the hull up with μ1·v; moving up: rebound, pulls it down with μ2·v."""
    plant = build_plant(vehicle, geometry="linear")
    v = 0.3
    down = plant.evaluate(_state(plant, dqd=[-v, 0.0]))
    up = plant.evaluate(_state(plant, dqd=[v, 0.0]))
    for i, s in enumerate(vehicle.stations, start=1):
        if s.damper is None:
            assert down[f"damper_force[{i}]"] == 0.0
            continue
        assert down[f"damper_force[{i}]"] == pytest.approx(11.9e3 * v)
        assert up[f"damper_force[{i}]"] == pytest.approx(-19.8e3 * v)
        # extension-positive convention: ḋ = −ṡ
        assert down[f"defl_dot[{i}]"] == pytest.approx(-v)


def test_damper_table_sign():
    """A force–velocity table (extension velocity → resisting force) acts as −table(ḋ)."""
    from tracksusp.design import m113

    vel = (-1.0, -0.1, 0.0, 0.1, 1.0)
    force = (-8e3, -1.5e3, 0.0, 2.5e3, 12e3)
    v = m113()
    d = Damper(11.9e3, 19.8e3, vel, force)
    v = dataclasses.replace(
        v,
        stations=tuple(dataclasses.replace(s, damper=d if s.damper else None) for s in v.stations),
    )
    plant = build_plant(v, geometry="linear")
    up = plant.evaluate(_state(plant, dqd=[0.1, 0.0]))  # extension at 0.1 m/s
    down = plant.evaluate(_state(plant, dqd=[-0.1, 0.0]))
    assert up["damper_force[1]"] == pytest.approx(-2.5e3)
    assert down["damper_force[1]"] == pytest.approx(1.5e3)


def test_bump_and_rebound_stops(vehicle):
    """Beyond the jounce travel the stop adds k·p·(1 + p/p_ref); beyond the rebound travel it
    pulls by the same law; inside the travel it is silent."""
    plant = build_plant(vehicle, geometry="linear", lift_off=False)
    jt, rt = vehicle.stations[0].jounce_travel, vehicle.stations[0].rebound_travel
    for dz, expect in [(-(jt + 0.03), +1), (-(jt - 0.01), 0), (rt + 0.02, -1), (rt - 0.01, 0)]:
        y = plant.evaluate(_state(plant, dq=[dz, 0.0]))
        for i in range(1, 6):
            d = y[f"defl[{i}]"]
            assert d == pytest.approx(dz)
            p = max(-d - jt, 0.0) - max(d - rt, 0.0)
            law = STOP_STIFFNESS * (abs(p) + p * p / STOP_PROGRESSION) * np.sign(p)
            assert y[f"stop_force[{i}]"] == pytest.approx(law, abs=1e-6)
            assert y[f"bump_stop[{i}]"] == expect
    s0 = plant.static.compression[0]
    assert float(stop_force(s0 + jt + 0.01, s0 + jt, s0 - rt)) == pytest.approx(
        STOP_STIFFNESS * 0.01 * 1.5
    )


def test_rigid_wheel_lift_off_never_pulls(vehicle):
    """Raise the hull far above static: the springs would pull (negative force); with lift-off
    the station force on the hull is exactly 0 and flagged, without it negative."""
    on = build_plant(vehicle, geometry="linear")
    off = build_plant(vehicle, geometry="linear", lift_off=False)
    dz = 0.09  # more than the 58 mm static compression
    y_on = on.evaluate(_state(on, dq=[dz, 0.0]))
    y_off = off.evaluate(_state(off, dq=[dz, 0.0]))
    for i in range(1, 6):
        assert y_off[f"force_total[{i}]"] < 0
        assert y_on[f"force_total[{i}]"] == 0.0
        assert y_on[f"lift_off[{i}]"] == 1.0
        assert y_on[f"force[{i}]"] == pytest.approx(-on.static.force[i - 1])
    # the hull then falls freely: acceleration −g
    assert y_on["z_acc"] == pytest.approx(-GRAVITY)


def test_unsprung_contact_is_one_sided(vehicle):
    """A wheel held above the road has zero contact force; pressed in, k_t·(w − y)."""
    plant = build_plant(vehicle, ("bounce", "pitch"), "unsprung", geometry="linear")
    n = plant.n_p
    dq = np.zeros(n)
    dq[2] = 0.05  # wheel 1 lifted 50 mm: more than its static contact compression
    dq[3] = -0.01  # wheel 2 pressed 10 mm further
    y = plant.evaluate(_state(plant, dq=dq))
    kt = vehicle.stations[0].contact_stiffness
    assert y["contact_total[1]"] == 0.0 and y["lift_off[1]"] == 1.0
    assert y["contact_total[2]"] == pytest.approx(plant.static.contact_force[1] + kt * 0.01)


def test_symmetric_vehicle_has_no_static_pitch():
    plant = build_plant(symmetric_vehicle())
    assert abs(plant.static.q[1]) < 1e-14


def test_bad_plant_arguments(vehicle):
    with pytest.raises(DesignError, match="geometry"):
        build_plant(vehicle, geometry="curved")
    with pytest.raises(DesignError, match="wheels"):
        build_plant(vehicle, wheels="tyres")
    no_mass = dataclasses.replace(
        vehicle, stations=tuple(dataclasses.replace(s, unsprung_mass=0.0) for s in vehicle.stations)
    )
    with pytest.raises(DesignError, match="unsprung_mass"):
        build_plant(no_mass, wheels="unsprung")
    with pytest.raises(DesignError, match="stop_stiffness"):
        build_plant(vehicle, stop_stiffness=-1.0)
