"""Load cases, imperfect sensors/preview/actuators and the robustness study.

Physics checked against derivations made here, not against the code's output: the parallel-axis
theorem both ways (about the new CG, and about the old CG then back), the static pitch of a
linear-spring hull from its two equilibrium equations (in the loaded and in the empty frame),
the steady offset a sensor bias gives a state-feedback loop (from the spring statics), and
the noise level by its sample standard deviation.
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import tracksusp
from tracksusp.active import LQR, ActuatorSpec
from tracksusp.active.faults import (
    REFERENCE_NOISE,
    ActuatorFailure,
    Perturbed,
    PreviewError,
    SensorError,
    sensor_error,
)
from tracksusp.active.preview import road_preview
from tracksusp.cli import main
from tracksusp.design import load_design, loads_design
from tracksusp.errors import DesignError
from tracksusp.linear import linear_model
from tracksusp.loadcase import LoadCase, apply_load_case, loaded_cg
from tracksusp.report.blocks import ReportContext, Table
from tracksusp.report.sections import SECTIONS
from tracksusp.report.sections import robustness as section
from tracksusp.road import Flat, Iso8608Road, RoadCase
from tracksusp.sim import closed_loop
from tracksusp.study.robustness import (
    QUICK_GRID,
    RobustnessGrid,
    axis_effects,
    feedback_loop,
    grid_size,
    linear_checks,
    robustness_table,
    worst_case,
)
from tracksusp.vehicle import GRAVITY, CrewPoint

G = GRAVITY


@pytest.fixture(scope="module")
def design():
    return load_design("m113_active")


# ---------------------------------------------------------------------------------------------
# load cases
# ---------------------------------------------------------------------------------------------
def test_load_case_hand_computation(vehicle):
    v = dataclasses.replace(vehicle, sprung_mass=1000.0, pitch_inertia=2000.0, roll_inertia=800.0)
    case = LoadCase("p", 250.0, (-2.0, 0.0, 1.0), pitch_inertia=10.0, roll_inertia=5.0)
    out = apply_load_case(v, case)
    # M = 1250; CG at 250·(−2, 0, 1)/1250 = (−0.4, 0, 0.2)
    assert out.sprung_mass == 1250.0
    # J_y' = 2000 + 1000·(0.4² + 0.2²) + 10 + 250·(1.6² + 0.8²) = 2000 + 200 + 10 + 800
    assert out.pitch_inertia == pytest.approx(3010.0, rel=1e-14)
    # J_x' = 800 + 1000·0.2² + 5 + 250·0.8² = 800 + 40 + 5 + 160
    assert out.roll_inertia == pytest.approx(1005.0, rel=1e-14)
    np.testing.assert_allclose(out.x, vehicle.x + 0.4, rtol=0, atol=1e-15)
    drv = out.driver
    assert (drv.x, drv.y, drv.z) == pytest.approx(
        (vehicle.driver.x + 0.4, vehicle.driver.y, vehicle.driver.z - 0.2), abs=1e-15
    )
    # what does not depend on the CG is unchanged
    assert out.stiffness.tolist() == vehicle.stiffness.tolist()
    assert out.damping.tolist() == vehicle.damping.tolist()


@settings(max_examples=40, deadline=None)
@given(
    mp=st.floats(1.0, 5000.0),
    xp=st.floats(-2.0, 2.0),
    zp=st.floats(-1.0, 1.5),
    jp=st.floats(0.0, 2000.0),
)
def test_parallel_axis_both_ways(vehicle, mp, xp, zp, jp):
    """Inertia about the new CG = (inertia about the old CG) − M·|r_c|² (Steiner backwards)."""
    out = apply_load_case(vehicle, LoadCase("p", mp, (xp, 0.0, zp), jp, 0.5 * jp))
    M = vehicle.sprung_mass + mp
    xc, zc = mp * xp / M, mp * zp / M
    about_old_y = vehicle.pitch_inertia + jp + mp * (xp**2 + zp**2)
    about_old_x = vehicle.roll_inertia + 0.5 * jp + mp * zp**2
    assert out.pitch_inertia == pytest.approx(about_old_y - M * (xc**2 + zc**2), rel=1e-12)
    assert out.roll_inertia == pytest.approx(about_old_x - M * zc**2, rel=1e-12)
    # the first moment of mass about the new CG vanishes
    assert vehicle.sprung_mass * (0.0 - xc) + mp * (xp - xc) == pytest.approx(0.0, abs=1e-9)


def _static_pitch(k, x, mass, moment):
    """Solve 2Σk(z + xφ) = −m g, 2Σk x(z + xφ) = moment by Cramer's rule (hand derivation)."""
    s0, s1, s2 = np.sum(k), np.sum(k * x), np.sum(k * x * x)
    det = 4.0 * (s0 * s2 - s1 * s1)
    f, mom = -mass * G, moment
    z = (f * 2 * s2 - 2 * s1 * mom) / det
    phi = (2 * s0 * mom - 2 * s1 * f) / det
    return z, phi


