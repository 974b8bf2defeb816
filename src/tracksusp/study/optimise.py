"""Passive-design optimisation: the damper coefficient for the best ride within a stroke limit.

:func:`optimise_damping` minimises the driver's absorbed power (or a_w) on a random road at a
speed, over a symmetric damper coefficient μ on the existing damper stations, subject to the
suspension travel limit ``sigma·σ_defl ≤ stroke_limit·travel`` at every station (frequency-domain
route, linear model). Soft damping isolates better but lets the hull move more on its springs;
hard damping passes the road velocity through -- there is an optimum, and the stroke limit may
push it up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from tracksusp.errors import DesignError, check_positive
from tracksusp.ride import spectral_ride_metrics
from tracksusp.vehicle import Vehicle, with_damper

__all__ = ["DamperOptimum", "optimise_damping"]


@dataclass(frozen=True)
class DamperOptimum:
    """Result of :func:`optimise_damping`.

    Attributes
    ----------
    damping : float
        Best feasible μ (N·s/m) on every damper.
    objective : float
        The objective there (W or m/s²).
    stroke_use : float
        ``sigma·σ_defl/travel`` there (the largest station).
    unconstrained_damping : float
        μ minimising the objective without the stroke limit (N·s/m).
    constraint_active : bool
        True when the stroke limit moved the optimum.
    success : bool
        False if no μ in the bounds meets the stroke limit (then ``damping`` minimises the
        stroke use).
    metric : str
        Objective metric name.
    """

    damping: float
    objective: float
    stroke_use: float
    unconstrained_damping: float
    constraint_active: bool
    success: bool
    metric: str


def optimise_damping(
    vehicle: Vehicle,
    road,
    speed: float,
    *,
    objective: str = "absorbed_power_driver",
    stroke_limit: float = 1.0,
    sigma: float = 3.0,
    bounds: tuple[float, float] = (1e3, 2e5),
    n_points: int = 600,
) -> DamperOptimum:
    """Damper coefficient minimising a ride metric subject to a stroke limit.

    Parameters
    ----------
    vehicle : Vehicle
        Base design; its dampers (stations) are kept, their coefficient varied (symmetric).
    road : Iso8608Road, SweepRoad, class letter or G_d(n0)
        Random road (PSD route).
    speed : float
        V (m/s).
    objective : str
        Metric of :func:`tracksusp.ride.spectral_ride_metrics` to minimise
        (``absorbed_power_driver``, ``aw_driver``, ``pitch_acc_rms``...).
    stroke_limit : float
        Allowed ``stroke_use`` (``sigma`` times the deflection r.m.s. over the smaller travel):
        1 means a ``sigma``-σ excursion just reaches the stop.
    sigma : float
        Multiple of the r.m.s. taken as the peak deflection.
    bounds : (float, float)
        Search range of μ (N·s/m), > 0.
    n_points : int
        Integration points of the PSD route.

    Returns
    -------
    DamperOptimum
    """
    if not vehicle.damper_stations:
        raise DesignError("vehicle.dampers", None, "a vehicle with dampers to optimise")
    speed = check_positive("speed", speed, "m/s")
    stroke_limit = check_positive("stroke_limit", stroke_limit)
    lo, hi = (check_positive("bounds", b, "N·s/m") for b in bounds)
    if not lo < hi:
        raise DesignError("bounds", bounds, "(μ_min, μ_max) with μ_min < μ_max (N·s/m)")

    cache: dict[float, dict] = {}

    def metrics(log_mu: float) -> dict:
        key = float(log_mu)
        if key not in cache:
            m = spectral_ride_metrics(
                with_damper(vehicle, math.exp(key)), road, speed, n_points=n_points, sigma=sigma
            )
            if objective not in m:
                raise DesignError("objective", objective, "a metric of spectral_ride_metrics")
            cache[key] = m
        return cache[key]

    def f(x):
        return metrics(x)[objective]

    def c(x):  # >= 0 when feasible
        return stroke_limit - metrics(x)["stroke_use"]

    a, b = math.log(lo), math.log(hi)
    grid = np.linspace(a, b, 33)
    fv = np.array([f(x) for x in grid])
    cv = np.array([c(x) for x in grid])
    k = int(np.argmin(fv))
    la, lb = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
    res = minimize_scalar(f, bounds=(la, lb), method="bounded", options={"xatol": 1e-6})
    x_free = float(res.x) if res.fun <= fv[k] else float(grid[k])
    if c(x_free) >= 0:
        return DamperOptimum(
            math.exp(x_free),
            f(x_free),
            metrics(x_free)["stroke_use"],
            math.exp(x_free),
            False,
            True,
            objective,
        )
    feasible = cv >= 0
    if not feasible.any():
        j = int(np.argmax(cv))
        x = float(grid[j])
        return DamperOptimum(
            math.exp(x), f(x), metrics(x)["stroke_use"], math.exp(x_free), True, False, objective
        )
    # the best point of the feasible set lies on its boundary next to the free optimum
    candidates = []
    for j in range(grid.size - 1):
        if feasible[j] != feasible[j + 1]:
            candidates.append(brentq(c, grid[j], grid[j + 1], xtol=1e-9))
    candidates += [float(x) for x in grid[feasible]]
    best = min(candidates, key=lambda x: f(x) if c(x) >= -1e-9 else math.inf)
    return DamperOptimum(
        math.exp(best),
        f(best),
        metrics(best)["stroke_use"],
        math.exp(x_free),
        True,
        True,
        objective,
    )
