"""The sweep engine (seeds, executors, checkpoint/resume, errors) and the study physics."""

from __future__ import annotations

import functools
import math

import numpy as np
import pandas as pd
import pytest

from tracksusp.errors import DesignError, NumericalError
from tracksusp.road import Iso8608Road, SineRoad
from tracksusp.study import (
    SweepInterrupted,
    case_seed,
    make_cases,
    run_cases,
    sweep,
)
from tracksusp.vehicle import scale_stiffness


# ---------------------------------------------------------------------------------------------
# simple case functions (module level: process pools pickle them by name)
# ---------------------------------------------------------------------------------------------
def _draw(case):
    """A 'random road' summary: the mean of 1000 normal draws from the case seed, and x·y."""
    rng = np.random.default_rng(case.seed)
    return {
        "draw": float(rng.standard_normal(1000).mean()),
        "xy": case.values["x"] * case.values["y"],
    }


def _fails_on_odd(case):
    if case.values["x"] % 2:
        raise NumericalError("odd x", time=1.5)
    return {"x2": case.values["x"] ** 2}


def _interrupt_at(stop, case):
    if case.index == stop:
        raise KeyboardInterrupt
    return {"x2": float(case.values["x"]) ** 2}


AXES = {"x": [1, 2, 3, 4, 5], "y": [0.5, 1.5, 2.5]}


# ---------------------------------------------------------------------------------------------
# engine
# ---------------------------------------------------------------------------------------------
def test_grid_order_and_seed_sharing():
    cases = make_cases(AXES, seed=7, seed_axes=["x"])
    assert len(cases) == 15
    assert [c.values for c in cases[:4]] == [
        {"x": 1, "y": 0.5},
        {"x": 1, "y": 1.5},
        {"x": 1, "y": 2.5},
        {"x": 2, "y": 0.5},
    ]
    # seed depends only on x: common random numbers across y
    for c in cases:
        assert c.seed == case_seed(7, AXES["x"].index(c.values["x"]))
    assert len({c.seed for c in cases}) == 5
    every = make_cases(AXES, seed=7)
    assert len({c.seed for c in every}) == 15
    assert len({c.key for c in every}) == 15
    # a different base seed changes every seed; the same one reproduces them
    assert {c.seed for c in make_cases(AXES, seed=8)}.isdisjoint({c.seed for c in every})
    assert [c.seed for c in make_cases(AXES, seed=7)] == [c.seed for c in every]


def test_same_results_serially_and_on_a_process_pool():
    cases = make_cases(AXES, seed=3)
    a = run_cases(_draw, cases, executor="serial", progress=False)
    b = run_cases(_draw, cases, executor="process", workers=2, chunksize=2, progress=False)
    pd.testing.assert_frame_equal(a, b)
    assert list(a["case"]) == list(range(15))
    assert np.allclose(a["xy"], a["x"] * a["y"])


def test_same_results_on_a_dask_cluster():
    distributed = pytest.importorskip("distributed")
    cases = make_cases(AXES, seed=3)
    a = run_cases(_draw, cases, executor="serial", progress=False)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        b = run_cases(_draw, cases, client=client, chunksize=4, progress=False)
    pd.testing.assert_frame_equal(a, b)


def test_failing_cases_are_reported_not_fatal():
    df = run_cases(
        _fails_on_odd, make_cases({"x": [1, 2, 3, 4]}), executor="serial", progress=False
    )
    assert list(df["x2"].isna()) == [True, False, True, False]
    assert df["error"].iloc[0].startswith("NumericalError: odd x (at t = 1.5 s)")
    assert pd.isna(df["error"].iloc[1]) and pd.isna(df["error"].iloc[3])  # no error recorded
    assert list(df["x2"].iloc[[1, 3]]) == [4, 16]