def test_static_pitch_closed_form(vehicle):
    """The loaded hull's static pitch (the linear model's equilibrium) against the two
    equilibrium equations of a linear-spring hull, in the loaded frame (weight at the CG) and
    in the empty frame (payload weight at its own position): one tilt, two derivations."""
    case = LoadCase("troops", 1210.0, (-0.9, 0.0, 0.3))
    loaded = apply_load_case(vehicle, case)
    rest = linear_model(loaded).static_equilibrium()
    k = vehicle.stiffness
    _, phi_loaded_frame = _static_pitch(k, loaded.x, loaded.sprung_mass, 0.0)
    z0, phi_empty_frame = _static_pitch(
        k, vehicle.x, loaded.sprung_mass, -case.mass * G * case.position[0]
    )
    assert float(rest.q[1]) == pytest.approx(phi_loaded_frame, rel=1e-12)
    assert float(rest.q[1]) == pytest.approx(phi_empty_frame, rel=1e-10)
    # the loaded CG sinks by z0 + x_c·φ (its point on the empty hull)
    xc = loaded_cg(vehicle, case)[0]
    assert float(rest.q[0]) == pytest.approx(z0 + xc * phi_empty_frame, rel=1e-10)
    # a payload aft of the CG lifts the nose more than the empty hull's own trim does
    assert float(rest.q[1]) > float(linear_model(vehicle).static_equilibrium().q[1])


def test_design_file_load_cases(design):
    (case,) = design.load_cases
    assert case.name == "troops" and case.mass == 1210.0
    shift = loaded_cg(design.vehicle, case)
    assert shift[0] < 0 and shift[2] > 0  # aft and up
    assert any(c.name == "troop_rear" for c in apply_load_case(design.vehicle, case).crew)
    assert design.to_toml()  # writes back what it read


BASE = """
[design]
name = "t"
[vehicle]
sprung_mass = 7819.24
pitch_inertia = 27287.61
roll_inertia = 13983.08
track_width = 2.159
[vehicle.station_defaults]
stiffness = 133.0e3
[[vehicle.stations]]
x = 1.3
[[vehicle.stations]]
x = 0.0
[[vehicle.stations]]
x = -1.3
"""


def test_cg_shift_equals_position():
    d = loads_design(BASE + "[[load_cases]]\nname='a'\nmass=500.0\ncg_shift=[-0.1, 0.0, 0.05]\n")
    (case,) = d.load_cases
    np.testing.assert_allclose(loaded_cg(d.vehicle, case), [-0.1, 0.0, 0.05], rtol=1e-13)


