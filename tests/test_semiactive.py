"""Semi-active dampers: the plant's damper (tracksusp.semi_active_damper, sim.plant) and the
semi-active controllers (tracksusp.active.semiactive).

Physics checked: the damper never injects energy (F·ḋ ≤ 0 at every sample, whatever the
command) and its coefficient stays within range; its force is −c·ḋ at every sample; the
valve lag is the first-order exponential; a range reduced to the passive coefficient is the
passive vehicle; the clipped LQR gives the active LQR's force where the range does not bind
(and the nearest force where it does); the semi-active MPC's plans keep within the damper's
force interval; on-off skyhook calms the hull on a road of white velocity spectrum
(Karnopp et al. 1974).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import tracksusp
from tracksusp.active import LQR
from tracksusp.active.semiactive import (
    ClippedLQR,
    Groundhook,
    OnOffSkyhook,
    SemiActiveController,
    SemiActiveMPC,
    SkyhookDamper,
    design_actuator,
    force_bounds,
    project_force,
)
from tracksusp.active.spec import default_semi_active, parse_semi_active_section
from tracksusp.controller import ActuatorSpec, Measurement
from tracksusp.design import load_design, loads_design
from tracksusp.errors import DesignError
from tracksusp.geometry import hull_geometry
from tracksusp.road import Iso8608Road, SineRoad
from tracksusp.semi_active_damper import SemiActiveSpec, semi_active_spec
from tracksusp.sim import closed_loop, simulate
from tracksusp.vehicle import Damper

V = tracksusp.m113()
STATIONS = (1, 2, 5)
MU = 15.85e3  # N·s/m, the M113's mean passive coefficient (the paper's Table 1)
SPEC = semi_active_spec(STATIONS, 3.0e3, 55.0e3, 30.0)
DT = 2.0e-3
SFX = [f"[{s}]" for s in STATIONS]


def _stack(traj, base):
    return np.stack([np.asarray(traj[base + s]) for s in SFX])


class Scripted(SemiActiveController):
    """Commands a scripted sequence of coefficients (any values, in range or not)."""

    def __init__(self, vehicle, spec, commands, dt=DT, wheels="rigid"):
        super().__init__(vehicle, spec, dt, wheels=wheels, name="scripted")
        self.commands = np.asarray(commands, dtype=float)
        self.k = 0

    def reset(self):
        super().reset()
        self.k = 0

    def coefficient(self, m):
        c = self.commands[self.k % len(self.commands)]
        self.k += 1
        return c

    def force(self, m):  # no clipping here: the loop and the plant must do it
        return self.coefficient(m)


# ---------------------------------------------------------------------------------------------
# the damper never injects energy, its coefficient stays within range, F = −c·ḋ
# ---------------------------------------------------------------------------------------------
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    commands=st.lists(
        st.lists(st.floats(-1e5, 2e5, allow_nan=False), min_size=3, max_size=3),
        min_size=1,
        max_size=20,
    ),
    road_class=st.sampled_from("CDE"),
    seed=st.integers(0, 50),
    speed=st.floats(3.0, 15.0),
    wheels=st.sampled_from(["rigid", "unsprung"]),
    bandwidth=st.sampled_from([math.inf, 30.0, 8.0]),
)
def test_damper_power_never_positive_and_coefficient_in_range(
    commands, road_class, seed, speed, wheels, bandwidth
):
    spec = semi_active_spec(STATIONS, 3.0e3, 55.0e3, bandwidth)
    c = Scripted(V, spec, commands, dt=4e-3, wheels=wheels)
    road = Iso8608Road(road_class, 200.0, seed=seed)
    traj = simulate(V, road, speed, 1.6, "nonlinear", controller=c, wheels=wheels, dt=DT)
    F, dd = _stack(traj, "u"), _stack(traj, "defl_dot")
    cd = _stack(traj, "c_damper")
    # the mechanical power of the damper, from its force on the hull and the stroke velocity
    assert np.all(F * dd <= 0.0)
    assert np.all(_stack(traj, "damper_power") <= 0.0)
    assert np.all(cd >= spec.c_min) and np.all(cd <= spec.c_max)
    # the force is −c·ḋ at each sample (not a held force): to rounding of one product
    np.testing.assert_allclose(F, -cd * dd, rtol=1e-12, atol=1e-9)
    # the commands were clipped, not passed through
    cmd = _stack(traj, "c_cmd")
    assert np.all(cmd >= spec.c_min) and np.all(cmd <= spec.c_max)


def test_a_held_force_would_inject_energy():
    """Why the force is evaluated in the plant: the former skyhook, an ideal force actuator
    computing −c·ḋ at the sample and holding it (zero-order), pushes with the stroke between
    samples (F·ḋ > 0), which the semi-active damper above never does."""
    from tracksusp.active import Skyhook

    held = Skyhook(V, c_sky=30e3, c_min=3e3, c_max=55e3, stations=STATIONS, dt=0.02)
    road = Iso8608Road("D", 200.0, seed=1)
    traj = simulate(V, road, 8.0, 4.0, "nonlinear", controller=held, dt=DT)
    assert np.max(_stack(traj, "u") * _stack(traj, "defl_dot")) > 0.0


def test_valve_lag_is_first_order():
    """A step command c_min → c_max: c(t) = c_max − (c_max − c_min)·e^{−t/τ}.

    Tolerance: RK4's relative error per step for ẏ = −y/τ is |h/τ|⁵/120 (the first neglected
    Taylor term), accumulated over the n steps of the run (times the step's amplitude).
    """
    spec = semi_active_spec(STATIONS, 3.0e3, 55.0e3, 20.0)
    c = Scripted(V, spec, [[spec.c_max] * 3])
    traj = simulate(V, SineRoad(0.02, 8.0), 5.0, 0.1, "nonlinear", controller=c, dt=DT)
    tau = spec.time_constant
    t = traj.t
    want = spec.c_max - (spec.c_max - spec.c_min) * np.exp(-t / tau)
    h = traj.meta["step"]
    n = t.size * traj.meta["substeps"]
    tol = 2 * n * (h / tau) ** 5 / 120 * (spec.c_max - spec.c_min)
    for s in SFX:
        np.testing.assert_allclose(traj["c_damper" + s], want, rtol=0, atol=tol)
    assert traj["c_damper[1]"][0] == spec.c_min  # the valve starts open


# ---------------------------------------------------------------------------------------------
# limit case: c_min = c_max = μ is the passive vehicle
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "wheels,bandwidth", [("rigid", math.inf), ("rigid", 30.0), ("unsprung", 30.0)]
)
def test_point_range_is_the_passive_vehicle(wheels, bandwidth):
    """A semi-active damper with c_min = c_max = μ at the damper stations is the passive
    damper μ (symmetric, so the passive law is the linear μ·ḋ): the same trajectory on a rough
    road with lift-off, stops and hanging wheels. Tolerance: the two evaluate the same
    products in a different order (rounding, ~1e-16 per step, amplified by the run's
    non-smooth events); 1e-8 of each signal's peak."""
    sym = dataclasses.replace(
        V,
        stations=tuple(
            dataclasses.replace(s, damper=None if s.damper is None else Damper(MU, MU))
            for s in V.stations
        ),
    )
    spec = semi_active_spec(STATIONS, MU, MU, bandwidth)
    road = Iso8608Road("E", 200.0, seed=3)
    kw = dict(wheels=wheels, dt=DT)
    passive = simulate(sym, road, 10.0, 3.0, "nonlinear", **kw)
    semi = simulate(sym, road, 10.0, 3.0, "nonlinear", controller=OnOffSkyhook(sym, spec), **kw)
    lifted = max(np.max(passive[f"lift_off[{i}]"]) for i in range(1, 6))
    assert lifted == 1.0  # the road is rough enough to lift wheels (the hanging law is used)
    for name in ("z", "phi", "phi_acc", "z_acc", "acc_driver", "defl[1]", "force[5]"):
        ref = np.asarray(passive[name])
        np.testing.assert_allclose(semi[name], ref, rtol=0, atol=1e-8 * np.max(np.abs(ref)))
    for s in SFX:
        ref = np.asarray(passive["damper_force" + s])
        np.testing.assert_allclose(semi["u" + s], ref, rtol=0, atol=1e-8 * np.max(np.abs(ref)))


# ---------------------------------------------------------------------------------------------
# the laws and the projection
# ---------------------------------------------------------------------------------------------
def _measurement(x, defl_dot, nc=5):
    z = np.zeros(nc)
    return Measurement(
        t=0.0,
        x=np.asarray(x, float),
        w=z,
        wdot=z,
        defl=z,
        defl_dot=np.asarray(defl_dot, float),
        hull_acc=np.zeros(2),
        force=np.zeros(0),
        preview=lambda tau: (np.zeros((len(np.atleast_1d(tau)), nc)),) * 2,
        speed=10.0,
    )


@given(
    f=st.floats(-5e4, 5e4, allow_nan=False),
    v=st.floats(-2.0, 2.0, allow_nan=False),
)
def test_projection_is_the_nearest_damper_force(f, v):
    """``−c·ḋ`` with ``c = project_force(F, ḋ)`` is the point of the damper's force interval
    nearest to F (checked against a dense scan of the interval)."""
    c_min, c_max = SPEC.c_min, SPEC.c_max
    c = float(project_force(f, v, c_min, c_max))
    assert c_min <= c <= c_max
    lo, hi = force_bounds(v, c_min, c_max)
    assert lo <= -c * v <= hi
    scan = -np.linspace(c_min, c_max, 20001) * v
    best = np.min(np.abs(scan - f))
    assert abs(-c * v - f) <= best + 1e-9 * max(abs(f), 1.0)


def test_skyhook_laws_against_their_definitions():
    geo = hull_geometry(V, ("bounce", "pitch"))
    corners = [c for c in range(geo.n_corners) if geo.station[c] + 1 in STATIONS]
    rng = np.random.default_rng(4)
    onoff, sky, gnd = OnOffSkyhook(V, SPEC), SkyhookDamper(V, SPEC, 20e3), Groundhook(V, SPEC)
    for _ in range(200):
        x = np.concatenate([rng.normal(0, 0.02, 2), rng.normal(0, 0.3, 2)])
        dd = rng.normal(0, 0.3, 5)
        m = _measurement(x, dd)
        vh = geo.G[corners] @ x[2:]
        d = dd[corners]
        vw = vh - d
        # on-off: firm exactly when the sky damper's force −c·v_h opposes the stroke
        np.testing.assert_array_equal(onoff.step(m), np.where(vh * d > 0, SPEC.c_max, SPEC.c_min))
        want = np.where(vh * d > 0, np.clip(20e3 * vh / d, SPEC.c_min, SPEC.c_max), SPEC.c_min)
        np.testing.assert_allclose(sky.step(m), want, rtol=1e-12)
        want = np.where(
            vw * d < 0, np.clip(-SPEC.c_max * vw / d, SPEC.c_min, SPEC.c_max), SPEC.c_min
        )
        np.testing.assert_allclose(gnd.step(m), want, rtol=1e-12)


# ---------------------------------------------------------------------------------------------
# clipped-optimal LQR
# ---------------------------------------------------------------------------------------------
ACT = ActuatorSpec(STATIONS, 10e3, math.inf, True)
WIDE = semi_active_spec(STATIONS, 1e-3, 1e12, math.inf)


@pytest.fixture(scope="module")
def lqr():
    return LQR(V, ACT, dt=0.01, preview="none")


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    x=st.lists(st.floats(-0.05, 0.05), min_size=4, max_size=4),
    ratio=st.lists(st.floats(1.0, 1e5), min_size=3, max_size=3),
)
def test_clipped_lqr_equals_lqr_where_the_range_does_not_bind(lqr, x, ratio):
    """Stroke velocities chosen so that the LQR's force needs c = −F/ḋ inside a huge range:
    the damper's force −c·ḋ is the LQR's force (to rounding)."""
    clipped = ClippedLQR(lqr, WIDE, V)
    geo = hull_geometry(V, ("bounce", "pitch"))
    corners = [c for c in range(geo.n_corners) if geo.station[c] + 1 in STATIONS]
    m0 = _measurement(x, np.zeros(5))
    F = lqr.step(m0)
    assume(np.all(np.abs(F) > 1.0))  # F = 0 needs c = 0, below any valve's range
    dd = np.zeros(5)
    # any positive coefficient c_j gives the force F_j at ḋ_j = −F_j/c_j
    dd[corners] = -F / np.asarray(ratio)
    m = dataclasses.replace(m0, defl_dot=dd)
    c = clipped.step(m)
    np.testing.assert_allclose(-c * dd[corners], lqr.step(m), rtol=1e-12, atol=1e-9)


