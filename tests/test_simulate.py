"""Time simulation: both models against closed forms, each other, energy and the paper.

Physics checks: the linear model's steady state against the frequency response
(C(jqI − A)⁻¹B + D, an independent route), the nonlinear model against the linear one at small
amplitude (large-angle terms below 1e-6), the paper's free and forced pitch solutions for a
layout where they are exact, energy conservation of undamped free runs and the damper's
dissipation, lift-off / bump-stop behaviour on a big bump, the asymmetric damper's mean
"jacking" force, symmetry of the roll model, and the controller plumbing (lag, limit,
measurements, a controller that emulates the passive damper).
"""

from __future__ import annotations

import ast
import dataclasses
import hashlib
import importlib
import importlib.util
import inspect
import math
import os
import pydoc
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import scipy.linalg
from conftest import symmetric_vehicle
from scipy.interpolate import PchipInterpolator

import tracksusp
import tracksusp.geometry
import tracksusp.road.hermite
import tracksusp.sim
import tracksusp.sim.characteristics
import tracksusp.sim.jit
import tracksusp.sim.plant
import tracksusp.sim.rk4 as sim_rk4
from tracksusp import analytic, simulate
from tracksusp.controller import ActuatorSpec, Controller, Passive
from tracksusp.design import load_design
from tracksusp.errors import DesignError, NumericalError
from tracksusp.linear import linear_model
from tracksusp.lti import hull_matrices, hull_model
from tracksusp.paper.figures import (
    free_decay_data,
    linear_characteristics,
    real_characteristics_effect,
    steady_state,
    symmetric_dampers,
)
from tracksusp.road import HalfRound, Iso8608Road, Profile, SineRoad, TwoTrackRoad
from tracksusp.sim import ClosedLoop, build_plant, closed_loop
from tracksusp.vehicle import GRAVITY, Damper, with_damper, with_dampers_on

DEG = math.pi / 180


@pytest.fixture(autouse=True)
def _vm(monkeypatch):
    """Run in the CasADi VM (no compile step); one test below checks the compiled path."""
    monkeypatch.setenv("TRACKSUSP_JIT", "0")


@pytest.fixture(scope="module")
def sym():
    return symmetric_vehicle()


@pytest.fixture(scope="module")
def m113_sym(vehicle):
    return with_damper(vehicle, 15.85e3)


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


def _undamped(v):
    return dataclasses.replace(
        v, stations=tuple(dataclasses.replace(s, damper=None) for s in v.stations)
    )


# ---------------------------------------------------------------------------------------------
# linear model: exact discretisation
# ---------------------------------------------------------------------------------------------
def test_linear_steady_state_equals_frequency_response(vehicle):
    """After the transient, the simulated sine response is Im(H(jq)·U e^{jqt}) with
    H = C(jqI − A)⁻¹B + D and U the station phasors (h/2)e^{j2πx_i/a}, (jq)·(h/2)e^{j2πx_i/a}."""
    h, a, V = 0.05, 7.0, 9.0
    tr = simulate(vehicle, SineRoad(h, a), V, 20.0, "linear")
    sys = hull_model(vehicle)
    q = 2 * math.pi * V / a
    W = 0.5 * h * np.exp(1j * 2 * math.pi * vehicle.x / a)
    U = np.concatenate([W, 1j * q * W])
    A, B, C, D = (np.asarray(m) for m in (sys.A, sys.B, sys.C, sys.D))
    Y = (C @ np.linalg.solve(1j * q * np.eye(A.shape[0]) - A, B) + D) @ U
    keep = tr.t > 15.0
    for name in ("phi", "z", "acc_driver", "defl[1]", "force[4]"):
        k = list(sys.output_labels).index(name)
        want = np.imag(Y[k] * np.exp(1j * q * tr.t[keep]))
        assert _rel(tr[name][keep], want) < 1e-7, name


# ---------------------------------------------------------------------------------------------
# nonlinear vs linear at small amplitude
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "dofs,wheels",
    [
        (("bounce", "pitch"), "rigid"),
        (("bounce", "pitch"), "unsprung"),
        (("bounce", "pitch", "roll"), "rigid"),
    ],
)
def test_small_amplitude_nonlinear_matches_linear(sym, dofs, wheels):
    """Symmetric layout (φ0 = 0), linear characteristics, symmetric dampers, exact angles.
    The largest nonlinear term at amplitude φ is the crew point's height z_c: its vertical
    acceleration gains −z_c·sin φ·φ̈, relative z_c·φ/x_c (4e-4 at φ = 1 mrad). At a 1 µm road
    amplitude (φ ~ 1 µrad) every term is below 1e-6 and both models agree to 1e-6 relative
    (independent integrators: exact discretisation vs RK4)."""
    if len(dofs) == 3:
        road = TwoTrackRoad.independent(SineRoad(2e-6, 6.0), SineRoad(2e-6, 6.0, phase=1.0))
    else:
        road = SineRoad(2e-6, 6.0)
    kw = dict(dofs=dofs, wheels=wheels)
    lin = simulate(sym, road, 8.0, 6.0, "linear", **kw)
    # unsprung: RK4 at the default 0.5 ms leaves ~1e-6 of the 16 Hz wheel hop in z_acc
    step = 2.5e-4 if wheels == "unsprung" else None
    nl = simulate(sym, road, 8.0, 6.0, "nonlinear", step=step, **kw)
    names = ["z", "phi", "z_acc", "acc_driver"] + list(lin.names_like("defl"))[:3]
    names += list(lin.names_like("force"))[:2]
    if len(dofs) == 3:
        names += ["psi", "psi_acc"]
    for name in names:
        assert _rel(nl[name], lin[name]) < 1e-6, name


