"""Physics checks of the exact sine-road response, resonance speeds and critical speed bands.

Every expected value comes from an independent route: a python-control time simulation, the
paper's closed form, hand-derived decoupled equations, static geometry, superposition.
"""

from __future__ import annotations

import dataclasses
import math

import control
import numpy as np
import pytest
import scipy.optimize
from conftest import symmetric_vehicle
from hypothesis import given, settings
from hypothesis import strategies as st

from tracksusp import analytic
from tracksusp.errors import DesignError
from tracksusp.frequency import (
    Model,
    critical_speed_bands,
    resonance_speeds,
    response_map,
    road_amplitude,
    road_response,
    speed_sweep,
    station_frequency_response,
    station_system,
    transmissibility,
)
from tracksusp.geometry import hull_geometry
from tracksusp.linear.phasor import road_phasor
from tracksusp.lti import hull_model
from tracksusp.vehicle import with_dampers_on

TWO_PI = 2 * math.pi
ROLL = ("bounce", "pitch", "roll")


# ---------------------------------------------------------------------------------------------
# 1. steady state of a python-control time simulation
# ---------------------------------------------------------------------------------------------
def _simulate(vehicle, speed, wavelength, dofs, wheels, tracks, T, dt=2e-4):
    """forced_response of hull_model with per-station road (and road-velocity) inputs."""
    sys = hull_model(vehicle, dofs, wheels)
    k = TWO_PI / wavelength
    w = k * speed
    t = np.arange(0.0, T + dt / 2, dt)
    geo = hull_geometry(vehicle, dofs)
    xc = geo.per_corner(vehicle.x)
    tau = np.array(
        [tracks[0] if s == "left" else tracks[1] if s == "right" else 1.0 for s in geo.side]
    )
    arg = w * t[None, :] + k * xc[:, None]
    W = tau[:, None] * np.sin(arg)
    U = np.vstack([W, tau[:, None] * w * np.cos(arg)])  # w, wdot (both wheel models)
    res = control.forced_response(sys, t, U)
    return sys, t, res.outputs, w


@pytest.mark.parametrize(
    "case",
    [
        # (vehicle variant, speed, wavelength, dofs, wheels, tracks, outputs)
        ("m113", 8.0, 9.0, ("bounce", "pitch"), "rigid", (1, 1), ("phi", "z", "acc_driver")),
        ("m113", 12.0, 6.0, ROLL, "rigid", (1, 0), ("phi", "psi", "deflR[2]", "acc_driver")),
        ("all_dampers", 8.0, 9.0, ("bounce", "pitch"), "unsprung", (1, 1), ("phi", "defl[3]")),
    ],
)
def test_time_simulation_steady_state_equals_phasor(vehicle, case):
    name, V, lam, dofs, wheels, tracks, outputs = case
    # unsprung: dampers everywhere so that every wheel-hop transient dies (the M113's stations
    # 3 and 4 have no damper and wheel-hop modes with ζ ~ 1e-8)
    v = with_dampers_on(vehicle, range(1, 6)) if name == "all_dampers" else vehicle
    sys, t, y, w = _simulate(v, V, lam, dofs, wheels, tracks, T=11.0)
    model = Model(dofs, wheels, tracks if len(dofs) == 3 else "same")
    last = t > t[-1] - 2 * TWO_PI / w  # the last two periods
    labels = list(sys.output_labels)
    for out in outputs:
        H = road_response(v, V, lam, out, model)
        expected = np.imag(H * np.exp(1j * w * t[last]))  # y = A·Im(H e^{jωt}), A = 1
        err = np.max(np.abs(y[labels.index(out)][last] - expected)) / abs(H)
        assert err < 1e-6, (out, err)


