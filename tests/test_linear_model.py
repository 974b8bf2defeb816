"""The one cached LinearModel: one eigen-decomposition and one model build per chart, and its
static equilibrium against a hand derivation."""

from __future__ import annotations

import itertools
import sys

import numpy as np
import pytest

import tracksusp.geometry
import tracksusp.linear.hull
from tracksusp import frequency
from tracksusp.errors import DesignError
from tracksusp.linear import eigen_decompositions, linear_model
from tracksusp.linear.charts import avoidance_chart_data, avoidance_chart_maps
from tracksusp.linear.modes import modes
from tracksusp.linear.phasor import road_phasor, road_phasors
from tracksusp.vehicle import GRAVITY, scale_stiffness

_FRESH = itertools.count(1)


def _fresh(vehicle):
    """A vehicle variant no earlier test has built a model of (the cache is cold for it)."""
    return scale_stiffness(vehicle, 1.0 + 1e-7 * next(_FRESH))


@pytest.fixture
def builds(monkeypatch):
    """Count calls of the model builders, wherever a tracksusp module holds a reference."""
    counts = {}
    originals = {
        "hull_geometry": tracksusp.geometry.hull_geometry,
        "hull_matrices": tracksusp.linear.hull.hull_matrices,
        "hull_state_space": tracksusp.linear.hull.hull_state_space,
        "hull_model": tracksusp.linear.hull.hull_model,
    }

    def counting(name, func):
        def wrapper(*args, **kwargs):
            counts[name] = counts.get(name, 0) + 1
            return func(*args, **kwargs)

        return wrapper

    for mod_name, mod in list(sys.modules.items()):
        if not mod_name.startswith("tracksusp") or mod is None:
            continue
        for name, func in originals.items():
            if getattr(mod, name, None) is func:
                monkeypatch.setattr(mod, name, counting(name, func))
    return counts


@pytest.mark.parametrize("model", [None, "roll+unsprung+anti"])
def test_one_chart_makes_one_eigen_decomposition(vehicle, builds, model):
    """``tracksusp chart -o`` for several wavelengths, limits and panels: the table (modes,
    resonance speeds, speed bands per limit) and the maps of every panel come from one model,
    built once, with one eigen-decomposition."""
    v = _fresh(vehicle)
    lam = np.array([3.0, 6.0, 12.0, 25.0])
    limits = {"pitch": np.radians(3.0), "acc_driver": 2.5, "travel": 0.8}
    before = eigen_decompositions()
    data, bands = avoidance_chart_data(v, lam, 0.1, limits, 70 / 3.6, model)
    maps, map_bands = avoidance_chart_maps(v, lam, 0.1, limits, 70 / 3.6, model, bands, 41)
    # and the public functions the chart is made of, called separately on the same vehicle
    frequency.resonance_speeds(v, lam, model)
    frequency.critical_speed_bands(v, 8.0, 0.1, np.radians(3.0), model=model)
    frequency.response_map(v, [0.0, 5.0], [4.0, 8.0], 0.1, model=model)
    frequency.road_response(v, 10.0, 8.0, model=model)
    assert eigen_decompositions() - before == 1
    assert builds.get("hull_matrices") == 1
    assert builds.get("hull_state_space", 0) + builds.get("hull_model", 0) == 1
    assert builds.get("hull_geometry") == 1
    assert len(data["wavelengths"]) == 4 and len(maps) == 3 == len(map_bands)
    assert set(bands) == set(limits)


def test_distinct_models_are_distinct(vehicle, builds):
    v = _fresh(vehicle)
    before = eigen_decompositions()
    modes(v)
    modes(v, ("bounce", "pitch"), "unsprung")
    frequency.road_response(v, 10.0, 8.0)
    frequency.road_response(v, 10.0, 8.0, "pitch", "unsprung")
    assert eigen_decompositions() - before == 2
    assert builds.get("hull_matrices") == 2


def test_functions_take_a_linear_model(vehicle):
    lm = linear_model(vehicle, wheels="unsprung")
    for f in (frequency.road_response, frequency.road_amplitude):
        args = (10.0, 8.0) if f is frequency.road_response else (10.0, 8.0, 0.1)
        assert f(lm, *args) == f(vehicle, *args, model="unsprung")
    assert frequency.resonance_speeds(lm, 8.0) == frequency.resonance_speeds(
        vehicle, 8.0, "unsprung"
    )
    with pytest.raises(DesignError, match="model"):
        frequency.road_response(lm, 10.0, 8.0, model="rigid")
    with pytest.raises(DesignError, match="dofs"):
        modes(lm, ("bounce", "pitch", "roll"))


