"""The one limiting-speed definition, :func:`tracksusp.study.limits.first_crossing`, on
functions whose crossings are known in closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tracksusp.errors import DesignError
from tracksusp.study.limits import crossing_grid, first_crossing

LO, HI = 0.5, 30.0
EPS = 4 * np.finfo(float).eps


def _tol(xtol, root):
    # brentq: |x - root| <= xtol + rtol·|root| (rtol = 4 eps)
    return xtol + EPS * abs(root) + 1e-15


@settings(max_examples=60, deadline=None)
@given(
    root=st.floats(LO * 1.01, HI * 0.99),
    power=st.floats(0.3, 4.0),
    limit=st.floats(0.1, 50.0),
    xtol=st.sampled_from([1e-2, 1e-3, 1e-6]),
    n_grid=st.integers(2, 24),
)
def test_monotone_power_law_root(root, power, limit, xtol, n_grid):
    """metric = limit·(v/root)^p crosses the limit exactly at v = root."""
    r = first_crossing(lambda v: limit * (v / root) ** power, limit, (LO, HI),
                       n_grid=n_grid, xtol=xtol)  # fmt: skip
    assert r.status == "found"
    assert abs(r.speed - root) <= _tol(xtol, root)
    assert r.speed_kmh == pytest.approx(3.6 * r.speed, rel=1e-15)
    assert r.value == limit and r.speed_range == (LO, HI)


@settings(max_examples=60, deadline=None)
@given(
    n_grid=st.integers(3, 20),
    k=st.integers(1, 19),
    a=st.floats(0.05, 0.95),
    b=st.floats(0.05, 0.95),
    xtol=st.sampled_from([1e-3, 1e-6]),
)
def test_non_monotone_first_crossing(n_grid, k, a, b, xtol):
    """A cubic with three roots r1 < r2 < r3 (negative below r1, positive between r1 and r2,
    negative again to r3): with a grid speed between r1 and r2, the answer is r1, the lowest
    crossing, not r3 (nor r2, where the metric falls back through the limit)."""
    grid = crossing_grid((LO, HI), n_grid)
    k = min(k, n_grid - 2)
    gk = grid[k]
    r1 = gk - a * (gk - grid[k - 1])
    r2 = gk + b * (grid[k + 1] - gk)
    r3 = r2 + 5.0
    limit = 2.0

    def metric(v):
        return limit + (v - r1) * (v - r2) * (v - r3)

    r = first_crossing(metric, limit, (LO, HI), n_grid=n_grid, xtol=xtol)
    assert r.status == "found"
    assert abs(r.speed - r1) <= _tol(xtol, r1)


def test_non_monotone_not_reached_reports_the_largest_value_seen():
    """A bump that peaks below the limit between grid points: not reached, the value is the
    largest metric on the grid, the speed None with the searched range."""
    grid = crossing_grid((LO, HI), 16)
    peak_at = grid[5]

    def metric(v):
        return 0.9 * math.exp(-(((v - peak_at) / 2.0) ** 2))

    r = first_crossing(metric, 1.0, (LO, HI), n_grid=16)
    assert r.status == "not_reached" and r.speed is None and r.speed_kmh is None
    assert r.value == pytest.approx(max(metric(v) for v in grid), rel=1e-15)
    assert r.describe() == "> 108" and r.evaluations == 16


def test_exceeded_at_the_lowest_speed():
    r = first_crossing(lambda v: 10.0 - v, 6.0, (LO, HI))
    assert r.status == "exceeded" and r.speed is None
    assert r.value == pytest.approx(10.0 - LO) and r.evaluations == 1
    assert r.describe() == "< 1.8"


def test_a_metric_just_at_the_limit_at_the_lowest_speed_is_exceeded():
    """'reaches' is >=: a metric equal to the limit at v_min is exceeded there."""
    r = first_crossing(lambda v: v / LO, 1.0, (LO, HI))
    assert r.status == "exceeded"


def test_known_values_give_the_same_answer_with_fewer_drives():
    """Pre-evaluated grid values (the parallel NRMM grid) change neither the root nor the
    status; only the grid drives are saved."""
    calls = []

    def metric(v):
        calls.append(v)
        return (v / 7.3) ** 2

    a = first_crossing(metric, 1.0, (LO, HI), n_grid=10, xtol=1e-6)
    n_plain = len(calls)
    grid = crossing_grid((LO, HI), 10)
    known = {float(v): (v / 7.3) ** 2 for v in grid}
    calls.clear()
    b = first_crossing(metric, 1.0, (LO, HI), n_grid=10, xtol=1e-6, known=known)
    assert b.speed == a.speed and b.status == a.status
    assert not set(calls) & set(known)
    assert len(calls) == b.evaluations < n_plain
    # no grid value is evaluated twice (brentq asks for the bracket ends again)
    assert len(set(calls)) == len(calls)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"speed_range": (3.0, 1.0)}, "speed_range"),
        ({"speed_range": (0.0, 1.0)}, "speed_range"),
        ({"xtol": 0.0}, "xtol"),
        ({"n_grid": 1}, "n_grid"),
        ({"limit": math.inf}, "limit"),
    ],
)
def test_bad_search_arguments(kwargs, field):
    args = {"speed_range": (LO, HI), "limit": 1.0, **kwargs}
    limit = args.pop("limit")
    with pytest.raises(DesignError, match=field):
        first_crossing(lambda v: v, limit, **args)


def test_nan_metric_is_named():
    with pytest.raises(DesignError, match="NaN"):
        first_crossing(lambda v: math.nan, 1.0, (LO, HI))
