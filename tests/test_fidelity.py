"""The model ladder: its first rung against the steady-state phasor, its rungs' availability."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from tracksusp.design import m113_design
from tracksusp.linear.phasor import road_phasors
from tracksusp.road import SineRoad
from tracksusp.study.fidelity import RUNGS, available_rungs, fidelity_ladder


def test_linear_rung_on_the_sine_road_is_the_steady_state_amplitude():
    """Rung 1 on a sine road after the transient: pitch r.m.s. = (h/2)·|H|/√2 with H the
    phasor of the one steady-state solver (an independent route: no time integration)."""
    design = m113_design()
    v = design.vehicle
    road, speed = SineRoad(0.02, 8.0), 20 / 3.6
    # settle for 25 s: the slowest mode decays as e^{-ζωt} (ζω ≈ 2.3 1/s): e^{-2.3·25} ≈ 1e-25
    table = fidelity_ladder(
        design, [("sine", road, speed, 40.0, 25.0)], rungs=RUNGS[:1], ride_speed=False
    )
    H = road_phasors(v, ["pitch"], speed, 8.0)["pitch"]
    expect = math.degrees(0.01 * abs(complex(np.asarray(H).ravel()[0])) / math.sqrt(2))
    # r.m.s. over 15 s of a sine of period 8/V = 1.44 s: a partial period biases the mean
    # square by at most (period / 2) / 15 s relative, below 5 %
    assert table["pitch_rms_deg"].iloc[0] == pytest.approx(expect, rel=0.05)


def test_rungs_follow_the_data_a_vehicle_has():
    v = m113_design().vehicle
    assert [r.name for r in available_rungs(v)] == [r.name for r in RUNGS]
    no_track = dataclasses.replace(v, track=None)
    assert [r.name for r in available_rungs(no_track)] == [r.name for r in RUNGS[:-1]]
    rigid_only = dataclasses.replace(
        v, stations=tuple(dataclasses.replace(s, unsprung_mass=0.0) for s in v.stations)
    )
    assert [r.name for r in available_rungs(rigid_only)] == ["linear rigid", "nonlinear rigid"]
