"""Controllers as python-control systems, closed-loop stability and loop margins (issue 13).

Each check is against an independent computation: the closed-loop matrix built by hand from
the design model's own exact sampling (not from python-control's ``sample_system``), the
separation principle, tracksusp's own closed-loop simulation, python-control's margins on a
loop built by hand, the skyhook's closed-form damping ratio, the textbook bounds that tie the
sensitivity peak to the classical margins.
"""

from __future__ import annotations

import dataclasses
import math

import control
import numpy as np
import pytest
import scipy.optimize
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linear_sum_assignment

import tracksusp
from tracksusp.active import LQG, LQR, MPC, Skyhook
from tracksusp.active.margins import (
    broken_loop,
    closed_loop,
    closed_loop_stability,
    loop_margins,
)
from tracksusp.active.model import design_model
from tracksusp.active.preview import road_preview
from tracksusp.active.systems import (
    actuator_system,
    controller_system,
    lqr_system,
    plant_system,
    skyhook_semiactive_system,
)
from tracksusp.controller import ActuatorSpec
from tracksusp.lti import hull_model
from tracksusp.vehicle import Station, Vehicle

DT = 0.02
ACT_LAG = ActuatorSpec((1, 2, 3, 4, 5), 10e3, 10.0, replaces_damper=True)
ACT_IDEAL = ActuatorSpec((1, 2, 5), 8e3)
EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def payload(vehicle) -> Vehicle:
    """A load case: +1.2 t and +15 % pitch inertia (the controller stays designed on the
    nominal M113)."""
    return dataclasses.replace(
        vehicle,
        name="payload",
        sprung_mass=vehicle.sprung_mass + 1200.0,
        pitch_inertia=1.15 * vehicle.pitch_inertia,
    )


@pytest.fixture(scope="module", params=[ACT_LAG, ACT_IDEAL], ids=["lag", "ideal"])
def lqr(request, vehicle):
    return LQR(vehicle, request.param, dt=DT, preview="wheelbase")


