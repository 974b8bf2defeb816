"""``sweep``: any design/road parameter × speed × road × controller, one row per case."""

from __future__ import annotations

import functools
import os
from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from tracksusp.errors import (
    DesignError,
    check_array,
    check_choice,
    check_nonnegative,
    check_positive,
)
from tracksusp.study.cases import DOMAINS, MODELS, SweepContext, evaluate_case
from tracksusp.study.engine import make_cases, run_cases
from tracksusp.study.parameters import apply_design, parameter
from tracksusp.study.roads import as_sweep_roads, with_road_values
from tracksusp.vehicle import Vehicle

__all__ = ["sweep", "sweep_cases", "SEED_BY"]

#: ``seed_by`` choices: "road" -- cases share a road realisation unless their road differs
#: (common random numbers: designs, speeds and controllers meet the same road); "case" -- each
#: case its own realisation.
SEED_BY = ("road", "case")


def _values(name: str, values) -> list:
    if isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)):
        values = [values]
    values = list(values)
    if not values:
        raise DesignError(name, values, "at least one value")
    return values


def sweep_cases(
    vehicle,
    params: dict | None = None,
    *,
    speeds=None,
    roads=None,
    controllers=None,
    modifiers: dict | None = None,
    domain: str = "frequency",
    duration: float = 30.0,
    settle: float = 5.0,
    model: str = "linear",
    metrics: Sequence[str] | None = None,
    n_points: int = 600,
    seed: int = 0,
    seed_by: str = "road",
    sim_options: dict | None = None,
):
    """Validate a sweep and build its context and cases (see :func:`sweep`).

    Returns
    -------
    (SweepContext, list of Case)
    """
    design = vehicle
    vehicle = getattr(design, "vehicle", design)  # a Design (its roads by name) or a Vehicle
    if not isinstance(vehicle, Vehicle):
        raise DesignError("vehicle", vehicle, "a tracksusp Design or Vehicle")
    check_choice("domain", domain, DOMAINS)
    check_choice("model", model, MODELS)
    check_choice("seed_by", seed_by, SEED_BY)
    duration = check_positive("duration", duration, "s")
    settle = check_nonnegative("settle", settle, "s")
    if domain == "time" and settle >= duration:
        raise DesignError("settle", settle, f"a time shorter than the duration ({duration:g} s)")
    modifiers = dict(modifiers or {})
    params = dict(params or {})
    axes: dict[str, list] = {}
    for name, vals in params.items():
        p = parameter(name, modifiers)
        if p.kind == "run":
            raise DesignError(
                "params", name, "a design or road parameter (give speeds with speeds=)"
            )
        axes[name] = _values(name, vals)
        if p.kind == "design":  # check every value now: one clear error before any work
            for v in axes[name]:
                apply_design(vehicle, {name: v}, modifiers)
    road_map = as_sweep_roads(roads, design)
    if road_map:
        axes["road"] = list(road_map)
    if controllers is not None:
        if isinstance(controllers, dict):
            ctrl_map = dict(controllers)
        else:
            ctrl_map = {}
            for c in _values("controllers", controllers):
                name = (
                    "passive"
                    if c is None
                    else getattr(c, "name", None) or getattr(c, "__name__", repr(c))
                )
                ctrl_map[name] = c
        if domain == "frequency" and any(
            c is not None and c != "passive" for c in ctrl_map.values()
        ):
            raise DesignError(
                "controllers",
                list(ctrl_map),
                "no active controllers in domain='frequency' (use domain='time')",
            )
        axes["controller"] = list(ctrl_map)
    else:
        ctrl_map = {}
    if speeds is None:
        raise DesignError("speeds", None, "one or more speeds (m/s)")
    sp = np.atleast_1d(check_array("speeds", speeds, "m/s", positive=True)).ravel()
    if sp.size == 0:
        raise DesignError("speeds", speeds, "one or more speeds (m/s)")
    axes["speed"] = [float(s) for s in sp]

    # road parameters must fit the roads
    road_values = {k: axes[k][0] for k in params if parameter(k, modifiers).kind == "road"}
    for rname in road_map or [None]:
        with_road_values(road_map.get(rname) if rname else None, road_values)
    if not road_map and not road_values:
        raise DesignError(
            "roads", None, "a road (roads=) or road parameters (road_height, road_class...)"
        )
    if metrics is not None:
        metrics = tuple(_values("metrics", metrics))
    ctx = SweepContext(
        vehicle=vehicle,
        roads=road_map,
        controllers=ctrl_map,
        modifiers=modifiers,
        domain=domain,
        duration=duration,
        settle=settle,
        model=model,
        metrics=metrics,
        n_points=int(n_points),
        sim_options=dict(sim_options or {}),
    )
    seed_axes = None
    if seed_by == "road":
        seed_axes = [
            k
            for k in axes
            if k == "road" or (k in params and parameter(k, modifiers).kind == "road")
        ]
    spec = repr(
        (
            vehicle,
            domain,
            duration,
            settle,
            model,
            metrics,
            n_points,
            sorted(ctx.sim_options.items()),
        )
    )
    cases = make_cases(axes, seed=seed, seed_axes=seed_axes, spec=spec)
    return ctx, cases


