"""Torsion-arm derivations against energy, finite differences and hand-solved cases."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from tracksusp.errors import DesignError, NumericalError
from tracksusp.torsion_arm import Shock, TorsionArm

GRAVITY = 9.80665
#: Project Chrono's current M113 arm (../shared/vehicles/chrono_parameters.csv).
M113_ARM = TorsionArm(
    (0.288, 0.134), 2.5e4, 1e4, 500.0, Shock((0.184, -0.106), (-0.3, 0.3), 100.0, 100.0)
)

arms = st.builds(
    TorsionArm,
    pivot=st.tuples(st.floats(0.15, 0.5), st.floats(-0.2, 0.3)),
    torsion_rate=st.floats(5e3, 1e5),
    preload=st.floats(0.0, 2e4),
    torsion_damping=st.floats(0.0, 1e3),
)


@settings(max_examples=40, deadline=None)
@given(arm=arms, a0=st.floats(-0.4, 0.3), span=st.floats(0.01, 0.3))
def test_work_of_the_wheel_force_equals_the_torsion_bar_energy(arm, a0, span):
    """Virtual work: ∫F df over the wheel travel = ∫T dθ over the arm rotation."""
    a1 = a0 + span
    if np.min(arm.lever(np.linspace(a0, a1, 50))) <= 0.02:
        return
    work_wheel = quad(lambda a: float(arm.wheel_force(a) * arm.lever(a)), a0, a1)[0]
    # the same integral written over the travel f (an independent quadrature variable)
    fs = np.linspace(float(arm.travel(a0)), float(arm.travel(a1)), 4001)
    angles = np.interp(fs, arm.travel(np.linspace(a0, a1, 20001)), np.linspace(a0, a1, 20001))
    work_f = np.trapezoid(arm.wheel_force(angles), fs)
    energy = arm.preload * span + 0.5 * arm.torsion_rate * (a1**2 - a0**2)
    assert work_wheel == pytest.approx(energy, rel=1e-9)
    assert work_f == pytest.approx(energy, rel=2e-5)


@settings(max_examples=40, deadline=None)
@given(arm=arms, a=st.floats(-0.4, 0.3))
def test_wheel_rate_is_the_derivative_of_force_against_travel(arm, a):
    if arm.lever(a) <= 0.05:
        return
    h = 1e-6
    num = (arm.wheel_force(a + h) - arm.wheel_force(a - h)) / (
        arm.travel(a + h) - arm.travel(a - h)
    )
    assert arm.state(a).rate == pytest.approx(float(num), rel=1e-6, abs=1e-3)


def test_geometry_keeps_the_arm_length_and_the_lever_is_horizontal():
    arm = M113_ARM
    assert arm.length == pytest.approx(0.3176, abs=1e-4)  # Chrono file: 0.3176 m
    assert math.degrees(arm.design_angle_below_horizontal) == pytest.approx(25.0, abs=0.1)
    p = np.array(arm.pivot)
    for a in np.linspace(-0.5, 0.5, 11):
        w = arm.wheel_centre(a)
        assert np.hypot(*(w - p)) == pytest.approx(arm.length, rel=1e-12)
        assert arm.lever(a) == pytest.approx(p[0] - w[0], rel=1e-12)  # horizontal distance
        assert arm.travel(a) == pytest.approx(w[1], abs=1e-15)
    assert arm.travel(0.1) > 0  # bump rotation lifts the wheel


def test_hand_solved_horizontal_arm():
    """Pivot level with the wheel, no preload: F = kθ/(L·cos θ); at θ = 0, C = k/L²,
    torsion damping c_t/L², a vertical damper at the wheel centre unchanged."""
    L, k = 0.4, 3e4
    arm = TorsionArm((L, 0.0), k, 0.0, 200.0, Shock((0.0, 0.0), None, 5e3, 7e3))
    s = arm.state(0.0)
    assert s.rate == pytest.approx(k / L**2, rel=1e-12)
    assert s.damping == pytest.approx(200.0 / L**2 + 6e3, rel=1e-12)
    assert s.force == pytest.approx(0.0, abs=1e-12)
    theta = 0.2
    assert float(arm.wheel_force(theta)) == pytest.approx(k * theta / (L * math.cos(theta)))
    load = 9000.0
    a = arm.static_angle(load)
    assert float(arm.wheel_force(a)) == pytest.approx(load, rel=1e-12)


def test_static_state_of_the_chrono_m113_arm():
    """The Chrono M113's 1e4 N·m preload would carry 34.7 kN at the design angle, 4.5 times a
    wheel's 7.67 kN share of the hull: the arm hangs ~19° below its design angle, where the
    lever is shorter and the wheel rate ~444 kN/m (vs the paper's 133 kN/m M113)."""
    load = 7819.24 * GRAVITY / 10
    a = M113_ARM.static_angle(load)
    s = M113_ARM.state(a)
    assert s.force == pytest.approx(load, rel=1e-10)
    assert math.degrees(a) == pytest.approx(-18.9, abs=0.1)
    assert s.rate == pytest.approx(4.44e5, rel=0.01)
    assert s.damping == pytest.approx(500 / s.lever**2 + 100 * s.shock_ratio**2, rel=1e-12)


def test_shock_ratio_by_power_balance():
    """A shock's force times its extension rate equals the wheel force times the wheel's droop
    rate: c·l̇² = c_w·ḟ² → c_w = c·(l̇/ḟ)², l̇/ḟ from a finite difference of the positions."""
    arm = M113_ARM
    a, h = -0.3, 1e-5
    dl = arm.shock_length(a + h) - arm.shock_length(a - h)
    df = arm.travel(a + h) - arm.travel(a - h)
    assert arm.shock_ratio(a) == pytest.approx(float(-dl / df), rel=1e-6)


def test_stops_and_errors():
    arm = TorsionArm((0.232, 0.217), 9557.0, 0.0, 191.0, None, (-0.12, 0.83), 350800.0)
    assert float(arm.torque(0.9)) == pytest.approx(9557 * 0.9 + 350800 * (0.9 - 0.83))
    assert float(arm.torque(-0.2)) == pytest.approx(-9557 * 0.2 - 350800 * 0.08)
    with pytest.raises(NumericalError):
        TorsionArm((0.3, 0.0), 1e3).static_angle(1e9)
    with pytest.raises(DesignError, match="arm.torsion_rate"):
        TorsionArm((0.3, 0.0), -1.0)
    with pytest.raises(DesignError, match="arm.pivot"):
        TorsionArm((0.0, 0.0), 1e4)
    with pytest.raises(DesignError, match="stop_angles"):
        TorsionArm((0.3, 0.0), 1e4, stop_angles=(0.5, -0.5))