def test_interrupt_keeps_finished_rows_and_resume_completes(tmp_path):
    out = tmp_path / "sweep.csv"
    cases = make_cases(AXES, seed=1)
    with pytest.raises(SweepInterrupted) as info:
        run_cases(
            functools.partial(_interrupt_at, 6), cases, executor="serial", out=out, progress=False
        )
    assert len(info.value.results) == 6 and info.value.total == 15
    saved = pd.read_csv(out)
    assert list(saved["case"]) == list(range(6))
    full = run_cases(
        functools.partial(_interrupt_at, -1),
        cases,
        executor="serial",
        out=out,
        resume=True,
        progress=False,
    )
    assert list(full["case"]) == list(range(15))
    np.testing.assert_allclose(full["x2"], full["x"].astype(float) ** 2)
    assert pd.read_csv(out).shape[0] == 15
    # settings changed (another spec): nothing is reused
    other = make_cases(AXES, seed=1, spec="other")
    assert not set(c.key for c in other) & set(saved["key"])


def test_bad_sweep_arguments_name_the_argument(vehicle):
    with pytest.raises(DesignError, match="param = 'stifness_scale'"):
        sweep(vehicle, {"stifness_scale": [1.0]}, speeds=[5.0], roads="C")
    with pytest.raises(DesignError, match="stiffness_scale"):
        sweep(vehicle, {"stiffness_scale": [1.0, -0.5]}, speeds=[5.0], roads="C")
    with pytest.raises(DesignError, match="speeds"):
        sweep(vehicle, {"stiffness_scale": [1.0]}, speeds=[0.0], roads="C")
    with pytest.raises(DesignError, match="road"):
        sweep(vehicle, {"road_height": [0.1]}, speeds=[5.0], roads="C")
    with pytest.raises(DesignError, match="workers"):
        sweep(vehicle, {}, speeds=[5.0], roads="C", workers=0)
    with pytest.raises(DesignError, match="roads"):
        sweep(vehicle, {"stiffness_scale": [1.0]}, speeds=[5.0])


def test_frequency_sweep_table(vehicle):
    df = sweep(
        vehicle,
        {"stiffness_scale": [0.5, 1.0], "damping": [10e3, 20e3]},
        speeds=[5.0, 10.0],
        roads={"C": "C", "sine": SineRoad(0.1, 5.0)},
        metrics=["pitch_rms", "pitch_amp", "aw_driver", "stroke_use"],
        executor="serial",
    )
    assert len(df) == 16
    assert {"case", "stiffness_scale", "damping", "road", "speed", "speed_kmh", "seed"} <= set(
        df.columns
    )
    assert np.allclose(df["speed_kmh"], 3.6 * df["speed"])
    sine = df[df.road == "sine"]
    rand = df[df.road == "C"]
    assert sine["pitch_amp"].notna().all() and sine["pitch_rms"].isna().all()
    assert rand["pitch_rms"].notna().all() and rand["pitch_amp"].isna().all()


def test_time_sweep_same_seeds_every_executor(vehicle):
    """A random-road time sweep gives identical rows serially and on 2 processes, the same
    road realisation for every design (seed_by='road'), and other seeds per class."""
    pytest.importorskip("tracksusp.sim")
    kw = dict(
        speeds=[8.0],
        roads=["C", "D"],
        domain="time",
        duration=6.0,
        settle=1.0,
        metrics=["pitch_rms", "aw_driver"],
        seed=11,
    )
    params = {"stiffness_scale": [0.8, 1.2]}
    a = sweep(vehicle, params, executor="serial", **kw)
    b = sweep(vehicle, params, executor="process", workers=2, **kw)
    pd.testing.assert_frame_equal(a, b)
    assert a.groupby("road")["seed"].nunique().eq(1).all()
    assert a["seed"].nunique() == 2


# ---------------------------------------------------------------------------------------------
# study physics on the frequency route
# ---------------------------------------------------------------------------------------------
def test_amplitude_is_linear_in_road_height(vehicle):
    df = sweep(
        vehicle, {"road_height": [0.02, 0.05, 0.1, 0.2]}, speeds=[4.0, 9.0], executor="serial"
    )
    for _, g in df.groupby("speed"):
        ratio = g["pitch_amp"] / g["road_height"]
        np.testing.assert_allclose(ratio, ratio.iloc[0], rtol=1e-12)