def sweep(
    vehicle,
    params: dict | None = None,
    *,
    speeds=None,
    roads=None,
    controllers=None,
    modifiers: dict | None = None,
    domain: str = "frequency",
    duration: float = 30.0,
    settle: float = 5.0,
    model: str = "linear",
    metrics: Sequence[str] | None = None,
    n_points: int = 600,
    seed: int = 0,
    seed_by: str = "road",
    sim_options: dict | None = None,
    executor: str | None = None,
    workers: int | None = None,
    client: Any = None,
    chunksize: int | None = None,
    progress: bool | str = "auto",
    out: str | os.PathLike | None = None,
    resume: bool = False,
) -> pd.DataFrame:
    """Sweep design and road parameters, speeds, roads and controllers; one row per case.

    Parameters
    ----------
    vehicle : Vehicle or Design
        Base design (a :class:`~tracksusp.design.Design` also names its ``[roads]`` cases).
    params : dict of str to sequence, optional
        Parameter name -> values, crossed in order (the last varies fastest, then roads,
        controllers and speeds). Design parameters: ``stiffness_scale``, ``stiffness`` (N/m),
        ``damping`` (N·s/m, symmetric), ``damping_scale``, ``compression``, ``rebound``,
        ``damper_stations`` (tuples or ``"1+2+5"``), ``sprung_mass``, ``pitch_inertia``,
        ``roll_inertia``, ``track_width``, ``mass_scale``, ``jounce_travel``,
        ``rebound_travel``, ``unsprung_mass``, ``contact_stiffness`` and the names in
        ``modifiers``. Road parameters: ``road_height`` (full h, m), ``road_amplitude`` (h/2),
        ``wavelength`` (m) for sine roads; ``road_class`` (A..H), ``gd_n0`` (m³) for random ones.
    speeds : array_like
        Speeds (m/s), > 0.
    roads : road, list or dict, optional
        :class:`~tracksusp.road.SineRoad`, :class:`~tracksusp.road.Iso8608Road`, a class letter,
        the name of a design-file road, any profile (time domain), or a list/dict of them. Road
        parameters apply to each road (a paper-like sine road h = 0.1 m, a = 5 m, or a class C
        road, when none is given).
    controllers : list or dict, optional
        ``None`` (passive), Controllers or factories ``f(vehicle) -> Controller``; time domain.
    modifiers : dict, optional
        Extra design parameters ``name -> f(vehicle, value) -> vehicle`` (module-level
        functions for process pools).
    domain : {"frequency", "time"}
        ``"frequency"``: steady-state amplitudes on sine roads
        (:func:`tracksusp.ride.sine_steady_state`: ``pitch_amp``, ``acc_driver_amp``,
        ``stroke_use``...) and PSD-route r.m.s. on random roads
        (:func:`tracksusp.ride.spectral_ride_metrics`: ``pitch_rms``, ``aw_driver``,
        ``absorbed_power_driver``...), linear model. ``"time"``: :func:`tracksusp.simulate`
        then :func:`tracksusp.ride.ride_metrics` (and ``*_amp`` on sine roads).
    duration, settle : float
        Time domain: drive length and initial transient excluded (s).
    model : {"linear", "nonlinear"}
        Time-domain plant.
    metrics : sequence of str, optional
        Metric names or glob patterns (``"stroke_use*"``) to keep; default all.
    n_points : int
        Spatial-frequency points of the PSD integrals.
    seed, seed_by : int, {"road", "case"}
        Base seed and what the case seed depends on (:data:`SEED_BY`).
    sim_options : dict, optional
        Extra keyword arguments for ``simulate``.
    executor, workers, client, chunksize
        ``"serial"``, ``"process"`` (``workers``, default all cores) or ``"dask"`` (``client``:
        a ``dask.distributed.Client`` or a scheduler address); default: Dask when a client is
        given, serial for frequency-domain sweeps (about 1 ms a case) unless ``workers`` is
        given, else a process pool on every core.
    progress : bool or "auto"
        tqdm bar (auto: on a terminal only).
    out, resume
        CSV written as the sweep runs; resume from it.

    Returns
    -------
    pandas.DataFrame
        ``case``, the axis columns (``speed`` in m/s, plus ``speed_kmh``), ``seed``, ``key``, the
        metrics in SI units, ``error`` if a case failed.
    """
    ctx, cases = sweep_cases(
        vehicle,
        params,
        speeds=speeds,
        roads=roads,
        controllers=controllers,
        modifiers=modifiers,
        domain=domain,
        duration=duration,
        settle=settle,
        model=model,
        metrics=metrics,
        n_points=n_points,
        seed=seed,
        seed_by=seed_by,
        sim_options=sim_options,
    )
    if executor is None and client is None and workers is None and domain == "frequency":
        executor = "serial"  # ~1 ms a case: a pool only adds start-up (benchmarks/RESULTS.md)
    df = run_cases(
        functools.partial(evaluate_case, ctx),
        cases,
        executor=executor,
        workers=workers,
        client=client,
        chunksize=chunksize,
        progress=progress,
        out=out,
        resume=resume,
    )
    return df