@pytest.mark.parametrize(
    ("block", "field"),
    [
        ("name='a'\nmass=-1.0\n", "load_cases[1].mass"),
        ("name='a'\nmass='x'\n", "load_cases[1].mass"),
        ("name='a'\n", "load_cases[1].mass"),
        ("name='a'\nmass=1.0\nposition=[0, 0.5, 0]\n", "load_cases[1].position[2]"),
        ("name='a'\nmass=1.0\nposition=[0, 0]\n", "load_cases[1].position"),
        ("name='a'\nmass=1.0\nposition=[0,0,0]\ncg_shift=[0,0,0]\n", "load_cases[1].cg_shift"),
        ("name='a'\nmass=0.0\ncg_shift=[0.1,0,0]\n", "load_cases[1].mass"),
        ("name='a'\nmass=1.0\nfoo=1\n", "load_cases[1].foo"),
        ("name='nominal'\nmass=1.0\n", "load_cases[1].name"),
        ("name='a b'\nmass=1.0\n", "load_cases[1].name"),
        ("name='a'\nmass=1.0\npitch_inertia=-2.0\n", "load_cases[1].pitch_inertia"),
        ("name='a'\nmass=1.0\n[[load_cases.crew]]\nname='1x'\nx=0\n", "load_cases[1].crew[1].name"),
        ("name='a'\nmass=1.0e6\nposition=[-1.3,0,0]\n", "load_cases[1]"),
    ],
)
def test_load_case_errors(block, field):
    with pytest.raises(DesignError) as err:
        loads_design(BASE + "[[load_cases]]\n" + block)
    assert err.value.field == field


def test_load_case_duplicate_name():
    text = BASE + "[[load_cases]]\nname='a'\nmass=1.0\n" * 2
    with pytest.raises(DesignError, match="load_cases\\[2\\].name"):
        loads_design(text)


# ---------------------------------------------------------------------------------------------
# perturbations
# ---------------------------------------------------------------------------------------------
ACT = ActuatorSpec((1, 2, 3, 4, 5), 10e3, 10.0, True)


@pytest.fixture(scope="module")
def lqr(vehicle):
    return LQR(vehicle, ACT, dt=0.02, preview=3.0)


@pytest.fixture(scope="module")
def road():
    return Iso8608Road("D", 400.0, seed=3)


def _arr(traj) -> np.ndarray:
    return np.stack([traj[n] for n in traj.signals])


def _run(vehicle, road, c, T=3.0, speed=8.0, model="linear"):
    return tracksusp.simulate(vehicle, road, speed, T, model=model, controller=c, dt=2e-3)


def test_no_error_is_the_nominal_run_bit_for_bit(vehicle, road, lqr):
    nominal = _run(vehicle, road, lqr)
    for wrapped in (
        Perturbed(lqr, vehicle),
        Perturbed(lqr, vehicle, sensor=SensorError(), preview=PreviewError(), failure=None),
        Perturbed(lqr, vehicle, sensor=sensor_error(0.0, 0.0, seed=5), preview=PreviewError(0, 0)),
    ):
        run = _run(vehicle, road, wrapped)
        assert run.signals == nominal.signals
        assert np.array_equal(_arr(run), _arr(nominal))


def test_failed_actuator_zero_and_stuck(vehicle, road, lqr):
    nominal = _run(vehicle, road, lqr)
    zero = _run(vehicle, road, Perturbed(lqr, vehicle, failure=ActuatorFailure(2, "zero")))
    assert np.all(zero["u_cmd[2]"] == 0.0) and np.all(zero["u[2]"] == 0.0)
    assert np.any(zero["u[1]"] != 0.0)
    t_fail = 1.0
    stuck = _run(
        vehicle, road, Perturbed(lqr, vehicle, failure=ActuatorFailure(2, "stuck", t_fail))
    )
    t = stuck.t
    before, after = t < t_fail - 1e-9, t >= t_fail - 1e-9
    # identical to the nominal run until it fails ...
    np.testing.assert_array_equal(_arr(stuck)[:, before], _arr(nominal)[:, before])
    # ... then holds the command of the failure sample for ever
    held = nominal["u_cmd[2]"][np.argmax(after)]
    assert held != 0.0
    np.testing.assert_array_equal(stuck["u_cmd[2]"][after], held)
    # the lagged force tends to it: u = held + (u(t_f) − held)·e^{−(t − t_f)/τ}
    tau = ACT.time_constant
    u0 = nominal["u[2]"][np.argmax(after)]
    expect = held + (u0 - held) * np.exp(-(t[after] - t[after][0]) / tau)
    np.testing.assert_allclose(stuck["u[2]"][after], expect, rtol=1e-9, atol=1e-9 * abs(held))