def _match(a, b):
    """Largest distance between two pole sets under the best one-to-one matching."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.size == b.size
    D = np.abs(a[:, None] - b[None, :])
    r, c = linear_sum_assignment(D)
    return D[r, c].max()


# ---- closed-loop poles against the loop built by hand ------------------------------------
@pytest.mark.parametrize("case", ["nominal", "payload"])
def test_lqr_loop_is_phi_minus_gamma_k(lqr, vehicle, payload, case):
    """The interconnected loop's A is Φ' − Γ'K with Φ', Γ' the driven vehicle's exact sampled
    design model (foh_discretise, one augmented exponential) and K the nominal design."""
    veh = vehicle if case == "nominal" else payload
    m = design_model(veh, lqr.actuator, DT)
    Acl = m.Phi - m.Gamma @ lqr.K
    sys = closed_loop(lqr, veh)
    assert list(sys.state_labels) == list(m.states)
    # two exponentials of the same ‖A·dt‖ ≈ 10 matrix by different algorithms: agree to a few
    # hundred eps of the largest entry
    scale = np.abs(Acl).max()
    assert np.abs(np.asarray(sys.A) - Acl).max() <= 1e3 * EPS * scale * 10
    # the poles: a non-defective spectrum, the same to the same order
    assert _match(sys.poles(), np.linalg.eigvals(Acl)) < 1e-9
    res = closed_loop_stability(lqr, veh)
    assert res.stable and res.unstable_poles.size == 0
    assert res.spectral_radius == pytest.approx(np.abs(np.linalg.eigvals(Acl)).max(), rel=1e-9)
    if case == "nominal":
        assert _match(res.poles, lqr.closed_loop_poles()) < 1e-9


def test_lqg_poles_are_separation_principle(vehicle):
    """Nominal LQG loop: the regulator's poles eig(Φ − ΓK) together with the filter's error
    poles eig(A − L C) (the road chain's own modes are not excited: the plant has no road)."""
    lqg = LQG(vehicle, ACT_LAG, dt=DT)
    d = lqg.design(10.0)
    ref = np.concatenate([lqg.lqr.closed_loop_poles(), np.linalg.eigvals(d["A"] - d["L"] @ d["C"])])
    poles = closed_loop_stability(lqg, vehicle, speed=10.0).poles
    # the wheelbase chain is a nilpotent shift block (a Jordan block at z = 0 of size ~ n_ξ):
    # its eigenvalues move by eps**(1/n_ξ) under roundoff; compare the rest tightly and count
    # the cluster at the origin
    small = 0.05
    big_p, big_r = poles[np.abs(poles) > small], ref[np.abs(ref) > small]
    assert _match(big_p, big_r) < 1e-8
    assert np.sum(np.abs(poles) <= small) == np.sum(np.abs(ref) <= small)


def test_lqg_loop_by_hand_on_payload(vehicle, payload):
    """LQG (nominal filter and gains) on the payload vehicle: the plant states x' = Φ'x + Γ'u,
    sensors y = C'_y x; filter Ẑ_f = (I − M C) Ẑ + M y, u = −K Ẑ_f, Ẑ⁺ = (A − BK) Ẑ_f."""
    lqg = LQG(vehicle, ACT_LAG, dt=DT)
    d = lqg.design(10.0)
    m = design_model(payload, ACT_LAG, DT)
    Cy = np.vstack(
        [
            np.eye(m.n_x)[m.states.index(s)] if s.startswith("f[") else m.output(s)[0]
            for s in lqg.sensors()
        ]
    )
    A, B, C, M, K = d["A"], d["B"], d["C"], d["M"], d["K"]
    IMC = np.eye(A.shape[0]) - M @ C
    top = np.hstack([m.Phi - m.Gamma @ K @ M @ Cy, -m.Gamma @ K @ IMC])
    bottom = np.hstack([(A - B @ K) @ M @ Cy, (A - B @ K) @ IMC])
    Acl = np.vstack([top, bottom])
    sys = closed_loop(lqg, payload, speed=10.0)
    scale = np.abs(Acl).max()
    assert np.abs(np.asarray(sys.A) - Acl).max() <= 1e4 * EPS * scale


# ---- time response against tracksusp's own closed-loop simulation --------------------------
def _interconnect_response(sys, x0_plant, n):
    x0 = np.zeros(sys.nstates)
    x0[: x0_plant.size] = x0_plant
    T = np.arange(n + 1) * DT
    resp = control.forced_response(sys, T, np.zeros((sys.ninputs, n + 1)), X0=x0)
    return {name: resp.outputs[i] for i, name in enumerate(sys.output_labels)}


@pytest.mark.parametrize("kind", ["lqr", "skyhook"])
def test_time_response_equals_simulate(kind, vehicle):
    """Flat road, initial pitch: the interconnect's response equals tracksusp.simulate's
    (linear model, same controller). Both sample the same LTI loop exactly (zero-order hold
    on the command), so they agree to roundoff growing at most linearly over the steps."""
    phi0, n = 0.03, 150
    if kind == "lqr":
        c = LQR(vehicle, ACT_LAG, dt=DT, preview=3.0)
        sys = closed_loop(c, vehicle, speed=10.0)
    else:  # the semi-active law, nonlinear: input_output_response of the interconnect
        c = Skyhook(vehicle, c_sky=30e3, c_min=1e3, c_max=40e3, force_limit=2.5e3)
        plant = plant_system(vehicle, c)
        ctrl = skyhook_semiactive_system(c, vehicle=vehicle)
        outs = ["z", "phi", "z_dot", "phi_dot"] + list(ctrl.output_labels)
        sys = control.interconnect(
            [plant, ctrl],
            inplist=["w[1]"],
            inputs=["w[1]"],
            outlist=outs,
            outputs=outs,
            check_unused=False,
        )
    traj = tracksusp.simulate(vehicle, None, 10.0, n * DT, "linear", controller=c, dt=DT, phi0=phi0)
    x0 = np.zeros(4)
    x0[1] = phi0
    if kind == "lqr":
        got = _interconnect_response(sys, x0, n)
    else:
        T = np.arange(n + 1) * DT
        X0 = np.concatenate([x0, np.zeros(sys.nstates - 4)])
        resp = control.input_output_response(sys, T, np.zeros((1, n + 1)), X0=X0)
        got = {name: resp.outputs[i] for i, name in enumerate(sys.output_labels)}
    tol = 1e-9 * n
    for s in ("z", "phi", "z_dot", "phi_dot"):
        ref = traj[s]
        assert np.abs(got[s] - ref).max() <= tol * np.abs(ref).max(), s
    # the commands: the trajectory's u_cmd is the limited command held from each sample
    for s in [s for s in got if s.startswith("u_cmd")]:
        ref = traj[s][:-1]
        assert np.abs(got[s][:-1] - ref).max() <= tol * max(np.abs(ref).max(), 1.0), s
    if kind == "skyhook":  # the nonlinear parts were exercised: the limit and the c_min switch
        F = np.vstack([got[s] for s in got if s.startswith("u_cmd")])
        assert np.sum(np.isclose(np.abs(F), 2.5e3)) > 3
        linear = -30e3 * (c._G @ np.vstack([got["z_dot"], got["phi_dot"]]))
        assert np.sum(np.abs(F - linear) > 0.1 * np.abs(linear) + 1.0) > 10


def test_lqg_time_response_with_sensor_noise_equals_simulate(vehicle):
    """LQG with an ideal actuator (its accelerometer sees the force: the plant holds the
    previous command) driven by the controller's own noise sequence: equal to simulate."""
    lqg = LQG(vehicle, ACT_IDEAL, dt=DT, seed=3)
    V, n, phi0 = 10.0, 120, 0.02
    traj = tracksusp.simulate(vehicle, None, V, n * DT, "linear", controller=lqg, dt=DT, phi0=phi0)
    plant = plant_system(vehicle, lqg, hold=True)
    ctrl = controller_system(lqg, V)
    sensors = list(ctrl.input_labels)
    ctrl.update_names(inputs=[f"meas:{s}" for s in sensors])
    k = len(sensors)
    noisy = control.ss(
        [],
        [],
        [],
        np.hstack([np.eye(k), np.eye(k)]),
        DT,
        inputs=sensors + [f"noise:{s}" for s in sensors],
        outputs=[f"meas:{s}" for s in sensors],
    )
    noise_in = [f"noise:{s}" for s in sensors]
    outs = ["z", "phi", "z_dot", "phi_dot"]
    sys = control.interconnect(
        [plant, noisy, ctrl],
        inplist=noise_in,
        inputs=noise_in,
        outlist=outs,
        outputs=outs,
        check_unused=False,
    )
    rng = np.random.default_rng(3)
    sigma = lqg.design(V)["sigma"]
    N = np.stack([rng.standard_normal(k) * sigma for _ in range(n + 1)], axis=1)
    X0 = np.zeros(sys.nstates)
    X0[1] = phi0
    resp = control.forced_response(sys, np.arange(n + 1) * DT, N, X0=X0)
    for i, s in enumerate(outs):
        ref = traj[s]
        assert np.abs(resp.outputs[i] - ref).max() <= 1e-8 * n * np.abs(ref).max(), s


def test_preview_feedforward_keeps_hull_on_a_raised_road(vehicle):
    """A road raised by h everywhere (w, preview heights; wdot = 0): the zero-cost equilibrium
    is the hull raised by h with no force, and the preview LQR must settle there (DC gains
    z: 1, φ: 0, u_cmd: 0). Without the road feed-forward the feedback alone pulls the hull."""
    for preview in ("none", "wheelbase"):
        c = LQR(vehicle, ACT_LAG, dt=DT, preview=preview)
        sys = closed_loop(c, vehicle, speed=8.0)
        road = [i for i, s in enumerate(sys.input_labels) if s.startswith(("w[", "xi["))]
        G = np.asarray(sys.dcgain())[:, road].sum(axis=1)
        out = list(sys.output_labels)
        assert G[out.index("z")] == pytest.approx(1.0, abs=1e-9)
        assert abs(G[out.index("phi")]) < 1e-9
        for s in out:
            if s.startswith("u_cmd") or s.startswith("defl["):
                assert abs(G[out.index(s)]) < 1e-9 * c.actuator.force_limit, s
    fb_only = closed_loop(LQR(vehicle, ACT_LAG, dt=DT, preview="wheelbase"), vehicle)
    road = [i for i, s in enumerate(fb_only.input_labels) if s.startswith("w[")]
    G = np.asarray(fb_only.dcgain())[:, road].sum(axis=1)
    assert abs(G[list(fb_only.output_labels).index("z")] - 1.0) > 1e-3


# ---- margins -------------------------------------------------------------------------------
def test_margins_equal_python_control_on_loop_built_by_hand(lqr, vehicle, payload):
    """Loop i broken, the others closed: L_i(z) = K_i (zI − Φ' + Γ'_{−i} K_{−i})⁻¹ Γ'_i from the
    design model of the driven (payload) vehicle and the nominal gains. python-control's
    stability_margins on it agree with loop_margins' to python-control's own accuracy, and
    the crossings solved independently (bisection on L_i evaluated by a linear solve) agree
    to roundoff."""
    res = loop_margins(lqr, payload)
    m = design_model(payload, lqr.actuator, DT)
    K = lqr.K
    n = m.n_x
    for i, lm in enumerate(res.margins):
        others = [j for j in range(m.n_u) if j != i]
        Ai = m.Phi - m.Gamma[:, others] @ K[others]
        Bi, Ci = m.Gamma[:, i], K[i]

        def H(w, Ai=Ai, Bi=Bi, Ci=Ci):
            return Ci @ np.linalg.solve(np.exp(1j * w * DT) * np.eye(n) - Ai, Bi)

        # python-control's own margins on the hand loop's frequency response (its FRD route:
        # crossings interpolated on the grid, log step Δ = 2.6e-3, so the crossing frequency
        # and phase agree to ~Δ² relative); it sees no crossing at the grid's ends
        Lw = np.array([H(x) for x in res.omega])
        gm, pm, sm, wpc, wgc, _ = control.stability_margins(control.frd(Lw, res.omega, dt=DT))
        if np.isfinite(wgc):
            assert lm.pm_frequency == pytest.approx(wgc, rel=1e-4)
            assert lm.phase_margin_deg == pytest.approx(pm, rel=1e-4)
        else:
            assert np.abs(Lw).max() < 1.0 and lm.phase_margin_deg == math.inf
        if np.isfinite(wpc) and wpc > 0:
            assert lm.gm_frequency == pytest.approx(wpc, rel=1e-4)
        assert 1.0 / lm.peak_sensitivity <= sm * (1 + 1e-9)
        # the crossings by bisection on the hand loop (|L| = 1, Im L = 0), to roundoff
        if np.isfinite(lm.pm_frequency):
            wg = lm.pm_frequency
            wg2 = scipy.optimize.brentq(lambda w: abs(H(w)) - 1, 0.99 * wg, 1.01 * wg, xtol=1e-13)
            assert wg == pytest.approx(wg2, rel=1e-9)
            ang = math.degrees(np.angle(H(wg2)))
            assert lm.phase_margin_deg == pytest.approx(np.remainder(ang, 360) - 180, abs=1e-7)
        # the gain margin by its definition: the closed loop with gain k·gm in loop i is
        # stable below k = 1 and unstable above
        if np.isfinite(lm.gain_margin):
            for k, stable in ((1 - 1e-6, True), (1 + 1e-6, False)):
                g = k * lm.gain_margin
                rho = np.abs(np.linalg.eigvals(Ai - g * np.outer(Bi, Ci))).max()
                assert (rho < 1.0) == stable, (lm.input, k, rho)
        wg = lm.pm_frequency if np.isfinite(lm.pm_frequency) else 0.0
        wp = lm.gm_frequency if np.isfinite(lm.gm_frequency) else 0.0
        # disk margin: 1/max|S − 1/2| of the hand-built loop on the same grid
        inner = [x for x in (wp, wg) if 0 < x < res.omega[-1]]
        w = np.unique(np.concatenate([[0.0, math.pi / DT], res.omega, inner]))
        Lj = np.array([H(x) for x in w])
        alpha = 1.0 / np.max(np.abs(1.0 / (1.0 + Lj) - 0.5))
        assert lm.disk_margin == pytest.approx(alpha, rel=1e-9)
        assert lm.peak_sensitivity == pytest.approx(np.max(np.abs(1 / (1 + Lj))), rel=1e-9)


def test_margin_bounds_from_sensitivity_peak(vehicle):
    """Textbook bounds for a stable loop with ‖S‖∞ = M_S (Skogestad & Postlethwaite 2.4):
    GM ≥ M_S/(M_S − 1) and PM ≥ 2·arcsin(1/(2 M_S)); and a disk margin guarantees no more
    than the classical margins (|disk GM| ≤ |GM| in dB, disk PM ≤ |PM|)."""
    for c in (LQR(vehicle, ACT_LAG, dt=DT), LQG(vehicle, ACT_LAG, dt=DT), Skyhook(vehicle)):
        res = loop_margins(c, vehicle)
        assert res.closed_loop_stable
        for lm in res.margins:
            Ms = lm.peak_sensitivity
            # GM in python-control's sense may be < 1 (a gain *reduction* margin): the bound
            # is on the distance of the critical gain from 1 in dB
            assert abs(lm.gain_margin_db) >= 20 * math.log10(Ms / (Ms - 1)) * (1 - 1e-9)
            if np.isfinite(lm.phase_margin_deg):
                assert abs(lm.phase_margin_deg) >= math.degrees(2 * math.asin(1 / (2 * Ms))) - 1e-3
            assert lm.disk_gain_margin_db <= abs(lm.gain_margin_db) + 1e-6
            if np.isfinite(lm.phase_margin_deg):
                assert lm.disk_phase_margin_deg <= abs(lm.phase_margin_deg) + 1e-3
            # the gain margin by its definition, on the broken loop itself: the loop closed
            # through k·gm·L is stable for k just below 1 and unstable just above
            if np.isfinite(lm.gain_margin):
                L = broken_loop(c, lm.input, vehicle)
                for k, stable in ((1 - 1e-6, True), (1 + 1e-6, False)):
                    cl = control.feedback(L * (k * lm.gain_margin), 1)
                    assert (np.abs(cl.poles()).max() < 1.0) == stable, (c.name, lm.input, k)
        frame = res.to_frame()
        assert list(frame["input"]) == list(controller_system(c, 10.0).output_labels)


# ---- skyhook on the one-degree-of-freedom limit --------------------------------------------
def _two_station(a=1.2, C=300e3, m=6000.0, J=7000.0) -> Vehicle:
    st = (Station(x=a, stiffness=C), Station(x=-a, stiffness=C))
    return Vehicle("two", m, J, 4000.0, 2.5, st)


@settings(max_examples=15, deadline=None)
@given(c_sky=st.floats(min_value=1e3, max_value=1.5e5))
def test_skyhook_damping_ratio_closed_form(c_sky):
    """Two undamped stations at ±a (bounce and pitch decouple): each corner is a quarter car
    of m/4 on C with a skyhook damper c, so bounce ζ = c/√(C m) at ω = √(4C/m), and pitch
    ζ = a c/√(C J) at ω = √(4 a² C/J)."""
    a, C, m, J = 1.2, 300e3, 6000.0, 7000.0
    v = _two_station(a, C, m, J)
    sk = Skyhook(v, c_sky=c_sky, c_min=0.0, c_max=1e6, stations=(1, 2))
    res = closed_loop_stability(sk, v, continuous=True)
    ref = []
    for wn, zeta in (
        (math.sqrt(4 * C / m), c_sky / math.sqrt(C * m)),
        (math.sqrt(4 * a * a * C / J), a * c_sky / math.sqrt(C * J)),
    ):
        ref += list(np.roots([1.0, 2 * zeta * wn, wn * wn]))
    assert _match(res.poles, ref) <= 1e-10 * max(abs(r) for r in ref)
    z_b, z_p = c_sky / math.sqrt(C * m), a * c_sky / math.sqrt(C * J)
    assert res.min_damping == pytest.approx(min(z_b, z_p, 1.0), rel=1e-9)
    # the same loop from hull_model, the actuators and the skyhook by hand, by name
    hull = hull_model(v, actuators=(1, 2))
    acts = actuator_system(sk.actuator, ["u[1]", "u[2]"])
    ctrl = controller_system(sk, dt=0.0, vehicle=v)
    loop = control.interconnect(
        [hull, acts, ctrl],
        inplist=["w[1]"],
        inputs=["w[1]"],
        outlist=["phi"],
        outputs=["phi"],
        check_unused=False,
    )
    assert _match(loop.poles(), ref) <= 1e-10 * max(abs(r) for r in ref)


# ---- instability is reported ---------------------------------------------------------------
def test_destabilising_gain_is_reported_not_raised(vehicle):
    """A skyhook with a negative gain is negative damping: the two-station vehicle's bounce
    grows at exactly ζ ω = c/√(C m)·√(4C/m) = 2|c|/m (1/s); an LQR with its gain flipped is
    unstable with the poles of Φ + ΓK outside the unit circle."""
    a, C, m, J = 1.2, 300e3, 6000.0, 7000.0
    v = _two_station(a, C, m, J)
    sk = Skyhook(v, c_sky=5e3, c_min=0.0, c_max=1e6, stations=(1, 2))
    sk.c_sky = -5e3  # deliberately destabilising
    res = closed_loop_stability(sk, v, continuous=True)
    assert not res.stable
    assert res.growth_rate == pytest.approx(2 * 5e3 / m * max(1.0, a * a * m / J), rel=1e-9)
    assert np.all(res.unstable_poles.real > 0) and res.unstable_poles.size == 4
    lqr = LQR(vehicle, ACT_LAG, dt=DT)
    lqr.K = -1.5 * lqr.K
    res = closed_loop_stability(lqr, vehicle)
    bad = np.linalg.eigvals(lqr.model.Phi - lqr.model.Gamma @ lqr.K)
    bad = bad[np.abs(bad) >= 1]
    assert not res.stable and bad.size > 0
    assert _match(res.unstable_poles, bad) < 1e-9
    margins = loop_margins(lqr, vehicle)
    assert margins.closed_loop_stable is False
    rows = res.to_frame()
    assert int((~rows["stable"]).sum()) == bad.size


def test_lqr_system_is_the_controller_law(vehicle):
    """The static system gives −K X − K_ξ ξ (the LQR's own command), and clips when asked."""
    c = LQR(vehicle, ACT_LAG, dt=DT, preview=2.0)
    sys = lqr_system(c, speed=12.0)
    rng = np.random.default_rng(1)
    X = rng.normal(size=c.model.n_x) * 0.01
    _, K_xi = c.road_model(12.0)
    xi = rng.normal(size=K_xi.shape[1]) * 0.05
    u = np.asarray(sys.D) @ np.concatenate([X, xi])
    assert np.allclose(u, c.command(X, xi, 12.0), rtol=1e-12, atol=1e-9)
    sat = lqr_system(c, speed=12.0, saturate=True)
    big = np.concatenate([X, xi]) * 1e3
    y = sat.output(0.0, [], big)
    assert np.allclose(y, np.clip(np.asarray(sys.D) @ big, -10e3, 10e3))
    assert np.abs(y).max() == pytest.approx(10e3)


def test_broken_loop_refuses_unknown_command(vehicle):
    c = LQR(vehicle, ACT_IDEAL, dt=DT)
    with pytest.raises(tracksusp.errors.DesignError, match="u_cmd"):
        broken_loop(c, "u_cmd[3]", vehicle)


def test_roll_model_margins_are_left_right_symmetric(vehicle):
    """The M113 is left–right symmetric: in the roll model the loop broken at the left
    actuator of a station has the margins of the right one (different loops, mirrored)."""
    sk = Skyhook(vehicle, c_sky=20e3, dofs=("bounce", "pitch", "roll"))
    res = loop_margins(sk, vehicle)
    by = {m.input: m for m in res.margins}
    assert len(by) == 2 * len(sk.actuator.stations)
    for k in sk.actuator.stations:
        left, right = by[f"u_cmdL[{k}]"], by[f"u_cmdR[{k}]"]
        for f in ("gain_margin", "phase_margin_deg", "disk_margin", "peak_sensitivity"):
            a, b = getattr(left, f), getattr(right, f)
            assert a == pytest.approx(b, rel=1e-9) or (math.isinf(a) and math.isinf(b)), f
    # and a roll loop is not a pitch loop: the rolled loop differs from the 2-DOF one
    flat = loop_margins(Skyhook(vehicle, c_sky=20e3), vehicle)
    assert flat.margins[0].disk_margin != pytest.approx(by["u_cmdL[1]"].disk_margin, rel=1e-3)


def test_mpc_linear_region_is_its_first_move(vehicle, payload):
    """The MPC's unconstrained system is −K X: the first move of its QP (solved by the MPC)
    for a small state on a flat road, where no limit binds (Riccati terminal cost: the
    finite-horizon optimum is the infinite-horizon one). Its loop on the payload vehicle is
    eig(Φ' − Γ'K)."""
    mpc = MPC(vehicle, ACT_LAG, dt=DT, horizon=20)
    sys = controller_system(mpc)
    rng = np.random.default_rng(5)
    speed = 8.0
    rp = road_preview(
        mpc.model.corner_x, speed, DT, mpc.preview, np.zeros(mpc.model.n_w, dtype=int)
    )
    n_xi = rp.n_xi
    for _ in range(3):
        X = rng.normal(size=mpc.model.n_x) * np.r_[2e-3, 2e-3, 1e-2, 1e-2, np.full(5, 100.0)]
        U, _ = mpc.plan(X, np.zeros(n_xi), speed)
        u = np.asarray(sys.D) @ X
        assert np.abs(U[0] - u).max() <= 1e-6 * np.abs(u).max()
    m = design_model(payload, ACT_LAG, DT)
    res = closed_loop_stability(mpc, payload)
    assert _match(res.poles, np.linalg.eigvals(m.Phi - m.Gamma @ mpc.K)) < 1e-9