def test_spectral_speed_sweep_matches_direct_calls(vehicle):
    from tracksusp.ride import spectral_ride_metrics

    df = sweep(
        vehicle,
        {"stiffness_scale": [0.7]},
        speeds=[6.0],
        roads=[Iso8608Road("D", 50.0, seed=1)],
        executor="serial",
    )
    ref = spectral_ride_metrics(scale_stiffness(vehicle, 0.7), "D", 6.0, n_points=600)
    assert df["absorbed_power_driver"].iloc[0] == pytest.approx(
        ref["absorbed_power_driver"], rel=1e-12
    )
    assert math.isfinite(df["aw_driver"].iloc[0])


# ---------------------------------------------------------------------------------------------
# the paper's parametric study (Figs. 13-16)
# ---------------------------------------------------------------------------------------------
def _pitch_amp(vehicle, speed, a=5.0, h=0.05):
    from tracksusp.ride import sine_steady_state

    return sine_steady_state(vehicle, speed, a, h)["pitch_amp"]


def test_softer_springs_give_smaller_amplitude_on_the_paper_case(vehicle):
    """Fig. 13. At the paper-like case (2 Hz, ≈ 1.9 × the pitch frequency) the hull is in its
    isolation range, where a base-excited oscillator's transmissibility grows with stiffness:
    softer springs, smaller amplitude -- in the linear model and in the nonlinear one."""
    from tracksusp.paper.study import PAPER_CASE, paper_figure

    amps = [_pitch_amp(scale_stiffness(vehicle, s), PAPER_CASE.speed) for s in (0.5, 1.0, 1.5)]
    assert amps[0] < amps[1] < amps[2]
    fig = paper_figure(vehicle, 13, model="nonlinear")
    steady = fig.steady.set_index("value")["pitch_amp"]
    assert steady[0.5] < steady[1.0] < steady[1.5]
    s = fig.summary
    assert np.all(np.diff(s.loc[s.value >= 0.5, "pitch_amp"]) > 0)


def test_softer_springs_are_not_better_below_the_pitch_resonance(vehicle):
    """Where the paper's finding does not hold: at 3 m/s on a = 5 m (0.6 Hz, below the soft
    design's 0.74 Hz pitch resonance) softening moves the resonance towards the excitation and
    the amplitude grows."""
    amps = [_pitch_amp(scale_stiffness(vehicle, s), 3.0) for s in (0.5, 1.0, 1.5)]
    assert amps[0] > amps[1] > amps[2]


def test_more_damping_lowers_the_resonant_amplitude(vehicle):
    """Fig. 14: the resonant (largest over speed) pitch amplitude falls as μ grows; in the
    isolation range (the paper-like case) more damping passes more road velocity: larger."""
    from tracksusp.paper.study import paper_figure

    fig = paper_figure(
        vehicle,
        14,
        model="linear",
        values=[8e3, 16e3, 32e3],
        summary_values=[4e3, 8e3, 16e3, 32e3, 64e3],
    )
    res = fig.summary["resonant_pitch_amp"].to_numpy()
    assert np.all(np.diff(res) < 0)
    assert np.all(np.diff(fig.summary["pitch_amp"].to_numpy()) > 0)
    # resonance moves to lower speed as damping grows (damped frequency below the natural one)
    assert np.all(np.diff(fig.summary["resonant_speed"].to_numpy()) <= 0)


def test_amplitude_is_linear_in_road_amplitude_in_the_linear_model(vehicle):
    """Fig. 16: linear time histories scale exactly with h and match the exact steady state;
    the nonlinear model follows for small h and falls below once wheels lift off."""
    from tracksusp.paper.study import paper_figure

    lin = paper_figure(vehicle, 16, model="linear", values=[0.025, 0.05, 0.1])
    st = lin.steady.set_index("value")["pitch_amp"]
    ratio = st / st.index.to_numpy()
    np.testing.assert_allclose(ratio, ratio.iloc[0], rtol=1e-9)
    exact = _pitch_amp(vehicle, lin.case.speed, h=0.05)
    assert st[0.05] == pytest.approx(exact, rel=2e-3)
    non = paper_figure(vehicle, 16, model="nonlinear", values=[0.025, 0.1]).steady.set_index(
        "value"
    )["pitch_amp"]
    assert non[0.025] == pytest.approx(st[0.025], rel=0.03)
    assert non[0.1] < 0.85 * st[0.1]