def test_failure_at_an_undriven_station_changes_nothing(vehicle, road):
    act = ActuatorSpec((1, 5), 10e3, 10.0, True)
    c = LQR(vehicle, act, dt=0.02, preview="none")
    a = _run(vehicle, road, c, T=1.0)
    b = _run(vehicle, road, Perturbed(c, vehicle, failure=ActuatorFailure(3, "zero")), T=1.0)
    assert np.array_equal(_arr(a), _arr(b))


def test_distance_error_of_one_preview_sample_is_a_shifted_road(vehicle, road, lqr):
    """δ = V·dt: the controller's known road ξ equals ξ on the road moved back by δ, and the
    nominal ξ one sample later (the preview's shift register moves by one)."""
    V = 8.0
    delta = V * lqr.dt
    loop = closed_loop(vehicle, road, V, 2.0, "linear", controller=lqr, dt=2e-3)
    shifted = closed_loop(
        vehicle, road, V, 2.0, "linear", controller=lqr, dt=2e-3, start=loop.view.start + delta
    )
    rp = road_preview(lqr.model.corner_x, V, lqr.dt, 3.0)
    wrapped = Perturbed(lqr, vehicle, preview=PreviewError(distance_error=delta))
    m0 = loop.measurement
    xi_err = rp.from_measurement(wrapped.perturb(m0))
    xi_shift = rp.from_measurement(shifted.measurement)
    np.testing.assert_allclose(xi_err, xi_shift, rtol=1e-9, atol=1e-12)
    m1 = loop.make_step(np.zeros(5))
    np.testing.assert_allclose(xi_err, rp.from_measurement(m1), rtol=1e-9, atol=1e-12)
    assert not np.allclose(xi_err, rp.from_measurement(m0))


def test_sensor_bias_gives_the_static_offset(vehicle):
    """A pitch-angle bias b on a rigid-wheel LQR: u = −K_q q − K_φ b − K_f f at rest with f = u,
    and the springs carry what the actuators push, K_s q = 2 Gᵀ u (G rows (1, x_i)), so
    (I + K_f + 2 K_q K_s⁻¹ Gᵀ) u = −K_φ b. The simulated loop settles there."""
    c = LQR(vehicle, ACT, dt=0.02, preview="none", wheels="rigid")
    b = 0.01
    run = tracksusp.simulate(
        vehicle,
        Flat(),
        8.0,
        12.0,
        model="linear",
        controller=Perturbed(c, vehicle, sensor=SensorError(bias={"phi": b})),
        wheels="rigid",
        dt=2e-3,
    )
    states = c.model.states
    K = c.K
    Kq = K[:, [states.index("z"), states.index("phi")]]
    Kf = K[:, [states.index(f"f[{i}]") for i in range(1, 6)]]
    Kphi = K[:, states.index("phi")]
    Gm = np.column_stack([np.ones(5), vehicle.x])
    Ks = 2.0 * Gm.T @ np.diag(vehicle.stiffness) @ Gm
    u = np.linalg.solve(np.eye(5) + Kf + 2.0 * Kq @ np.linalg.solve(Ks, Gm.T), -Kphi * b)
    q = np.linalg.solve(Ks, 2.0 * Gm.T @ u)
    assert abs(q[1]) > 1e-4  # a visible offset
    assert run["phi"][-1] == pytest.approx(q[1], rel=1e-6)
    assert run["z"][-1] == pytest.approx(q[0], rel=1e-6)
    np.testing.assert_allclose([run[f"u[{i}]"][-1] for i in range(1, 6)], u, rtol=1e-6)