# ---------------------------------------------------------------------------------------------
# 2. the paper's closed form (symmetric layout, symmetric dampers)
# ---------------------------------------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(V=st.floats(0.5, 30.0), lam=st.floats(1.0, 80.0), h=st.floats(0.01, 0.5))
def test_symmetric_pitch_equals_paper_amplitude_and_phase(V, lam, h):
    v = symmetric_vehicle()
    H = road_response(v, V, lam, "pitch")
    sol = analytic.forced_pitch_solution(v, V, lam, h)
    scale = max(sol.amplitude, 1e-12)
    assert abs(abs(H) * h / 2 - sol.amplitude) <= 1e-9 * scale
    # φ = M cos qt + N sin qt = (h/2)·Im(H e^{jqt})  =>  M = (h/2) Im H,  N = (h/2) Re H
    assert abs(h / 2 * H.imag - sol.M) <= 1e-9 * scale
    assert abs(h / 2 * H.real - sol.N) <= 1e-9 * scale


# ---------------------------------------------------------------------------------------------
# 3. static limit and wheelbase nulls
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", [None, "unsprung", "roll", "roll+unsprung"])
def test_static_limit_follows_the_road(vehicle, model):
    """λ → ∞ at fixed speed: the hull rides the road: bounce → 1, pitch → slope 2π/λ."""
    V = 15.0
    errs = []
    for lam in (1e3, 1e4):
        k = TWO_PI / lam
        b = road_response(vehicle, V, lam, "bounce", model)
        p = road_response(vehicle, V, lam, "pitch", model)
        # the road slope leads the height by 90°: slope phasor = j·k
        errs.append((abs(b - 1.0), abs(p / (1j * k) - 1.0), abs(abs(p) / k - 1.0)))
    (b3, p3, m3), (b4, p4, m4) = errs
    assert b4 < 1e-5 and p4 < 1e-4 and m4 < 1e-5
    # bounce and the pitch magnitude converge like 1/λ²; the pitch phase like 1/λ (for an
    # asymmetric layout the curvature of the road, −k²x²/2, tilts the C-weighted fit in
    # quadrature with the slope)
    assert b4 < 0.02 * b3 and m4 < 0.02 * m3 and p4 < 0.15 * p3


def test_static_limit_of_roll_on_antiphase_road(vehicle):
    """Anti-phase tracks, λ → ∞: the hull takes the road's cross slope, roll → 2/B."""
    r = road_response(vehicle, 10.0, 1e4, "roll", "roll+anti")
    assert abs(abs(r) / (2.0 / vehicle.track_width) - 1.0) < 1e-6
    # in phase with the road up to O(k): the C-weighted mean station position is not zero
    assert abs(np.angle(r)) < 1e-3


def _wheelbase_null_wavelengths(x, lo=0.6, hi=12.0):
    """Roots in λ of Σ x_i sin(2π x_i/λ) (found independently of the code under test)."""

    def S(lam):
        return float(np.sum(x * np.sin(TWO_PI * x / lam)))

    grid = np.linspace(lo, hi, 4000)
    vals = np.array([S(g) for g in grid])
    idx = np.flatnonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)
    return [scipy.optimize.brentq(S, grid[i], grid[i + 1], xtol=1e-14) for i in idx]


@pytest.mark.parametrize("damped", [(1, 2, 3, 4, 5), ()])
def test_wheelbase_nulls_cancel_pitch(damped):
    v = symmetric_vehicle(damped=damped)
    roots = _wheelbase_null_wavelengths(v.x)
    assert len(roots) >= 3
    for lam in roots:
        for V in (3.0, 11.0, 23.0):
            null = abs(road_response(v, V, lam, "pitch"))
            near = abs(road_response(v, V, lam * 1.15, "pitch"))
            assert null < 1e-9 * near, (lam, V, null, near)


@pytest.mark.parametrize("damped", [(1, 2, 3, 4, 5), ()])
def test_decoupled_pitch_closed_form(damped):
    """Symmetric layout, equal dampers on all (or no) stations: the pitch equation decouples,
    J φ̈ + Σ2μx² φ̇ + Σ2Cx² φ = Σ (2C + 2μ d/dt) x_i w_i, so
    H = (2C + 2jωμ) Σ x_i e^{jkx_i} / (Σ2Cx² − Jω² + jω Σ2μx²)."""
    v = symmetric_vehicle(damped=damped)
    x, C, mu, J = v.x, v.stiffness[0], v.damping, v.pitch_inertia
    V = np.array([2.0, 7.0, 19.0])[:, None]
    lam = np.array([1.3, 3.0, 8.0, 25.0])[None, :]
    k = TWO_PI / lam
    w = k * V
    e = np.exp(1j * k[..., None] * x)  # (1, 4, 5)
    num = np.sum((2 * C + 2j * w[..., None] * mu) * x * e, axis=-1)
    den = np.sum(2 * C * x**2) - J * w**2 + 1j * w * np.sum(2 * mu * x**2)
    H = road_response(v, V, lam, "pitch")
    assert np.allclose(H, num / den, rtol=1e-10, atol=0)


