"""Wheel-ground contact: contact damping of unsprung wheels and the hanging-wheel limit of
rigid ones (issue 11, items 1 and 2), each against an independent computation."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import tracksusp
from tracksusp.design import bundled_designs, load_design, m113_design
from tracksusp.linear.model import linear_model
from tracksusp.linear.phasor import road_phasors
from tracksusp.ride.drive import ride_metrics
from tracksusp.road import Iso8608Road, SineRoad

DOFS = [("bounce", "pitch"), ("bounce", "pitch", "roll")]


def _min_damping_ratio(vehicle, dofs, wheels) -> tuple[float, float]:
    lam = np.linalg.eigvals(linear_model(vehicle, dofs, wheels).A)
    osc = lam[np.abs(lam) > 1e-9]
    zeta = -osc.real / np.abs(osc)
    i = int(np.argmin(zeta))
    return float(zeta[i]), float(abs(osc[i]) / (2 * np.pi))


def _without_contact_damping(v):
    return dataclasses.replace(
        v, stations=tuple(dataclasses.replace(s, contact_damping=0.0) for s in v.stations)
    )


# ---------------------------------------------------------------------------------------------
# contact damping: eigenvalue bound
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", bundled_designs())
@pytest.mark.parametrize("wheels", ["rigid", "unsprung"])
@pytest.mark.parametrize("dofs", DOFS)
def test_no_mode_of_a_bundled_design_below_five_percent_damping(name, wheels, dofs):
    """Every mode of every bundled design, rigid and unsprung wheels, with and without roll,
    has ζ = −Re λ/|λ| >= 0.05 (issue 11). Measured minimum: 0.077 (m113_chrono unsprung, 1.6 Hz);
    the M113 family's wheel hop has ζ ≈ 0.09 from c_t = 0.2·sqrt(k_t·m_w); the rigid-wheel
    M113 (the paper's design) has ζ >= 0.35 in every mode."""
    zeta, f = _min_damping_ratio(load_design(name).vehicle, dofs, wheels)
    assert zeta >= 0.05, f"{name}: ζ = {zeta:.4f} at {f:.2f} Hz"


def test_the_bound_fails_without_contact_damping(vehicle):
    """The same bound catches the undamped wheel hop of the M113's stations 3 and 4 (no
    damper) when the contact damping is removed: ζ ≈ 0 at ~16 Hz (the issue's finding)."""
    zeta, f = _min_damping_ratio(_without_contact_damping(vehicle), DOFS[0], "unsprung")
    assert zeta < 1e-6 and 15.0 < f < 17.0
    # with it, the wheel-hop ζ is close to the c/(2·sqrt((k_t + C)·m_w)) of one station
    s = vehicle.stations[2]
    zeta_hop = s.contact_damping / (
        2 * np.sqrt((s.contact_stiffness + s.stiffness) * s.unsprung_mass)
    )
    zeta2, _ = _min_damping_ratio(vehicle, DOFS[0], "unsprung")
    assert zeta2 == pytest.approx(zeta_hop, rel=0.05)


# ---------------------------------------------------------------------------------------------
# contact damping: frequency response against an independent second-order solve
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("wavelength", [3.0, 8.0, 20.0])
def test_unsprung_frequency_response_equals_second_order_solve(vehicle, wavelength):
    """Bounce–pitch, unsprung wheels with contact damping, written out by hand per side:

    m_s z̈ = Σ 2 [C_i e_i + μ_i ė_i],  J φ̈ = Σ 2 x_i [C_i e_i + μ_i ė_i],
    m_w ÿ_i = −C_i e_i − μ_i ė_i + k_t (w_i − y_i) + c_t (ẇ_i − ẏ_i),  e_i = y_i − z − x_i φ,

    with w_i = e^{j k x_i} e^{jωt}; solved as (−ω²M + jωD + K) p = f at each frequency. The
    contact force phasor is k_t (w − y) + c_t jω (w − y). Agreement to rounding (1e-9)."""
    v = vehicle
    x = v.x
    n = len(x)
    C = v.stiffness
    mu = v.damping
    mw = np.array([s.unsprung_mass for s in v.stations])
    kt = np.array([s.contact_stiffness for s in v.stations])
    ct = np.array([s.contact_damping for s in v.stations])
    assert np.all(ct > 0)
    speeds = np.linspace(2.0, 25.0, 12)
    k = 2 * np.pi / wavelength
    H = road_phasors(
        v,
        ["z", "phi", "y[3]", "contact[3]", "contact[1]"],
        speeds,
        wavelength,
        {"wheels": "unsprung"},
    )
    for j, V in enumerate(speeds):
        om = k * V
        jw = 1j * om
        # unknowns p = (z, φ, y_1..y_n); residual rows as the equations above
        A = np.zeros((n + 2, n + 2), dtype=complex)
        f = np.zeros(n + 2, dtype=complex)
        w = np.exp(1j * k * x)
        for i in range(n):
            g = C[i] + jw * mu[i]  # force per unit e_i
            e = np.zeros(n + 2, dtype=complex)
            e[0], e[1], e[2 + i] = -1.0, -x[i], 1.0
            A[0] += 2 * g * e
            A[1] += 2 * x[i] * g * e
            A[2 + i] += -g * e
            A[2 + i, 2 + i] += -(kt[i] + jw * ct[i])
            f[2 + i] = -(kt[i] + jw * ct[i]) * w[i]
        A[0, 0] += om**2 * v.sprung_mass
        A[1, 1] += om**2 * v.pitch_inertia
        for i in range(n):
            A[2 + i, 2 + i] += om**2 * mw[i]
        p = np.linalg.solve(A, f)
        contact = (kt + jw * ct) * (w - p[2:])
        for name, ref in (
            ("z", p[0]),
            ("phi", p[1]),
            ("y[3]", p[4]),
            ("contact[3]", contact[2]),
            ("contact[1]", contact[0]),
        ):
            got = H[name][j]
            assert abs(got - ref) <= 1e-9 * abs(ref) + 1e-15, (name, V, got, ref)


# ---------------------------------------------------------------------------------------------
# contact damping: the nonlinear unsprung drive is no longer chaotic
# ---------------------------------------------------------------------------------------------
def test_unsprung_drive_ride_metrics_insensitive_to_initial_pitch(vehicle):
    """60 s, nonlinear unsprung model, ISO 8608 class C at 40 km/h: a 1e-7 rad change of the
    initial pitch moves the pitch r.m.s. and the driver's absorbed power by < 0.5 % (issue 11).
    Measured with the design's contact damping: 1.6e-8 and 1.3e-9; without it (c_t = 0) the
    same change moved them by 14 % and 53 % (chaotic wheel hop at the undamped stations)."""
    road = Iso8608Road("C", length=720.0, seed=1)
    out = []
    for phi0 in (0.0, 1e-7):
        tr = tracksusp.simulate(
            vehicle, road, 40 / 3.6, 60.0, "nonlinear", wheels="unsprung", phi0=phi0
        )
        m = ride_metrics(tr, vehicle, settle=1.0)
        out.append((m["pitch_rms"], m["absorbed_power_driver"]))
    for a, b in zip(*out, strict=True):
        assert abs(b / a - 1.0) < 5e-3


# ---------------------------------------------------------------------------------------------
# hanging-wheel limit of rigid wheels
# ---------------------------------------------------------------------------------------------
def _light(v, m, kt=1e8):
    """Unsprung wheels of mass m on stiff, critically damped contact (c = 2·sqrt(k_t·m))."""
    c = 2 * np.sqrt(kt * m)
    return dataclasses.replace(
        v,
        stations=tuple(
            dataclasses.replace(s, unsprung_mass=m, contact_stiffness=kt, contact_damping=c)
            for s in v.stations
        ),
    )


def _pitch(tr, settle):
    p = tr["pitch"][tr.t >= settle]
    return np.array([np.sqrt(np.mean(p**2)), np.max(np.abs(p))])


def _resonance_speed(v, wavelength):
    sp = np.linspace(3.0, 15.0, 601)
    return float(sp[np.argmax(np.abs(road_phasors(v, ["pitch"], sp, wavelength)["pitch"]))])


@pytest.mark.parametrize("case", ["sine", "bump"])
def test_hanging_wheel_is_the_light_wheel_limit(vehicle, case):
    """Rigid wheels with the hanging-wheel law against an independent model of the limit: the
    unsprung plant with wheels of 4, 2, 1 kg on stiff (1e8 N/m), critically damped contact.

    On the paper's sine road (h = 0.1 m, a = 8 m) at the pitch resonance speed and over the
    design's bump at 20 km/h, pitch r.m.s. and peak. Tolerance: the light-wheel results
    converge linearly in the mass (successive differences halve, checked), so the 1 kg run
    is within one difference (< 0.1 %) of the massless limit; with the contact compliance
    C/k_t = 0.13 %, the touchdown ramp (HANG_RAMP, ~1 ms) and the rigid run's RK4 error at
    its default 1 ms step (1e-4 on the bump, step-converged), the hanging-wheel law lands well
    within the issue's 1 % (measured: sine 0.18 % r.m.s., 0.16 % peak; bump 0.05 %, 0.15 %).
    The former clipped-force law misses by more than 3 % on both roads (measured: sine r.m.s.
    4.6 %, bump peak 12.5 %), so the tolerance discriminates."""
    v = vehicle
    if case == "sine":
        road, V, T, settle, step = SineRoad(0.1, 8.0), _resonance_speed(v, 8.0), 12.0, 4.0, None
    else:
        road, V, T, settle, step = m113_design().roads["bump"].road, 20 / 3.6, 8.0, 0.0, None
    light = {
        m: _pitch(
            tracksusp.simulate(_light(v, m), road, V, T, "nonlinear", wheels="unsprung", step=5e-5),
            settle,
        )
        for m in (4.0, 2.0, 1.0)
    }
    d1 = light[2.0] - light[4.0]
    d2 = light[1.0] - light[2.0]
    assert np.all(np.abs(d2) < 0.7 * np.abs(d1) + 1e-6 * light[1.0])  # converging in m
    limit = light[1.0] + d2  # one more halving (linear convergence)
    assert np.all(np.abs(d2) / limit < 1e-3)
    new = _pitch(tracksusp.simulate(v, road, V, T, "nonlinear", step=step), settle)
    old = _pitch(tracksusp.simulate(v, road, V, T, "nonlinear", step=step, lift_off="clip"), settle)
    assert np.all(np.abs(new / limit - 1) < 0.01), new / limit - 1
    assert np.max(np.abs(old / limit - 1)) > 0.03, old / limit - 1


def test_hanging_wheel_carries_no_force_and_relaxes_through_its_damper(vehicle):
    """While a rigid wheel hangs its station force is exactly 0 and its spring compression
    follows C·s + μ2·ṡ = 0 (rebound, linear spring, stops not reached): s decays as
    e^{−C t/μ2} between the samples of one hanging interval (checked against the closed form
    over 20 ms, RK4 at 1 ms: relative error ~(h·C/μ2)^4/120 ≈ 1e-9)."""
    road = SineRoad(0.1, 8.0)
    tr = tracksusp.simulate(vehicle, road, _resonance_speed(vehicle, 8.0), 8.0, "nonlinear")
    lifted = tr["lift_off[1]"] > 0
    assert lifted.any()
    assert np.all(tr["force_total[1]"][lifted] == 0.0)
    st = vehicle.stations[0]
    i0 = int(np.argmax(lifted[1000:])) + 1000
    n = 20
    if not np.all(lifted[i0 + 2 : i0 + 2 + n]):
        pytest.skip("hanging interval shorter than 20 ms")
    s = tr["s_spring[1]"][i0 + 2 : i0 + 2 + n]
    t = tr.t[i0 + 2 : i0 + 2 + n] - tr.t[i0 + 2]
    rate = st.stiffness / st.damper.rebound
    np.testing.assert_allclose(s, s[0] * np.exp(-rate * t), rtol=1e-6)
