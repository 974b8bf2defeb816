"""Track: belt-run geometry, end forces and geometric stiffness, shoe bridging, the static
tension in the hull's equilibrium (hand-solved)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from tracksusp.errors import DesignError
from tracksusp.linear import linear_model
from tracksusp.sim import simulate
from tracksusp.track import Track, shoe_bridging, track_run, with_track_tension
from tracksusp.vehicle import GRAVITY, Station, Vehicle


def test_run_between_equal_pulleys_is_the_centre_line():
    beta, length = track_run((0.0, 0.0), 0.3, (0.8, 0.6), 0.3)
    assert beta == pytest.approx(math.atan2(0.6, 0.8), rel=1e-12)
    assert length == pytest.approx(1.0, rel=1e-12)


def test_run_is_tangent_to_both_circles():
    """The belt line at angle β leaves the wheel's bottom-front and touches the pulley: the
    distance of both centres from that line equals their radii (on the same side)."""
    w, rw, p, rp = (0.0, 0.0), 0.305, (0.655, 0.215), 0.2605
    beta, length = track_run(w, rw, p, rp)
    n = np.array([math.sin(beta), -math.cos(beta)])  # unit normal, pointing below the run
    tw = np.array(w) + rw * n  # tangent point on the wheel
    tp = tw + length * np.array([math.cos(beta), math.sin(beta)])
    assert np.hypot(*(tp - np.array(p))) == pytest.approx(rp, rel=1e-12)
    assert np.dot(np.array(p) - tp, n) == pytest.approx(-rp, rel=1e-12)


def test_end_forces_and_string_stiffness():
    tr = Track(1.0e4, math.radians(30), math.radians(10), 0.5, 0.7)
    f, r = tr.end_forces
    assert f == pytest.approx(5.0e3) and r == pytest.approx(1.0e4 * math.sin(math.radians(10)))
    kf, kr = tr.end_stiffness
    # string: a rise δ of the wheel changes the run's vertical force by T·cos²β·δ/ℓ
    delta = 1e-6
    beta2 = math.atan2(0.5 * math.sin(math.radians(30)) - delta, 0.5 * math.cos(math.radians(30)))
    num = (1.0e4 * math.sin(math.radians(30)) - 1.0e4 * math.sin(beta2)) / delta
    assert kf == pytest.approx(num, rel=1e-5)
    assert kr == pytest.approx(1.0e4 * math.cos(math.radians(10)) ** 2 / 0.7)
    with pytest.raises(DesignError, match="track.front_angle"):
        Track(1e4, 2.0, 0.1, 0.5, 0.5)


def test_shoe_bridging_hand_cases():
    dx, p = 0.01, 0.16
    h = np.zeros(200)
    h[100:105] = -0.05  # a 5 cm deep dip 5 cm long: shorter than a shoe
    out = shoe_bridging(h, dx, p)
    assert out[95:110].max() == 0.0 and out.min() == 0.0  # bridged: invisible to the wheels
    bump = np.zeros(200)
    bump[100] = 0.02  # a narrow bump lifts the whole shoe over it: p wide
    out = shoe_bridging(bump, dx, p)
    assert np.count_nonzero(out == 0.02) == 17  # 0.16 m at 1 cm, both ends included
    np.testing.assert_array_equal(shoe_bridging(bump, dx, 0.0), bump)
    wide = np.zeros(200)
    wide[80:130] = -0.05  # a dip longer than a shoe still shows in its middle
    assert shoe_bridging(wide, dx, p)[105] == -0.05


def _two_station(C=150e3, x=1.0, m=4000.0):
    st = (Station(x, C), Station(-x, C))
    return Vehicle("two", m, 8000.0, 4000.0, 2.0, st)


def test_static_tension_in_the_hull_equilibrium_by_hand():
    """Symmetric two-station vehicle, a run of tension T at angle β at both ends: each spring
    carries m·g/4 + T·sin β per side at rest, at the rate C + T·cos²β/ℓ."""
    v = _two_station()
    T, beta, ell = 2.0e4, math.radians(20), 0.6
    tracked = with_track_tension(v, Track(T, beta, beta, ell, ell))
    k_g = T * math.cos(beta) ** 2 / ell
    assert tracked.stations[0].stiffness == pytest.approx(150e3 + k_g)
    # the tables' equilibrium: (C + k_g)·s − F = m·g/4  (per side, per station)
    F = T * math.sin(beta)
    for st in tracked.stations:
        s = np.array(st.spring_deflection)
        f = np.array(st.spring_force)
        s_rest = np.interp(v.sprung_mass * GRAVITY / 4, f, s)
        assert s_rest == pytest.approx((v.sprung_mass * GRAVITY / 4 + F) / (150e3 + k_g), rel=1e-12)
    # the linear model sees the stiffer end stations: bounce frequency sqrt(4(C+k)/m)
    lam = linear_model(tracked).eigen.values
    wb = math.sqrt(4 * (150e3 + k_g) / v.sprung_mass)
    assert np.min(np.abs(np.abs(lam) - wb)) < 1e-9 * wb


def test_simulate_track_static_tension_in_the_nonlinear_equilibrium():
    """``simulate(..., track=True)``: the nonlinear plant's computed static equilibrium of the
    hand-solved two-station vehicle has every spring compressed by (m·g/4 + T·sin β)/(C + k_g)
    (the Newton solve of the force balance, not the table's interpolation); without the track
    by m·g/4/C. A vehicle without track data is refused."""
    v = _two_station()
    T, beta, ell = 2.0e4, math.radians(20), 0.6
    tracked = dataclasses.replace(v, track=Track(T, beta, beta, ell, ell))
    k_g = T * math.cos(beta) ** 2 / ell
    F = T * math.sin(beta)
    load = v.sprung_mass * GRAVITY / 4
    for track, expected in ((True, (load + F) / (150e3 + k_g)), (False, load / 150e3)):
        tr = simulate(tracked, None, 1.0, 0.01, "nonlinear", track=track)
        comp = tr.meta["static"]["compression"]
        for name in ("compression[1]", "compression[2]"):
            assert comp[name] == pytest.approx(expected, rel=1e-9)
        assert tr.meta["track"] is track
    with pytest.raises(DesignError, match="track"):
        simulate(v, None, 1.0, 0.01, "nonlinear", track=True)
