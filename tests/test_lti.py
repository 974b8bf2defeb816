"""The state-space hull models: structure, energy, static limits, the stiff-contact limit."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import symmetric_vehicle
from hypothesis import given, settings
from hypothesis import strategies as st

from tracksusp.lti import hull_matrices, hull_model, pitch_model
from tracksusp.vehicle import Damper, Station, Vehicle, with_damper

DOFS = [("bounce", "pitch"), ("bounce", "pitch", "roll")]


def test_default_model_signals(vehicle):
    sys = hull_model(vehicle)
    assert list(sys.state_labels) == ["z", "phi", "z_dot", "phi_dot"]
    assert sys.input_labels[:2] == ["w[1]", "w[2]"] and "wdot[5]" in sys.input_labels
    for name in ("z_acc", "phi_acc", "defl[3]", "force[1]", "acc_driver"):
        assert name in sys.output_labels
    roll = hull_model(vehicle, dofs=DOFS[1], wheels="unsprung", actuators=[1, 5])
    assert "psi" in roll.state_labels and "yL[3]" in roll.state_labels
    assert roll.input_labels[-4:] == ["uL[1]", "uL[5]", "uR[1]", "uR[5]"]
    # unsprung wheels take the road velocity too (it drives the contact damping)
    assert roll.input_labels[:20] == [f"w{s}[{i}]" for s in "LR" for i in range(1, 6)] + [
        f"wdot{s}[{i}]" for s in "LR" for i in range(1, 6)
    ]


@pytest.mark.parametrize("dofs", DOFS)
@pytest.mark.parametrize("wheels", ["rigid", "unsprung"])
def test_undamped_model_conserves_energy(vehicle, dofs, wheels):
    """With D = 0, E = ½ pᵀK p + ½ ṗᵀM ṗ is invariant: Aᵀ P + P A = 0 for P = diag(K, M)
    (no dampers and no contact damping)."""
    v = with_damper(vehicle, 0.0)
    v = dataclasses.replace(
        v, stations=tuple(dataclasses.replace(s, contact_damping=0.0) for s in v.stations)
    )
    hm = hull_matrices(v, dofs, wheels)
    np.testing.assert_allclose(hm.K, hm.K.T, atol=1e-9)
    np.testing.assert_allclose(hm.M, hm.M.T)
    assert np.all(np.linalg.eigvalsh(hm.K) > 0)
    A = hull_model(v, dofs, wheels).A
    n = hm.M.shape[0]
    P = np.block([[hm.K, np.zeros((n, n))], [np.zeros((n, n)), hm.M]])
    lyap = A.T @ P + P @ A
    assert np.max(np.abs(lyap)) < 1e-9 * np.max(np.abs(P))
    # and with dampers, dE/dt = −ṗᵀ D ṗ ≤ 0 exactly
    hmd = hull_matrices(vehicle, dofs, wheels)
    Ad = hull_model(vehicle, dofs, wheels).A
    Pd = np.block([[hmd.K, np.zeros((n, n))], [np.zeros((n, n)), hmd.M]])
    Q = Ad.T @ Pd + Pd @ Ad
    np.testing.assert_allclose(Q[n:, n:], -2 * hmd.D, atol=1e-6 * np.max(np.abs(hmd.D)))
    assert np.all(np.linalg.eigvalsh(hmd.D) > -1e-6)


def _random_vehicle(xs, cs, mus):
    stations = tuple(
        Station(x=x, stiffness=c, damper=Damper(m, m) if m > 0 else None)
        for x, c, m in zip(xs, cs, mus, strict=True)
    )
    return Vehicle("random", 8000.0, 27000.0, 14000.0, 2.2, stations)


layouts = st.integers(2, 7).flatmap(
    lambda n: st.tuples(
        st.lists(st.floats(-2.5, 2.5), min_size=n, max_size=n, unique=True).filter(
            lambda xs: min(abs(a - b) for i, a in enumerate(xs) for b in xs[i + 1 :]) > 0.05
        ),
        st.lists(st.floats(5e4, 3e5), min_size=n, max_size=n),
        st.lists(st.sampled_from([0.0, 8e3, 20e3]), min_size=n, max_size=n),
    )
)


@settings(max_examples=30, deadline=None)
@given(layouts)
def test_static_limits_for_any_layout(layout):
    """A road raised uniformly lifts the hull by the same amount; a road tilted by θ pitches it by θ."""
    v = _random_vehicle(*layout)
    sys = hull_model(v)
    G = sys.dcgain()  # zero frequency: wdot inputs are then zero in reality, use the w columns
    n = v.n_stations
    out = {k: i for i, k in enumerate(sys.output_labels)}
    w_cols = slice(0, n)
    lift = G[:, w_cols] @ np.ones(n)
    assert lift[out["z"]] == pytest.approx(1.0, rel=1e-9)
    assert lift[out["phi"]] == pytest.approx(0.0, abs=1e-9)
    theta = 0.01
    tilt = G[:, w_cols] @ (theta * v.x)
    assert tilt[out["phi"]] == pytest.approx(theta, rel=1e-8)
    assert tilt[out["z"]] == pytest.approx(0.0, abs=1e-9)
    # the static suspension deflection under either is zero
    assert np.max(np.abs(lift[out["defl[1]"] : out["defl[1]"] + n])) < 1e-9


def test_gravity_static_deflection_matches_the_closed_form(vehicle):
    hm = hull_matrices(vehicle)
    q = np.linalg.solve(hm.K, [-vehicle.sprung_mass * 9.80665, 0.0])
    defl = hm.Sp @ q
    # force balance: Σ 2 C_i d_i = −m g and moment balance Σ 2 C_i d_i x_i = 0
    assert np.sum(2 * vehicle.stiffness * defl) == pytest.approx(-vehicle.sprung_mass * 9.80665)
    assert np.sum(2 * vehicle.stiffness * defl * vehicle.x) == pytest.approx(0.0, abs=1e-6)
    assert np.mean(-defl) == pytest.approx(vehicle.static_deflection, rel=0.05)


@pytest.mark.parametrize("dofs", DOFS)
def test_stiff_contact_tends_to_rigid_wheels(vehicle, dofs):
    """A wheel of (near) zero mass on a contact spring k_t puts k_t in series with the station's
    impedance Z = C + jωμ, which becomes Z·k_t/(Z + k_t) = Z·(1 − Z/k_t + ...): the unsprung
    model differs from the rigid one by O(|Z|/k_t), at most 2·max|Z|/k_t here (5.2e-6 at 5 Hz
    for k_t = 1e11), and the difference falls exactly as 1/k_t (first order)."""
    freqs = (0.3, 1.0, 2.0, 5.0)
    names = ("z", "phi", "z_acc", "acc_driver", f"defl{'[2]' if len(dofs) == 2 else 'L[2]'}")

    def error(kt):
        stiff = dataclasses.replace(
            vehicle,
            stations=tuple(
                dataclasses.replace(s, contact_stiffness=kt, unsprung_mass=1.0)
                for s in vehicle.stations
            ),
        )
        rigid = hull_model(stiff, dofs, "rigid")
        soft = hull_model(stiff, dofs, "unsprung")
        nc = rigid.ninputs // 2
        worst = 0.0
        for f in freqs:
            s = 2j * np.pi * f
            Hr, Hu = rigid(s), soft(s)
            for name in names:
                row = Hr[rigid.output_labels.index(name)]
                r = row[:nc] + s * row[nc:]  # road velocity = s · road height
                u = Hu[soft.output_labels.index(name), :nc]
                worst = max(worst, np.max(np.abs(u - r)) / np.max(np.abs(r)))
        return worst

    e10, e11 = error(1e10), error(1e11)
    Z = np.abs(vehicle.stiffness + 2j * np.pi * max(freqs) * vehicle.damping)
    assert e11 <= 2 * np.max(Z) / 1e11
    assert e11 / e10 == pytest.approx(0.1, rel=0.01)


def test_roll_model_splits_sides_and_reduces_to_2dof_for_equal_tracks(vehicle):
    two = hull_model(vehicle)
    three = hull_model(vehicle, DOFS[1])
    n = vehicle.n_stations
    s = 2j * np.pi * 1.3
    H2, H3 = two(s), three(s)
    for name in ("z", "phi"):
        # same road under both tracks: sum the left and right columns
        r3 = H3[three.output_labels.index(name)]
        both = r3[:n] + r3[n : 2 * n] + s * (r3[2 * n : 3 * n] + r3[3 * n :])
        r2 = H2[two.output_labels.index(name)]
        np.testing.assert_allclose(both, r2[:n] + s * r2[n:], rtol=1e-10)
    # anti-phase road (left up, right down): pure roll, no bounce or pitch
    r_z = H3[three.output_labels.index("z")]
    anti = r_z[:n] - r_z[n : 2 * n]
    assert np.max(np.abs(anti)) < 1e-12
    # static roll: left raised by +B/2·θ, right lowered → ψ = θ
    G = three.dcgain()
    half = vehicle.track_width / 2
    psi = (
        G[three.output_labels.index("psi"), : 2 * n]
        @ np.r_[np.full(n, half), np.full(n, -half)]
        * 0.01
    )
    assert psi == pytest.approx(0.01, rel=1e-9)


def test_actuator_force_acts_between_hull_and_wheel(vehicle):
    """Static response to a force at station 1 only, solved by hand from the two free bodies."""
    sys = hull_model(vehicle, wheels="unsprung", actuators=True)
    n = vehicle.n_stations
    u = np.zeros(n)
    u[0] = 1000.0
    resp = sys.dcgain()[:, 2 * n : 3 * n] @ u  # inputs w, wdot, u
    C = vehicle.stiffness
    kt = np.array([s.contact_stiffness for s in vehicle.stations])
    x = vehicle.x
    # wheel i: k_t y_i = C_i (z + x_i φ − y_i) − u_i  →  y_i = (C_i (z + x_i φ) − u_i)/(C_i + k_t)
    # hull: Σ 2[−C_i (z + x_i φ − y_i) + u_i]·(1, x_i) = 0; the spring force through a wheel is
    # then C_i·k_t/(C_i + k_t)·(z + x_i φ) − (k_t/(C_i + k_t))·u_i, so the hull sees series springs
    s_ = C * kt / (C + kt)
    g = kt / (C + kt)
    A = np.array([[np.sum(s_), np.sum(s_ * x)], [np.sum(s_ * x), np.sum(s_ * x**2)]])
    rhs = np.array([np.sum(g * u), np.sum(g * u * x)])
    z, phi = np.linalg.solve(A, rhs)
    assert resp[sys.output_labels.index("z")] == pytest.approx(z, rel=1e-9)
    assert resp[sys.output_labels.index("phi")] == pytest.approx(phi, rel=1e-9)
    assert z > 0 and phi > 0  # a force at the front station lifts the nose


def test_pitch_model_is_the_pitch_row_without_bounce(vehicle):
    sys = pitch_model(vehicle)
    hm = hull_matrices(vehicle)
    assert sys.A[1, 0] == pytest.approx(-hm.K[1, 1] / vehicle.pitch_inertia)
    assert sys.A[1, 1] == pytest.approx(-hm.D[1, 1] / vehicle.pitch_inertia)
    np.testing.assert_allclose(sys.B[1], np.r_[hm.Bw[1], hm.Bwd[1]] / vehicle.pitch_inertia)


def test_symmetric_layout_has_no_coupling(sym_vehicle):
    hm = hull_matrices(sym_vehicle)
    assert abs(hm.K[0, 1]) < 1e-6 * hm.K[0, 0]
    assert abs(hm.D[0, 1]) < 1e-6 * hm.D[0, 0]
    asym = symmetric_vehicle(damped=(1, 2, 5))
    assert abs(hull_matrices(asym).D[0, 1]) > 1e3


def test_bad_model_arguments(vehicle):
    with pytest.raises(ValueError, match="dofs"):
        hull_model(vehicle, dofs=("pitch",))
    with pytest.raises(ValueError, match="wheels"):
        hull_model(vehicle, wheels="soft")
    with pytest.raises(ValueError, match="actuators"):
        hull_model(vehicle, actuators=[6])
    massless = dataclasses.replace(
        vehicle, stations=tuple(dataclasses.replace(s, unsprung_mass=0.0) for s in vehicle.stations)
    )
    with pytest.raises(ValueError, match=r"stations\[1\].unsprung_mass"):
        hull_model(massless, wheels="unsprung")


def test_contact_damping_dissipates_the_wheel_velocity_relative_to_the_road(vehicle):
    """The unsprung model's damping matrix is the dampers' plus diag(2·c_t) on the wheel rows
    (both sides lumped), positive semidefinite; its road-velocity input is c_t on the same
    rows, so that a wheel moving with the road (ẏ = ẇ) feels no contact damping force."""
    hm = hull_matrices(vehicle, wheels="unsprung")
    hm0 = hull_matrices(with_damper(vehicle, 0.0), wheels="unsprung")
    nq = 2
    ct = np.array([s.contact_damping for s in vehicle.stations])
    np.testing.assert_allclose(np.diag(hm0.D)[nq:], 2 * ct)
    np.testing.assert_allclose(hm.Bwd[nq:], np.diag(2 * ct))
    assert np.all(hm.Bwd[:nq] == 0)
    assert np.min(np.linalg.eigvalsh(hm.D)) > -1e-9 * np.max(np.abs(hm.D))
    # wheels and road moving together at 1 m/s, hull still: contact damping force 0
    v_road = np.ones(len(ct))
    pdot = np.concatenate([np.zeros(nq), v_road])
    f = -hm0.D @ pdot + hm0.Bwd @ v_road
    np.testing.assert_allclose(f, 0.0, atol=1e-9)