# ---------------------------------------------------------------------------------------------
# 4. roll model road cases
# ---------------------------------------------------------------------------------------------
def test_roll_model_same_road_equals_bounce_pitch_model(vehicle):
    V = np.array([3.0, 9.0, 17.0])[:, None]
    lam = np.array([1.5, 4.0, 11.0, 30.0])[None, :]
    for wheels in ("rigid", "unsprung"):
        for out_2, out_3 in (
            ("pitch", "pitch"),
            ("bounce_acc", "bounce_acc"),
            ("acc_driver", "acc_driver"),
            ("defl[5]", "deflL[5]"),
            ("defl[5]", "deflR[5]"),
        ):
            a = road_response(vehicle, V, lam, out_2, Model(wheels=wheels))
            b = road_response(vehicle, V, lam, out_3, Model(ROLL, wheels, "same"))
            assert np.allclose(a, b, rtol=1e-9, atol=1e-12 * np.abs(a).max())
        r = road_response(vehicle, V, lam, "roll", Model(ROLL, wheels, "same"))
        assert np.max(np.abs(r)) < 1e-12


def test_antiphase_road_gives_pure_roll_and_superposition(vehicle):
    V = np.array([4.0, 13.0])[:, None]
    lam = np.array([2.0, 6.0, 20.0])[None, :]
    for wheels in ("rigid", "unsprung"):
        roll = np.abs(road_response(vehicle, V, lam, "roll", Model(ROLL, wheels, "anti")))
        for out in ("bounce", "pitch"):
            r = road_response(vehicle, V, lam, out, Model(ROLL, wheels, "anti"))
            assert np.max(np.abs(r)) < 1e-12 * roll.max()
        # one track alone = half the symmetric case + half the antisymmetric case
        for out in ("pitch", "roll", "acc_driver", "deflL[1]"):
            left = road_response(vehicle, V, lam, out, Model(ROLL, wheels, "left"))
            same = road_response(vehicle, V, lam, out, Model(ROLL, wheels, "same"))
            anti = road_response(vehicle, V, lam, out, Model(ROLL, wheels, "anti"))
            assert np.allclose(left, 0.5 * (same + anti), rtol=1e-9, atol=1e-14)
        # a right track shifted by θ: linear in the two track factors
        th = 0.7
        gen = road_response(vehicle, V, lam, "roll", Model(ROLL, wheels, (1, np.exp(1j * th))))
        right = road_response(vehicle, V, lam, "roll", Model(ROLL, wheels, "right"))
        left = road_response(vehicle, V, lam, "roll", Model(ROLL, wheels, "left"))
        assert np.allclose(gen, left + np.exp(1j * th) * right, rtol=1e-9, atol=1e-14)


def test_antiphase_roll_closed_form(vehicle):
    """Anti-phase road, rigid wheels: J_x ψ̈ = −B Σ_i [C_i((B/2)ψ − w_i) + μ_i((B/2)ψ̇ − ẇ_i)]."""
    B, Jx = vehicle.track_width, vehicle.roll_inertia
    C, mu, x = vehicle.stiffness, vehicle.damping, vehicle.x
    V, lam = 9.0, np.array([1.7, 3.3, 7.0, 15.0])
    k = TWO_PI / lam
    w = k * V
    Z = C[None, :] + 1j * w[:, None] * mu[None, :]
    num = B * np.sum(Z * np.exp(1j * k[:, None] * x), axis=1)
    den = -Jx * w**2 + B**2 / 2 * np.sum(Z, axis=1)
    H = road_response(vehicle, V, lam, "roll", "roll+anti")
    assert np.allclose(H, num / den, rtol=1e-10)


