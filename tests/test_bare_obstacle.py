"""A bare half-round under point contact is refused; its legitimate forms run and converge.

The bare semicircle ``w = sqrt(r² − s²)`` is vertical at both edges (``w' ~ 1/sqrt(distance)``):
a point follower's damper force ``c·V·w'`` has a finite impulse but an unbounded square, so
its acceleration has no limit as ``dt → 0``, and a road sample on an edge (the bundled Marder
at 20 km/h: ``ẇ = −4e7 m/s`` at t = 1.494 s) makes the cubic Hermite between samples reach
``±1e4`` m and flips the hull. Checked here:

* the refusal (:func:`tracksusp.sim.excitation.check_point_contact`): ``simulate`` with a
  bare half-round and point-contact wheels raises a DesignError naming ``road`` (the value:
  the half-round, also inside sums, scalings, sequences, one track of two, a RoadCase), for
  both models and both wheel kinds; the CLI prints one line and exits 2;
* the guard on the sampled road (:func:`~tracksusp.sim.excitation.check_road_interpolation`):
  the excess of a cubic Hermite beyond its ends against its closed form and a dense
  evaluation (an independent computation), a profile with an unbounded slope that is not a
  HalfRound refused with the cubic's height, and resolved roads passing;
* the legitimate paths (the wheel-centre path ``wheel_radius = R``, the bare bump on the
  wheel envelope) converge in dt, to tolerances derived from the quadrature and event-timing
  error of a run (below), where the bare point contact does not;
* smooth roads' numbers are unchanged: the checks only read the samples (the runs are
  bit-identical with and without them; their physics -- the sine steady state against the
  frequency response to 1e-7 -- is checked in tests/test_simulate.py).
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import tracksusp
from tracksusp.cli import main
from tracksusp.design import load_design
from tracksusp.errors import DesignError
from tracksusp.geometry import hull_geometry
from tracksusp.road import (
    CrgRoad,
    Flat,
    HalfRound,
    Iso8608Road,
    Profile,
    RoadCase,
    Sequence,
    SineRoad,
    TrapezoidalBump,
    TwoTrackRoad,
    corner_excitation,
    hermite,
)
from tracksusp.sim.excitation import (
    INTERPOLATION_TOLERANCE,
    check_road_interpolation,
    default_start,
    hermite_excess,
)

#: The module (``tracksusp.sim.simulate`` as an attribute is the function).
SIM = importlib.import_module("tracksusp.sim.simulate")

BUMP = HalfRound(0.15, 10.0)
SPEED = 20 / 3.6
DURATION = 5.0


def _no_checks(monkeypatch):
    """Run ``simulate`` without the two new checks (to show what they prevent or keep)."""
    monkeypatch.setattr(SIM, "check_point_contact", lambda road, envelope: None)
    monkeypatch.setattr(SIM, "check_road_interpolation", lambda *args: None)


def _rms(x) -> float:
    return float(np.sqrt(np.mean(np.asarray(x) ** 2)))


# ---------------------------------------------------------------------------------------------
# the refusal
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", ["linear", "nonlinear"])
@pytest.mark.parametrize("wheels", ["rigid", "unsprung"])
def test_a_bare_half_round_under_point_contact_is_refused(vehicle, model, wheels):
    with pytest.raises(DesignError) as err:
        tracksusp.simulate(vehicle, BUMP, SPEED, DURATION, model, wheels=wheels)
    e = err.value
    assert e.field == "road" and e.value is BUMP
    assert "wheel_radius" in e.expected and "envelope=True" in e.expected


@pytest.mark.parametrize(
    "road",
    [
        Iso8608Road("C", 300.0, seed=1) + BUMP,
        2.0 * BUMP,
        Sequence([(Flat(), 30.0), (BUMP, 30.0)], start=-20.0),
        TwoTrackRoad(BUMP, Flat()),
        RoadCase("bare", BUMP),
    ],
    ids=["sum", "scaled", "sequence", "one track", "road case"],
)
def test_the_bare_half_round_is_found_inside_any_road(vehicle, road):
    with pytest.raises(DesignError) as err:
        tracksusp.simulate(vehicle, road, SPEED, 2.0, "linear", dofs=("bounce", "pitch", "roll"))
    assert err.value.field == "road" and err.value.value is BUMP


@pytest.mark.parametrize("spec", ["bump:h=0.15,wheel=0", "bump:h=0.1,wheel=0"])
def test_the_cli_refuses_a_bare_bump_in_one_line(capsys, spec):
    """Both were accepted with exit 0 before (the M113 does not flip on them; its numbers
    depended on where the samples fell, see the convergence test below)."""
    rc = main(["simulate", "--road", spec, "--model", "nonlinear"])
    out, err = capsys.readouterr()
    assert rc == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err
    assert lines[0].startswith("tracksusp simulate: error: road = HalfRound(")
    assert "wheel_radius=0.0" in lines[0] and "envelope=True" in lines[0]


# ---------------------------------------------------------------------------------------------
# the guard on the sampled road: the cubic's excess
# ---------------------------------------------------------------------------------------------
def test_hermite_excess_closed_form():
    """Equal ends and equal slopes m: the cubic is m·h·u(1 − u)(1 − 2u) (u = s/h), with turning
    points at u = (1 ∓ 1/√3)/2 and height ±m·h/(6√3) there."""
    h, m = 2e-3, -4.0e7
    e, s, y = hermite_excess(np.array([0.0]), np.array([m]), np.array([0.0]), np.array([m]), h)
    assert e[0] == pytest.approx(abs(m) * h / (6 * math.sqrt(3)), rel=1e-12)
    assert abs(y[0]) == pytest.approx(e[0], rel=1e-12)  # the ends are at 0
    u = s[0] / h
    assert min(abs(u - (1 - 1 / math.sqrt(3)) / 2), abs(u - (1 + 1 / math.sqrt(3)) / 2)) < 1e-9


finite = st.floats(-10.0, 10.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(finite, finite, finite, finite, st.floats(1e-4, 1.0))
def test_hermite_excess_equals_a_dense_evaluation(y0, m0, y1, m1, h):
    """The excess beyond the ends equals the cubic's largest excursion on 20 001 points
    (tracksusp.road.hermite): the dense value is a lower bound, short of the true one by at most
    max|y''|·(Δs)²/8 (the cubic is flat at its extremum); and it is within the bound
    check_road_interpolation filters with."""
    n = 20_001
    s = np.linspace(0.0, h, n)
    y, _ = hermite(y0, m0, y1, m1, h, s)
    lo, hi = min(y0, y1), max(y0, y1)
    dense = max(0.0, float(np.max(y)) - hi, lo - float(np.min(y)))
    e, _, _ = hermite_excess(*(np.array([v]) for v in (y0, m0, y1, m1)), h)
    _, dy = hermite(y0, m0, y1, m1, h, s)
    curv = float(np.max(np.abs(np.diff(dy)))) / (h / (n - 1))
    scale = 1e-12 * (abs(y0) + abs(y1) + (abs(m0) + abs(m1)) * h + 1.0)
    assert dense <= e[0] + scale
    assert e[0] <= dense + curv * (h / (n - 1)) ** 2 / 8 + scale
    # the guard's pre-filter: the cubic stays within h/4·max|m − d| of its chord
    d = (y1 - y0) / h
    assert dense <= h / 4 * max(abs(m0 - d), abs(m1 - d)) + scale


@pytest.mark.parametrize("dt", [2e-3, 1e-3, 5e-4])
def test_an_unbounded_slope_that_is_no_half_round_is_refused_by_the_guard(dt):
    """A profile with the bare semicircle's heights and slopes under another name passes the
    refusal; on the Marder at 20 km/h a station sample lands on its edge (t = 1.494 s) and the
    guard refuses the run with the cubic's height (``±|ẇ|·dt/(6√3)`` scale: thousands of m)
    instead of integrating it (before: the hull flipped, 1.9e6°, at every dt)."""

    class Semicircle(Profile):
        road_kind = "obstacle"

        def _hs(self, x, want_h, want_s):
            return BUMP._hs(x, want_h, want_s)

    v = load_design("marder").vehicle
    with pytest.raises(DesignError) as err:
        tracksusp.simulate(v, Semicircle(), SPEED, DURATION, "nonlinear", dt=dt)
    e = err.value
    assert e.field == "road" and isinstance(e.value, Semicircle)
    assert "t = 1.494 s" in e.expected and "cubic" in e.expected
    reached = float(e.expected.split("reaches ")[1].split(" m")[0])
    assert abs(reached) > 100 * BUMP.radius


def _largest_excess_ratio(vehicle, road, speed, duration, dt, dofs=("bounce", "pitch")):
    """Largest excess of the sampled road's cubic beyond its ends, over the road's range."""
    geo = hull_geometry(vehicle, dofs)
    t = np.arange(int(round(duration / dt)) + 1) * dt
    x0 = default_start(road, geo, vehicle.x)
    if road.extent is not None and math.isinf(road.domain[0]):  # a course held flat outside
        x0 = road.extent[0] - float(np.min(vehicle.x))
    w, wd = corner_excitation(road, geo, vehicle.x, speed, t, x0)
    e, _, _ = hermite_excess(w[:-1], wd[:-1], w[1:], wd[1:], dt)
    return float(np.max(e) / (np.max(w) - np.min(w))), (road, geo, vehicle.x, speed, t, x0, w, wd)


RESOLVED = [
    ("sine", SineRoad(0.1, 8.0), 4.0, 16.0),
    ("iso C", Iso8608Road("C", 800.0, seed=1), 40 / 3.6, 40.0),
    ("iso E", Iso8608Road("E", 800.0, seed=3), 60 / 3.6, 20.0),
    ("wheel path", HalfRound(0.3, 10.0, wheel_radius=0.305), 60 / 3.6, 3.0),
    ("trapezoid", TrapezoidalBump(0.1, 0.5, 0.2, 7.0), SPEED, DURATION),
]


@pytest.mark.parametrize("dt", [1e-3, 2e-3, 1e-2])
@pytest.mark.parametrize("name,road,speed,duration", RESOLVED, ids=[r[0] for r in RESOLVED])
def test_roads_the_samples_resolve_pass_the_guard(vehicle, name, road, speed, duration, dt):
    """Smooth and kinked roads (up to 10 ms, 60 km/h) stay far inside the tolerance (one road
    height range): measured below 0.08 of it."""
    ratio, args = _largest_excess_ratio(vehicle, road, speed, duration, dt)
    assert ratio < 0.1 * INTERPOLATION_TOLERANCE, name
    check_road_interpolation(*args)


@pytest.mark.parametrize("inches", [2, 8])
def test_measured_half_rounds_pass_the_guard_without_the_envelope(vehicle, inches):
    """Chrono's gridded half-rounds (steep edge cells, no envelope) at 50 km/h and 2 ms: the
    excess grows like V·dt across the edge cells (measured 0.25 of the height for 2 in),
    within the tolerance."""
    path = f"../shared/terrain/halfround_{inches}in.crg"
    try:
        road = CrgRoad(path)
    except (DesignError, OSError):
        pytest.skip("no Chrono terrain in ../shared")
    ratio, args = _largest_excess_ratio(vehicle, road, 50 / 3.6, 6.0, 2e-3)
    assert ratio < 0.5 * INTERPOLATION_TOLERANCE
    check_road_interpolation(*args)


# ---------------------------------------------------------------------------------------------
# the legitimate paths converge in dt; the bare point contact does not
# ---------------------------------------------------------------------------------------------
LEGITIMATE = [
    ("wheel-centre path", HalfRound(0.15, 10.0, wheel_radius=0.305), {}),
    ("wheel envelope", BUMP, {"envelope": True}),
]


def _tolerances(tr, h: float, h_ref: float, n_corners: int):
    """Mean-square tolerances of pitch (deg²) and driver acceleration ((m/s²)²) between runs at
    output steps ``h`` and ``h_ref``, from the run at ``h_ref``.

    A run's mean square is the rectangle rule ``(1/N)·Σ f(t_k)`` of ``(1/T)∫f dt``.
    Pitch is continuous: the rule's error is at most ``h·TV(f)/T`` (f of bounded variation),
    and the road the integrator sees -- the Hermite interpolant of samples ``h`` apart -- errs
    at the obstacle's edges (its only kinks) by the same order, so two runs differ by at most
    ``2·(h + h_ref)·TV(φ²)/T`` (the bound of tests/test_fidelity.py). The acceleration jumps
    (by ``c·V·Δslope`` at each kink, and at each lift-off switch), and its total variation is
    wider than its value; but each such event moves the rule by at most its jump ``|Δ(a²)|``
    for one sample of each run, and the Hermite interval around it by as much again:
    ``2·(h + h_ref)·Σ|Δ(a²)|/T`` over the ``n_events`` events (the two edges under every
    corner plus the run's lift-off switches), each jump bounded by one of the ``n_events``
    largest sample-to-sample changes of ``a²``; between events ``a`` is smooth and the rule's
    error is that of its end samples, ``(h + h_ref)·(a(0)² + a(T)²)/T`` to first order.
    (Measured: the bounds are 18-570× the differences of the wheel-centre path and the
    envelope; the bare point contact's acceleration difference is 17× the rigid bound.)
    """
    T = float(tr.t[-1])
    phi2 = np.degrees(np.asarray(tr["phi"])) ** 2
    tol_phi = 2 * (h + h_ref) * float(np.sum(np.abs(np.diff(phi2)))) / T
    a2 = np.asarray(tr["acc_driver"]) ** 2
    flags = np.stack([np.asarray(tr[n]) for n in tr.names_like("lift_off")])
    n_events = 2 * n_corners + int(np.sum(np.abs(np.diff(flags, axis=1)) > 0.5))
    jumps = np.sort(np.abs(np.diff(a2)))[::-1][:n_events]
    tol_acc = (h + h_ref) * (2 * float(np.sum(jumps)) + a2[0] + a2[-1]) / T
    return tol_phi, tol_acc


@pytest.mark.parametrize("wheels", ["rigid", "unsprung"])
@pytest.mark.parametrize("name,road,options", LEGITIMATE, ids=[c[0] for c in LEGITIMATE])
def test_legitimate_half_rounds_converge_in_dt(vehicle, wheels, name, road, options):
    """Pitch and driver acceleration r.m.s. at 1 ms and 0.5 ms agree within the derived
    tolerance (:func:`_tolerances`, converted to r.m.s. as ``Δms/(rms_h + rms_ref)``)."""
    h, h_ref = 1e-3, 5e-4
    runs = {
        dt: tracksusp.simulate(
            vehicle, road, SPEED, DURATION, "nonlinear", wheels=wheels, dt=dt, **options
        )
        for dt in (h, h_ref)
    }
    tol_phi, tol_acc = _tolerances(runs[h_ref], h, h_ref, vehicle.n_stations)
    for sig, tol in (("phi", tol_phi), ("acc_driver", tol_acc)):
        f = (lambda x: np.degrees(x)) if sig == "phi" else (lambda x: x)
        r, r_ref = (_rms(f(np.asarray(runs[dt][sig]))) for dt in (h, h_ref))
        assert r_ref > 0
        assert abs(r - r_ref) <= tol / (r + r_ref), (name, wheels, sig, r, r_ref)


def test_the_bare_point_contact_does_not_converge(vehicle, monkeypatch):
    """What the refusal prevents: with the checks removed, the rigid M113 on the bare bump's
    points changes its driver acceleration r.m.s. between 1 ms and 0.5 ms by more than the
    bound the wheel-centre path meets (measured 4.34 → 7.45 m/s², against 2.774 → 2.764 and a
    bound of 0.19 m/s²)."""
    _no_checks(monkeypatch)
    h, h_ref = 1e-3, 5e-4
    legit = LEGITIMATE[0][1]
    ref = tracksusp.simulate(vehicle, legit, SPEED, DURATION, "nonlinear", dt=h_ref)
    _, tol_acc = _tolerances(ref, h, h_ref, vehicle.n_stations)
    a = [
        _rms(tracksusp.simulate(vehicle, BUMP, SPEED, DURATION, "nonlinear", dt=dt)["acc_driver"])
        for dt in (h, h_ref)
    ]
    assert abs(a[0] - a[1]) > tol_acc / (a[0] + a[1]), a


# ---------------------------------------------------------------------------------------------
# smooth roads: unchanged
# ---------------------------------------------------------------------------------------------
SMOOTH = [SineRoad(0.1, 8.0), Iso8608Road("C", 400.0, seed=1), Iso8608Road("E", 400.0, seed=3)]


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
@pytest.mark.parametrize("road", SMOOTH, ids=["sine", "iso C", "iso E"])
def test_smooth_roads_runs_are_unchanged_by_the_checks(vehicle, monkeypatch, model, road):
    """The checks read the samples and change nothing: every signal of a run with them equals
    the run without them, bit for bit (their physics: tests/test_simulate.py)."""
    speed, duration = 30 / 3.6, 8.0
    with_checks = tracksusp.simulate(vehicle, road, speed, duration, model, dt=2e-3)
    _no_checks(monkeypatch)
    without = tracksusp.simulate(vehicle, road, speed, duration, model, dt=2e-3)
    assert with_checks.signals == without.signals
    for name in with_checks.signals:
        np.testing.assert_array_equal(np.asarray(with_checks[name]), np.asarray(without[name]))
