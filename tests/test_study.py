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
    assert df["error"].iloc[1] is None or (isinstance(df["error"].iloc[1], float))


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
    pytest.importorskip("tracksusp.simulate")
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