def test_plants_of_equal_structure_share_code_and_others_do_not(vehicle, monkeypatch):
    """The RK4/output functions are cached per plant *structure* (in-process, and compiled on
    disk under the same key), every number being a run-time parameter. Regression: until
    4318c56 the structure did not say which stations carry a damper, so a plant built after
    one with fewer dampers ran that plant's code (its missing damper terms) and a run's result
    depended on which test had built a plant first in the process -- the intermittent
    small-amplitude and big-bump failures. Whatever the build order, each run must be
    bit-identical to the same run from an empty cache."""
    table = Damper(11.9e3, 19.8e3, (-1.0, -0.1, 0.0, 0.1, 1.0), (-8e3, -1.5e3, 0.0, 2.5e3, 12e3))
    variants = {
        "dampers 1, 2, 5": vehicle,
        "dampers everywhere": with_dampers_on(vehicle, range(1, 6)),
        "damper tables at 1, 2, 5": dataclasses.replace(
            vehicle,
            stations=tuple(
                dataclasses.replace(s, damper=table if s.damper else None) for s in vehicle.stations
            ),
        ),
    }
    road = SineRoad(0.05, 6.0)

    def run(v):
        return simulate(v, road, 8.0, 1.0, "nonlinear").stack("force_total")

    fresh = {}
    for name, v in variants.items():
        monkeypatch.setattr(sim_rk4, "_CACHE", {})
        fresh[name] = run(v)
    monkeypatch.setattr(sim_rk4, "_CACHE", {})
    for name in [*variants, *reversed(variants)]:
        np.testing.assert_array_equal(run(variants[name]), fresh[name], err_msg=name)
    # ... and the layouts really differ (the check above is not comparing equal runs)
    assert _rel(fresh["dampers everywhere"], fresh["dampers 1, 2, 5"]) > 1e-3


def test_small_amplitude_random_road_with_small_angle_kinematics(m113_sym):
    """The asymmetric M113 (φ0 ≠ 0) with the small-angle kinematics: same agreement on a
    random road."""
    road = 0.02 * Iso8608Road("C", 200, seed=5)
    lin = simulate(m113_sym, road, 10.0, 15.0, "linear")
    nl = simulate(m113_sym, road, 10.0, 15.0, "nonlinear", geometry="linear")
    for name in ("z", "phi", "acc_driver", "defl[1]", "force[5]", "z_acc"):
        assert _rel(nl[name], lin[name]) < 1e-6, name


def test_compiled_code_equals_vm(monkeypatch, vehicle):
    """The C code compiled from the CasADi functions gives the VM's numbers."""
    road = Iso8608Road("C", 150, seed=2)
    vm = simulate(vehicle, road, 12.0, 5.0, "nonlinear")
    monkeypatch.setenv("TRACKSUSP_JIT", "1")
    cc = simulate(vehicle, road, 12.0, 5.0, "nonlinear")
    if not cc.meta["compiled"]:
        pytest.skip(f"no compiled code: {cc.meta['jit_fallback_reason']}")
    assert vm.meta["compiled"] is False
    for name in ("phi", "z", "acc_driver", "force_total[2]"):
        np.testing.assert_allclose(cc[name], vm[name], rtol=1e-10, atol=1e-12)


# ---------------------------------------------------------------------------------------------
# the paper's closed forms (exact for a symmetric layout)
# ---------------------------------------------------------------------------------------------
def test_free_decay_matches_paper_for_symmetric_layout(sym):
    """Fig. 7 physics: with Σ C x = Σ μ x = 0 pitch decouples from bounce and the paper's
    damped free solution is exact; the nonlinear model agrees with small-angle kinematics
    and no lift-off; exact angles move it by O(φ0²)."""
    phi0 = 3 * DEG
    t_end = 4.0
    lin = simulate(sym, None, 1.0, t_end, "linear", phi0=phi0)
    ref = analytic.free_pitch_response(sym, lin.t, phi0)
    assert _rel(lin["pitch"], ref) < 1e-8
    assert np.max(np.abs(lin["bounce"])) < 1e-12
    nl = simulate(sym, None, 1.0, t_end, "nonlinear", phi0=phi0, geometry="linear", lift_off=False)
    assert _rel(nl["pitch"], ref) < 1e-6
    exact = simulate(sym, None, 1.0, t_end, "nonlinear", phi0=phi0, lift_off=False)
    assert 1e-5 < _rel(exact["pitch"], ref) < 2 * phi0**2
    # 3° nose up lifts the front wheels of the rigid model: 1.33 m · sin 3° > 58 mm static
    lifted = simulate(sym, None, 1.0, t_end, "nonlinear", phi0=phi0)
    assert lifted["lift_off[1]"][0] == 1.0
    assert np.all(lifted.stack("force_total") >= 0.0)


