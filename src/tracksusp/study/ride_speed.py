"""Ride-limited speed: how fast a design may drive on a roughness before the ride limit.

The NRMM ride limit is the speed at which the driver's absorbed power reaches 6 W
(:data:`tracksusp.metrics.ABSORBED_POWER_LIMIT_W`); ISO 2631-1 Annex C reads the weighted r.m.s.
a_w against comfort bands (below 0.315 m/s² not uncomfortable, 0.315–0.63 a little
uncomfortable, 0.5–1 fairly uncomfortable, 0.8–1.6 uncomfortable, 1.25–2.5 very uncomfortable,
above 2 extremely uncomfortable). :func:`ride_limited_speed` finds the lowest speed at which a
metric reaches its limit -- :func:`tracksusp.study.limits.first_crossing`, the one definition
of a limiting speed (a log-spaced grid brackets the first crossing, then Brent's method
refines it to ``xtol``; a limit not reached in the range, or exceeded at its lowest speed, has
speed None with the searched range) -- by default on the frequency-domain route
(:func:`tracksusp.ride.spectral_ride_metrics`); any other evaluator -- a time-domain
simulation with a controller (:func:`time_domain_evaluator`), a closed-loop model -- can be
passed as ``evaluate``. :func:`ride_speed_table` runs designs × roughnesses × criteria on any
executor.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import pandas as pd

from tracksusp import road as _road
from tracksusp.errors import DesignError, check_positive
from tracksusp.metrics import ABSORBED_POWER_LIMIT_W
from tracksusp.ride import ride_metrics, spectral_ride_metrics
from tracksusp.road import RoadCase, drive_length
from tracksusp.sim import simulate
from tracksusp.study.executors import run_map
from tracksusp.study.limits import first_crossing
from tracksusp.study.roads import as_sweep_road
from tracksusp.vehicle import Vehicle

__all__ = [
    "Criterion",
    "DEFAULT_CRITERIA",
    "COMFORT_LEVELS",
    "RideSpeed",
    "ride_limited_speed",
    "ride_speed_table",
    "time_domain_evaluator",
    "frequency_domain_evaluator",
    "roughness_rms",
    "road_for_roughness",
]

#: ISO 2631-1 Annex C comfort levels used by default (m/s²).
COMFORT_LEVELS = (0.315, 0.63, 1.0)


@dataclass(frozen=True)
class Criterion:
    """A ride limit: metric ``<kind>_<crew>`` reaching ``limit``.

    Attributes
    ----------
    kind : {"absorbed_power", "aw"}
        Absorbed power (W) or ISO 2631-1 weighted r.m.s. (m/s²) at the crew point.
    limit : float
        The level (W or m/s²).
    crew : str
        Crew point name (default the driver).
    """

    kind: str
    limit: float
    crew: str = "driver"

    def __post_init__(self):
        if self.kind not in ("absorbed_power", "aw"):
            raise DesignError("criterion", self.kind, "'absorbed_power' or 'aw'")
        check_positive("limit", self.limit, "W" if self.kind == "absorbed_power" else "m/s²")

    @property
    def metric(self) -> str:
        """Metric name in the evaluator's output (``absorbed_power_driver``...)."""
        return f"{self.kind}_{self.crew}"

    @property
    def label(self) -> str:
        """``"6 W"`` or ``"a_w 0.315 m/s²"``."""
        return f"{self.limit:g} W" if self.kind == "absorbed_power" else f"a_w {self.limit:g} m/s²"

    @classmethod
    def parse(cls, text: str, crew: str = "driver") -> Criterion:
        """``"ap=6"``, ``"6W"``, ``"aw=0.315"`` -> Criterion."""
        t = str(text).strip().lower().replace(" ", "")
        try:
            if t.startswith(("ap=", "absorbed_power=")):
                return cls("absorbed_power", float(t.split("=", 1)[1]), crew)
            if t.endswith("w") and not t.startswith("aw"):
                return cls("absorbed_power", float(t[:-1]), crew)
            if t.startswith("aw="):
                return cls("aw", float(t[3:]), crew)
        except ValueError:
            pass
        raise DesignError("criterion", text, "'ap=6' (absorbed power, W) or 'aw=0.315' (m/s²)")


#: 6 W absorbed power and the ISO 2631-1 comfort levels 0.315, 0.63 and 1.0 m/s².
DEFAULT_CRITERIA = (Criterion("absorbed_power", ABSORBED_POWER_LIMIT_W),) + tuple(
    Criterion("aw", a) for a in COMFORT_LEVELS
)


