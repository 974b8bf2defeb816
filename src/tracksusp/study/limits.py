"""The one definition of a limiting speed: the lowest speed at which a metric reaches its limit.

Every ride-limited and shock-limited speed of tracksusp (ISO 2631 comfort levels, the 6 W
absorbed power, the 2.5 g obstacle shock) is :func:`first_crossing` of a metric against
speed over a searched range. A speed search answers one of three things, and says which:

* ``"found"`` -- the metric crosses its limit at ``speed`` (bracketed on a log-spaced grid,
  refined by Brent's method to ``xtol``);
* ``"exceeded"`` -- the metric is already above the limit at the lowest searched speed: the
  limiting speed is *below* the range, ``speed`` is None;
* ``"not_reached"`` -- the metric stays below the limit over the whole range: the limiting
  speed is *above* it, ``speed`` is None.

``speed`` is never 0 or ∞ for a case that was not found: tables and JSON show null with the
searched range beside it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from tracksusp.errors import DesignError, check_positive

__all__ = ["SpeedLimit", "first_crossing", "crossing_grid", "STATUSES"]

STATUSES = ("found", "exceeded", "not_reached")


@dataclass(frozen=True)
class SpeedLimit:
    """Result of a limiting-speed search.

    Attributes
    ----------
    status : {"found", "exceeded", "not_reached"}
    speed : float or None
        The limiting speed (m/s) when found, else None.
    limit : float
        The metric's limit.
    value : float
        The metric at ``speed`` (found), at the lowest speed (exceeded) or the largest value
        seen (not reached).
    speed_range : (float, float)
        The searched range (m/s).
    evaluations : int
        Number of metric evaluations.
    """

    status: str
    speed: float | None
    limit: float
    value: float
    speed_range: tuple[float, float]
    evaluations: int

    @property
    def speed_kmh(self) -> float | None:
        """The limiting speed in km/h (None when not found)."""
        return None if self.speed is None else 3.6 * self.speed

    def describe(self, unit: str = "km/h") -> str:
        """``"23.4"``, ``"< 1.8"`` (exceeded) or ``"> 108"`` (not reached), in km/h or m/s."""
        k = 3.6 if unit == "km/h" else 1.0
        lo, hi = self.speed_range
        if self.status == "found":
            return f"{k * self.speed:.1f}"
        if self.status == "exceeded":
            return f"< {k * lo:.3g}"
        return f"> {k * hi:.3g}"


def crossing_grid(speed_range: tuple[float, float], n_grid: int = 16) -> np.ndarray:
    """The grid speeds (m/s) on which :func:`first_crossing` brackets the first crossing.

    ``n_grid`` log-spaced speeds from ``v_min`` to ``v_max`` inclusive. A caller that wants to
    evaluate them in parallel (they are independent) evaluates this grid first and passes the
    values to :func:`first_crossing` as ``known``: the search and its answer are unchanged.
    """
    lo, hi = (check_positive("speed_range", s, "m/s") for s in speed_range)
    if not lo < hi:
        raise DesignError("speed_range", speed_range, "(v_min, v_max) with v_min < v_max (m/s)")
    n_grid = int(n_grid)
    if n_grid < 2:
        raise DesignError("n_grid", n_grid, "at least 2 grid speeds")
    return np.geomspace(lo, hi, n_grid)


def first_crossing(
    metric: Callable[[float], float],
    limit: float,
    speed_range: tuple[float, float],
    *,
    n_grid: int = 16,
    xtol: float = 1e-3,
    known: dict[float, float] | None = None,
) -> SpeedLimit:
    """Lowest speed in ``speed_range`` at which ``metric(speed)`` reaches ``limit``.

    Parameters
    ----------
    metric : callable
        ``metric(speed) -> float`` (speed in m/s).
    limit : float
        The limit the metric is compared with (same unit).
    speed_range : (float, float)
        ``(v_min, v_max)`` (m/s), 0 < v_min < v_max.
    n_grid : int
        Log-spaced grid speeds that bracket the first crossing (a crossing narrower than the
        grid spacing can be missed; the grid is the search's resolution of non-monotone
        metrics).
    xtol : float
        Speed tolerance of the root (m/s), > 0.
    known : dict of float to float, optional
        Metric values already evaluated (speed in m/s -> value), e.g. the grid of
        :func:`crossing_grid` evaluated in parallel; looked up instead of calling ``metric``
        (they do not count as evaluations).

    Returns
    -------
    SpeedLimit
    """
    lo, hi = (check_positive("speed_range", s, "m/s") for s in speed_range)
    if not lo < hi:
        raise DesignError("speed_range", speed_range, "(v_min, v_max) with v_min < v_max (m/s)")
    xtol = check_positive("xtol", xtol, "m/s")
    if not math.isfinite(limit):
        raise DesignError("limit", limit, "a finite limit")
    grid = crossing_grid((lo, hi), n_grid)
    known = dict(known or {})
    calls = 0

    def g(v: float) -> float:
        nonlocal calls
        v = float(v)
        if v in known:
            value = float(known[v])
        else:
            calls += 1
            value = known[v] = float(metric(v))  # brentq asks again for the bracket ends
        if math.isnan(value):
            raise DesignError("metric", value, f"a number at {v:.6g} m/s (the metric gave NaN)")
        return value - limit

    prev_v, prev_g = float(grid[0]), g(grid[0])
    if prev_g >= 0:
        return SpeedLimit("exceeded", None, limit, prev_g + limit, (lo, hi), calls)
    top = prev_g
    for v in grid[1:]:
        gv = g(v)
        if gv >= 0:
            root = brentq(g, prev_v, float(v), xtol=xtol, rtol=4 * np.finfo(float).eps)
            return SpeedLimit("found", float(root), limit, limit, (lo, hi), calls)
        top = max(top, gv)
        prev_v, prev_g = float(v), gv
    return SpeedLimit("not_reached", None, limit, top + limit, (lo, hi), calls)
