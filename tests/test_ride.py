"""Ride metrics: closed forms on known signals, static equilibrium, and the frequency-domain route
against a long linear time simulation within a derived statistical tolerance."""

from __future__ import annotations

import dataclasses
import math

import control
import numpy as np
import pytest
from conftest import symmetric_vehicle
from hypothesis import given, settings
from hypothesis import strategies as st

from tracksusp import analytic, metrics
from tracksusp.errors import DesignError
from tracksusp.linear.phasor import road_phasors
from tracksusp.lti import hull_matrices, hull_model
from tracksusp.ride import (
    output_psd,
    phasors,
    ride_metrics,
    sine_steady_state,
    spectral_ride_metrics,
    static_station_loads,
)
from tracksusp.road import Iso8608Road, station_excitation
from tracksusp.vehicle import GRAVITY


class _Traj:
    """A minimal trajectory: ``.t`` and signals by name."""

    def __init__(self, t, **signals):
        self.t = np.asarray(t)
        self._s = signals

    def __getitem__(self, name):
        return self._s[name]


# ---------------------------------------------------------------------------------------------
# static equilibrium
# ---------------------------------------------------------------------------------------------
def test_static_loads_carry_the_weight_without_moment(vehicle):
    """Σ 2F_i = m_s·g and Σ 2F_i·x_i = 0: the hull is in force and moment equilibrium."""
    F = static_station_loads(vehicle)
    assert 2 * F.sum() == pytest.approx(vehicle.sprung_mass * GRAVITY, rel=1e-12)
    assert abs(2 * np.sum(F * vehicle.x)) < 1e-9 * vehicle.sprung_mass * GRAVITY
    # a symmetric layout of equal springs shares the weight equally
    Fs = static_station_loads(symmetric_vehicle())
    np.testing.assert_allclose(Fs, Fs.mean(), rtol=1e-12)


# ---------------------------------------------------------------------------------------------
# trajectory metrics on signals with known answers
# ---------------------------------------------------------------------------------------------
@settings(max_examples=15, deadline=None)
@given(
    amp=st.floats(1e-3, 0.1),
    f=st.floats(0.5, 4.0),
)
def test_sine_statistics(amp, f, vehicle):
    """A whole number of periods of A·sin: r.m.s. A/√2, peak A, crest √2; rate and acc too."""
    dt = 0.002
    periods = 6
    t = np.arange(0.0, periods / f, dt)
    w = 2 * math.pi * f
    tr = _Traj(
        t,
        pitch=amp * np.sin(w * t),
        pitch_rate=amp * w * np.cos(w * t),
        pitch_acc=-amp * w * w * np.sin(w * t),
    )
    m = ride_metrics(tr, vehicle)
    assert m["pitch_rms"] == pytest.approx(amp / math.sqrt(2), rel=2e-3)
    assert m["pitch_peak"] == pytest.approx(amp, rel=1e-3)
    assert m["pitch_crest"] == pytest.approx(math.sqrt(2), rel=3e-3)
    assert m["pitch_rate_rms"] == pytest.approx(amp * w / math.sqrt(2), rel=2e-3)
    assert m["pitch_acc_rms"] == pytest.approx(amp * w * w / math.sqrt(2), rel=2e-3)


def test_driver_weighted_measures_of_a_sine(vehicle):
    """A steady sine at the driver: a_w = |Wk(f)|·A/√2, VDV⁴ = (3/8)·(|Wk|A)⁴·T, AP = ∫|H|²."""
    dt, f, A = 1e-3, 4.0, 1.5
    t = np.arange(0.0, 40.0, dt)
    a = A * np.sin(2 * math.pi * f * t)
    m = ride_metrics(_Traj(t, acc_driver=a), vehicle, settle=5.0)
    wk = metrics.weighting_factor("Wk", f)
    assert m["acc_driver_rms"] == pytest.approx(A / math.sqrt(2), rel=1e-3)
    assert m["aw_driver"] == pytest.approx(wk * A / math.sqrt(2), rel=5e-3)
    T = m["duration"]
    assert m["vdv_driver"] == pytest.approx((3 / 8 * (wk * A) ** 4 * T) ** 0.25, rel=5e-3)
    assert m["mtvv_driver"] == pytest.approx(wk * A / math.sqrt(2), rel=2e-2)
    # absorbed power: |H(j2πf)|² · (A ft/m)²/2 from the WES filter's transfer function
    s = 2j * math.pi * f
    h = 14.5 * s * (s + 44) / ((s + 63) * (s * s + 24 * s + 750))
    assert m["absorbed_power_driver"] == pytest.approx(
        abs(h) ** 2 * (A / 0.3048) ** 2 / 2, rel=5e-3
    )