# ---------------------------------------------------------------------------------------------
# 5. unsprung wheels on a very stiff contact behave like rigid wheels
# ---------------------------------------------------------------------------------------------
def test_stiff_contact_tends_to_rigid_wheels(vehicle):
    V = np.array([5.0, 15.0])[:, None]
    lam = np.array([2.0, 5.0, 15.0])[None, :]

    def stiff(kt):
        return vehicle.replace(
            stations=tuple(dataclasses.replace(s, contact_stiffness=kt) for s in vehicle.stations)
        )

    errs = []
    for out in ("pitch", "bounce_acc", "acc_driver", "defl[2]"):
        rigid = road_response(vehicle, V, lam, out)
        e = [
            np.max(np.abs(road_response(stiff(kt), V, lam, out, "unsprung") - rigid))
            / np.max(np.abs(rigid))
            for kt in (1e8, 1e10)
        ]
        errs.append(e)
        assert e[1] < 1e-4 and e[1] < 0.05 * e[0], (out, e)


# ---------------------------------------------------------------------------------------------
# 6. single-station inputs (python-control) superpose to the whole vehicle
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("output", ["pitch", "pitch_acc"])
def test_station_responses_superpose_to_road_response(vehicle, output):
    """Σ_i H_i(jω)·e^{jωx_i/V}: the station Bode data (python-control's frequency_response for
    the proper outputs) with each station's exact lead."""
    V = 11.0
    omega = np.linspace(0.5, 60.0, 37)
    total = sum(
        station_frequency_response(vehicle, i, omega, output).frdata[0, 0]
        * np.exp(1j * omega * vehicle.x[i - 1] / V)
        for i in range(1, vehicle.n_stations + 1)
    )
    curve = transmissibility(vehicle, V, frequency=omega / TWO_PI, output=output)
    assert np.allclose(curve.response, total, rtol=1e-9)
    assert np.allclose(curve.frd().frdata[0, 0], total, rtol=1e-9)


def test_station_system_is_proper_only_where_it_should_be(vehicle):
    sys = station_system(vehicle, 1, "pitch")
    assert sys.ninputs == 1 and sys.noutputs == 1
    # DC gain of pitch per unit road at the front station: K⁻¹ Bw column, from the paper's
    # coefficients: [a b; b e]·m [z; φ] = 2C[1; x1]
    k = analytic.coefficients(vehicle)
    m = vehicle.sprung_mass
    K = m * np.array([[k.a, k.b], [k.b, k.e]])
    zp = np.linalg.solve(K, 2 * vehicle.stiffness[0] * np.array([1.0, vehicle.x[0]]))
    assert abs(control.dcgain(sys) - zp[1]) < 1e-12 * abs(zp[1])
    with pytest.raises(DesignError, match="output"):
        station_system(vehicle, 1, "pitch_acc")  # improper: damper feeds road acceleration


def test_three_abscissae_describe_one_curve(vehicle):
    V = 12.0
    f = np.linspace(0.3, 6.0, 25)
    a = transmissibility(vehicle, V, frequency=f)
    b = transmissibility(vehicle, V, wavelength=V / f)
    c = transmissibility(vehicle, V, spatial_frequency=f / V)
    assert np.allclose(a.response, b.response, rtol=1e-12)
    assert np.allclose(a.response, c.response, rtol=1e-12)
    s = speed_sweep(vehicle, 6.0, f * 6.0)
    assert np.allclose(s.frequency, f) and s.fixed == "wavelength"


# ---------------------------------------------------------------------------------------------
# 7. resonance speeds
# ---------------------------------------------------------------------------------------------
def test_resonance_speeds_symmetric_match_paper_frequencies():
    """Symmetric layout + symmetric dampers: pitch decouples, so the coupled model's pitch
    eigenvalue has |λ| = ω_φ and Im λ = ω_d of the paper."""
    v = symmetric_vehicle()
    lam = np.array([5.0, 10.0, 20.0])
    res = {r.mode: r for r in resonance_speeds(v, lam)}
    wphi = analytic.pitch_natural_frequency(v)
    wd = analytic.pitch_damped_frequency(v)
    assert np.allclose(res["pitch"].speed, wphi / TWO_PI * lam, rtol=1e-10)
    assert np.allclose(res["pitch"].damped_speed, wd / TWO_PI * lam, rtol=1e-10)
    assert np.allclose(res["bounce"].speed, analytic.bounce_natural_frequency(v) / TWO_PI * lam)


