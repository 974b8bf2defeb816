"""The model ladder: its first rung against the steady-state phasor, its rungs' availability,
its rigid rung over the obstacle converging in the step, and a diverged rung as a row."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest

from tracksusp.design import load_design, m113_design
from tracksusp.linear.phasor import road_phasors
from tracksusp.report.blocks import ReportContext, Table, WarningBox
from tracksusp.report.sections import fidelity as fidelity_report
from tracksusp.road import SineRoad
from tracksusp.sim import simulate
from tracksusp.study.compare import pitch_resonance_speed
from tracksusp.study.fidelity import (
    POINT_CONTACT_FRACTION,
    RUNGS,
    available_rungs,
    default_fidelity_roads,
    fidelity_ladder,
    point_contact_road,
)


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


def _bump_runs(name, steps):
    """The 'nonlinear rigid' rung over the ladder's obstacle (as its point-contact rungs drive
    it) at each output step in ``steps`` (s), the integration step the ladder's default."""
    design = load_design(name)
    v = design.vehicle
    label, road, speed, _, _ = default_fidelity_roads(design)[-1]
    assert label.startswith("half-round") and road.wheel_radius == 0.0
    driven = point_contact_road(road, v)
    return v, {h: simulate(v, driven, speed, 6.0, dt=h, **RUNGS[1].options) for h in steps}


@pytest.mark.parametrize("name", ["m113", "marder"])
def test_nonlinear_rigid_rung_over_the_obstacle_converges_as_the_step_halves(name):
    """Over the ladder's half-round the rigid-wheel rung's metrics converge as dt halves (the
    bare edge gave the Marder 891° at 2 ms and 56° at 0.5 ms).

    Tolerances: a run's mean square is the rectangle rule ``(1/N)·Σ f(t_k)`` of
    ``(1/T)∫f dt``, whose error is at most ``h·TV(f)/T`` for any ``f`` of bounded variation;
    the road the integrator sees is the Hermite interpolant of samples ``h`` apart, an error
    of the same order at the obstacle's two edges (the only kinks), so each run is within
    ``2·h·TV(f)/T`` of the limit and two runs within ``2·(h + h_ref)·TV(f)/T`` of each other,
    ``TV`` from the finest run. The lift-off fraction is a mean of 0/1 flags: each switch of
    a flag moves it by at most one sample of each run plus the event's timing error (one
    step), ``n_switch·2·(h + h_ref)/(n_corners·T)``.

    The driver's acceleration is not asserted: the rigid wheel passes the slope's jump at the
    contact path's edges to it as a jump of ``c·V·Δslope``, and its ``TV`` bound is wider
    than the value (measured: within 3.5 % of the 0.25 ms run from 1 ms on, 11-14 % at 2 ms)."""
    h_ref = 2.5e-4
    steps = (2e-3, 1e-3, 5e-4, h_ref)
    v, runs = _bump_runs(name, steps)
    ref = runs[h_ref]
    T = ref.t[-1]
    f_ref = np.degrees(np.asarray(ref["phi"])) ** 2
    tv = float(np.sum(np.abs(np.diff(f_ref))))
    flags = np.stack([np.asarray(ref[f"lift_off[{i}]"]) for i in range(1, v.n_stations + 1)])
    n_switch = int(np.sum(np.abs(np.diff(flags, axis=1)) > 0.5))
    lift_ref = float(np.mean(flags))
    assert lift_ref > 0  # the obstacle lifts wheels: the hanging-wheel law is exercised
    for h in steps[:-1]:
        tr = runs[h]
        ms = float(np.mean(np.degrees(np.asarray(tr["phi"])) ** 2))
        assert abs(ms - float(np.mean(f_ref))) <= 2 * (h + h_ref) * tv / T, (name, h)
        lift = float(
            np.mean([np.asarray(tr[f"lift_off[{i}]"]) for i in range(1, v.n_stations + 1)])
        )
        assert abs(lift - lift_ref) <= n_switch * 2 * (h + h_ref) / (v.n_stations * T), (name, h)


def test_the_bare_edge_is_what_the_point_contact_rungs_no_longer_see():
    """The defect: on the 2 ms grid a Marder station's road sample lands on the bare
    half-round's edge, where the slope −s/sqrt(r² − s²) is unbounded; the point-contact road
    bounds it by sqrt(r² + 2rε)/ε (the path of a disc of radius ε)."""
    design = load_design("marder")
    v = design.vehicle
    _, road, speed, duration, _ = default_fidelity_roads(design)[-1]
    eps = POINT_CONTACT_FRACTION * v.wheel_radius
    driven = point_contact_road(road, v)
    assert driven.wheel_radius == pytest.approx(eps)
    t = np.arange(0.0, duration, 2e-3)
    pos = speed * t[:, None] + v.x[None, :]
    _, bare_slope = road.height_and_slope(pos)
    _, slope = driven.height_and_slope(pos)
    r = road.radius
    assert np.max(np.abs(bare_slope)) > 1e4  # the sample on the edge
    assert np.max(np.abs(slope)) <= math.sqrt(r * r + 2 * r * eps) / eps * (1 + 1e-12)
    assert point_contact_road(SineRoad(0.1, 8.0), v) == SineRoad(0.1, 8.0)


def test_a_rung_that_diverges_is_a_row_not_an_exception(monkeypatch):
    """A road that flips the hull (a 2 m sine at the pitch resonance speed: far beyond what a
    0.15-0.3 m travel suspension carries) gives rows with status 'diverged (...)' and NaN
    metrics, and the other road's rows are still computed and finite."""
    design = m113_design()
    v = design.vehicle
    speed = pitch_resonance_speed(v, 8.0)
    table = fidelity_ladder(
        design,
        [
            ("fine", SineRoad(0.02, 8.0), speed, 6.0, 2.0),
            ("flip", SineRoad(2.0, 8.0), speed, 6.0, 2.0),
        ],
        rungs=RUNGS[:2],
        ride_speed=False,
    )
    fine, flip = table[table["road"] == "fine"], table[table["road"] == "flip"]
    assert list(fine["status"]) == ["ok", "ok"]
    assert np.all(np.isfinite(fine["pitch_rms_deg"]))
    assert all(s.startswith("diverged (") and "pitched" in s for s in flip["status"])
    assert flip[["pitch_rms_deg", "acc_driver_rms", "absorbed_power_w"]].isna().all().all()
    assert flip["d_pitch_pct"].isna().all()
    # the section renders such a table (and a diverged 6 W search) instead of failing: the
    # status in the ladder's table, a warning naming the rows, the reason in the speed cell
    speed_row = {"road": "6 W speed, ISO 8608 class D", "model": "nonlinear rigid",
                 "adds": "time route (simulation)", "speed_kmh": math.nan,
                 "status": "diverged (the hull pitched 50°)", "range_kmh": "3.6-108"}  # fmt: skip
    full = pd.concat([table, pd.DataFrame([speed_row])], ignore_index=True)
    monkeypatch.setattr(fidelity_report, "fidelity_ladder", lambda *a, **k: full)
    section = fidelity_report.fidelity_section(ReportContext(design, quick=True))
    tables = {b.name: b.frame for b in section.blocks if isinstance(b, Table)}
    ladder = tables["fidelity_ladder"]
    assert list(ladder["status"][ladder["road"] == "flip"]) == list(flip["status"])
    warnings = [b.text for b in section.blocks if isinstance(b, WarningBox)]
    assert len(warnings) == 1 and "linear rigid on flip" in warnings[0]
    assert tables["fidelity_ride_speed"]["6 W speed (km/h)"].iloc[-1] == speed_row["status"]