def test_clipped_lqr_in_closed_loop_gives_the_lqr_force_at_each_sample(lqr):
    """On the plant, with an ideal valve: at each controller sample where the projection does
    not bind, the damper's force (plant output) equals the LQR's force for that measurement;
    where it binds, the damper's force is at the end of its interval nearest the LQR's."""
    clipped = ClippedLQR(lqr, SPEC_IDEAL, V)
    loop = closed_loop(V, SineRoad(0.03, 6.0), 6.0, 2.0, "nonlinear", controller=clipped, dt=DT)
    y = loop.measurement
    rec = []
    while not loop.done:
        k = loop.k
        c = clipped.step(y)
        rec.append((k, c, clipped.last_force.copy(), clipped.stroke_velocity(y)))
        y = loop.make_step(c)
    traj = loop.trajectory()
    F = _stack(traj, "u")
    inside = binding = 0
    for k, c, f_lqr, v in rec:
        free = (c > SPEC_IDEAL.c_min) & (c < SPEC_IDEAL.c_max)
        np.testing.assert_allclose(F[free, k], f_lqr[free], rtol=1e-9, atol=1e-6)
        lo, hi = force_bounds(v, SPEC_IDEAL.c_min, SPEC_IDEAL.c_max)
        want = np.clip(f_lqr, lo, hi)
        np.testing.assert_allclose(F[:, k], want, rtol=1e-9, atol=1e-6)
        inside += int(free.sum())
        binding += int((~free).sum())
    assert inside > 0 and binding > 0  # both cases occurred


