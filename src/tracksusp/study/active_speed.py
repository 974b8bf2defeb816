"""Active suspension on the ride-limited-speed chart: how much faster for the same 6 W.

The NRMM ride-limited speed is the speed at which the driver's absorbed power reaches 6 W on
a terrain (:mod:`tracksusp.study.ride_speed`). :func:`active_ride_speeds` finds it for each
ISO 8608 class with the passive vehicle and with active controllers (LQR, MPC...), by closed-loop
time simulation on the nonlinear plant (:func:`tracksusp.study.ride_speed.time_domain_evaluator`:
the same random-road realisation at every speed), so the rows of the passive and active
vehicle are directly comparable. The search itself (a speed grid bracketing the first crossing,
then Brent's method) is the study module's :func:`~tracksusp.study.ride_speed.ride_limited_speed`.
"""

from __future__ import annotations

import math

import pandas as pd

from tracksusp.active.spec import default_wheels
from tracksusp.controller import Passive
from tracksusp.design import as_design
from tracksusp.errors import DesignError, check_positive
from tracksusp.study.compare import _controllers
from tracksusp.study.executors import run_map
from tracksusp.study.ride_speed import Criterion, ride_limited_speed, time_domain_evaluator

__all__ = ["active_ride_speeds", "RIDE_SPEED_COLUMNS"]

#: Columns of :func:`active_ride_speeds`.
RIDE_SPEED_COLUMNS = (
    "road_class",
    "controller",
    "criterion",
    "speed",
    "speed_kmh",
    "status",
    "speed_gain",
)


def active_ride_speeds(
    design_or_vehicle=None,
    road_classes=("D", "E", "F"),
    controllers=("lqr", "mpc"),
    *,
    limit: float = 6.0,
    duration: float = 30.0,
    settle: float = 5.0,
    model: str = "nonlinear",
    wheels: str | None = None,
    speed_range: tuple[float, float] = (1.0, 25.0),
    n_grid: int = 8,
    xtol: float = 0.05,
    seed: int = 0,
    dt: float = 2.0e-3,
    executor: str | None = "serial",
    workers: int | None = None,
) -> pd.DataFrame:
    """Ride-limited speed (absorbed power = ``limit`` at the driver) per road class and controller.

    Parameters
    ----------
    design_or_vehicle : Design, Vehicle, str or path, optional
        Default the bundled M113 (its ``[active]``/``[controllers]``, else the defaults).
    road_classes : iterable of str
        ISO 8608 classes (``"A"``..``"H"``).
    controllers : iterable
        Controller names of the design or Controller objects; the passive vehicle is always
        included first.
    limit : float
        Absorbed-power limit (W), default 6 W (NRMM).
    duration, settle : float
        Drive per evaluation and its start transient (s).
    model, wheels, dt
        Simulation (:func:`tracksusp.simulate`); ``wheels`` default unsprung when the design
        has wheel masses.
    speed_range : (float, float)
        Search range (m/s); a controller that stays below the limit up to the top speed is
        reported ``"not_reached"`` with speed ``inf``.
    n_grid : int
        Grid speeds bracketing the crossing.
    xtol : float
        Speed tolerance (m/s).
    seed : int
        Road realisation.
    executor, workers
        Where the per-class searches run (:func:`tracksusp.study.executors.run_map`):
        ``"serial"`` (default) or ``"process"`` (one road class per task; the controllers are
        then built in the workers from names, or pickled when given as objects).

    Returns
    -------
    pandas.DataFrame
        Columns :data:`RIDE_SPEED_COLUMNS`: ``speed`` (m/s), ``speed_kmh``, ``status``
        (``found``/``not_reached``/``exceeded``) and ``speed_gain`` (speed over the passive
        vehicle's on the same class; ``inf`` when the active vehicle never reaches the limit).
    """
    design = as_design(design_or_vehicle)
    vehicle = design.vehicle
    limit = check_positive("limit", limit, "W")
    _controllers(design, controllers)  # validate the names here, not in a worker
    classes = [str(c).upper() for c in road_classes]
    for c in classes:
        if c not in tuple("ABCDEFGH"):
            raise DesignError("road_classes", c, "ISO 8608 classes 'A'..'H'")
    opts = dict(
        criterion=Criterion("absorbed_power", limit),
        duration=duration,
        settle=settle,
        model=model,
        wheels=wheels or default_wheels(vehicle),
        speed_range=speed_range,
        n_grid=n_grid,
        xtol=xtol,
        seed=seed,
        dt=dt,
    )
    jobs = [(design, cls, controllers, opts) for cls in classes]
    done = dict(run_map(_class_rows, jobs, executor=executor, workers=workers, chunksize=1))
    rows = [row for k in range(len(jobs)) for row in done[k]]
    return pd.DataFrame(rows, columns=list(RIDE_SPEED_COLUMNS))


def _class_rows(job) -> list[dict]:
    """Rows of :func:`active_ride_speeds` for one road class (a picklable work item)."""
    design, cls, controllers, o = job
    vehicle = design.vehicle
    crit = o["criterion"]
    rows = []
    passive_speed = math.nan
    for name, c in _controllers(design, controllers).items():
        ctrl = None if isinstance(c, Passive) else c
        ev = time_domain_evaluator(
            ctrl,
            duration=o["duration"],
            settle=o["settle"],
            model=o["model"],
            seed=o["seed"],
            wheels=o["wheels"],
            dt=o["dt"],
        )
        r = ride_limited_speed(
            vehicle,
            cls,
            crit,
            speed_range=o["speed_range"],
            n_grid=o["n_grid"],
            xtol=o["xtol"],
            evaluate=ev,
        )
        speed = math.nan if r.speed is None else float(r.speed)
        if name == "passive":
            passive_speed = speed
        gain = speed / passive_speed if passive_speed > 0 else math.nan
        rows.append(
            {
                "road_class": cls,
                "controller": name,
                "criterion": crit.label,
                "speed": speed,
                "speed_kmh": 3.6 * speed,
                "status": r.status,
                "speed_gain": gain,
            }
        )
    return rows
