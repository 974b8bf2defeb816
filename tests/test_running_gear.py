"""Stations derived from torsion arms: statics, the wheel quantities of the arm, the Chrono
vehicles' design files."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator
from scipy.optimize import brentq

from tracksusp.design import design_path, load_design, loads_design
from tracksusp.errors import DesignError
from tracksusp.linear import linear_model
from tracksusp.vehicle import GRAVITY

CHRONO = ("m113_chrono", "m113a", "marder")


@pytest.mark.parametrize("name", CHRONO)
def test_static_arm_angles_carry_the_hull(name):
    """Force and pitch-moment balance of the arms' static wheel loads (independent of the
    solver: summed here from the derived loads)."""
    design = load_design(name)
    v = design.vehicle
    derived = design.running_gear
    loads = np.array([d.load for d in derived])
    assert 2 * loads.sum() == pytest.approx(v.sprung_mass * GRAVITY, rel=1e-9)
    assert abs(2 * (loads * v.x).sum()) < 1e-8 * v.sprung_mass * GRAVITY * np.abs(v.x).max()


@pytest.mark.parametrize("name", CHRONO)
def test_linear_model_of_the_derived_rates_reproduces_the_loads(name):
    """The linear static equilibrium with the derived wheel rates distributes the weight as
    the nonlinear arms do, to the arms' rate variation over the hull's pitch at rest."""
    design = load_design(name)
    v = design.vehicle
    loads = np.array([d.load for d in design.running_gear])
    lin = linear_model(v).static_equilibrium().force
    rates = v.stiffness
    spread = (rates.max() - rates.min()) / rates.mean()
    np.testing.assert_allclose(lin, loads, rtol=max(spread, 1e-6))


def test_derived_stations_of_the_chrono_m113():
    design = load_design("m113_chrono")
    v = design.vehicle
    s1, s3 = v.stations[0], v.stations[2]
    # torsion damping at every wheel, plus the shock at 1, 2, 5
    d = design.running_gear
    lever3 = d[2].lever
    assert s3.damper.average == pytest.approx(500.0 / lever3**2, rel=1e-12)
    assert s1.damper.average > s3.damper.average
    assert v.damper_stations == (1, 2, 3, 4, 5)
    # the spring table's slope at rest (PCHIP, as the plant interpolates it) is the wheel rate
    defl, force = np.array(s3.spring_deflection), np.array(s3.spring_force)
    table = PchipInterpolator(defl, force)
    travel_at_rest = brentq(lambda f: table(f) - d[2].load, defl[0], defl[-1])
    assert float(table.derivative()(travel_at_rest)) == pytest.approx(s3.stiffness, rel=1e-3)
    assert v.wheel_radius == 0.305


def test_m113a_stops_and_clipped_shock():
    design = load_design("m113a")
    v = design.vehicle
    s1 = v.stations[0]
    assert math.isfinite(s1.jounce_travel) and math.isfinite(s1.rebound_travel)
    assert s1.jounce_travel > 0.1 and 0.0 < s1.rebound_travel < 0.1
    vel = np.array(s1.damper.velocity_table)
    force = np.array(s1.damper.force_table)
    c_t = 191.0 / design.running_gear[0].lever ** 2
    # beyond the clip speed the shock adds a constant: only the torsion damping's slope remains
    fast = vel > 0.5
    np.testing.assert_allclose(np.diff(force[fast]) / np.diff(vel[fast]), c_t, rtol=1e-9)
    assert force[vel == 0.254][0] == pytest.approx(c_t * 0.254 + 8756.34 * 0.254, rel=1e-9)
    assert v.damper_stations == (1, 2, 3, 4, 5)  # torsion damping everywhere


def test_arm_and_typed_stiffness_do_not_mix():
    text = design_path("m113_chrono").read_text()
    bad = text.replace("x = 1.3085\n", "x = 1.3085\nstiffness = 1.0e5\n", 1)
    with pytest.raises(DesignError, match="stiffness"):
        loads_design(bad)
    bad = text.replace("torsion_rate = 2.5e4", "torsion_rate = -2.5e4")
    with pytest.raises(DesignError, match="vehicle.arm.torsion_rate"):
        loads_design(bad)
    bad = text.replace("stations = [1, 2, 5]", "stations = [1, 2, 9]")
    with pytest.raises(DesignError, match="vehicle.arm.shock.stations"):
        loads_design(bad)
