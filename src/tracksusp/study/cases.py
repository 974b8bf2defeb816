"""What one sweep case computes: the frequency-domain route or a time-domain simulation.

:class:`SweepContext` holds what every case shares (base vehicle, roads, controllers, settings);
:func:`evaluate_case` turns a :class:`~tracksusp.study.engine.Case` into a dict of metrics. Both
are picklable, so a process pool or a Dask cluster runs them unchanged.
"""

from __future__ import annotations

import fnmatch
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tracksusp import ride
from tracksusp import road as _road
from tracksusp.errors import DesignError
from tracksusp.road import RoadCase
from tracksusp.sim import simulate
from tracksusp.study.parameters import apply_design, check_speed
from tracksusp.study.roads import with_road_values
from tracksusp.vehicle import Vehicle

__all__ = ["SweepContext", "evaluate_case", "select_metrics", "DOMAINS", "MODELS"]

DOMAINS = ("frequency", "time")
MODELS = ("linear", "nonlinear")


@dataclass(frozen=True)
class SweepContext:
    """Settings shared by the cases of a sweep.

    Attributes
    ----------
    vehicle : Vehicle
        The base design (design parameters make the case's variant from it).
    roads : dict of str to RoadCase
        Road cases by name (the ``road`` axis picks one).
    controllers : dict of str to object
        Controller by name: ``None`` (passive), a Controller, or a factory
        ``f(vehicle) -> Controller`` (designed for each case's variant).
    modifiers : dict
        User design parameters ``name -> f(vehicle, value)``.
    domain : {"frequency", "time"}
    duration, settle : float
        Time-domain drive length and the start transient left out of the metrics (s).
    model : {"linear", "nonlinear"}
        Time-domain plant.
    metrics : tuple of str or None
        Metric names or glob patterns to keep (None: all).
    n_points : int
        Frequency-domain integration points.
    sim_options : dict
        Extra keyword arguments for :func:`tracksusp.simulate.simulate`.
    """

    vehicle: Vehicle
    roads: dict[str, RoadCase]
    controllers: dict[str, Any] = field(default_factory=dict)
    modifiers: dict = field(default_factory=dict)
    domain: str = "frequency"
    duration: float = 30.0
    settle: float = 5.0
    model: str = "linear"
    metrics: tuple[str, ...] | None = None
    n_points: int = 600
    sim_options: dict = field(default_factory=dict)


def select_metrics(result: dict, patterns) -> dict:
    """Keep the entries of ``result`` whose name matches one of ``patterns`` (fnmatch globs)."""
    if patterns is None:
        return result
    return {
        k: v
        for k, v in result.items()
        if k == "error" or any(fnmatch.fnmatchcase(k, p) for p in patterns)
    }


def _case_road(ctx: SweepContext, values: dict) -> RoadCase | None:
    name = values.get("road")
    base = None
    if name is not None:
        base = ctx.roads[name]
    return with_road_values(base, values)


def _controller(ctx: SweepContext, values: dict, vehicle: Vehicle):
    name = values.get("controller")
    if name is None:
        return None
    obj = ctx.controllers[name]
    if obj is None or (isinstance(obj, str) and obj == "passive"):
        return None
    if hasattr(obj, "force"):
        return obj
    if callable(obj):
        return obj(vehicle)
    raise DesignError(
        "controllers", name, "None, a Controller or a factory f(vehicle) -> Controller"
    )


def evaluate_case(ctx: SweepContext, case) -> dict:
    """Metrics of one case (see :func:`tracksusp.study.sweep` for the names)."""
    values = case.values
    vehicle = apply_design(ctx.vehicle, values, ctx.modifiers)
    road = _case_road(ctx, values)
    if road is None:
        raise DesignError("road", None, "a road for the case (roads= or road parameters)")
    if "speed" not in values:
        raise DesignError("speed", None, "a speed for the case (speeds=)")
    speed = check_speed(values["speed"])
    if ctx.domain == "frequency":
        out = _frequency(ctx, vehicle, road, speed)
    else:
        out = _time(ctx, vehicle, road, speed, case.seed, _controller(ctx, values, vehicle))
    return select_metrics(out, ctx.metrics)


def _frequency(ctx: SweepContext, vehicle: Vehicle, road: RoadCase, speed: float) -> dict:
    if road.is_sine:
        return ride.sine_steady_state(vehicle, speed, road.wavelength, road.height)
    if road.is_spectral:
        return ride.spectral_ride_metrics(vehicle, road, speed, n_points=ctx.n_points)
    raise DesignError(
        "road", road.name, "a sine or ISO 8608 road for domain='frequency' (use domain='time')"
    )


def drive_length(vehicle: Vehicle, speed: float, duration: float) -> tuple[float, float]:
    """``(x0, length)``: CG start position and road length (m) covering a drive of ``duration``.

    :func:`tracksusp.road.drive_length` on the vehicle's stations.
    """
    return _road.drive_length(vehicle.x, speed, duration)


def steady_amplitudes(t: np.ndarray, signals: dict, period: float, settle: float) -> dict:
    """Half the peak-to-peak of each signal over the whole periods after ``settle`` (same units)."""
    out = {}
    span = t[-1] - max(t[0] + settle, t[0])
    if not math.isfinite(period) or period <= 0 or span < period:
        return out
    n_per = math.floor(span / period)
    start = t[-1] - n_per * period
    keep = t >= start - 1e-12
    for name, x in signals.items():
        if x is not None:
            xs = np.asarray(x, dtype=float)[keep]
            out[f"{name}_amp"] = 0.5 * float(xs.max() - xs.min())
    return out


def _time(ctx: SweepContext, vehicle, road: RoadCase, speed: float, seed: int, controller) -> dict:
    x0, length = drive_length(vehicle, speed, ctx.duration)
    profile = road.realise(length=length, seed=seed)
    kwargs = dict(ctx.sim_options)
    kwargs.setdefault("start", x0)
    traj = simulate(
        vehicle, profile, speed, ctx.duration, model=ctx.model, controller=controller, **kwargs
    )
    out = ride.ride_metrics(traj, vehicle, settle=ctx.settle)
    if road.is_sine:
        t = np.asarray(traj.t, dtype=float)
        sig = {
            "pitch": ride._signal(traj, "pitch", "phi"),
            "bounce": ride._signal(traj, "bounce", "z"),
            "pitch_acc": ride._signal(traj, "pitch_acc", "phi_acc"),
        }
        for c in vehicle.crew:
            sig[f"acc_{c.name}"] = ride._signal(traj, f"acc_{c.name}")
        out.update(steady_amplitudes(t, sig, road.wavelength / speed, ctx.settle))
    return out