@dataclass(frozen=True)
class RideSpeed:
    """Result of :func:`ride_limited_speed`.

    Attributes
    ----------
    criterion : Criterion
    speed : float or None
        Lowest speed at which the metric reaches the limit (m/s); None when it is not found:
        ``status == "not_reached"`` (the limit is not reached within ``speed_range``: the
        speed is above ``speed_range[1]``) or ``"exceeded"`` (the limit is exceeded already at
        ``speed_range[0]``: the speed is below it).
    status : {"found", "not_reached", "exceeded"}
    value : float
        Metric at ``speed`` (the limit when found), at the lowest speed (exceeded), the largest
        seen on the grid (not reached).
    speed_range : (float, float)
        Search range (m/s).
    evaluations : int
        Evaluator calls.
    """

    criterion: Criterion
    speed: float | None
    status: str
    value: float
    speed_range: tuple[float, float]
    evaluations: int

    @property
    def speed_kmh(self) -> float | None:
        """``speed`` in km/h (None when not found)."""
        return None if self.speed is None else 3.6 * self.speed

    def describe(self) -> str:
        """``"23.4"`` (km/h), ``"> 108"`` (not reached) or ``"< 1.8"`` (exceeded)."""
        lo, hi = self.speed_range
        if self.status == "found":
            return f"{self.speed_kmh:.1f}"
        return f"> {3.6 * hi:.3g}" if self.status == "not_reached" else f"< {3.6 * lo:.3g}"


def frequency_domain_evaluator(n_points: int = 600) -> Callable:
    """``evaluate(vehicle, road, speed) -> metrics`` on the PSD route (picklable partial)."""
    return functools.partial(_spectral, n_points=n_points)


def _spectral(vehicle, road, speed, n_points=600):
    return spectral_ride_metrics(vehicle, road, speed, n_points=n_points)


class time_domain_evaluator:  # noqa: N801 - used like a function factory
    """``evaluate(vehicle, road, speed) -> metrics`` by simulation (with a controller).

    Parameters
    ----------
    controller : Controller, factory ``f(vehicle) -> Controller`` or None
        ``None`` for the passive vehicle.
    duration, settle : float
        Drive and start transient (s).
    model : {"linear", "nonlinear"}
    seed : int
        Seed of the random road realisation.
    max_speed : float
        The road is generated long enough for a drive at this speed (m/s) whatever the speed
        evaluated, so every speed up to it meets the *same* realisation (an ISO 8608 road's
        lines depend on its length): the metric is then a smooth function of speed and its
        crossing is well defined. Faster speeds get a longer road.
    **sim_options
        Passed to :func:`tracksusp.simulate.simulate`.
    """

    def __init__(
        self,
        controller=None,
        *,
        duration=60.0,
        settle=5.0,
        model="nonlinear",
        seed=0,
        max_speed=30.0,
        **sim_options,
    ):
        self.controller = controller
        self.max_speed = check_positive("max_speed", max_speed, "m/s")
        self.duration = check_positive("duration", duration, "s")
        self.settle = settle
        self.model = model
        self.seed = seed
        self.sim_options = sim_options

    def __call__(self, vehicle, road, speed):
        sr = as_sweep_road(road) if not isinstance(road, RoadCase) else road
        x0, length = drive_length(vehicle.x, max(speed, self.max_speed), self.duration)
        profile = sr.realise(length=length, seed=self.seed)
        ctrl = self.controller
        if ctrl is not None and not hasattr(ctrl, "force") and callable(ctrl):
            ctrl = ctrl(vehicle)
        traj = simulate(
            vehicle,
            profile,
            speed,
            self.duration,
            model=self.model,
            controller=ctrl,
            start=x0,
            **self.sim_options,
        )
        return ride_metrics(traj, vehicle, settle=self.settle)


def roughness_rms(road) -> float:
    """R.m.s. height (m) of a random road over its band: ``sqrt(∫ G_d dn)``."""
    sr = road if isinstance(road, RoadCase) else as_sweep_road(road)
    if not sr.is_spectral:
        raise DesignError("road", road, "a random (ISO 8608) road")
    return math.sqrt(sr.variance())


def road_for_roughness(
    rms: float, band=_road.ISO8608_BAND, waviness: float = _road.ISO8608_WAVINESS
) -> RoadCase:
    """The ISO 8608-shaped random road of r.m.s. height ``rms`` (m) over ``band``."""
    rms = check_positive("rms", rms, "m")
    unit = RoadCase.iso8608("unit", gd_n0=1.0, band=tuple(band), waviness=waviness)
    gd = (rms / roughness_rms(unit)) ** 2
    return RoadCase.iso8608(f"rms{rms:g}", gd_n0=gd, band=tuple(band), waviness=waviness)


