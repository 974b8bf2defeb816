"""The one road case: a named road, its kind, its extent, the speeds to drive it at, and how long.

Part of :mod:`tracksusp.road` (see its docstring for the conventions).

A :class:`RoadCase` is what every study drives on: a ``[roads.NAME]`` table of a design file
(:func:`tracksusp.road.road_from_table`), a ``--road`` spec of the CLI
(:func:`tracksusp.road.parse_road`), a road of a sweep or of a ride-limited-speed search, a
road of the active-suspension comparison. It holds

* ``name``, ``road`` (the :class:`~tracksusp.road.Profile` or
  :class:`~tracksusp.road.TwoTrackRoad`), ``speeds`` (m/s), ``description``, and how the tracks
  were built (``tracks``, ``correlation``) when the design file said so;
* ``kind``: declared by the profile's class (:attr:`Profile.road_kind`, one of
  :data:`~tracksusp.road.ROAD_KINDS`), never guessed from a type name; a profile whose class
  declares none is refused;
* the extent: :attr:`RoadCase.extent` (where the road is defined), :attr:`RoadCase.obstacle_start`
  (an obstacle's ``position``) and :attr:`RoadCase.end` (the road position past which nothing
  happens: an obstacle's end, ``inf`` otherwise);
* the one drive rule: :meth:`RoadCase.duration`, :meth:`RoadCase.settle` (with a
  :class:`DriveRule`) and :func:`drive_length` (the road a drive of a given duration covers).

A random (ISO 8608) case's profile is one realisation; sweeps and ride-speed searches draw their
own with :meth:`RoadCase.realise` (length and seed per case), and the frequency-domain route uses
only its spectrum (:meth:`RoadCase.psd`, which is :meth:`Iso8608Road.psd`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tracksusp.errors import DesignError
from tracksusp.road.iso8608 import ISO8608_BAND, ISO8608_WAVINESS, Iso8608Road
from tracksusp.road.profile import ROAD_KINDS, Profile, SineRoad
from tracksusp.road.two_track import TwoTrackRoad

__all__ = [
    "RoadCase",
    "DriveRule",
    "COMPARISON_DRIVE",
    "REPORT_DRIVE",
    "drive_length",
    "obstacle_end",
    "road_kind",
]


def road_kind(road: Any) -> str:
    """The kind a road's class declares (:attr:`Profile.road_kind`).

    Raises
    ------
    DesignError
        ``road`` is not a Profile or TwoTrackRoad, or its class declares no kind (a new
        Profile subclass must set the class attribute ``road_kind``).
    """
    if not isinstance(road, Profile | TwoTrackRoad):
        raise DesignError("road", road, "a road Profile or a TwoTrackRoad")
    kind = road.road_kind
    if kind is None:
        raise DesignError(
            "road",
            type(road).__name__,
            "a Profile subclass that declares its kind: set the class attribute road_kind to "
            "one of " + ", ".join(ROAD_KINDS),
        )
    if kind not in ROAD_KINDS:
        raise DesignError("road_kind", kind, "one of " + ", ".join(ROAD_KINDS))
    return kind


def obstacle_end(road: Any) -> float:
    """Road position (m) past which an obstacle no longer acts, ``inf`` if there is none.

    The end of the obstacle's ``support`` (half-round, trapezoid, pothole), else 1 m past its
    ``position`` (steps and ramps, whose new level persists), else ``inf``.
    """
    sup = getattr(road, "support", None)
    if sup is not None:
        return float(sup[1])
    pos = getattr(road, "position", None)
    return float(pos) + 1.0 if pos is not None else math.inf


def drive_length(station_x: Any, speed: float, duration: float) -> tuple[float, float]:
    """``(x0, length)``: CG start position and road length (m) covering a drive.

    The rearmost station starts 1 m past the road start (``x = 0``) and the foremost ends 1 m
    before the road end.

    Parameters
    ----------
    station_x : array_like, shape (n_stations,)
        Station offsets from the CG (m, + ahead): ``vehicle.x``.
    speed : float
        V (m/s).
    duration : float
        Drive duration (s).

    Returns
    -------
    x0, length : float
        ``x0 = 1 − min x_i`` and ``length = x0 + V·T + max x_i + 1`` (m).
    """
    x = np.asarray(station_x, dtype=float)
    x0 = float(-x.min()) + 1.0
    return x0, x0 + speed * duration + float(x.max()) + 1.0


@dataclass(frozen=True)
class DriveRule:
    """How long to drive a road case at a speed, and how much of the start to leave out.

    Steady roads (sine, random, measured, flat, composite, and obstacles without a finite end)
    are driven for ``steady`` seconds (``steady_quick`` in quick mode). An obstacle is driven
    until the vehicle has passed it::

        T = min(cap, roundup(distance / V + margin, step))
        distance = anchor + distance_margin (+ vehicle length if past_vehicle)

    with ``anchor`` the obstacle's end (:attr:`RoadCase.end`, ``anchor="end"``) or its start
    (:attr:`RoadCase.obstacle_start`, ``anchor="start"``). The settling time left out of the
    metrics is ``min(settle[kind], settle_fraction·T)``.

    Attributes
    ----------
    steady, steady_quick : float
        Duration of a steady drive (s).
    anchor : {"end", "start"}
        Which end of an obstacle the distance counts from.
    distance_margin : float
        Distance driven past the anchor (m).
    past_vehicle : bool
        Add the vehicle's length (first to last station, m) to the distance.
    margin, margin_quick : float
        Time added after the distance is covered (s).
    cap : float
        Longest obstacle drive (s).
    step : float
        Round the obstacle duration up to a multiple of this (s); 0: no rounding.
    settle_by_kind : tuple of (str, float)
        Settling time per kind (s); ``settle_default`` for kinds not listed.
    settle_default : float
    settle_fraction : float
        The settling time is at most this fraction of the duration.
    """

    steady: float
    steady_quick: float
    anchor: str = "end"
    distance_margin: float = 0.0
    past_vehicle: bool = True
    margin: float = 0.0
    margin_quick: float = 0.0
    cap: float = math.inf
    step: float = 0.0
    settle_by_kind: tuple[tuple[str, float], ...] = ()
    settle_default: float = 0.0
    settle_fraction: float = 1.0


#: The active-suspension comparison's rule (:func:`tracksusp.compare`): 25 s (8 s quick) on
#: steady roads; past an obstacle's end and the vehicle's length plus 5 s (3 s quick), rounded
#: up to 0.02 s; settling 4 s on sine roads, 0 on obstacles, 2 s otherwise, at most half the drive.
COMPARISON_DRIVE = DriveRule(
    steady=25.0,
    steady_quick=8.0,
    anchor="end",
    past_vehicle=True,
    margin=5.0,
    margin_quick=3.0,
    step=0.02,
    settle_by_kind=(("sine", 4.0), ("obstacle", 0.0)),
    settle_default=2.0,
    settle_fraction=0.5,
)

#: The report's ride section's rule: 40 s (10 s quick) on steady roads; an obstacle until the
#: CG is 15 m past its start, at most 30 s; settling min(2 s, 20 % of the drive).
REPORT_DRIVE = DriveRule(
    steady=40.0,
    steady_quick=10.0,
    anchor="start",
    distance_margin=15.0,
    past_vehicle=False,
    cap=30.0,
    settle_default=2.0,
    settle_fraction=0.2,
)


def _speeds(value: Any) -> tuple[float, ...]:
    arr = np.atleast_1d(np.asarray(value, dtype=float)) if value is not None else np.zeros(0)
    if arr.ndim != 1 or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise DesignError("speeds", value, "positive speeds (m/s)")
    return tuple(float(s) for s in arr)


@dataclass(frozen=True)
class RoadCase:
    """A road case: a road, its kind and extent, the speeds to drive it at.

    Parameters
    ----------
    name : str
        The case's name (``sine_8m`` for ``[roads.sine_8m]``; a CLI spec's text).
    road : Profile or TwoTrackRoad
        The road. For a random road, one realisation (see :meth:`realise`).
    speeds : sequence of float, default ()
        Speeds (m/s) to study the road at; positive.
    description : str, default ""
    kind : str, optional
        Default: declared by the road's class (:attr:`Profile.road_kind`); give it only to
        override that (one of :data:`~tracksusp.road.ROAD_KINDS`).
    end : float, optional
        Road position (m) past which nothing happens; default :func:`obstacle_end` for an
        obstacle, ``inf`` otherwise.
    tracks : {"same", "independent", "correlated"} or None
        How the design file built the two tracks (None: one track).
    correlation : float or None
        The left/right correlation of a ``tracks = "correlated"`` case.

    Raises
    ------
    DesignError
        Not a road, a road class without a declared kind, non-positive speeds, an unknown kind.
    """

    name: str
    road: Profile | TwoTrackRoad
    speeds: tuple[float, ...] = ()
    description: str = ""
    # not in the repr: a design's repr (and so a sweep's identity hash) stays what it was
    kind: str | None = field(default=None, repr=False)
    end: float | None = field(default=None, repr=False)
    tracks: str | None = field(default=None, repr=False)
    correlation: float | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        s = object.__setattr__
        if not isinstance(self.name, str) or not self.name:
            raise DesignError("name", self.name, "a non-empty road case name")
        declared = road_kind(self.road)
        if self.kind is None:
            s(self, "kind", declared)
        elif self.kind not in ROAD_KINDS:
            raise DesignError("kind", self.kind, "one of " + ", ".join(ROAD_KINDS))
        s(self, "speeds", _speeds(self.speeds) if len(tuple(self.speeds)) else ())
        if self.end is None:
            s(self, "end", obstacle_end(self.road) if self.kind == "obstacle" else math.inf)
        else:
            s(self, "end", float(self.end))

    # -- constructors ------------------------------------------------------------------------
    @classmethod
    def iso8608(
        cls,
        name: str,
        road_class: str | None = None,
        *,
        gd_n0: float | None = None,
        band: tuple[float, float] = ISO8608_BAND,
        waviness: float = ISO8608_WAVINESS,
        speeds: Any = (),
        description: str = "",
    ) -> RoadCase:
        """A random road case known by its spectrum (class or ``G_d(n0)``, band, waviness).

        Its profile is a short realisation (one synthesis period, ``1/n_min``, seed 0); drives
        use :meth:`realise`.
        """
        if road_class is not None and gd_n0 is not None:
            raise DesignError("gd_n0", gd_n0, "None when road_class is given (give one of them)")
        band = tuple(band)
        try:
            nominal = 1.0 / float(band[0])
        except (TypeError, ValueError, ZeroDivisionError, IndexError):
            nominal = 1.0 / ISO8608_BAND[0]  # Iso8608Road reports the bad band
        profile = Iso8608Road(road_class, nominal, 0, gd_n0=gd_n0, band=band, waviness=waviness)
        return cls(name, profile, speeds, description)

    @classmethod
    def sine(cls, name: str, height: float, wavelength: float, **kwargs) -> RoadCase:
        """A sine road case (full height and wavelength, m)."""
        return cls(name, SineRoad(height, wavelength), **kwargs)

    def with_road(self, road: Profile | TwoTrackRoad, name: str | None = None) -> RoadCase:
        """The same case (name, speeds, description) on another road; kind and end re-derived."""
        return RoadCase(
            self.name if name is None else name,
            road,
            self.speeds,
            self.description,
            tracks=self.tracks,
            correlation=self.correlation,
        )

    # -- description -------------------------------------------------------------------------
    @property
    def profile(self) -> Profile | TwoTrackRoad:
        """The road (same as ``road``)."""
        return self.road

    @property
    def speeds_kmh(self) -> tuple[float, ...]:
        """``speeds`` in km/h."""
        return tuple(s * 3.6 for s in self.speeds)

    @property
    def extent(self) -> tuple[float, float] | None:
        """``(x_start, x_end)`` (m) where the road is defined, ``None`` if infinite."""
        return self.road.extent

    @property
    def obstacle_start(self) -> float | None:
        """An obstacle's ``position`` (m, where it starts); ``None`` for other roads."""
        pos = getattr(self.road, "position", None)
        return None if pos is None else float(pos)

    @property
    def is_sine(self) -> bool:
        """The road is a :class:`SineRoad` (the paper's sine; its amplitudes are steady)."""
        return isinstance(self.road, SineRoad)

    @property
    def is_spectral(self) -> bool:
        """The road is an :class:`Iso8608Road`: the frequency-domain route can use its PSD."""
        return isinstance(self.road, Iso8608Road)

    def _need(self, what: str, ok: bool, expected: str):
        if not ok:
            raise DesignError("road", self.name, f"{expected} (for {what}; road is {self.kind})")

    @property
    def height(self) -> float:
        """Sine road: full (peak-to-peak) height h (m)."""
        self._need("height", self.is_sine, "a sine road")
        return self.road.h

    @property
    def wavelength(self) -> float:
        """Sine road: wavelength a (m)."""
        self._need("wavelength", self.is_sine, "a sine road")
        return self.road.wavelength

    @property
    def road_class(self) -> str | None:
        """Random road: ISO 8608 class, ``None`` when given by ``G_d(n0)`` (or not random)."""
        return self.road.road_class if self.is_spectral else None

    @property
    def gd_n0(self) -> float:
        """Random road: ``G_d(n0)`` used (m³); NaN for other roads."""
        return self.road.gd if self.is_spectral else math.nan

    @property
    def band(self) -> tuple[float, float]:
        """Random road: spatial-frequency band (cycles/m)."""
        self._need("band", self.is_spectral, "an ISO 8608 road")
        return self.road.band

    @property
    def waviness(self) -> float:
        """Random road: ISO 8608 waviness w."""
        self._need("waviness", self.is_spectral, "an ISO 8608 road")
        return self.road.waviness

    def psd(self, n: Any) -> Any:
        """Random road: one-sided ``G_d(n)`` (m³), 0 outside the band (:meth:`Iso8608Road.psd`)."""
        self._need("psd", self.is_spectral, "an ISO 8608 road")
        return self.road.psd(n)

    def variance(self) -> float:
        """Random road: ``∫ G_d dn`` over the band (m²) (:meth:`Iso8608Road.variance`)."""
        self._need("variance", self.is_spectral, "an ISO 8608 road")
        return self.road.variance()

    # -- driving -----------------------------------------------------------------------------
    def realise(self, *, length: float, seed: int) -> Profile | TwoTrackRoad:
        """The profile a drive meets: a fresh ISO 8608 realisation for a random case.

        Parameters
        ----------
        length : float
            Road length (m) a random road must cover (from x = 0); see :func:`drive_length`.
        seed : int
            Seed of the random road's phases.

        Returns
        -------
        Profile or TwoTrackRoad
            For an :class:`Iso8608Road` case, ``Iso8608Road`` of the same class (or
            ``G_d(n0)``), band and waviness with ``length`` and ``seed`` (grid and ``outside``
            at their defaults); every other road unchanged.
        """
        r = self.road
        if not self.is_spectral:
            return r
        if r.road_class is not None:
            return Iso8608Road(
                r.road_class, length, seed=int(seed), band=r.band, waviness=r.waviness
            )
        return Iso8608Road(
            None, length, seed=int(seed), gd_n0=r.gd, band=r.band, waviness=r.waviness
        )

    def duration(
        self,
        speed: float,
        vehicle_length: float,
        quick: bool = False,
        rule: DriveRule = COMPARISON_DRIVE,
    ) -> float:
        """Drive duration (s) of this case at ``speed`` (the one rule; see :class:`DriveRule`).

        Parameters
        ----------
        speed : float
            V (m/s), > 0.
        vehicle_length : float
            First to last station (m): ``max(vehicle.x) − min(vehicle.x)``.
        quick : bool
            The short variant (tests, ``--quick`` reports).
        rule : DriveRule
            :data:`COMPARISON_DRIVE` (default) or :data:`REPORT_DRIVE`.
        """
        anchor = self.end if rule.anchor == "end" else self.obstacle_start
        if self.kind != "obstacle" or anchor is None or not math.isfinite(anchor):
            return rule.steady_quick if quick else rule.steady
        distance = anchor + rule.distance_margin
        if rule.past_vehicle:
            distance = distance + float(vehicle_length)
        t = distance / speed + (rule.margin_quick if quick else rule.margin)
        if rule.step > 0:
            t = float(np.ceil(t / rule.step) * rule.step)
        return float(min(rule.cap, t))

    def settle(self, duration: float, rule: DriveRule = COMPARISON_DRIVE) -> float:
        """Start transient (s) left out of a drive of ``duration`` s (see :class:`DriveRule`)."""
        by_kind = dict(rule.settle_by_kind)
        return min(by_kind.get(self.kind, rule.settle_default), rule.settle_fraction * duration)

    def drive_length(self, station_x: Any, speed: float, duration: float) -> tuple[float, float]:
        """:func:`drive_length` (``(x0, length)``, m) of a drive on this case."""
        return drive_length(station_x, speed, duration)