def test_response_frequency_is_the_excitation_frequency(vehicle):
    """Fig. 15: the steady response oscillates at q = 2πV/a, so its frequency RISES with speed
    (the paper's text says it falls); above resonance the amplitude falls with speed."""
    from tracksusp.paper.study import paper_figure

    fig = paper_figure(vehicle, 15, model="linear")
    st = fig.steady
    np.testing.assert_allclose(st["frequency_hz"], st["value"] / fig.case.wavelength, rtol=2e-3)
    above = st[st["value"] > 6.0]["pitch_amp"].to_numpy()
    assert len(above) >= 2 and np.all(np.diff(above) < 0)


# ---------------------------------------------------------------------------------------------
# ride-limited speed and optimisation
# ---------------------------------------------------------------------------------------------
def test_ride_limited_speeds_follow_linearity_across_classes(vehicle):
    """Output variances are linear in G_d(n0) and the classes step by 4: a_w doubles and the
    absorbed power quadruples from one class to the next, so the speed where class X+1 reaches
    2·a_w (or 4·P) is the speed where class X reaches a_w (or P)."""
    from tracksusp.study import Criterion, ride_limited_speed

    for lo, hi in [("B", "C"), ("D", "E")]:
        a = ride_limited_speed(vehicle, lo, Criterion("aw", 0.4), xtol=1e-6)
        b = ride_limited_speed(vehicle, hi, Criterion("aw", 0.8), xtol=1e-6)
        assert a.status == b.status == "found"
        assert b.speed == pytest.approx(a.speed, rel=1e-5)
    p = ride_limited_speed(vehicle, "D", Criterion("absorbed_power", 1.5), xtol=1e-6)
    q = ride_limited_speed(vehicle, "E", Criterion("absorbed_power", 6.0), xtol=1e-6)
    assert q.speed == pytest.approx(p.speed, rel=1e-5)


def test_ride_limited_speed_edges(vehicle):
    from tracksusp.study import Criterion, ride_limited_speed
    from tracksusp.study.ride_speed import frequency_domain_evaluator
    from tracksusp.study.roads import as_sweep_road

    spectral_ride_metrics = frequency_domain_evaluator()  # the default evaluator, n = 600

    # not reached: null speed with the searched range; the 6 W power on class A stays below
    # 6 W even at the top of the range (checked independently at 30 m/s)
    a = ride_limited_speed(vehicle, "A", Criterion("absorbed_power", 6.0))
    assert a.status == "not_reached" and a.speed is None and a.speed_kmh is None
    assert a.speed_range == (0.5, 30.0) and a.describe() == "> 108"
    top = spectral_ride_metrics(vehicle, as_sweep_road("A"), 30.0)["absorbed_power_driver"]
    assert top < 6.0 and a.value >= top - 1e-12 * top
    # exceeded: a_w on class H is above 0.315 m/s² already at the lowest speed
    r = ride_limited_speed(vehicle, "H", Criterion("aw", 0.315))
    assert r.status == "exceeded" and r.speed is None and r.describe() == "< 1.8"
    low = spectral_ride_metrics(vehicle, as_sweep_road("H"), 0.5)["aw_driver"]
    assert low >= 0.315 and r.value == pytest.approx(low, rel=1e-12)
    with pytest.raises(DesignError, match="criterion"):
        ride_limited_speed(vehicle, "C", "xyz=1")