def test_sensor_noise_level_and_seed(vehicle, lqr, road):
    loop = closed_loop(vehicle, road, 8.0, 1.0, "linear", controller=lqr, dt=2e-3)
    m = loop.measurement
    w = Perturbed(lqr, vehicle, sensor=sensor_error(2.0, 0.0, seed=7))
    draws = np.array([w.perturb(m).x - m.x for _ in range(4000)])
    states = linear_model(vehicle, lqr.dofs, lqr.wheels, ACT.stations).system.state_labels
    expect = [2.0 * REFERENCE_NOISE["x"][tracksusp.signals.unit(s)] for s in states]
    # sample std of n normal draws: relative standard error 1/sqrt(2n) = 1.1 %; 5 of them
    np.testing.assert_allclose(draws.std(axis=0), expect, rtol=5 / math.sqrt(2 * 4000))
    w.reset()
    again = np.array([w.perturb(m).x - m.x for _ in range(10)])
    np.testing.assert_array_equal(again, draws[:10])
    other = Perturbed(lqr, vehicle, sensor=sensor_error(2.0, 0.0, seed=8)).perturb(m).x - m.x
    assert not np.array_equal(other, draws[0])


def test_bad_perturbations(vehicle, lqr, road):
    with pytest.raises(DesignError, match="failure.mode"):
        ActuatorFailure(1, "melted")
    with pytest.raises(DesignError, match="failure.station"):
        Perturbed(lqr, vehicle, failure=ActuatorFailure(9))
    with pytest.raises(DesignError, match="preview.height_noise"):
        PreviewError(-1.0)
    w = Perturbed(lqr, vehicle, sensor=SensorError(noise={"nosuch": 1.0}))
    loop = closed_loop(vehicle, road, 8.0, 1.0, "linear", controller=lqr, dt=2e-3)
    with pytest.raises(DesignError, match="sensor.noise.nosuch"):
        w.perturb(loop.measurement)


# ---------------------------------------------------------------------------------------------
# the study
# ---------------------------------------------------------------------------------------------
def test_linear_checks_match_the_controllers_own_poles(vehicle, lqr):
    rho = float(np.max(np.abs(lqr.closed_loop_poles())))
    out = linear_checks(lqr, vehicle)
    assert out["cl_stable"] is True
    assert out["cl_spectral_radius"] == pytest.approx(rho, rel=1e-12)
    # a failed actuator removes its input column: the same as the gain with that row zeroed
    m = lqr.model
    K = lqr.K.copy()
    K[0] = 0.0
    rho_fail = float(np.max(np.abs(np.linalg.eigvals(m.Phi - m.Gamma @ K))))
    failed = linear_checks(lqr, vehicle, ActuatorFailure(1))
    assert failed["cl_spectral_radius"] == pytest.approx(rho_fail, rel=1e-12)


SMALL = RobustnessGrid(
    speeds=(6.0, 9.0),
    bandwidths_hz=(5.0,),  # the nominal (as designed) is added
    sensor_noise=(1.0,),  # 0 is added
    sensor_bias=(0.0,),
    preview_height_noise=(0.0,),
    preview_distance_error=(0.0,),
    failures=(ActuatorFailure(2, "zero"),),  # None is added
    duration=1.0,
)


@pytest.fixture(scope="module")
def small_table(design):
    return robustness_table(design, SMALL, ["lqr"], model="linear", executor="serial")