SPEC_IDEAL = semi_active_spec(STATIONS, 3.0e3, 55.0e3, math.inf)


# ---------------------------------------------------------------------------------------------
# semi-active MPC
# ---------------------------------------------------------------------------------------------
def test_semi_active_mpc_plans_satisfy_their_constraints():
    """Each sample's plan keeps the force of its first ``hold`` stages in the damper's
    interval at the stroke velocity measured then (later stages within the force limit) (tolerance: the MPC's own acceptance of a plan, 1e-6 of the force
    scale), the bounds bind on some samples, and the command gives the plan's first force."""
    act = design_actuator(SPEC_IDEAL, 10e3)
    mpc = SemiActiveMPC(V, SPEC_IDEAL, act, dt=0.02, horizon=12, preview=3.0)
    loop = closed_loop(V, Iso8608Road("D", 300.0, seed=5), 8.0, 3.0, "nonlinear",
                       controller=mpc, dt=DT)  # fmt: skip
    y = loop.measurement
    tol = 1e-6 * act.force_limit
    bound_active = 0
    steps = 0
    while not loop.done:
        c = mpc.step(y)
        v = mpc._semi.stroke_velocity(y)
        lo, hi = mpc.last_bounds
        want_lo, want_hi = force_bounds(v, SPEC_IDEAL.c_min, SPEC_IDEAL.c_max)
        np.testing.assert_allclose(lo, np.clip(want_lo, -10e3, 10e3))
        np.testing.assert_allclose(hi, np.clip(want_hi, -10e3, 10e3))
        U = mpc.last_plan
        H = mpc.hold  # stages bounded by the measured velocity; later ones by ±force_limit
        assert np.all(U[:H] >= lo - tol) and np.all(U[:H] <= hi + tol)
        assert np.all(np.abs(U[H:]) <= act.force_limit + tol)
        bound_active += int(np.any((U[:H] <= lo + tol) | (U[:H] >= hi - tol)))
        np.testing.assert_allclose(-c * v, np.clip(mpc.last_force, lo, hi), rtol=1e-9, atol=1e-6)
        steps += 1
        y = loop.make_step(c)
    assert mpc.stats()["fallbacks"] == 0
    assert bound_active > steps // 4  # the constraints matter