def test_suspension_use_counts_and_fractions(vehicle):
    """Known deflection and force records give known stop contacts, lift-off and load factor."""
    st1 = vehicle.stations[0]
    t = np.arange(0.0, 10.0, 0.01)  # 1000 samples
    n = t.size
    # station 1: two excursions beyond the bump stop, 0.5 s each (50 samples)
    d1 = np.zeros(n)
    d1[100:150] = -1.2 * st1.jounce_travel
    d1[500:550] = -1.1 * st1.jounce_travel
    # station 2: peak extension of half its rebound travel
    d2 = np.zeros(n)
    d2[300] = 0.5 * vehicle.stations[1].rebound_travel
    F0 = static_station_loads(vehicle)
    # station 3 loses its whole static load (lift-off) during 20 % of the time, and carries
    # twice its static load at one sample
    f3 = np.zeros(n)
    f3[:200] = -1.5 * F0[2]
    f3[700] = F0[2]
    sig = {"defl[1]": d1, "defl[2]": d2, "force[3]": f3}
    m = ride_metrics(_Traj(t, **sig), vehicle)
    assert m["stroke_use[1]"] == pytest.approx(1.2)
    assert m["stroke_use[2]"] == pytest.approx(0.5)
    assert m["stroke_use"] == pytest.approx(1.2)
    assert m["bumpstop_count"] == 2
    assert m["bumpstop_time"] == pytest.approx(1.0)
    assert m["liftoff_fraction"] == pytest.approx(0.2)
    assert m["load_factor"] == pytest.approx(2.0)
    # a simulator's own flags win over the load and travel tests
    flag = np.zeros(n)
    flag[:10] = 1.0
    stop = np.zeros(n)
    stop[20:30] = -1.0  # rebound stop
    m2 = ride_metrics(_Traj(t, **sig, **{"lift_off[3]": flag, "bump_stop[1]": stop}), vehicle)
    assert m2["liftoff_fraction"] == pytest.approx(0.01)
    assert m2["bumpstop_count"] == 1
    assert m2["bumpstop_time"] == pytest.approx(0.1)


def test_actuator_power_of_an_in_phase_force(vehicle):
    """u = F·sin, ḋ = V·sin on both sides of one station: mean power 2·F·V/2 = F·V."""
    t = np.arange(0.0, 4.0, 0.001)
    s = np.sin(2 * math.pi * t)
    m = ride_metrics(_Traj(t, **{"u[1]": 1000.0 * s, "defl_dot[1]": 0.2 * s}), vehicle)
    assert m["actuator_power_mean"] == pytest.approx(1000.0 * 0.2, rel=1e-3)
    assert m["actuator_force_peak"] == pytest.approx(1000.0, rel=1e-4)
    assert m["actuator_force_rms"] == pytest.approx(1000.0 / math.sqrt(2), rel=1e-3)


def test_bad_trajectory_input(vehicle):
    t = np.arange(0.0, 1.0, 0.01)
    with pytest.raises(DesignError, match="settle"):
        ride_metrics(_Traj(t, pitch=np.zeros_like(t)), vehicle, settle=5.0)
    with pytest.raises(DesignError, match="pitch"):
        ride_metrics(_Traj(t, pitch=np.zeros(3)), vehicle)