def test_undamped_resonance_lies_in_a_forbidden_band():
    v = symmetric_vehicle(damped=())
    lam = 9.0
    res = {r.mode: r for r in resonance_speeds(v, lam)}
    Vr = float(res["pitch"].speed)
    assert Vr == pytest.approx(analytic.pitch_natural_frequency(v) / TWO_PI * lam, rel=1e-12)
    bands = critical_speed_bands(v, lam, 0.001, math.radians(5.0), max_speed=3 * Vr)
    assert any(lo < Vr < hi for lo, hi in bands.forbidden)


def test_roll_and_wheel_hop_modes_are_listed(vehicle):
    names = [r.mode for r in resonance_speeds(vehicle, 5.0, "roll+unsprung")]
    assert {"bounce", "pitch", "roll"} <= set(names) and names.count("wheel_hop") == 10


# ---------------------------------------------------------------------------------------------
# 8. critical speed bands
# ---------------------------------------------------------------------------------------------
def _check_bands(v, b, output, model=None):
    A = b.height / 2
    amp = lambda V: float(road_amplitude(v, V, b.wavelength, b.height, output, model))  # noqa: E731
    for lo, hi in b.forbidden:
        for e in (lo, hi):
            if 0.0 < e < b.max_speed:
                assert amp(e) == pytest.approx(b.limit, rel=1e-6)
        for V in np.linspace(lo, hi, 7)[1:-1]:
            assert amp(V) > b.limit
    for lo, hi in b.admissible:
        for V in np.linspace(lo, hi, 7)[1:-1]:
            assert amp(V) < b.limit
    # the bands tile [0, max_speed]
    edges = sorted(b.forbidden + b.admissible)
    assert edges[0][0] == 0.0 and edges[-1][1] == b.max_speed
    assert all(abs(p[1] - q[0]) < 1e-12 for p, q in zip(edges, edges[1:], strict=False))
    # a dense brute-force scan agrees to its grid spacing
    Vs = np.linspace(1e-3, b.max_speed, 4001)
    over = road_amplitude(v, Vs, b.wavelength, b.height, output, model) > b.limit
    inside = ~b.is_admissible(Vs)
    step = Vs[1] - Vs[0]
    near_edge = np.zeros_like(over)
    for lo, hi in b.forbidden:
        near_edge |= (np.abs(Vs - lo) < step) | (np.abs(Vs - hi) < step)
    assert np.all((over == inside) | near_edge)
    assert A > 0


def test_m113_pitch_bands_edges_equal_the_limit(vehicle):
    b = critical_speed_bands(vehicle, 5.0, 0.1, math.radians(3.0))
    assert len(b.forbidden) == 1
    _check_bands(vehicle, b, "pitch")


@settings(max_examples=15, deadline=None)
@given(lam=st.floats(1.5, 40.0), limit_deg=st.floats(0.5, 6.0), h=st.floats(0.02, 0.3))
def test_pitch_band_edges_property(vehicle, lam, limit_deg, h):
    b = critical_speed_bands(vehicle, lam, h, math.radians(limit_deg), max_speed=25.0, n_grid=200)
    _check_bands(vehicle, b, "pitch")


@pytest.mark.parametrize(
    "output,limit,model",
    [("acc_driver", 2.0, None), ("travel", 0.5, None), ("pitch", math.radians(2), "roll+unsprung")],
)
def test_other_outputs_band_edges(vehicle, output, limit, model):
    for lam in (3.0, 8.0):
        b = critical_speed_bands(vehicle, lam, 0.15, limit, output, model=model)
        _check_bands(vehicle, b, output, model)


