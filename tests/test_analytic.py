"""The paper's closed forms against the exact state-space models and against themselves."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from conftest import symmetric_vehicle
from hypothesis import given, settings
from hypothesis import strategies as st

from tracksusp import analytic
from tracksusp.lti import hull_model, pitch_model
from tracksusp.vehicle import with_damper


def test_m113_paper_frequencies_match_reference_values(vehicle):
    # REFERENCE.md: ω_φ ≈ 6.59 rad/s (1.05 Hz), bounce ≈ 2.08 Hz, static deflection ≈ 58 mm,
    # computed there by hand from the published masses and positions.
    assert analytic.pitch_natural_frequency(vehicle) == pytest.approx(6.59, abs=0.005)
    assert analytic.bounce_natural_frequency(vehicle) / (2 * math.pi) == pytest.approx(
        2.08, abs=0.005
    )
    assert vehicle.static_deflection == pytest.approx(0.058, abs=0.0005)


def test_symmetric_layout_decouples_and_eigenvalues_are_the_papers(sym_vehicle):
    k = analytic.coefficients(sym_vehicle)
    assert abs(k.b) < 1e-9 * k.a * 1.0
    sys = hull_model(sym_vehicle)
    lam = np.linalg.eigvals(sys.A)
    wn = np.abs(lam)
    w_phi = analytic.pitch_natural_frequency(sym_vehicle)
    w_z = analytic.bounce_natural_frequency(sym_vehicle)
    n = analytic.pitch_damping_rate(sym_vehicle)
    pitch = lam[np.argmin(np.abs(wn - w_phi))]
    bounce = lam[np.argmin(np.abs(wn - w_z))]
    assert abs(pitch) == pytest.approx(w_phi, rel=1e-9)
    assert abs(bounce) == pytest.approx(w_z, rel=1e-9)
    assert -pitch.real == pytest.approx(n, rel=1e-9)
    assert abs(pitch.imag) == pytest.approx(analytic.pitch_damped_frequency(sym_vehicle), rel=1e-9)
    # bounce damping rate from the same Rayleigh function: Σ 2μ / (2 m_s)
    assert -bounce.real == pytest.approx(
        np.sum(sym_vehicle.damping) / sym_vehicle.sprung_mass, rel=1e-9
    )


def test_coupled_undamped_frequencies_solve_the_hand_derived_characteristic_equation(vehicle):
    # (a − ω²)(e/ρ² − ω²) − b·(b/ρ²) = 0, a quadratic in ω² written from the paper's coefficients
    k = analytic.coefficients(vehicle)
    assert abs(k.b) > 1.0  # the real M113 layout is asymmetric: b ≠ 0
    roots = np.sort(
        np.roots([1.0, -(k.a + k.e / k.rho_y2), k.a * k.e / k.rho_y2 - k.b**2 / k.rho_y2])
    )
    undamped = with_damper(vehicle, 0.0)
    w = np.sort(np.abs(np.linalg.eigvals(hull_model(undamped).A)))[::2]
    np.testing.assert_allclose(w**2, roots, rtol=1e-10)
    np.testing.assert_allclose(
        analytic.coupled_natural_frequencies(vehicle), np.sqrt(roots), rtol=1e-12
    )


@pytest.mark.parametrize("delta", [1.5, 2.0, 4.0, 10.0])
def test_damping_from_decrement_gives_that_decrement_per_damped_period(vehicle, delta):
    mu = analytic.damping_from_decrement(vehicle, delta)
    v = with_damper(vehicle, mu)
    sys = pitch_model(v)
    n = analytic.pitch_damping_rate(v)
    w = analytic.pitch_natural_frequency(v)
    Td = 2 * math.pi / math.sqrt(w * w - n * n)
    # after one damped period the 1-DOF state is the initial state divided by δ, exactly
    Phi = scipy.linalg.expm(sys.A * Td)
    np.testing.assert_allclose(Phi, np.eye(2) / delta, atol=1e-10)
    assert analytic.decrement_from_damping(vehicle, mu) == pytest.approx(delta, rel=1e-12)


@settings(max_examples=40, deadline=None)
@given(mu=st.floats(0.0, 25e3))  # underdamped range (critical ≈ 40 kN·s/m here)
def test_decrement_and_damping_are_inverse(mu):
    v = symmetric_vehicle()
    delta = analytic.decrement_from_damping(v, mu)
    if delta > 1.0 + 1e-9:
        assert analytic.damping_from_decrement(v, delta) == pytest.approx(mu, rel=1e-8, abs=1e-6)


def test_free_response_solves_the_ode_and_initial_conditions(vehicle):
    n = analytic.pitch_damping_rate(vehicle)
    w = analytic.pitch_natural_frequency(vehicle)
    phi0, phid0 = math.radians(3), 0.02
    t = np.linspace(0, 5, 2001)
    phi = analytic.free_pitch_response(vehicle, t, phi0, phid0)
    # compare with the exact matrix exponential of φ̈ + 2nφ̇ + ω²φ = 0
    A = np.array([[0, 1], [-w * w, -2 * n]])
    ref = np.array([(scipy.linalg.expm(A * tk) @ [phi0, phid0])[0] for tk in t[::50]])
    np.testing.assert_allclose(phi[::50], ref, atol=1e-12)
    # the paper's form φ = φ_o / cos α_o · e^(−nt) cos(ω_d t + α_o) with φ̇_o = 0
    phi_p = analytic.free_pitch_response(vehicle, t, phi0)
    wd = math.sqrt(w * w - n * n)
    alpha = math.atan(-n / wd)
    np.testing.assert_allclose(
        phi_p, phi0 / math.cos(alpha) * np.exp(-n * t) * np.cos(wd * t + alpha), atol=1e-14
    )


def test_forced_response_satisfies_its_ode_and_initial_conditions(vehicle):
    sol = analytic.forced_pitch_solution(vehicle, 8.0, 6.0, 0.1, phi0=0.01, phidot0=-0.05)
    t = np.linspace(0.0, 6.0, 6001)
    h = 1e-4
    f = sol(t)
    fp = (sol(t + h) - sol(t - h)) / (2 * h)
    fpp = (sol(t + h) - 2 * f + sol(t - h)) / h**2
    residual = (
        fpp
        + 2 * sol.n * fp
        + sol.omega**2 * f
        - (sol.E * np.cos(sol.q * t) + sol.D * np.sin(sol.q * t))
    )
    scale = abs(sol.E) + abs(sol.D)
    assert np.max(np.abs(residual)) < 1e-5 * scale
    assert sol(0.0) == pytest.approx(0.01, abs=1e-15)
    assert (sol(h) - sol(-h)) / (2 * h) == pytest.approx(-0.05, rel=1e-6)


@pytest.mark.parametrize("speed,wavelength", [(3.0, 4.0), (8.0, 6.0), (12.0, 10.0), (15.0, 25.0)])
def test_forced_steady_state_equals_pitch_model_for_symmetric_layout(
    sym_vehicle, speed, wavelength
):
    h = 0.1
    sol = analytic.forced_pitch_solution(sym_vehicle, speed, wavelength, h)
    q = 2 * math.pi * speed / wavelength
    sys = pitch_model(sym_vehicle)
    H = sys(1j * q)[0]  # phi row: (n_inputs,)
    x = sym_vehicle.x
    n = len(x)
    # w_i = (h/2) sin(qt + θ_i) = Im[(h/2) e^{jθ_i} e^{jqt}]; ẇ_i = jq w_i
    theta = 2 * math.pi * x / wavelength
    W = 0.5 * h * np.exp(1j * theta)
    phasor = np.sum(H[:n] * W) + np.sum(H[n:] * 1j * q * W)
    # Im[P e^{jqt}] = Im P cos qt + Re P sin qt  ->  M = Im P, N = Re P
    assert sol.M == pytest.approx(phasor.imag, rel=1e-9, abs=1e-12 * abs(phasor))
    assert sol.N == pytest.approx(phasor.real, rel=1e-9, abs=1e-12 * abs(phasor))
    assert sol.amplitude == pytest.approx(abs(phasor), rel=1e-9)


def test_forced_solution_differs_from_exact_pitch_model_for_asymmetric_layout(vehicle):
    # the paper's E and D drop Σ l_i cos θ_i terms: for the real M113 they do not vanish
    speed, wavelength = 6.0, 7.0
    q = 2 * math.pi * speed / wavelength
    H = pitch_model(vehicle)(1j * q)[0]
    n = vehicle.n_stations
    W = 0.05 * np.exp(1j * 2 * math.pi * vehicle.x / wavelength)
    exact = abs(np.sum(H[:n] * W) + np.sum(H[n:] * 1j * q * W))
    paper = analytic.forced_pitch_amplitude(vehicle, speed, wavelength, 0.1)
    assert abs(paper - exact) > 1e-3 * exact


def test_bad_arguments_name_the_argument(vehicle):
    for kwargs, field in [
        ({"speed": 0.0}, "speed"),
        ({"wavelength": -1.0}, "wavelength"),
        ({"height": float("nan")}, "height"),
    ]:
        args = {"speed": 5.0, "wavelength": 5.0, "height": 0.1, **kwargs}
        with pytest.raises(ValueError, match=field):
            analytic.forced_pitch_solution(vehicle, **args)
    with pytest.raises(ValueError, match="delta"):
        analytic.damping_from_decrement(vehicle, 0.9)


def test_paper_solution_refuses_an_overdamped_pitch_mode(vehicle):
    heavy = with_damper(vehicle, 5e5)
    assert analytic.pitch_damping_rate(heavy) > analytic.pitch_natural_frequency(heavy)
    with pytest.raises(ValueError, match="underdamped"):
        analytic.free_pitch_response(heavy, [0.0, 1.0], 0.05)