def test_six_watt_speed_verified_in_the_time_domain(vehicle):
    """At the PSD route's 6 W speed on class E, a 100 s linear simulation absorbs 6 W within
    the statistical tolerance of a mean square over T: relative std
    sqrt(∫S_y² df / T)/∫S_y df, S_y the absorbed-power filter output PSD; 4σ + 0.5 %."""
    from tracksusp.metrics import FT_PER_M
    from tracksusp.ride import output_psd
    from tracksusp.study import ride_limited_speed, time_domain_evaluator

    r = ride_limited_speed(vehicle, "E", xtol=1e-6)
    assert r.status == "found"
    T, settle = 100.0, 5.0
    m = time_domain_evaluator(None, duration=T, settle=settle, model="linear", seed=5)(
        vehicle, "E", r.speed
    )
    f, S = output_psd(vehicle, "E", r.speed, "acc_driver", n_points=2000)
    s = 2j * np.pi * f
    Sy = np.abs(14.5 * s * (s + 44) / ((s + 63) * (s * s + 24 * s + 750))) ** 2 * S * FT_PER_M**2
    sig = math.sqrt(np.trapezoid(Sy * Sy, f) / (T - settle)) / np.trapezoid(Sy, f)
    assert abs(m["absorbed_power_driver"] / 6.0 - 1) < 4 * sig + 0.005


def test_damper_optimum_is_a_minimum_and_respects_the_stroke_limit(vehicle):
    from tracksusp.ride import spectral_ride_metrics
    from tracksusp.study import optimise_damping
    from tracksusp.vehicle import with_damper

    def ap(mu):
        return spectral_ride_metrics(with_damper(vehicle, mu), "D", 8.0, n_points=600)

    free = optimise_damping(vehicle, "D", 8.0, stroke_limit=2.0)
    assert free.success and not free.constraint_active
    for f in (0.95, 1.05):
        assert ap(free.damping * f)["absorbed_power_driver"] > free.objective
    tight = optimise_damping(vehicle, "D", 8.0, stroke_limit=0.6)
    assert tight.success and tight.constraint_active
    assert tight.stroke_use == pytest.approx(0.6, rel=1e-6)
    assert tight.damping > free.damping and tight.objective > free.objective
    # softer than the optimum violates the limit
    assert ap(0.98 * tight.damping)["stroke_use"] > 0.6


def test_study_figures_draw_from_results(vehicle):
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from tracksusp.paper.study import paper_figure
    from tracksusp.plots.study import plot_paper_figure, plot_ride_speed, plot_sweep
    from tracksusp.study import ride_speed_table

    fig = plot_paper_figure(paper_figure(vehicle, 16, model="linear", values=[0.05]))
    assert isinstance(fig, Figure) and len(fig.axes) == 2
    table = ride_speed_table(vehicle, ["C", "D"], ["ap=6"])
    assert isinstance(plot_ride_speed(table), Figure)
    df = sweep(
        vehicle, {"stiffness_scale": [0.5, 1.0]}, speeds=[5.0, 10.0], roads="C", executor="serial"
    )
    assert len(plot_sweep(df, "speed", "aw_driver", "stiffness_scale").axes[0].lines) == 2


def test_real_time_domain_sweep_is_the_same_serially_on_a_pool_and_on_dask(vehicle):
    """A nonlinear sweep over a seeded random road gives identical tables in every mode."""
    distributed = pytest.importorskip("distributed")
    from tracksusp.study import sweep

    kwargs = dict(
        speeds=[8.0],
        roads=["C"],
        domain="time",
        duration=3.0,
        settle=1.0,
        model="nonlinear",
        seed=11,
        progress=False,
    )
    params = {"stiffness_scale": [0.8, 1.2]}
    a = sweep(vehicle, params, executor="serial", **kwargs)
    b = sweep(vehicle, params, executor="process", workers=2, **kwargs)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        c = sweep(vehicle, params, client=client, **kwargs)
    pd.testing.assert_frame_equal(a, b)
    pd.testing.assert_frame_equal(a, c)
    # the physics differs between the cases (the same road, another spring)
    assert len(a) == 2 and a["seed"].nunique() == 1  # seeded per road: both cases see one road
    assert a["pitch_rms"].iloc[0] != a["pitch_rms"].iloc[1]