def test_travel_is_the_worst_station_fraction_of_the_stroke(vehicle):
    V, lam, h = 9.0, 4.0, 0.2
    travel = road_amplitude(vehicle, V, lam, h, "travel")
    # a sine deflection reaches both stops' sides: the shorter travel of each station binds
    per_station = [
        abs(road_response(vehicle, V, lam, f"defl[{i}]"))
        * h
        / 2
        / min(s.jounce_travel, s.rebound_travel)
        for i, s in enumerate(vehicle.stations, start=1)
    ]
    assert travel == pytest.approx(max(per_station), rel=1e-12)
    assert travel > 0.1  # a real fraction of the stroke, not a vanishing number


def test_static_band_starts_at_zero(vehicle):
    """On a short steep road the hull pitches beyond the limit even when crawling."""
    lam, h = 6.0, 0.4
    static = road_amplitude(vehicle, 1e-6, lam, h)
    b = critical_speed_bands(vehicle, lam, h, 0.5 * static)
    assert b.forbidden[0][0] == 0.0


# ---------------------------------------------------------------------------------------------
# 9. maps, methods and bad input
# ---------------------------------------------------------------------------------------------
def test_response_map_matches_pointwise_amplitudes(vehicle):
    V = np.linspace(0.0, 20.0, 9)
    lam = np.linspace(2.0, 30.0, 7)
    m = response_map(vehicle, V, lam, 0.1, limit=math.radians(3))
    assert m.amplitude.shape == (9, 7)
    ref = road_amplitude(vehicle, np.maximum(V, 1e-9)[:, None], lam[None, :], 0.1)
    assert np.allclose(m.amplitude, ref, rtol=1e-7)


@pytest.mark.parametrize("model", [None, "roll+unsprung+left"])
def test_modal_and_batched_solve_agree(vehicle, model):
    k = TWO_PI / np.array([1.1, 3.0, 9.0, 40.0])[None, :]
    w = k * np.array([0.0, 2.0, 14.0])[:, None]
    for out in ("pitch", "acc_driver"):
        a = road_phasor(vehicle, out, model, "modal")(w, k)
        b = road_phasor(vehicle, out, model, "solve")(w, k)
        assert np.allclose(a, b, rtol=1e-9, atol=1e-12 * np.abs(b).max())


@pytest.mark.parametrize(
    "kwargs,field",
    [
        (dict(speed=0.0), "speed"),
        (dict(speed=-3.0), "speed"),
        (dict(speed=float("nan")), "speed"),
        (dict(wavelength=0.0), "wavelength"),
        (dict(wavelength=[2.0, float("nan")]), "wavelength"),
        (dict(output="nonsense"), "output"),
        (dict(output="travel"), "output"),
        (dict(model="roll+sideways"), "model"),
        (dict(model=Model), "model"),
    ],
)
def test_road_response_bad_input(vehicle, kwargs, field):
    args = dict(speed=10.0, wavelength=5.0, output="pitch", model=None) | kwargs
    with pytest.raises(DesignError) as err:
        road_response(vehicle, **args)
    assert err.value.field.startswith(field)


def test_model_and_band_bad_input(vehicle):
    with pytest.raises(DesignError, match="tracks"):
        Model(tracks="anti")  # the bounce-pitch model has one road for both tracks
    with pytest.raises(DesignError, match="output"):
        road_response(vehicle, 10.0, 5.0, "defl[3]", "roll")  # sides must be named
    for kw, field in (
        (dict(limit=0.0), "limit"),
        (dict(limit=-1.0), "limit"),
        (dict(limit=float("nan")), "limit"),
        (dict(height=0.0), "height"),
        (dict(wavelength=-2.0), "wavelength"),
        (dict(max_speed=0.0), "max_speed"),
        (dict(output="bogus"), "output"),
    ):
        args = dict(wavelength=5.0, height=0.1, limit=0.05) | kw
        with pytest.raises(DesignError) as err:
            critical_speed_bands(vehicle, **args)
        assert err.value.field == field
    with pytest.raises(DesignError) as err:
        resonance_speeds(vehicle, 0.0)
    assert err.value.field == "wavelength"