def test_forced_response_matches_paper_for_symmetric_layout(sym):
    """Fig. 10 physics: the paper's forced solution (E, D, M, N, C1, C2) is the exact pitch
    response from rest of the symmetric layout on the sine road, transient included."""
    V, a, h = 6.0, 8.0, 0.1
    lin = simulate(sym, SineRoad(h, a), V, 8.0, "linear")
    ref = analytic.forced_pitch_response(sym, lin.t, V, a, h)
    assert _rel(lin["pitch"], ref) < 1e-8


def test_fig7_data_the_coupled_m113_against_the_paper(vehicle):
    """Fig. 7 data for the real (asymmetric) M113. The linear curve is the exact free response
    e^{At}x0 of the coupled model. Against the paper's decoupled solution it differs, to
    first order, by (a) the drift of the coupled pitch eigenvalue from the paper's −n ± jω_d,
    |Δn| + |Δω_d| times t·e^{−nt} ≤ 1/(n e), and (b) the bounce mode's pitch component excited
    by φ0 (modal decomposition of x0): the sum is the tolerance (measured 0.74 % against a
    bound of 2.1 %). The nonlinear curve is the nonlinear run, in which 3° nose up lifts the
    front wheels (1.31 m · sin 3° = 68 mm > 58 mm static deflection)."""
    data = free_decay_data(duration=2.0)
    phi0 = 3 * DEG
    assert data.analytic[0] == pytest.approx(phi0)
    A = np.asarray(hull_model(vehicle).A)
    x0 = np.array([0.0, phi0, 0.0, 0.0])
    k = np.arange(0, data.t.size, 50)
    exact = np.array([(scipy.linalg.expm(A * data.t[i]) @ x0)[1] for i in k])
    np.testing.assert_allclose(data.simulated["linear"][k], exact, rtol=0, atol=1e-10 * phi0)
    lam, vec = np.linalg.eig(A)
    c = np.linalg.solve(vec, x0)
    w_phi = analytic.pitch_natural_frequency(vehicle)
    n, wd = analytic.pitch_damping_rate(vehicle), analytic.pitch_damped_frequency(vehicle)
    is_pitch = np.abs(np.abs(lam) - w_phi) < 0.5 * w_phi
    assert is_pitch.sum() == 2
    p = lam[is_pitch][0]
    drift = (abs(-p.real - n) + abs(abs(p.imag) - wd)) / (n * math.e)
    bounce_part = np.sum(np.abs(c[~is_pitch] * vec[1, ~is_pitch])) / phi0
    assert 0.0 < _rel(data.simulated["linear"], data.analytic) < drift + bounce_part
    nl = simulate(vehicle, None, 1.0, 2.0, "nonlinear", phi0=phi0)
    np.testing.assert_array_equal(data.simulated["nonlinear"], nl["pitch"])
    assert nl["pitch"][0] == pytest.approx(phi0)
    assert nl["lift_off[1]"][0] == 1.0 and nl["lift_off[5]"][0] == 0.0
    assert np.all(nl.stack("force_total") >= 0.0)


def test_fig12_variants_collapse_for_linear_symmetric_characteristics(sym):
    """For a symmetric layout with linear, symmetric characteristics and a road small enough
    to stay in contact, every Fig. 12 variant is the paper's solution (ratio 1, no offset)."""
    (eff,) = real_characteristics_effect(sym, speeds_kmh=(20.0,), height=0.01, duration=8.0)
    for label, row in eff.rows.items():
        assert row["amplitude_ratio"] == pytest.approx(1.0, abs=2e-5), label
        assert abs(row["mean_offset_deg"]) < 1e-6, label
        assert row["liftoff_fraction"] == 0.0


def test_fig12_real_characteristics_move_the_response():
    """m113_real on the 0.1 m sine road: below resonance the characteristics move the steady
    amplitude by well under 5 %, the asymmetric damper adds a mean offset; at resonance
    the wheels lift off and the amplitude drops (by 0.6 % with hanging wheels, the light-wheel
    limit; the former clipped-force law, whose road kept driving the lifted damper, gave more)."""
    low, res = real_characteristics_effect(speeds_kmh=(15.0, 30.0), duration=10.0)
    for row in low.rows.values():
        assert abs(row["amplitude_ratio"] - 1.0) < 0.05
    assert abs(low.rows["asymmetric damper"]["mean_offset_deg"]) > 10 * abs(
        low.rows["nonlinear, linear characteristics"]["mean_offset_deg"]
    )
    assert res.rows["real characteristics"]["liftoff_fraction"] > 0.01
    assert res.rows["real characteristics"]["amplitude_ratio"] < 0.997


# ---------------------------------------------------------------------------------------------
# energy
# ---------------------------------------------------------------------------------------------
def _energy(tr, v, plant_static, spring_energy):
    """T + m g z + Σ 2·U_spring(s) of the rigid-wheel 2-DOF hull from the trajectory."""
    z = plant_static["z0"] + tr["z"]
    T = 0.5 * v.sprung_mass * tr["z_dot"] ** 2 + 0.5 * v.pitch_inertia * tr["phi_dot"] ** 2
    U = v.sprung_mass * GRAVITY * z
    comp = tr.meta["static"]["compression"]
    for i in range(1, v.n_stations + 1):
        s = comp[f"compression[{i}]"] - tr[f"defl[{i}]"]
        U = U + 2 * spring_energy(i - 1, s)
    return T + U, T


