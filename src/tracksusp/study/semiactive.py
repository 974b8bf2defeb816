"""Passive, semi-active and active suspension on the same roads and metrics, with their power.

:func:`semiactive_comparison` drives the design's vehicle over the comparison's roads
(:func:`tracksusp.study.compare.default_cases`) with the passive dampers, the semi-active
dampers of the design's ``[semi_active]`` table (:func:`tracksusp.active.spec.semi_active_for`)
under each semi-active law (:mod:`tracksusp.active.semiactive`), and the design's active
controllers (LQR and MPC of ``[controllers]``, force actuators of ``[active]``), all on the
nonlinear plant, and tabulates the comparison's ride metrics
(:func:`tracksusp.study.compare.comparison_table`) with the power each suspension needs.

Power (W, whole vehicle, both sides; ``p(t) = Σ_i m_i·F_i·ḋ_i`` over the suspension's
force elements, ``F_i`` the force on the hull, ``ḋ_i`` the stroke velocity, extension positive,
``m_i`` the number of sides a corner stands for):

``dissipated_power``
    mean power the dampers (passive or semi-active) take out, ``−mean(Σ m·F_d·ḋ)``;
``actuator_power_rms``, ``actuator_positive_power``
    r.m.s. and mean positive part of the force actuators' mechanical power (active only: what
    a supply without energy recovery must deliver). A semi-active damper's is 0 by
    construction (its ``F·ḋ ≤ 0``).

The semi-active valve's **electrical** power (tens of watts for a CVD solenoid or an MR coil)
is not modelled: the table gives the mechanical power only.

Controllers (names in the table): ``passive``; ``onoff_skyhook``, ``skyhook_sa`` (continuous,
``c_sky = c_max``), ``groundhook``, ``clipped_lqr``, ``mpc_sa`` (semi-active); ``lqr``,
``mpc`` (active). The clipped LQR and the semi-active MPC take the design's LQR/MPC options
(weights, preview; the MPC with :data:`tracksusp.active.spec.SEMI_MPC_OPTIONS`) and the ``[active]`` force limit as
Bryson's force scale, at the semi-active stations.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd

from tracksusp.active.spec import (
    SEMI_ACTIVE_LAWS,
    ControllerSpec,
    build_controller,
    controller_options,
    controllers_for,
    default_wheels,
    semi_active_controllers,
    semi_active_for,
)
from tracksusp.controller import Controller, Passive
from tracksusp.design import as_design
from tracksusp.errors import check_positive
from tracksusp.geometry import hull_geometry
from tracksusp.ride import ride_metrics
from tracksusp.semi_active_damper import SemiActiveSpec, is_semi_active
from tracksusp.sim import simulate
from tracksusp.study.compare import ComparisonRun, comparison_table, default_cases

__all__ = [
    "SEMI_ACTIVE_LAWS",
    "POWER_COLUMNS",
    "semi_active_controllers",
    "suspension_power",
    "semiactive_comparison",
]

#: Active controllers of the design compared against them.
ACTIVE = ("lqr", "mpc")
#: Columns added to the comparison table.
POWER_COLUMNS = (
    "kind",
    "dissipated_power",
    "actuator_power_rms",
    "actuator_positive_power",
    "c_mean",
    "c_max_fraction",
)


def suspension_power(traj, vehicle) -> dict:
    """Power figures of one run (W, whole vehicle; see the module docstring).

    Returns
    -------
    dict
        ``dissipated_power``, ``actuator_power_rms``, ``actuator_positive_power``, and for a
        semi-active run ``c_mean`` (N·s/m) and ``c_max_fraction`` (time at ``c_max``).
    """
    dofs = tuple(traj.meta.get("dofs", ("bounce", "pitch")))
    geo = hull_geometry(vehicle, dofs)
    t = np.asarray(traj.t)
    p_damp = np.zeros_like(t)
    p_act = np.zeros_like(t)
    semi = [s for s in geo.suffix if f"c_damper{s}" in traj.signals]
    for c, s in enumerate(geo.suffix):
        m = float(geo.multiplicity[c])
        dd = np.asarray(traj[f"defl_dot{s}"])
        if f"damper_force{s}" in traj.signals:
            p_damp += m * np.asarray(traj[f"damper_force{s}"]) * dd
        if f"u{s}" in traj.signals and s not in semi:
            p_act += m * np.asarray(traj[f"u{s}"]) * dd
    out = {
        "dissipated_power": float(-np.mean(p_damp)) + 0.0,  # no "-0.0" without dampers
        "actuator_power_rms": float(np.sqrt(np.mean(p_act**2))),
        "actuator_positive_power": float(np.mean(np.maximum(p_act, 0.0))),
        "c_mean": math.nan,
        "c_max_fraction": math.nan,
    }
    if semi:
        cs = np.stack([np.asarray(traj[f"c_damper{s}"]) for s in semi])
        out["c_mean"] = float(np.mean(cs))
        cmax = float(np.max(cs))
        out["c_max_fraction"] = float(np.mean(cs >= cmax * (1 - 1e-9)))
    return out


def _kind(c: Controller) -> str:
    if isinstance(c, Passive) or c.actuator is None:
        return "passive"
    return "semi-active" if is_semi_active(c.actuator) else "active"


def semiactive_comparison(
    design=None,
    roads=None,
    *,
    spec: SemiActiveSpec | None = None,
    laws=SEMI_ACTIVE_LAWS,
    active=ACTIVE,
    wheels: str | None = None,
    duration: float | None = None,
    settle: float | None = None,
    quick: bool = False,
    dt: float = 2.0e-3,
    progress=None,
) -> pd.DataFrame:
    """Passive, semi-active and active on the same roads: ride metrics and power.

    Parameters
    ----------
    design : Design, Vehicle, str or path, optional
        Default the bundled M113.
    roads : list of RoadCase, optional
        Default :func:`tracksusp.study.compare.default_cases` (each at its speeds).
    spec : SemiActiveSpec, optional
        The semi-active dampers (default the design's ``[semi_active]``, else
        :func:`~tracksusp.active.spec.default_semi_active`).
    laws : iterable of str
        Semi-active laws (:data:`SEMI_ACTIVE_LAWS`).
    active : iterable of str
        Active controllers of the design (``[controllers]`` names, default ``lqr``, ``mpc``).
    wheels : {"rigid", "unsprung"}, optional
        Plant wheels (default unsprung when the design has wheel masses).
    duration, settle, quick, dt
        As :func:`tracksusp.study.compare.compare`.
    progress : callable, optional
        ``progress(road, speed, controller)`` after each run.

    Returns
    -------
    pandas.DataFrame
        The columns of :func:`~tracksusp.study.compare.comparison_table` (reductions against
        the passive run on the same road and speed) and :data:`POWER_COLUMNS`; one row per
        road, speed and controller. ``attrs["semi_active"]`` describes the dampers and
        ``attrs["note"]`` what the power leaves out.
    """
    design = as_design(design)
    vehicle = design.vehicle
    wheels = wheels or default_wheels(vehicle)
    spec = spec or semi_active_for(design)
    ctrls: dict[str, Controller] = {"passive": Passive()}
    ctrls.update(semi_active_controllers(design, spec, laws, wheels))
    if active:
        built = controllers_for(design, list(active))
        for name, c in built.items():
            if c.wheels != wheels:  # the design's default follows the vehicle, as the plant
                opts = controller_options(design, name)
                opts["wheels"] = wheels
                c = build_controller(ControllerSpec(name, name, opts), design)
            ctrls[name] = c
    cases = default_cases(design, wheels) if roads is None else list(roads)
    span = float(np.max(vehicle.x) - np.min(vehicle.x))
    runs, extra = [], []
    for case in cases:
        for v in case.speeds:
            if duration is not None:
                T = check_positive("duration", duration, "s")
            else:
                T = case.duration(v, span, quick)
            s = case.settle(T) if settle is None else min(float(settle), 0.5 * T)
            for name, c in ctrls.items():
                traj = simulate(
                    vehicle, case.road, v, T, "nonlinear", controller=c, wheels=wheels, dt=dt
                )
                met = ride_metrics(traj, vehicle, settle=s)
                stats = dict(traj.meta.get("controller_stats") or {})
                runs.append(ComparisonRun(case.name, v, name, met, traj.t, {}, stats, s))
                keep = traj.t >= traj.t[0] + s
                extra.append({"kind": _kind(c), **suspension_power(_after(traj, keep), vehicle)})
                if progress is not None:
                    progress(case.name, v, name)
    table = comparison_table(runs)
    for col in POWER_COLUMNS:
        table[col] = [e[col] for e in extra]
    table.attrs["semi_active"] = {
        "stations": list(spec.stations),
        "c_min": spec.c_min,
        "c_max": spec.c_max,
        "bandwidth_hz": spec.bandwidth_hz,
    }
    table.attrs["note"] = (
        "mechanical power only: the semi-active valve's electrical power is not modelled"
    )
    return table


@dataclasses.dataclass(frozen=True)
class _Window:
    """A trajectory restricted to samples ``keep`` (the power averages skip the settle)."""

    t: np.ndarray
    signals: tuple
    data: dict
    meta: dict

    def __getitem__(self, name):
        return self.data[name]


def _after(traj, keep) -> _Window:
    data = {n: np.asarray(traj[n])[keep] for n in traj.signals}
    return _Window(np.asarray(traj.t)[keep], tuple(traj.signals), data, traj.meta)
