"""The vehicle as data: frozen dataclasses for the hull, its road-wheel stations and crew points.

Conventions (see ``docs/design-files.md``): x forward, y left, z up; station positions ``x`` are
measured from the hull's centre of gravity, positive ahead of it; station 1 is the front road
wheel. Every per-station number is **per station per side** (the paper's C_i and μ): the hull
equations carry the factor 2 of the two tracks. SI units throughout (m, kg, N, s).

Variants for studies are made with :func:`dataclasses.replace` or the helpers
:func:`scale_stiffness`, :func:`with_damper`, :func:`with_dampers_on`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np

from tracksusp.errors import DesignError, check_nonnegative, check_positive

__all__ = [
    "Damper",
    "Station",
    "CrewPoint",
    "Vehicle",
    "GRAVITY",
    "scale_stiffness",
    "with_damper",
    "with_dampers_on",
]

#: Standard gravity (m/s²).
GRAVITY = 9.80665


@dataclass(frozen=True)
class Damper:
    """A hydraulic shock absorber at one station (per side).

    Parameters
    ----------
    compression : float
        Damping coefficient in the compression (jounce) stroke μ1 (N·s/m).
    rebound : float
        Damping coefficient in the rebound (extension) stroke μ2 (N·s/m).
    velocity_table, force_table : tuple of float, optional
        A measured force–velocity characteristic (m/s → N, extension velocity positive, force
        opposing the motion as a positive number for positive velocity). When given, the
        nonlinear plant uses it instead of the two coefficients; the linear models always use
        :attr:`average`.
    """

    compression: float
    rebound: float
    velocity_table: tuple[float, ...] | None = None
    force_table: tuple[float, ...] | None = None

    @property
    def average(self) -> float:
        """The linear models' coefficient μ = (μ1 + μ2)/2 (N·s/m), as in the paper's Table 1."""
        return 0.5 * (self.compression + self.rebound)


@dataclass(frozen=True)
class Station:
    """One road-wheel station (one wheel on each side, identical on both sides).

    Parameters
    ----------
    x : float
        Longitudinal position from the CG (m), positive ahead of it.
    stiffness : float
        Wheel rate C_i: vertical wheel force per vertical wheel travel (N/m), per side.
    damper : Damper or None
        Shock absorber at this station, if any.
    unsprung_mass : float
        Road-wheel mass lumped at the station, per side (kg); used by ``wheels="unsprung"``.
    contact_stiffness : float
        Vertical stiffness between road wheel and ground through the track (N/m), per side;
        used by ``wheels="unsprung"``.
    contact_damping : float
        Vertical damping between road wheel and ground (rubber tyre and track pad), per side
        (N·s/m); used by ``wheels="unsprung"``. It damps the wheel-hop modes of stations without
        a shock absorber.
    jounce_travel : float
        Wheel travel from static equilibrium to the bump stop, in compression (m, > 0).
    rebound_travel : float
        Wheel travel from static equilibrium to the rebound stop, in extension (m, > 0).
    spring_deflection, spring_force : tuple of float, optional
        Measured suspension characteristic: spring compression from the unloaded position (m)
        → vertical wheel force (N), monotone. The nonlinear plant interpolates it with a
        monotone (PCHIP) spline; the linear models use ``stiffness``.
    stop_stiffness : float
        Initial rate of this station's bump and rebound stops (N/m, per side); None: the
        plant's default (an assumption, see :mod:`tracksusp.characteristics`).
    """

    x: float
    stiffness: float
    damper: Damper | None = None
    unsprung_mass: float = 0.0
    contact_stiffness: float = 0.0
    contact_damping: float = 0.0
    jounce_travel: float = float("inf")
    rebound_travel: float = float("inf")
    spring_deflection: tuple[float, ...] | None = None
    spring_force: tuple[float, ...] | None = None
    stop_stiffness: float | None = None

    @property
    def damping(self) -> float:
        """Average damping coefficient of the station (N·s/m); 0 without a damper."""
        return 0.0 if self.damper is None else self.damper.average

    @property
    def stroke(self) -> float:
        """Total wheel travel between the stops (m)."""
        return self.jounce_travel + self.rebound_travel


@dataclass(frozen=True)
class CrewPoint:
    """A point on the hull where ride is assessed (driver's seat, commander, gunner).

    Parameters
    ----------
    name : str
        Identifier used in signal names (``acc_driver``).
    x, y, z : float
        Position relative to the CG (m): x forward, y left, z up.
    """

    name: str
    x: float
    y: float = 0.0
    z: float = 0.0


@dataclass(frozen=True)
class Vehicle:
    """A tracked vehicle's sprung hull and its suspension stations.

    Parameters
    ----------
    name : str
        Design name.
    sprung_mass : float
        Sprung (hull) mass m_s (kg).
    pitch_inertia : float
        Pitch moment of inertia about the CG J_y (kg·m²).
    roll_inertia : float
        Roll moment of inertia about the CG J_x (kg·m²).
    track_width : float
        Track centre distance B (m).
    stations : tuple of Station
        Road-wheel stations, front (station 1) to rear.
    crew : tuple of CrewPoint
        Crew points; the first named ``driver`` is used for driver metrics.
    wheel_radius : float
        Road-wheel radius r (m); 0 for a point follower. The time route drives the wheels on
        the road's envelope for this radius (:mod:`tracksusp.road.envelope`).
    track : tracksusp.track.Track or None
        The track as it acts on the hull (static tension at the end stations, shoe bridging);
        used by the models only when asked (``track=True``).
    """

    name: str
    sprung_mass: float
    pitch_inertia: float
    roll_inertia: float
    track_width: float
    stations: tuple[Station, ...]
    crew: tuple[CrewPoint, ...] = ()
    wheel_radius: float = 0.0
    track: Any = None

    def __post_init__(self):
        check_positive("sprung_mass", self.sprung_mass, "kg")
        check_positive("pitch_inertia", self.pitch_inertia, "kg·m²")
        check_positive("roll_inertia", self.roll_inertia, "kg·m²")
        check_positive("track_width", self.track_width, "m")
        check_nonnegative("wheel_radius", self.wheel_radius, "m")
        if len(self.stations) < 2:
            raise DesignError("stations", len(self.stations), "at least two stations")
        xs = [s.x for s in self.stations]
        if len(set(xs)) != len(xs):
            raise DesignError("stations.x", xs, "distinct station positions")
        for i, s in enumerate(self.stations, start=1):
            check_positive(f"stations[{i}].stiffness", s.stiffness, "N/m")
            check_nonnegative(f"stations[{i}].unsprung_mass", s.unsprung_mass, "kg")
            check_nonnegative(f"stations[{i}].contact_damping", s.contact_damping, "N·s/m")
            if s.damper is not None:
                check_nonnegative(f"stations[{i}].damper.compression", s.damper.compression)
                check_nonnegative(f"stations[{i}].damper.rebound", s.damper.rebound)

    # -- convenient views -------------------------------------------------------------
    @property
    def n_stations(self) -> int:
        """Number of stations per side."""
        return len(self.stations)

    @property
    def x(self) -> np.ndarray:
        """Station positions from the CG (m), shape (n_stations,)."""
        return np.array([s.x for s in self.stations])

    @property
    def stiffness(self) -> np.ndarray:
        """Station wheel rates C_i (N/m), shape (n_stations,)."""
        return np.array([s.stiffness for s in self.stations])

    @property
    def damping(self) -> np.ndarray:
        """Average station damping μ_i (N·s/m), 0 where there is no damper, shape (n_stations,)."""
        return np.array([s.damping for s in self.stations])

    @property
    def damper_stations(self) -> tuple[int, ...]:
        """1-based indices of the stations that carry a damper."""
        return tuple(i for i, s in enumerate(self.stations, start=1) if s.damper is not None)

    @property
    def driver(self) -> CrewPoint:
        """The crew point named ``driver`` (or the first crew point; the CG if none)."""
        for c in self.crew:
            if c.name == "driver":
                return c
        return self.crew[0] if self.crew else CrewPoint("cg", 0.0)

    @property
    def static_deflection(self) -> float:
        """Mean static spring deflection m_s·g / (2·ΣC_i) (m)."""
        return self.sprung_mass * GRAVITY / (2.0 * float(self.stiffness.sum()))

    def replace(self, **changes) -> Vehicle:
        """Return a copy with fields replaced (``dataclasses.replace``)."""
        return dataclasses.replace(self, **changes)


def scale_stiffness(vehicle: Vehicle, factor: float) -> Vehicle:
    """Return ``vehicle`` with every wheel rate (and spring table force) multiplied by ``factor``."""
    factor = check_positive("factor", factor)

    def scaled(s: Station) -> Station:
        force = None if s.spring_force is None else tuple(f * factor for f in s.spring_force)
        return dataclasses.replace(s, stiffness=s.stiffness * factor, spring_force=force)

    return dataclasses.replace(vehicle, stations=tuple(scaled(s) for s in vehicle.stations))


def with_damper(vehicle: Vehicle, compression: float, rebound: float | None = None) -> Vehicle:
    """Return ``vehicle`` with every existing damper replaced by one of the given coefficients.

    ``rebound`` defaults to ``compression`` (a symmetric damper). Coefficients in N·s/m.
    """
    compression = check_nonnegative("compression", compression, "N·s/m")
    rebound = compression if rebound is None else check_nonnegative("rebound", rebound, "N·s/m")
    damper = Damper(compression, rebound)
    return dataclasses.replace(
        vehicle,
        stations=tuple(
            s if s.damper is None else dataclasses.replace(s, damper=damper)
            for s in vehicle.stations
        ),
    )


def with_dampers_on(vehicle: Vehicle, stations, damper: Damper | None = None) -> Vehicle:
    """Return ``vehicle`` with dampers on exactly the 1-based ``stations``.

    ``damper`` defaults to the vehicle's first existing damper.
    """
    stations = tuple(int(i) for i in stations)
    for i in stations:
        if not 1 <= i <= vehicle.n_stations:
            raise DesignError("stations", i, f"a station number from 1 to {vehicle.n_stations}")
    if damper is None:
        existing = [s.damper for s in vehicle.stations if s.damper is not None]
        if not existing:
            raise DesignError("damper", None, "a Damper (the vehicle has none to copy)")
        damper = existing[0]
    return dataclasses.replace(
        vehicle,
        stations=tuple(
            dataclasses.replace(s, damper=damper if i in stations else None)
            for i, s in enumerate(vehicle.stations, start=1)
        ),
    )