# ---------------------------------------------------------------------------------------------
# on-off skyhook calms the hull (Karnopp, Crosby and Harwood 1974)
# ---------------------------------------------------------------------------------------------
def test_on_off_skyhook_reduces_hull_velocity():
    """On an ISO 8608 road (waviness 2: a white road-velocity spectrum, the input of the skyhook
    theory) the hull's absolute velocity at the damper stations, r.m.s., is lower with on-off
    skyhook than with the passive dampers: the sky damper damps the hull modes without
    transmitting the road's velocity through the damper while the hull moves with it."""
    road = Iso8608Road("C", 600.0, seed=7)
    geo = hull_geometry(V, ("bounce", "pitch"))
    corners = [c for c in range(geo.n_corners) if geo.station[c] + 1 in STATIONS]
    G = geo.G[corners]

    def hull_velocity_rms(traj):
        k = traj.t >= 2.0
        vel = G @ np.vstack([traj["z_dot"][k], traj["phi_dot"][k]])
        return np.sqrt(np.mean(vel**2))

    passive = simulate(V, road, 40 / 3.6, 12.0, "nonlinear", dt=DT)
    sky = simulate(V, road, 40 / 3.6, 12.0, "nonlinear", controller=OnOffSkyhook(V, SPEC), dt=DT)
    assert hull_velocity_rms(sky) < 0.85 * hull_velocity_rms(passive)