# ---------------------------------------------------------------------------------------------
# frequency route
# ---------------------------------------------------------------------------------------------
def test_phasors_equal_the_state_space_frequency_response(vehicle):
    """The ride route's phasors (the one modal solver, every output at once) equal
    C(jωI−A)⁻¹B + D of hull_model on [ŵ, jωŵ], and one road_response call per output."""
    sys = hull_model(vehicle)
    V = 9.0
    n = np.array([0.03, 0.2, 0.9])
    names = ["pitch", "bounce", "pitch_acc", "acc_driver", "defl[1]", "defl[4]"]
    H = phasors(vehicle, V, n, names)
    labels = list(sys.output_labels)
    rows = {"pitch": "phi", "bounce": "z", "pitch_acc": "phi_acc"}
    for k, nk in enumerate(n):
        w = 2 * math.pi * V * nk
        what = np.exp(2j * math.pi * nk * vehicle.x)
        u = np.concatenate([what, 1j * w * what])
        y = sys(1j * w) @ u
        for name in names:
            ref = y[labels.index(rows.get(name, name))]
            assert H[name][k] == pytest.approx(ref, rel=1e-9, abs=1e-14)
    # the same solver one output at a time (tracksusp.frequency.road_response)
    R = phasors(vehicle, V, n, names, method="road_response")
    for name in names:
        np.testing.assert_allclose(R[name], H[name], rtol=1e-12, atol=1e-15)
    spec_b = spectral_ride_metrics(vehicle, "C", V, n_points=200)
    spec_r = spectral_ride_metrics(vehicle, "C", V, n_points=200, method="road_response")
    for key, value in spec_b.items():
        assert spec_r[key] == pytest.approx(value, rel=1e-9), key


def test_phasors_match_an_independent_second_order_solve(vehicle):
    """(−ω²M + jωD + K)·p̂ = (Bw + jω·Bwd)·ŵ solved directly gives the ride route's phasors."""
    hm = hull_matrices(vehicle)
    V = 7.0
    n = np.geomspace(0.011, 2.83, 40)
    omega = 2 * math.pi * V * n
    what = np.exp(2j * math.pi * n[:, None] * vehicle.x[None, :])
    Z = -(omega**2)[:, None, None] * hm.M + 1j * omega[:, None, None] * hm.D + hm.K
    rhs = what @ hm.Bw.T + (1j * omega[:, None] * what) @ hm.Bwd.T
    p = np.linalg.solve(Z, rhs[..., None])[..., 0]
    driver = next(c for c in vehicle.crew if c.name == "driver")
    want = {
        "bounce": p[:, 0],
        "pitch": p[:, 1],
        "pitch_rate": 1j * omega * p[:, 1],
        "bounce_acc": -(omega**2) * p[:, 0],
        "acc_driver": -(omega**2) * (p[:, 0] + driver.x * p[:, 1]),
        "defl[2]": p @ hm.geometry.G[1] - what[:, 1],
    }
    got = road_phasors(vehicle, list(want), V, 1.0 / n)
    for name, ref in want.items():
        np.testing.assert_allclose(got[name], ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())


def test_sine_steady_state_equals_the_paper_for_a_symmetric_layout():
    """Symmetric layout and dampers: bounce and pitch decouple and the pitch amplitude is the
    paper's √(M² + N²) (its E and D are then exact)."""
    v = symmetric_vehicle()
    for V, a, h in [(6.0, 5.0, 0.1), (12.0, 7.0, 0.05), (3.0, 3.0, 0.2)]:
        out = sine_steady_state(v, V, a, h)
        ref = analytic.forced_pitch_amplitude(v, V, a, h)
        assert out["pitch_amp"] == pytest.approx(ref, rel=1e-9)
        assert out["frequency_hz"] == pytest.approx(V / a)


def test_spectral_variance_is_the_sum_over_the_road_lines(vehicle):
    """Over one synthesis period the lines of an ISO road are orthogonal, so the steady-state
    mean square of an output is exactly Σ |H(n_k)|²·A_k²/2; the PSD integral ∫|H|²·G_d dn is
    its limit for fine line spacing (here 1/2000 cycles/m). Variances are linear in G_d(n0)."""
    road = Iso8608Road("C", 2000.0, seed=3)
    n, amp, _ = road.components()
    V = 8.0
    names = ["pitch", "acc_driver", "defl[1]"]
    H = phasors(vehicle, V, n, names)
    spec = spectral_ride_metrics(vehicle, road, V, n_points=3000)
    for name in names:
        lines = float(np.sum(np.abs(H[name]) ** 2 * amp**2 / 2))
        key = "defl_rms[1]" if name == "defl[1]" else f"{name}_rms"
        assert spec[key] ** 2 == pytest.approx(lines, rel=5e-3), name
    d = spectral_ride_metrics(vehicle, "D", V, n_points=3000)
    c = spectral_ride_metrics(vehicle, "C", V, n_points=3000)
    for key in ("pitch_rms", "aw_driver", "stroke_use"):
        assert d[key] / c[key] == pytest.approx(2.0, rel=1e-12)  # G_d ratio 4
    assert d["absorbed_power_driver"] / c["absorbed_power_driver"] == pytest.approx(4.0, rel=1e-12)