def test_full_factorial(design, small_table):
    # controllers 2 (passive added) × loads 2 × road 1 × speeds 2 × bw 2 × noise 2 × fail 2
    n = 2 * 2 * 1 * 2 * 2 * 2 * 2
    assert len(small_table) == n == grid_size(design, SMALL, ["lqr"])
    axes = ["controller", "load_case", "road", "speed", "bandwidth_hz", "sensor_noise", "failure"]
    assert not small_table[axes].astype(str).duplicated().any()
    assert set(small_table["status"]) == {"ok"}
    # the troops' rear seat is assessed too: its absorbed power is part of the crew maximum
    troops = small_table[small_table.load_case == "troops"]
    assert (troops["absorbed_power_max"] >= troops["absorbed_power"]).all()
    nominal = small_table[
        (small_table.load_case == "nominal")
        & small_table.bandwidth_hz.isna()
        & (small_table.sensor_noise == 0)
        & (small_table.failure == "none")
    ]
    assert len(nominal) == 2 * 2 and np.all(nominal["pitch_acc_ratio"] == 1.0)
    # the passive vehicle cannot see sensors or actuators: one run per load, road and speed
    p = small_table[small_table.controller == "passive"]
    assert p.groupby(["load_case", "speed"])["pitch_acc_rms"].nunique().max() == 1
    eff = axis_effects(small_table)
    assert set(eff["axis"]) == {"load_case", "bandwidth_hz", "sensor_noise", "failure"}
    at_nominal = eff[eff["level"].isin(["nominal", "as designed", "0", "none"])]
    assert np.all(at_nominal["alone"] == 1.0)  # every other axis nominal: the reference itself
    w = worst_case(small_table)
    assert list(w["controller"]) == ["passive", "lqr"]
    assert (w["runs"] == n // 2).all()


def test_serial_equals_process_pool_and_dask(design, small_table):
    pooled = robustness_table(design, SMALL, ["lqr"], model="linear", executor="process", workers=2)
    pd.testing.assert_frame_equal(pooled, small_table)
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        on_dask = robustness_table(design, SMALL, ["lqr"], model="linear", client=client)
    pd.testing.assert_frame_equal(on_dask, small_table)


def test_grid_errors(design):
    with pytest.raises(DesignError, match="load_cases"):
        grid_size(design, RobustnessGrid(load_cases=("nosuch",)))
    with pytest.raises(DesignError, match="sensor_noise"):
        grid_size(design, RobustnessGrid(sensor_noise=(-1.0,)))
    with pytest.raises(DesignError, match="roads"):
        grid_size(design, RobustnessGrid(roads=("nosuch",)))
    assert grid_size(design, RobustnessGrid(roads=(RoadCase("r", Flat(), (5.0,)),))) > 0


def test_report_section_shows_the_api_worst_case(design, monkeypatch):
    tiny = RobustnessGrid(
        load_cases=(),
        speeds=(8.0,),
        bandwidths_hz=(),
        sensor_noise=(),
        sensor_bias=(),
        preview_height_noise=(),
        preview_distance_error=(),
        failures=(ActuatorFailure(1, "zero"),),
        duration=1.0,
    )
    monkeypatch.setattr(section, "QUICK_GRID", tiny)
    ctx = ReportContext(design)
    s = SECTIONS["robustness"](ctx)
    names = [*design.controllers, *section.REPORT_SEMI_ACTIVE]
    worst = worst_case(robustness_table(design, tiny, names))
    shown = ctx.metrics["robustness"]["worst_pitch_acc_ratio"]
    assert shown == dict(zip(worst["controller"], worst["worst"], strict=True))
    assert set(shown) == set(design.controllers) | {"passive"} | set(section.REPORT_SEMI_ACTIVE)
    (table,) = [b for b in s.blocks if isinstance(b, Table) and b.name == "robustness_worst_case"]
    assert list(table.frame["controller"]) == list(worst["controller"])
    # the margins table: every linear controller's weakest loop, each closed loop stable
    (margins,) = [b for b in s.blocks if isinstance(b, Table) and b.name == "robustness_margins"]
    assert set(margins.frame["closed loop"]) == {"stable"}
    assert set(margins.frame["controller"]) == set(design.controllers) - {"passive"}


def test_cli(design, capsys, tmp_path):
    assert main(["robustness", "m113_active", "--load-cases", "nosuch"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("tracksusp robustness: error: load_cases") and len(err) == 1
    out = tmp_path / "r.csv"
    args = ["robustness", "m113_active", "--quick", "--controllers", "passive", "--json"]
    assert main(args + ["--csv", str(out), "--workers", "1"]) == 0
    doc = json.loads(capsys.readouterr().out, parse_constant=pytest.fail)  # no NaN in JSON
    n = grid_size(design, QUICK_GRID, ["passive"])
    assert set(doc) == {"command", "design", "rows", "worst_case"} and len(doc["rows"]) == n
    assert len(pd.read_csv(out)) == n


@pytest.mark.parametrize("failure", [None, ActuatorFailure(4, "zero")])
def test_feedback_loop_is_the_simulated_linear_loop(vehicle, failure):
    """On a flat road the sampled linear plant under the LQR moves exactly by the loop matrix
    of the linear checks: X_{k+1} = A X_k, with a 3 Hz plant actuator against the 10 Hz design
    and the loaded vehicle (the design on the empty one)."""
    c = LQR(vehicle, ACT, dt=0.02, preview="none", wheels="rigid")
    loaded = apply_load_case(vehicle, LoadCase("p", 1210.0, (-0.9, 0.0, 0.3)))
    wrapped = Perturbed(c, loaded, bandwidth_hz=3.0, failure=failure)
    A, states = feedback_loop(wrapped, loaded, failure)
    traj = tracksusp.simulate(
        loaded, Flat(), 8.0, 1.0, model="linear", controller=wrapped, wheels="rigid",
        dt=2e-3, phi0=0.02, z0=-0.01,
    )  # fmt: skip
    names = [s.replace("f[", "u[") for s in states]
    X = np.stack([traj[n] for n in names])[:, ::10]  # at the controller samples
    np.testing.assert_allclose(X[:, 1:], A @ X[:, :-1], rtol=0, atol=1e-9 * np.abs(X).max())
    assert np.abs(X[:, -1]).max() > 1e-6  # still moving: the test is not of zeros


def test_bias_by_unit_reaches_only_those_states(vehicle, lqr, road):
    loop = closed_loop(vehicle, road, 8.0, 1.0, "linear", controller=lqr, dt=2e-3)
    m = loop.measurement
    w = Perturbed(lqr, vehicle, sensor=SensorError(bias={"x": {"rad": 0.01}, "defl": 2e-3}))
    p = w.perturb(m)
    states = linear_model(vehicle, lqr.dofs, lqr.wheels, ACT.stations).system.state_labels
    expect = np.array([0.01 if s == "phi" else 0.0 for s in states])
    np.testing.assert_allclose(p.x - m.x, expect, rtol=0, atol=1e-15)
    np.testing.assert_allclose(p.defl - m.defl, 2e-3, rtol=0, atol=1e-15)
    assert np.array_equal(p.defl_dot, m.defl_dot) and np.array_equal(p.hull_acc, m.hull_acc)


def test_load_case_crew_point_replaces_by_name(vehicle):
    seat = CrewPoint("driver", 1.0, 0.0, 0.5)
    out = apply_load_case(vehicle, LoadCase("c", 100.0, (0.0, 0.0, 0.0), crew=(seat,)))
    assert [c.name for c in out.crew] == [c.name for c in vehicle.crew]
    assert (out.driver.x, out.driver.z) == (1.0, 0.5)  # CG unmoved: payload at the CG


def test_margin_table_shares_equal_loops_and_sees_the_load_case():
    """Controllers with the same feedback gain (LQR with and without preview, the MPC's
    linear region) get identical margins; a load case changes the plant, so it changes the
    LQR's margins, and every linear loop of the bundled design is stable (its spectral radius
    from linear_checks below 1 agrees)."""
    from tracksusp.study.robustness import margin_table

    design = load_design("m113_active")
    m = margin_table(design, ["lqr", "lqr_nopreview"])
    a = m[m.controller == "lqr"].reset_index(drop=True)
    b = m[m.controller == "lqr_nopreview"].reset_index(drop=True)
    cols = ["disk_margin", "gain_margin_db", "peak_sensitivity"]
    np.testing.assert_array_equal(a[cols].to_numpy(), b[cols].to_numpy())
    nominal = a[a.load_case == "nominal"]["disk_margin"].to_numpy()
    loaded = a[a.load_case != "nominal"]["disk_margin"].to_numpy()
    assert loaded.size == nominal.size and np.max(np.abs(loaded - nominal)) > 1e-3
    assert m["closed_loop_stable"].all()
    # α = 1/||S - 1/2||∞ ≤ 2/(... ) bound: a disk margin α guarantees |S| ≤ 1/α + 1/2
    assert (m["peak_sensitivity"] <= 1.0 / m["disk_margin"] + 0.5 + 1e-9).all()