# ---------------------------------------------------------------------------------------------
# design file
# ---------------------------------------------------------------------------------------------
def test_bundled_active_design_has_semi_active_dampers():
    d = load_design("designs/m113_active.toml")
    assert isinstance(d.semi_active, SemiActiveSpec)
    assert d.semi_active.stations == V.damper_stations
    assert 0.1 * MU <= d.semi_active.c_min <= 0.2 * MU
    assert 3.0 * MU <= d.semi_active.c_max <= 4.0 * MU
    assert 20.0 <= d.semi_active.bandwidth_hz <= 50.0
    for key in ("c_min", "c_max", "bandwidth_hz"):
        assert f"semi_active.{key}" in d.assumptions
    assert loads_design(d.to_toml()) == d


@pytest.mark.parametrize(
    "table,field",
    [
        ({"c_max": 5e4}, "semi_active.c_min"),
        ({"c_min": 1e3}, "semi_active.c_max"),
        ({"c_min": 0.0, "c_max": 5e4}, "semi_active.c_min"),
        ({"c_min": 6e4, "c_max": 5e4}, "semi_active.c_min"),
        ({"c_min": 1e3, "c_max": math.inf}, "semi_active.c_max"),
        ({"c_min": 1e3, "c_max": "big"}, "semi_active.c_max"),
        ({"c_min": 1e3, "c_max": 5e4, "bandwidth_hz": -1.0}, "semi_active.bandwidth_hz"),
        ({"c_min": 1e3, "c_max": 5e4, "stations": [9]}, "semi_active.stations[0]"),
        ({"c_min": 1e3, "c_max": 5e4, "valve": 1}, "semi_active.valve"),
    ],
)
def test_semi_active_table_errors_name_the_field(table, field):
    with pytest.raises(DesignError) as e:
        parse_semi_active_section(table, "semi_active", ".", V)
    assert e.value.field == field


def test_semi_active_defaults_and_linear_model_refused():
    spec = default_semi_active(V)
    assert spec.stations == (1, 2, 5)
    assert spec.c_min == pytest.approx(0.2 * MU) and spec.c_max == pytest.approx(3.5 * MU)
    with pytest.raises(DesignError) as e:
        simulate(V, SineRoad(0.05, 8.0), 5.0, 1.0, "linear", controller=OnOffSkyhook(V, spec))
    assert e.value.field == "model"


# ---------------------------------------------------------------------------------------------
# the comparison study and its power figures
# ---------------------------------------------------------------------------------------------
def test_semiactive_comparison_power_columns():
    """One short drive: the dampers' dissipated power of the passive run equals the damper law
    integrated independently (Σ sides·μ(ḋ)·ḋ² from the stroke velocities alone, μ1 in
    compression, μ2 in extension; a hanging wheel's damper dissipates too); the semi-active damper
    needs no actuator power; the active LQR dissipates nothing in dampers (it replaced them)
    and its positive power is at most its r.m.s. power."""
    from tracksusp.road import RoadCase
    from tracksusp.study.semiactive import semiactive_comparison, suspension_power

    case = RoadCase("class_c", Iso8608Road("C", 200.0, seed=11), (8.0,))
    table = semiactive_comparison(
        V,
        [case],
        spec=SPEC,
        laws=("onoff_skyhook", "clipped_lqr"),
        active=("lqr",),
        wheels="rigid",
        duration=3.0,
        settle=0.5,
    )
    assert list(table["controller"]) == ["passive", "onoff_skyhook", "clipped_lqr", "lqr"]
    assert list(table["kind"]) == ["passive", "semi-active", "semi-active", "active"]
    semi = table[table["kind"] == "semi-active"]
    assert np.all(semi["actuator_power_rms"] == 0.0) and np.all(semi["dissipated_power"] > 0)
    assert np.all((semi["c_mean"] >= SPEC.c_min) & (semi["c_mean"] <= SPEC.c_max))
    act = table[table["kind"] == "active"].iloc[0]
    assert act["dissipated_power"] == 0.0
    assert 0.0 < act["actuator_positive_power"] <= act["actuator_power_rms"]
    # the passive run, independently
    traj = simulate(V, case.road, 8.0, 3.0, "nonlinear", wheels="rigid", dt=DT)
    k = traj.t >= 0.5
    p = 0.0
    for i in STATIONS:
        dd = np.asarray(traj[f"defl_dot[{i}]"])[k]
        d = V.stations[i - 1].damper
        mu = np.where(dd < 0.0, d.compression, d.rebound)  # ḋ < 0: compression
        p = p + 2.0 * mu * dd**2
    want = float(np.mean(p))
    got = table.iloc[0]["dissipated_power"]
    assert got == pytest.approx(want, rel=1e-9)
    assert suspension_power(traj, V)["actuator_power_rms"] == 0.0