@pytest.mark.parametrize("design", ["m113", "m113_real"])
def test_undamped_free_run_conserves_energy(design):
    """No dampers, no lift-off, exact angles: T + m_s g z + Σ 2∫F ds is constant (the paper's
    T with the exact kinematics is conservative); spring energy ½Cs² or the integral of the
    scipy PCHIP of the table."""
    v = _undamped(load_design(design).vehicle)
    tr = simulate(v, None, 1.0, 3.0, "nonlinear", phi0=2 * DEG, z0=0.01, lift_off=False)
    st0 = tr.meta["static"]
    if v.stations[0].spring_deflection is None:

        def spring_energy(k, s):
            return 0.5 * v.stations[k].stiffness * s**2
    else:
        anti = PchipInterpolator(v.stations[0].spring_deflection, v.stations[0].spring_force)
        anti = anti.antiderivative()

        def spring_energy(k, s):
            assert np.all((s > -0.06) & (s < 0.24))  # inside the table
            return anti(s) - anti(0.0)

    E, T = _energy(tr, v, st0, spring_energy)
    assert np.ptp(E) < 1e-8 * np.max(T)
    assert np.max(T) > 100.0  # it really moves


def test_damper_dissipation_balances_energy_loss(vehicle):
    """With the asymmetric dampers: E(0) − E(t) = ∫ Σ 2·F_d·ṡ dt (ṡ = −ḋ the compression rate),
    and the dissipated power is never negative."""
    tr = simulate(vehicle, None, 1.0, 3.0, "nonlinear", phi0=1.5 * DEG, lift_off=False)
    E, _ = _energy(tr, vehicle, tr.meta["static"], lambda k, s: 0.5 * 133e3 * s**2)
    P = sum(2 * tr[f"damper_force[{i}]"] * -tr[f"defl_dot[{i}]"] for i in (1, 2, 5))
    assert np.all(P >= -1e-9)
    dissipated = np.concatenate([[0.0], np.cumsum(0.5 * (P[1:] + P[:-1]) * np.diff(tr.t))])
    loss = E[0] - E
    assert np.max(np.abs(loss - dissipated)) < 1e-4 * loss[-1]


# ---------------------------------------------------------------------------------------------
# lift-off and stops on a big bump
# ---------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def big_bump():
    return HalfRound(0.25, 5.0, wheel_radius=0.305)


def test_big_bump_rigid_lift_off_and_stops(vehicle, big_bump):
    """At 30 km/h over a 0.25 m bump: wheels leave the ground (flagged, station load exactly 0,
    never negative), the bump stops engage exactly beyond the jounce travel, and during the
    first stop contact the stop (an extra upward force) limits the compression compared with
    the same run without stops (identical until the contact)."""
    tr = simulate(vehicle, big_bump, 30 / 3.6, 4.0, "nonlinear")
    free = simulate(vehicle, big_bump, 30 / 3.6, 4.0, "nonlinear", bump_stops=False)
    lin = simulate(vehicle, big_bump, 30 / 3.6, 4.0, "linear")
    F = tr.stack("force_total")
    lifted = tr.stack("lift_off") > 0.5
    assert lifted.any()
    assert np.all(F >= 0.0)
    np.testing.assert_array_equal(F[lifted], 0.0)
    assert lin.stack("force_total").min() < 0  # the linear model would pull the hull down
    d = tr.stack("defl")
    jt = vehicle.stations[0].jounce_travel
    beyond = d < -jt
    assert beyond.any()
    stop = tr.stack("stop_force")
    assert np.all(stop[beyond] > 0) and np.all(stop[~beyond & (d < 0)] == 0)
    np.testing.assert_array_equal(tr.stack("bump_stop")[beyond], 1.0)
    df = free.stack("defl")
    k1, c = np.argwhere(beyond)[0]
    np.testing.assert_allclose(df[:k1], d[:k1], atol=1e-12)  # the stop engages in step k1
    k2 = k1 + int(np.argmax(df[k1:, c] > -jt))  # end of the stop-free excursion
    assert d[k1:k2, c].min() > df[k1:k2, c].min() + 0.005


def test_big_bump_unsprung_contact_one_sided(vehicle, big_bump):
    tr = simulate(vehicle, big_bump, 30 / 3.6, 3.0, "nonlinear", wheels="unsprung")
    N = tr.stack("contact_total")
    assert np.all(N >= 0.0)
    lifted = tr.stack("lift_off") > 0.5
    assert lifted.any()
    np.testing.assert_array_equal(N[lifted], 0.0)


