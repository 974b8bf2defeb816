"""The model ladder: what each modelled element of a tracked vehicle changes in its ride.

One vehicle, a few roads, and a ladder of models, each adding one element to the one before:

1. ``linear rigid`` -- the paper's model solved exactly: linear springs, average dampers,
   rigid road wheels following the road point by point;
2. ``nonlinear rigid`` -- the spring and damper characteristics (compression ≠ rebound,
   tables), bump and rebound stops, and a lifted wheel that hangs (the light-wheel limit);
3. ``nonlinear unsprung`` -- road-wheel masses on the contact stiffness and damping of the
   rubber tyre and track pad;
4. ``+ envelope`` -- the wheels roll on the road's wheel envelope (radius ``wheel_radius``);
5. ``+ track`` -- the belt's static tension at the end stations and shoe bridging.

:func:`fidelity_ladder` drives every rung over every road and tabulates pitch r.m.s., the
driver's vertical acceleration r.m.s. and absorbed power, and, with ``ride_speed=True``, the
6 W ride-limited speed on a random road found by :func:`tracksusp.study.limits.first_crossing`
on each rung (the time route) beside the linear frequency-domain route. The change each rung
makes is the difference to the row above it.

Point contact on an obstacle. The rungs without the envelope (1-3) follow the road point by
point, and a bare half-round has a vertical tangent at both edges: its slope grows like
``1/sqrt(distance)``, so the road velocity ``V·w'`` fed to the dampers (rigid wheels) or to the
tyre damping (unsprung wheels) is unbounded. The force ``c·V·w'`` is integrable in time (the
impulse is finite) but its square is not (``∝ 1/t``): the point model's acceleration and
absorbed power on a bare half-round have no limit as the step goes to zero, and a road sample
that lands on an edge in floating point (the bundled Marder at 20 km/h on the 2 ms grid:
``|ẇ| = 4e7 m/s``) gives a force of ``1e12 N`` and a hull that flips, at every step. So the
point-contact rungs drive over the obstacle as seen by a contact of radius
``ε =`` :data:`POINT_CONTACT_FRACTION` ``× R`` (the half-round rolled by ``ε``, slope bounded by
``sqrt(r² + 2rε)/ε``), and the envelope rungs over the bare obstacle with the wheel's own
envelope of radius ``R``; the envelope row against the row above it is then the change from a
small contact to the real wheel -- the envelope's effect, less the small part that the
radius ``ε`` already takes (the Minkowski sum of the two discs, ``ε + R``, differs from ``R``
by ``POINT_CONTACT_FRACTION``). Roads with a bounded slope (sine, ISO 8608, a half-round that
already has a wheel radius) are driven unchanged by every rung.

A rung that fails numerically on a road (:class:`~tracksusp.errors.NumericalError`, e.g. an
:class:`~tracksusp.errors.AttitudeError` when the hull flips) gives a row with status
``"diverged (reason)"`` and no metrics, not an exception: the ladder is a comparison, and one
model outside its range is a result of it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import pandas as pd

from tracksusp.design import as_design
from tracksusp.errors import DesignError, NumericalError
from tracksusp.ride import ride_metrics
from tracksusp.road import HalfRound, Iso8608Road, RoadCase, SineRoad
from tracksusp.sim import simulate
from tracksusp.study.compare import pitch_resonance_speed
from tracksusp.study.ride_speed import ride_limited_speed, time_domain_evaluator

__all__ = [
    "Rung",
    "RUNGS",
    "POINT_CONTACT_FRACTION",
    "fidelity_ladder",
    "available_rungs",
    "default_fidelity_roads",
    "point_contact_road",
]

#: Radius of the contact the point-contact rungs roll over a bare obstacle, as a fraction of
#: the road wheel's radius (of the obstacle's radius when the vehicle has no wheel radius).
#: Small against the wheel, so that the envelope rung keeps (1 − this fraction of) the
#: envelope's effect; large enough to bound the road velocity on a half-round
#: (``V·sqrt(r² + 2rε)/ε``: 29 m/s for the Marder's 0.15 m bump at 20 km/h, against 4e7 m/s
#: at a sample on the bare edge).
POINT_CONTACT_FRACTION = 0.1


@dataclass(frozen=True)
class Rung:
    """One model of the ladder.

    Attributes
    ----------
    name : str
    adds : str
        What this rung adds to the one before (for tables).
    options : dict
        Keyword arguments of :func:`tracksusp.simulate`.
    """

    name: str
    adds: str
    options: dict


RUNGS: tuple[Rung, ...] = (
    Rung("linear rigid", "the paper's model, exact (linear springs, average dampers)",
         {"model": "linear", "wheels": "rigid"}),
    Rung("nonlinear rigid", "characteristics, stops, hanging wheels at lift-off",
         {"model": "nonlinear", "wheels": "rigid"}),
    Rung("nonlinear unsprung", "road-wheel masses on contact stiffness and damping",
         {"model": "nonlinear", "wheels": "unsprung"}),
    Rung("+ envelope", "wheels on the road's wheel envelope",
         {"model": "nonlinear", "wheels": "unsprung", "envelope": True}),
    Rung("+ track", "belt tension at the end stations, shoe bridging",
         {"model": "nonlinear", "wheels": "unsprung", "envelope": True, "track": True}),
)  # fmt: skip


def available_rungs(vehicle) -> tuple[Rung, ...]:
    """The rungs ``vehicle`` has data for (unsprung: wheel masses and contact stiffness;
    envelope: a wheel radius; track: a track)."""
    out = []
    unsprung = all(s.unsprung_mass > 0 and s.contact_stiffness > 0 for s in vehicle.stations)
    for r in RUNGS:
        o = r.options
        if o.get("wheels") == "unsprung" and not unsprung:
            break
        if o.get("envelope") and vehicle.wheel_radius <= 0:
            break
        if o.get("track") and vehicle.track is None:
            break
        out.append(r)
    return tuple(out)


def point_contact_road(road, vehicle):
    """The road a point-contact rung (no envelope) drives over instead of ``road``.

    A bare :class:`~tracksusp.road.HalfRound` (``wheel_radius = 0``, slope unbounded at its
    edges) becomes the same half-round rolled by a contact of radius
    ``ε = POINT_CONTACT_FRACTION × R`` (``R`` the vehicle's wheel radius, else the bump's
    radius); every other road is returned unchanged. See the module docstring.

    Parameters
    ----------
    road : Profile
    vehicle : Vehicle

    Returns
    -------
    Profile
    """
    if isinstance(road, HalfRound) and road.wheel_radius == 0.0:
        base = vehicle.wheel_radius if vehicle.wheel_radius > 0 else road.radius
        return dataclasses.replace(road, wheel_radius=POINT_CONTACT_FRACTION * base)
    return road


def default_fidelity_roads(design) -> list[tuple[str, object, float, float, float]]:
    """``(label, road, speed m/s, duration s, settle s)`` of the ladder's roads: the design's
    sine road at its pitch resonance speed (the pitch mode's, as in the comparison), ISO 8608 classes C, D and E (at 40, 30 and
    15 km/h; the design's realisations where it has them), and the
    design's obstacle (else a 0.15 m half-round) at 20 km/h -- as a bare obstacle, so that
    the envelope rung, not the road, makes the wheel-centre path (the point-contact rungs
    drive over it as :func:`point_contact_road`)."""
    design = as_design(design)
    v = design.vehicle
    sine = next((c.road for c in design.roads.values() if isinstance(c.road, SineRoad)), None)
    sine = sine or SineRoad(0.1, 8.0)

    def iso(cls: str, seed: int):
        return next(
            (c.road for c in design.roads.values()
             if isinstance(c.road, Iso8608Road) and c.road.road_class == cls),
            Iso8608Road(cls, 1500.0, seed=seed),
        )  # fmt: skip

    bump = next(
        (c.road for c in design.roads.values() if isinstance(c.road, HalfRound)),
        HalfRound(0.15, 10.0),
    )
    bump = dataclasses.replace(bump, wheel_radius=0.0)
    v_res = pitch_resonance_speed(v, sine.wavelength)
    h = sine.h
    return [
        (f"sine h = {h:g} m, a = {sine.wavelength:g} m at {3.6 * v_res:.1f} km/h (pitch resonance)",
         sine, v_res, 16.0, 6.0),
        ("ISO 8608 class C at 40 km/h", iso("C", 1), 40 / 3.6, 40.0, 2.0),
        ("ISO 8608 class D at 30 km/h", iso("D", 2), 30 / 3.6, 40.0, 2.0),
        ("ISO 8608 class E at 15 km/h", iso("E", 3), 15 / 3.6, 40.0, 2.0),
        (f"half-round r = {bump.radius:g} m at 20 km/h", bump, 20 / 3.6,
         math.ceil((bump.position + 2 * bump.radius + 12.0) / (20 / 3.6)), 0.0),
    ]  # fmt: skip


def fidelity_ladder(
    design,
    roads=None,
    *,
    rungs=None,
    ride_speed: bool = True,
    ride_class: str = "D",
    speed_range: tuple[float, float] = (1.0, 30.0),
    xtol: float = 0.25 / 3.6,
    drive: float = 20.0,
    quick: bool = False,
) -> pd.DataFrame:
    """Every rung of the ladder over every road: the ride metrics and what each rung changes.

    Parameters
    ----------
    design : Design or Vehicle
    roads : list of (label, road, speed, duration, settle), optional
        Default :func:`default_fidelity_roads`.
    rungs : sequence of Rung, optional
        Default every rung the vehicle has data for (:func:`available_rungs`).
    ride_speed : bool
        Add the 6 W ride-limited speed on ISO 8608 ``ride_class`` for each rung (time route,
        ``drive`` s drives over one road realisation) and the linear frequency-domain route.
    speed_range, xtol
        Search range and tolerance of the ride-limited speed (m/s).
    quick : bool
        Shorter drives (for tests and quick reports).

    Returns
    -------
    pandas.DataFrame
        One row per road × rung: ``road``, ``model``, ``adds``, ``pitch_rms_deg``,
        ``acc_driver_rms``, ``absorbed_power_w``, ``liftoff_fraction``, ``status`` (``"ok"``,
        or ``"diverged (reason)"`` with NaN metrics when the simulation failed numerically),
        and the relative change of each metric against the rung above (``d_pitch_pct``,
        ``d_acc_pct``, ``d_power_pct``; NaN where either row diverged); with ``ride_speed`` an
        extra road ``"6 W speed, class D"`` with ``speed_kmh``, ``status`` and ``route`` per
        rung (speed NaN when not found, with the range; status ``"diverged (reason)"`` when a
        drive of the search failed numerically).
    """
    design = as_design(design)
    v = design.vehicle
    rungs = tuple(rungs) if rungs is not None else available_rungs(v)
    if not rungs:
        raise DesignError("rungs", rungs, "at least one rung of the model ladder")
    roads = roads if roads is not None else default_fidelity_roads(design)
    driver = f"acc_{v.driver.name}"
    rows = []
    for label, road, speed, duration, settle in roads:
        if quick:
            duration, settle = max(6.0, 0.4 * duration), min(settle, 2.0)
        prev = None
        for rung in rungs:
            driven = road if rung.options.get("envelope") else point_contact_road(road, v)
            row = {"road": label, "model": rung.name, "adds": rung.adds}
            try:
                traj = simulate(v, driven, speed, duration, dt=2e-3, **rung.options)
                m = ride_metrics(traj, v, settle=settle)
            except NumericalError as exc:
                row.update(dict.fromkeys(_METRICS, math.nan), liftoff_fraction=math.nan)
                row["status"] = f"diverged ({exc})"
            else:
                row.update(
                    pitch_rms_deg=math.degrees(m["pitch_rms"]),
                    acc_driver_rms=m.get(f"{driver}_rms", math.nan),
                    absorbed_power_w=m.get(f"absorbed_power_{v.driver.name}", math.nan),
                    liftoff_fraction=m.get("liftoff_fraction", 0.0),
                    status="ok",
                )
            for key, col in _METRICS.items():
                row[col] = math.nan if prev is None else 100.0 * (row[key] / prev[key] - 1.0)
            rows.append(row)
            prev = row
    if ride_speed:
        case = RoadCase.iso8608(f"class_{ride_class.lower()}", ride_class)
        lin = ride_limited_speed(v, case, speed_range=speed_range, xtol=xtol)
        rows.append(_speed_row(ride_class, "linear rigid", "frequency route (PSD, linear)", lin))
        for rung in rungs:
            ev = time_domain_evaluator(
                None, duration=(0.5 if quick else 1.0) * drive, settle=2.0, seed=2,
                max_speed=speed_range[1], dt=2e-3, **rung.options,
            )  # fmt: skip
            try:
                res = ride_limited_speed(
                    v, case, speed_range=speed_range, xtol=xtol, evaluate=ev,
                    n_grid=8 if quick else 12,
                )  # fmt: skip
            except NumericalError as exc:
                res = _Diverged(f"diverged ({exc})", speed_range)
            rows.append(_speed_row(ride_class, rung.name, "time route (simulation)", res))
    return pd.DataFrame(rows)


#: Metric columns of a run row and the columns of their change against the rung above.
_METRICS = {
    "pitch_rms_deg": "d_pitch_pct",
    "acc_driver_rms": "d_acc_pct",
    "absorbed_power_w": "d_power_pct",
}


@dataclass(frozen=True)
class _Diverged:
    """A ride-speed search that ended in a numerical failure (for :func:`_speed_row`)."""

    status: str
    speed_range: tuple[float, float]
    speed: None = None


def _speed_row(ride_class, model, route, res) -> dict:
    speed = getattr(res, "speed", None)
    status = getattr(res, "status", "found")
    found = speed is not None and status == "found" and math.isfinite(speed)
    lo, hi = getattr(res, "speed_range", (math.nan, math.nan))
    return {
        "road": f"6 W speed, ISO 8608 class {ride_class}",
        "model": model,
        "adds": route,
        "speed_kmh": 3.6 * speed if found else math.nan,
        "status": status,
        "range_kmh": f"{3.6 * lo:g}-{3.6 * hi:g}",
    }