def ride_limited_speed(
    vehicle: Vehicle,
    road,
    criterion: Criterion | str = DEFAULT_CRITERIA[0],
    *,
    speed_range: tuple[float, float] = (0.5, 30.0),
    n_grid: int = 16,
    xtol: float = 1e-3,
    evaluate: Callable | None = None,
) -> RideSpeed:
    """Lowest speed at which a ride metric reaches its limit on a random road.

    Parameters
    ----------
    vehicle : Vehicle
    road : Iso8608Road, RoadCase, class letter or G_d(n0)
        The terrain (a class letter means the class's geometric-mean ``G_d(n0)``).
    criterion : Criterion or str
        Default 6 W absorbed power at the driver; strings as :meth:`Criterion.parse`.
    speed_range : (float, float)
        Search range (m/s).
    n_grid : int
        Log-spaced grid speeds that bracket the first crossing.
    xtol : float
        Speed tolerance of the root (m/s).
    evaluate : callable, optional
        ``evaluate(vehicle, road, speed) -> dict`` with the criterion's metric; default the
        frequency-domain route (linear model, passive). Pass
        :func:`time_domain_evaluator` (with a controller) for active designs.

    Returns
    -------
    RideSpeed
    """
    if isinstance(criterion, str):
        criterion = Criterion.parse(criterion)
    lo, hi = (check_positive("speed_range", s, "m/s") for s in speed_range)
    if not lo < hi:
        raise DesignError("speed_range", speed_range, "(v_min, v_max) with v_min < v_max (m/s)")
    if isinstance(road, str | int | float) or isinstance(road, _road.Iso8608Road):
        road = (
            as_sweep_road(road)
            if not isinstance(road, int | float)
            else RoadCase.iso8608("gd", gd_n0=check_positive("road", road, "m³"))
        )
    evaluate = evaluate or frequency_domain_evaluator()
    metric = functools.partial(_criterion_metric, evaluate, vehicle, road, criterion.metric)
    r = first_crossing(metric, criterion.limit, (lo, hi), n_grid=n_grid, xtol=xtol)
    return RideSpeed(criterion, r.speed, r.status, r.value, r.speed_range, r.evaluations)


def _criterion_metric(evaluate, vehicle, road, name, speed):
    return float(evaluate(vehicle, road, float(speed))[name])


def _table_job(job) -> list[dict]:
    name, vehicle, road, criteria, kwargs = job
    rows = []
    for c in criteria:
        r = ride_limited_speed(vehicle, road, c, **kwargs)
        rows.append(
            {
                "design": name,
                "road": road.name,
                "road_class": road.road_class,
                "gd_n0": road.gd_n0,
                "roughness_rms": roughness_rms(road),
                "criterion": c.label,
                "metric": c.metric,
                "limit": c.limit,
                "speed": math.nan if r.speed is None else r.speed,
                "speed_kmh": math.nan if r.speed is None else r.speed_kmh,
                "status": r.status,
                "speed_min_kmh": 3.6 * r.speed_range[0],
                "speed_max_kmh": 3.6 * r.speed_range[1],
            }
        )
    return rows


def ride_speed_table(
    designs: Vehicle | dict[str, Vehicle],
    roads: Sequence = tuple(_road.ISO8608_CLASSES),
    criteria: Sequence[Criterion | str] = DEFAULT_CRITERIA,
    *,
    speed_range: tuple[float, float] = (0.5, 30.0),
    evaluate: Callable | None = None,
    executor: str | None = "serial",
    workers: int | None = None,
    client: Any = None,
) -> pd.DataFrame:
    """Ride-limited speeds of designs × roughnesses × criteria.

    Parameters
    ----------
    designs : Vehicle or dict of str to Vehicle
        One design or several by name.
    roads : sequence
        Class letters (default A..H), G_d(n0) values (m³), Iso8608Road or RoadCase objects.
    criteria : sequence of Criterion or str
        Default :data:`DEFAULT_CRITERIA` (6 W; a_w 0.315, 0.63, 1.0 m/s²).
    speed_range, evaluate
        See :func:`ride_limited_speed`.
    executor, workers, client
        See :func:`tracksusp.study.executors.run_map` (one task per design × road).

    Returns
    -------
    pandas.DataFrame
        ``design, road, road_class, gd_n0 (m³), roughness_rms (m), criterion, metric, limit,
        speed (m/s), speed_kmh, status, speed_min_kmh, speed_max_kmh``; ``speed`` and
        ``speed_kmh`` are NaN (null) unless ``status == "found"``: ``"not_reached"`` (above
        ``speed_max_kmh``) or ``"exceeded"`` (below ``speed_min_kmh``).
    """
    if isinstance(designs, Vehicle):
        designs = {designs.name: designs}
    crit = [Criterion.parse(c) if isinstance(c, str) else c for c in criteria]
    srs = []
    for r in roads:
        if isinstance(r, int | float) and not isinstance(r, bool):
            srs.append(RoadCase.iso8608(f"gd{r:g}", gd_n0=check_positive("roads", r, "m³")))
        else:
            srs.append(as_sweep_road(r))
    kwargs = {"speed_range": speed_range, "evaluate": evaluate}
    jobs = [(name, v, r, crit, kwargs) for name, v in designs.items() for r in srs]
    results = dict(run_map(_table_job, jobs, executor=executor, workers=workers, client=client))
    rows = [row for k in range(len(jobs)) for row in results[k]]
    return pd.DataFrame(rows)