# ---------------------------------------------------------------------------------------------
# asymmetric damper: jacking
# ---------------------------------------------------------------------------------------------
def test_asymmetric_damper_mean_force_and_offset(vehicle):
    """A stiffer rebound stroke gives a mean damper force (μ1 − μ2)·|ṡ|_peak/π < 0 per station
    (sinusoidal ṡ) and the hull settles below static by K⁻¹·Σ Gᵀ 2F̄ (the time-averaged
    equations of motion with linear springs)."""
    tr = simulate(vehicle, SineRoad(0.03, 8.0), 5.0, 14.0, "nonlinear", geometry="linear")
    q = 2 * math.pi * 5.0 / 8.0
    Fbar = np.zeros(5)
    for i in (1, 2, 5):
        sdot = -tr[f"defl_dot[{i}]"]
        amp = steady_state(tr.t, sdot, q, periods=4).amplitude
        Fbar[i - 1] = steady_state(tr.t, tr[f"damper_force[{i}]"], q, periods=4).mean
        assert Fbar[i - 1] == pytest.approx((11.9e3 - 19.8e3) * amp / math.pi, rel=0.01)
    hm = hull_matrices(vehicle)
    q_bar = np.linalg.solve(hm.K, hm.geometry.G.T @ (2 * Fbar))
    z_mean = steady_state(tr.t, tr["z"], q, periods=4).mean
    phi_mean = steady_state(tr.t, tr["phi"], q, periods=4).mean
    assert z_mean < 0
    assert z_mean == pytest.approx(q_bar[0], rel=0.02)
    assert phi_mean == pytest.approx(q_bar[1], rel=0.05, abs=1e-6)
    sym_run = simulate(
        symmetric_dampers(vehicle), SineRoad(0.03, 8.0), 5.0, 14.0, "nonlinear", geometry="linear"
    )
    assert abs(steady_state(sym_run.t, sym_run["z"], q).mean) < 0.01 * abs(z_mean)


# ---------------------------------------------------------------------------------------------
# roll
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_roll_symmetry(m113_sym, model):
    """Same profile on both tracks: no roll, and bounce/pitch equal the 2-DOF model's.
    Mirrored tracks: no bounce or pitch (small-angle kinematics, symmetric dampers: an
    asymmetric damper in compression on one side and rebound on the other would push), only
    roll."""
    vehicle = m113_sym
    road = SineRoad(0.04, 6.0)
    kw = {"geometry": "linear"} if model == "nonlinear" else {}
    two = simulate(vehicle, road, 7.0, 4.0, model, **kw)
    same = simulate(
        vehicle, TwoTrackRoad.same(road), 7.0, 4.0, model, dofs=("bounce", "pitch", "roll"), **kw
    )
    assert np.max(np.abs(same["roll"])) < 1e-12
    np.testing.assert_allclose(
        same["pitch"], two["pitch"], atol=1e-12 * np.max(np.abs(two["pitch"]))
    )
    anti = simulate(
        vehicle,
        TwoTrackRoad.independent(road, -1.0 * road),
        7.0,
        4.0,
        model,
        dofs=("bounce", "pitch", "roll"),
        **kw,
    )
    assert np.max(np.abs(anti["roll"])) > 1e-3
    assert np.max(np.abs(anti["pitch"])) < 1e-10 and np.max(np.abs(anti["bounce"])) < 1e-10


# ---------------------------------------------------------------------------------------------
# controllers
# ---------------------------------------------------------------------------------------------
class ConstantForce(Controller):
    name = "constant"

    def __init__(
        self, force, limit=1e4, bandwidth_hz=float("inf"), dt=0.01, stations=(1, 2, 3, 4, 5)
    ):
        self.F = force
        self.dt = dt
        self.actuator = ActuatorSpec(tuple(stations), limit, bandwidth_hz)
        self.calls = 0

    def reset(self):
        self.calls = 0

    def force(self, m):
        self.calls += 1
        return np.full(len(self.actuator.stations), self.F)

    def stats(self):
        return {"calls": self.calls}


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_actuator_lag_limit_and_static_shift(sym, model):
    """A held command F through a first-order lag: u(t) = F(1 − e^{−t/τ}); the hull settles at
    K⁻¹·Gᵀ·2F (each actuator pushes hull up, wheel down, both sides). A command above the
    limit is cut to the limit."""
    kw = {"geometry": "linear"} if model == "nonlinear" else {}
    c = ConstantForce(3000.0, bandwidth_hz=2.0)
    tr = simulate(sym, None, 1.0, 8.0, model, c, **kw)
    tau = 1 / (2 * math.pi * 2.0)
    np.testing.assert_allclose(tr["u[2]"], 3000.0 * (1 - np.exp(-tr.t / tau)), atol=1e-6)
    np.testing.assert_allclose(tr["u_cmd[2]"], 3000.0)
    assert tr.meta["controller_stats"] == {"calls": 800}
    hm = hull_matrices(sym)
    q_ss = np.linalg.solve(hm.K, hm.geometry.G.T @ np.full(5, 2 * 3000.0))
    # after 8 s the slowest transient (bounce, Σ2μ/2m_s ≈ 8 1/s) is down by e^-60: the hull
    # sits at the static shift to rounding
    assert tr["z"][-1] == pytest.approx(q_ss[0], rel=1e-9)
    assert abs(tr["phi"][-1]) < 1e-9 * abs(q_ss[0])  # symmetric layout: no pitch
    big = simulate(sym, None, 1.0, 0.1, model, ConstantForce(5e4, limit=2e3), **kw)
    np.testing.assert_allclose(big["u_cmd[1]"], 2e3)
    assert big.meta["controller_saturated_calls"] == big.meta["controller_calls"] == 10