def test_frequency_route_agrees_with_a_long_linear_simulation(vehicle):
    """A class C road at 10 m/s for 200 s through hull_model (python-control forced_response,
    exact for piecewise-linear input) against the PSD route.

    Tolerance: for a stationary Gaussian output of one-sided PSD S(f) averaged over T, the
    mean-square estimate has variance ``(1/T)·∫S² df`` (Bendat & Piersol), so the r.m.s. has a
    relative standard deviation ``σ_r = ½·sqrt(∫S² df / T) / ∫S df``. The test allows 4σ_r plus
    the 1.1 % Wk and 2 % absorbed-power discretisation error at 250 Hz (metrics module notes).
    A sum of sinusoids with fixed amplitudes (the ISO road synthesis) spreads less than a
    Gaussian process, so the bound is conservative.
    """
    V, T, dt = 10.0, 200.0, 0.004
    x0 = 2.0
    road = Iso8608Road("C", x0 + V * T + 3.0, seed=20240)
    t = np.arange(0.0, T, dt)
    ex = station_excitation(road, vehicle.x, V, t, x0=x0)
    sys = hull_model(vehicle)
    resp = control.forced_response(sys, t, np.vstack([ex.w.T, ex.wdot.T]))
    labels = list(sys.output_labels)
    settle = 5.0
    keep = t >= settle
    spec = spectral_ride_metrics(vehicle, road, V, n_points=2000)
    T_avg = T - settle
    for name, label in [("pitch", "phi"), ("bounce_acc", "z_acc"), ("acc_driver", "acc_driver")]:
        y = resp.outputs[labels.index(label)][keep]
        rms_t = float(np.sqrt(np.mean(y * y)))
        f, S = output_psd(vehicle, road, V, name, n_points=2000)
        var = np.trapezoid(S, f)
        sig_r = 0.5 * math.sqrt(np.trapezoid(S * S, f) / T_avg) / var
        assert spec[f"{name}_rms"] == pytest.approx(math.sqrt(var), rel=1e-12)
        assert abs(rms_t / math.sqrt(var) - 1) < 4 * sig_r, (name, rms_t, math.sqrt(var), sig_r)
    a = resp.outputs[labels.index("acc_driver")]
    m = ride_metrics(_Traj(t, acc_driver=a), vehicle, settle=settle)
    f, S = output_psd(vehicle, road, V, "acc_driver", n_points=2000)
    sig_r = 0.5 * math.sqrt(np.trapezoid(S * S, f) / T_avg) / np.trapezoid(S, f)
    assert abs(m["aw_driver"] / spec["aw_driver"] - 1) < 4 * sig_r + 0.011
    # absorbed power is a mean square: twice the relative spread of an r.m.s.
    assert abs(m["absorbed_power_driver"] / spec["absorbed_power_driver"] - 1) < 8 * sig_r + 0.02


def test_frequency_route_input_errors(vehicle):
    with pytest.raises(DesignError, match="speed"):
        spectral_ride_metrics(vehicle, "C", 0.0)
    with pytest.raises(DesignError, match="road"):
        spectral_ride_metrics(vehicle, "Z", 5.0)
    with pytest.raises(DesignError, match="output"):
        output_psd(vehicle, "C", 5.0, "nonsense")


def test_more_travel_means_less_stroke_use(vehicle):
    """stroke_use is deflection over travel: doubling both travels halves it, on both routes."""
    v2 = dataclasses.replace(
        vehicle,
        stations=tuple(
            dataclasses.replace(
                s, jounce_travel=2 * s.jounce_travel, rebound_travel=2 * s.rebound_travel
            )
            for s in vehicle.stations
        ),
    )
    a = spectral_ride_metrics(vehicle, "D", 8.0)["stroke_use"]
    b = spectral_ride_metrics(v2, "D", 8.0)["stroke_use"]
    assert b == pytest.approx(a / 2, rel=1e-12)
    assert sine_steady_state(v2, 8.0, 5.0, 0.1)["stroke_use"] == pytest.approx(
        sine_steady_state(vehicle, 8.0, 5.0, 0.1)["stroke_use"] / 2, rel=1e-12
    )