# ---------------------------------------------------------------------------------------------
# static equilibrium against a hand derivation
# ---------------------------------------------------------------------------------------------
def _hand_rigid(vehicle):
    """Rigid wheels, bounce and pitch: with S_k = Σ 2·C_i·x_iᵏ (both sides) the rest state
    solves S0·z0 + S1·φ0 = −m_s·g (vertical forces) and S1·z0 + S2·φ0 = 0 (moments about the
    CG), so z0 = −m_s·g·S2/Δ and φ0 = m_s·g·S1/Δ with Δ = S0·S2 − S1²; station i's spring is
    compressed by −(z0 + x_i·φ0) and carries C_i times that per side."""
    C, x, mg = vehicle.stiffness, vehicle.x, vehicle.sprung_mass * GRAVITY
    S0, S1, S2 = (np.sum(2 * C * x**k) for k in range(3))
    delta = S0 * S2 - S1**2
    z0, phi0 = -mg * S2 / delta, mg * S1 / delta
    compression = -(z0 + x * phi0)
    return z0, phi0, compression, C * compression


def test_rigid_static_equilibrium_by_hand(vehicle):
    eq = linear_model(vehicle).static_equilibrium()
    z0, phi0, compression, force = _hand_rigid(vehicle)
    np.testing.assert_allclose(eq.q, [z0, phi0], rtol=1e-12)
    np.testing.assert_allclose(eq.compression, compression, rtol=1e-12)
    np.testing.assert_allclose(eq.force, force, rtol=1e-12)
    np.testing.assert_array_equal(eq.contact_force, eq.force)
    mg = vehicle.sprung_mass * GRAVITY
    assert 2 * eq.contact_force.sum() == pytest.approx(mg, rel=1e-12)  # total = weight
    assert abs(2 * np.sum(eq.contact_force * vehicle.x)) < 1e-12 * mg * np.abs(vehicle.x).max()


def test_unsprung_static_equilibrium_by_hand(vehicle):
    """Unsprung wheels: the hull hangs on the same springs (same spring forces as with rigid
    wheels), each wheel adds its weight to the ground load and sinks into the ground by its
    ground load over the contact stiffness; the ground carries the whole weight, with the
    moment of the wheel weights about the CG."""
    eq = linear_model(vehicle, wheels="unsprung").static_equilibrium()
    _, _, compression, force = _hand_rigid(vehicle)
    mw = np.array([s.unsprung_mass for s in vehicle.stations])
    kt = np.array([s.contact_stiffness for s in vehicle.stations])
    contact = force + mw * GRAVITY
    np.testing.assert_allclose(eq.force, force, rtol=1e-9)
    np.testing.assert_allclose(eq.compression, compression, rtol=1e-9)
    np.testing.assert_allclose(eq.contact_force, contact, rtol=1e-9)
    np.testing.assert_allclose(eq.q[2:], -contact / kt, rtol=1e-9)  # wheel sink (m)
    # the hull sits a spring compression above each wheel
    hull = eq.q[0] + vehicle.x * eq.q[1]
    np.testing.assert_allclose(hull, eq.q[2:] - compression, rtol=1e-9)
    weight = (vehicle.sprung_mass + 2 * mw.sum()) * GRAVITY
    assert 2 * eq.contact_force.sum() == pytest.approx(weight, rel=1e-12)
    moment = 2 * np.sum(eq.contact_force * vehicle.x)
    assert moment == pytest.approx(2 * np.sum(mw * GRAVITY * vehicle.x), abs=1e-9 * weight)


def test_roll_static_equilibrium_is_level(vehicle):
    """With roll and equal sides the hull rests level (ψ0 = 0) and each side's corner carries
    the bounce-pitch model's per-side station load."""
    eq = linear_model(vehicle, ("bounce", "pitch", "roll")).static_equilibrium()
    _, _, _, force = _hand_rigid(vehicle)
    assert abs(eq.q[2]) < 1e-12
    np.testing.assert_allclose(eq.contact_force, np.concatenate([force, force]), rtol=1e-12)
    assert eq.contact_force.sum() == pytest.approx(vehicle.sprung_mass * GRAVITY, rel=1e-12)


def test_grid_terms_are_kept_and_give_the_same_phasors(vehicle):
    """The spectral route's grid path (one speed over a wavenumber grid, its terms kept with the
    phasor) equals the direct evaluation, output by output."""
    names = ["pitch", "bounce_acc", "acc_driver", "defl[3]"]
    lam = 1.0 / np.geomspace(0.011, 2.83, 50)
    a = road_phasors(vehicle, names, 7.0, lam)
    b = road_phasors(vehicle, names, 11.0, lam)
    ph = road_phasor(vehicle, tuple(names))
    assert len(ph._grids) == 1  # both speeds used one set of grid terms
    for name in names:
        np.testing.assert_array_equal(a[name], frequency.road_response(vehicle, 7.0, lam, name))
        np.testing.assert_array_equal(b[name], frequency.road_response(vehicle, 11.0, lam, name))