class Recorder(Controller):
    """Records the measurements; commands nothing."""

    name = "recorder"

    def __init__(self, dofs=("bounce", "pitch"), wheels="rigid", dt=0.05):
        self.dt, self.dofs, self.wheels = dt, dofs, wheels
        self.actuator = ActuatorSpec((1, 5), 1e3)
        self.log = []

    def reset(self):
        self.log = []

    def force(self, m):
        w_ahead, _ = m.preview(np.array([0.0, 0.1]))
        self.log.append((m, w_ahead))
        return np.zeros(len(m.force))


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_measurement_is_the_plant_state(vehicle, model):
    """Measurement.x is the state deviation in the controller model's order, w/defl are the
    trajectory's, and the preview shows the road ahead: the road under a station at t + τ."""
    rec = Recorder()
    road = SineRoad(0.05, 5.0)
    tr = simulate(vehicle, road, 10.0, 1.0, model, rec)
    assert len(rec.log) == 20
    for m, w_ahead in rec.log[1:]:
        k = int(round(m.t / 1e-3))
        np.testing.assert_allclose(
            m.x, [tr[n][k] for n in ("z", "phi", "z_dot", "phi_dot")], atol=1e-12
        )
        np.testing.assert_allclose(m.w, [tr[f"w[{i}]"][k] for i in range(1, 6)], atol=1e-12)
        np.testing.assert_allclose(m.defl, [tr[f"defl[{i}]"][k] for i in range(1, 6)], atol=1e-12)
        np.testing.assert_allclose(w_ahead[0], m.w, atol=1e-12)
        k2 = k + 100
        if k2 < len(tr):
            np.testing.assert_allclose(
                w_ahead[1], [tr[f"w[{i}]"][k2] for i in range(1, 6)], atol=1e-9
            )


def test_measurement_for_a_richer_controller_model(vehicle):
    """A controller designed on the roll + unsprung model driving the rigid 2-DOF plant sees
    roll 0 and wheels following the road (y = w)."""
    rec = Recorder(dofs=("bounce", "pitch", "roll"), wheels="unsprung")
    tr = simulate(
        vehicle,
        SineRoad(0.05, 5.0),
        10.0,
        0.5,
        "nonlinear",
        rec,
        dofs=("bounce", "pitch"),
        wheels="rigid",
    )
    states = list(hull_model(vehicle, rec.dofs, rec.wheels, actuators=(1, 5)).state_labels)
    m, _ = rec.log[5]
    k = int(round(m.t / 1e-3))
    x = dict(zip(states, m.x, strict=True))
    assert x["psi"] == 0.0 and x["psi_dot"] == 0.0
    assert x["yL[3]"] == pytest.approx(tr["w[3]"][k]) and x["yR[3]"] == pytest.approx(tr["w[3]"][k])
    assert x["yL_dot[2]"] == pytest.approx(tr["wdot[2]"][k])
    assert len(m.w) == 10 and len(m.force) == 4


class DamperEmulator(Controller):
    """Force −μ·ḋ at the damper stations (sign check of the actuator convention)."""

    name = "emulator"

    def __init__(self, mu):
        self.mu, self.dt = mu, 0.001
        self.actuator = ActuatorSpec((1, 2, 5), 1e6, replaces_damper=True)

    def force(self, m):
        return -self.mu * m.defl_dot[[0, 1, 4]]


def test_controller_emulating_the_damper_reproduces_the_passive_run(m113_sym):
    road = Iso8608Road("C", 150, seed=4)
    passive = simulate(m113_sym, road, 12.0, 6.0, "linear")
    active = simulate(m113_sym, road, 12.0, 6.0, "linear", DamperEmulator(15.85e3))
    none = simulate(m113_sym, road, 12.0, 6.0, "linear", Passive())
    np.testing.assert_array_equal(none["pitch"], passive["pitch"])
    assert _rel(active["pitch"], passive["pitch"]) < 0.03  # held for 1 ms: a small lag only
    undamped = simulate(_undamped(m113_sym), road, 12.0, 6.0, "linear")
    assert _rel(undamped["pitch"], passive["pitch"]) > 10 * _rel(active["pitch"], passive["pitch"])


# ---------------------------------------------------------------------------------------------
# trajectory, export, bad input
# ---------------------------------------------------------------------------------------------
def test_trajectory_names_aliases_and_csv(vehicle, tmp_path):
    tr = simulate(vehicle, SineRoad(0.05, 8.0), 10.0, 0.5, "nonlinear")
    assert tr.t[0] == 0.0 and tr.t[-1] == pytest.approx(0.5) and len(tr) == 501
    np.testing.assert_array_equal(tr["pitch"], tr["phi"])
    np.testing.assert_array_equal(tr["bounce"], tr["z"])
    assert tr.stack("defl").shape == (501, 5)
    for n in ("acc_driver", "lift_off[3]", "bump_stop[1]", "force_total[5]", "contact[2]"):
        assert n in tr.signals
    assert tr.meta["model"] == "nonlinear" and tr.meta["speed"] == 10.0
    assert tr.meta["step"] == 1e-3
    path = tmp_path / "run.csv"
    tr.to_csv(path)
    df = pd.read_csv(path)
    assert list(df.columns) == ["t", *tr.signals]
    np.testing.assert_allclose(df["phi"], tr["phi"], rtol=1e-8, atol=1e-15)
    assert os.listdir(tmp_path) == ["run.csv"]
    with pytest.raises(KeyError):
        tr["nope"]


class _NanRoad(Profile):
    def _hs(self, x, want_h, want_s):
        h = np.where(x > 3.0, np.nan, 0.0)
        return h, np.zeros_like(x)


@pytest.mark.parametrize(
    "kwargs,field",
    [
        ({"speed": 0.0}, "speed"),
        ({"speed": -3.0}, "speed"),
        ({"speed": float("nan")}, "speed"),
        ({"duration": 0.0}, "duration"),
        ({"duration": 1.0005}, "duration"),
        ({"model": "ode"}, "model"),
        ({"road": Iso8608Road("C", 5, seed=1)}, "road"),
        ({"road": _NanRoad()}, "road"),
        ({"road": "sine"}, "road"),
        ({"model": "nonlinear", "step": 0.05, "dt": 0.05}, "step"),
        ({"model": "nonlinear", "step": 0.0003}, "step"),
        ({"initial": {"theta": 1.0}}, "initial"),
        ({"controller": ConstantForce(1.0, dt=0.0015)}, "controller.dt"),
    ],
)
def test_bad_input_names_the_argument(vehicle, kwargs, field):
    args = {"road": SineRoad(0.05, 8.0), "speed": 10.0, "duration": 1.0, "model": "linear"}
    args.update(kwargs)
    with pytest.raises(DesignError) as exc:
        simulate(vehicle, args.pop("road"), args.pop("speed"), args.pop("duration"), **args)
    assert exc.value.field == field


def test_integrator_failure_reports_the_time(vehicle):
    with pytest.raises(NumericalError) as exc:
        simulate(vehicle, None, 1.0, 1.0, "nonlinear", initial={"z_dot": -1e200})
    assert exc.value.time is not None and 0 < exc.value.time <= 1.0


def test_linear_characteristics_helpers():
    real = load_design("m113_real").vehicle
    lin = linear_characteristics(real)
    assert all(s.spring_deflection is None for s in lin.stations)
    sym_d = symmetric_dampers(real)
    assert all(
        s.damper is None or s.damper.compression == s.damper.rebound == 15.85e3
        for s in sym_d.stations
    )


def test_cli_simulate_json_and_errors(capsys, tmp_path):
    """The CLI prints the run's numbers as JSON, writes CSV/plot atomically and turns bad input
    into one line with exit code 2."""
    import json

    from tracksusp.cli import main

    csv = tmp_path / "run.csv"
    rc = main(
        [
            "simulate",
            "--road",
            "sine:h=0.02,a=8",
            "--speed-kmh",
            "20",
            "--duration",
            "2",
            "--model",
            "nonlinear",
            "--json",
            "--csv",
            str(csv),
        ]
    )
    assert rc == 0
    (data,) = json.loads(capsys.readouterr().out)["rows"]
    assert data["model"] == "nonlinear" and data["speed_kmh"] == pytest.approx(20.0)
    assert 0 < data["pitch_peak_deg"] < 2 and data["liftoff_fraction"] == 0.0
    assert pd.read_csv(csv).shape[0] == 2001
    assert main(["simulate", "--road", "iso:C,length=30", "--duration", "60"]) == 2
    assert "road shorter than the drive" in capsys.readouterr().err
    assert main(["simulate", "--road", "wobbly"]) == 2
    assert main(["simulate", "--speed-kmh", "0"]) == 2


# ---------------------------------------------------------------------------------------------
# the public API: a plain function, a one-step closed loop, one-way layering
# ---------------------------------------------------------------------------------------------
def test_simulate_is_a_plain_function_with_its_signature():
    """``tracksusp.simulate`` is the function (no callable module): its signature names its
    parameters and help() shows its docstring."""

    f = tracksusp.simulate
    assert inspect.isfunction(f) and f is tracksusp.sim.simulate
    params = inspect.signature(f).parameters
    assert list(params)[:6] == ["vehicle", "road", "speed", "duration", "model", "controller"]
    for name in ("dofs", "wheels", "dt", "step", "initial", "phi0", "start", "geometry", "block"):
        assert params[name].kind is inspect.Parameter.KEYWORD_ONLY, name
    assert params["model"].default == "linear" and params["dt"].default == 1e-3
    assert inspect.getdoc(f).startswith("Drive ``vehicle`` over ``road`` at constant ``speed``")
    text = pydoc.render_doc(f, renderer=pydoc.plaintext)
    assert text.startswith("Python Library Documentation: function simulate")
    assert "Drive ``vehicle`` over ``road``" in text and "Returns" in text
    assert importlib.util.find_spec("tracksusp.simulate") is None  # no module to shadow it


class StepOnly(Controller):
    """A controller written against the one-step API only (``step``, no ``force``)."""

    name = "step-only"

    def __init__(self, mu=15.85e3):
        self.mu, self.dt = mu, 0.005
        self.actuator = ActuatorSpec((1, 2, 5), 2e4, 20.0, replaces_damper=True)
        self.steps = 0

    def reset(self):
        self.steps = 0

    def step(self, m):
        self.steps += 1
        return -self.mu * m.defl_dot[[0, 1, 4]]


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
def test_closed_loop_make_step_is_the_simulate_loop(vehicle, model):
    """Driving the ClosedLoop from a user's own loop (do-mpc's make_step manner) gives the
    very trajectory simulate(controller=...) gives; step() and force() are one interface."""
    road = Iso8608Road("C", 150, seed=4)
    c = StepOnly()
    ref = simulate(vehicle, road, 12.0, 2.0, model, c)
    assert ref.meta["controller_calls"] == 400 and c.steps == 400
    loop = closed_loop(vehicle, road, 12.0, 2.0, model, controller=c)
    assert isinstance(loop, ClosedLoop) and loop.t == 0.0 and not loop.done
    y = loop.measurement
    n = 0
    while not loop.done:
        y = loop.make_step(c.step(y))
        n += 1
        assert loop.t == pytest.approx(n * c.dt)
    assert n == 400 and y.t == pytest.approx(2.0)
    traj = loop.trajectory()
    assert traj.signals == ref.signals
    for name in ("phi", "z_acc", "u[1]", "u_cmd[5]", "force_total[2]"):
        np.testing.assert_array_equal(traj[name], ref[name], err_msg=name)
    assert traj.meta["controller_calls"] == 400
    # force() of a step-only controller is its step()
    np.testing.assert_array_equal(c.force(y), c.step(y))
    with pytest.raises(DesignError):
        loop.make_step(np.zeros(3))  # the run is over


def test_closed_loop_checks_the_force_and_the_controller(vehicle):
    loop = closed_loop(vehicle, SineRoad(0.05, 8.0), 10.0, 1.0, controller=StepOnly())
    with pytest.raises(DesignError) as exc:
        loop.make_step(np.zeros(2))
    assert exc.value.field == "controller.force"
    with pytest.raises(NumericalError):
        loop.make_step([0.0, np.nan, 0.0])
    partial = loop.make_step([1e5, 0.0, 0.0])  # above the limit: clipped, counted
    assert partial.t == pytest.approx(0.005)
    tr = loop.trajectory()
    assert len(tr) == 6 and tr["u_cmd[1]"][0] == 2e4 and tr.meta["controller_saturated_calls"] == 1
    with pytest.raises(DesignError) as exc:
        closed_loop(vehicle, None, 10.0, 1.0, controller=Passive())
    assert exc.value.field == "controller"
    with pytest.raises(DesignError) as exc:
        closed_loop(vehicle, None, 10.0, 1.0, controller=StepOnly(), dtt=1e-3)
    assert exc.value.field == "dtt"


def test_a_controller_with_neither_force_nor_step_says_so(vehicle):
    class Empty(Controller):
        actuator = ActuatorSpec((1,), 1e3)

    with pytest.raises(NotImplementedError, match="neither force"):
        simulate(vehicle, None, 1.0, 0.1, "linear", Empty())


def _imports(path):
    """(module, is_top_level) for every import statement of a source file."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    top = {id(node) for node in tree.body}
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, id(node) in top) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module:
            out.append((node.module, id(node) in top))
    return out


def test_sim_layering():
    """sim/ never imports tracksusp.active (the controller interface sits below both), the
    interface depends on errors only, and no function-level import dodges a cycle (only the
    lazy pandas/matplotlib imports of the trajectory's export and plot)."""
    pkg = Path(tracksusp.__file__).parent
    lazy = {"pandas", "tracksusp.plots.time"}
    for path in sorted((pkg / "sim").glob("*.py")):
        for module, top in _imports(path):
            assert not module.startswith("tracksusp.active"), (path.name, module)
            assert top or module in lazy, (path.name, module)
    ours = {m for m, _ in _imports(pkg / "controller.py") if m.startswith("tracksusp")}
    assert ours == {"tracksusp.errors"}
    assert all(top for _, top in _imports(pkg / "controller.py"))


def test_compiled_code_key_hashes_the_moved_sources():
    """The compiled-library key covers the files that shape the generated C, at their new
    places (a moved file would otherwise silently drop out of the key)."""
    pkg = Path(tracksusp.__file__).resolve().parent
    files = {(pkg / f).resolve() for f in sim_rk4.SOURCES}
    for mod in (
        tracksusp.sim.plant,
        tracksusp.sim.characteristics,
        sim_rk4,
        tracksusp.sim.jit,
        tracksusp.geometry,
        importlib.import_module("tracksusp.road.hermite"),  # the module (its name is a function)
    ):
        assert Path(mod.__file__).resolve() in files, mod.__name__
    h = hashlib.sha256()
    for f in sim_rk4.SOURCES:
        h.update((pkg / f).read_bytes())
    assert sim_rk4._SOURCE_HASH == h.hexdigest()


def test_linear_runner_uses_the_one_linear_model(vehicle):
    """The linear run's static equilibrium (its absolute forces) is the LinearModel's, and the
    plant's Newton solve starts from it (linear springs, small angles: no iteration needed)."""
    st = linear_model(vehicle).static_equilibrium()
    tr = simulate(vehicle, None, 1.0, 0.01, "linear")
    np.testing.assert_array_equal(tr["force_total[3]"], np.full(len(tr), st.force[2]))
    assert tr.meta["static"]["z0"] == st.q[0]
    plant = build_plant(vehicle, geometry="linear")
    assert plant.static.iterations <= 1
    np.testing.assert_allclose(plant.static.q, st.q, rtol=1e-12)
