"""The simulation's view of its road argument: the profile to drive, its name for the
record, and the default start position. The road under every corner is
:func:`tracksusp.road.corner_excitation` (the one station-excitation implementation).
"""

from __future__ import annotations

import math

import numpy as np

from tracksusp.errors import DesignError
from tracksusp.geometry import HullGeometry
from tracksusp.road import Flat, Profile, TwoTrackRoad
from tracksusp.road.envelope import wheel_envelope

__all__ = ["road_profile", "road_name", "default_start", "running_gear_road"]


def road_profile(road):
    """The road a simulation drives on: a Profile or TwoTrackRoad (``None`` is flat; a
    RoadCase gives its road).

    Raises
    ------
    DesignError
        Anything else.
    """
    if road is None:
        return Flat()
    inner = getattr(road, "road", None)  # a RoadCase from a design file
    if inner is not None and not isinstance(road, Profile | TwoTrackRoad):
        road = inner
    if not isinstance(road, Profile | TwoTrackRoad):
        raise DesignError("road", road, "a road Profile, a TwoTrackRoad, a RoadCase or None")
    return road


def road_name(road) -> str:
    """A short human name for a road (for titles and tables)."""
    name = type(road).__name__
    if name == "SineRoad":
        return f"sine road h = {road.h:g} m, a = {road.wavelength:g} m"
    if name == "Iso8608Road":
        cls = road.road_class or f"G_d(n0) = {road.gd:.3g} m³"
        return f"ISO 8608 class {cls}, {road.length:g} m, seed {road.seed_used}"
    if name == "Flat":
        return "flat road"
    if name == "TwoTrackRoad":
        return f"two tracks ({road_name(road.left)} | {road_name(road.right)})"
    return name


def default_start(road, geo: HullGeometry, xs: np.ndarray) -> float:
    """Road position of the CG at t = 0 (m): 0, or for a road starting at x_a the position
    putting the rear station on x_a."""
    lo = road.domain[0]
    x_min = float(np.min(xs[geo.station]))
    if math.isfinite(lo) and lo > x_min:
        return lo - x_min
    return 0.0


def running_gear_road(road, radius: float, shoe_pitch: float, extent: tuple[float, float]):
    """The road the wheel centres follow: each track's profile bridged by the track shoes
    (running maximum over ``shoe_pitch``) and then enveloped by a wheel of ``radius``
    (:func:`tracksusp.road.wheel_envelope`), computed once on the envelope grid over
    ``extent``.

    Parameters
    ----------
    road : Profile or TwoTrackRoad
    radius : float
        Road-wheel radius (m); 0: no envelope.
    shoe_pitch : float
        Track shoe length (m); 0: no bridging.
    extent : (float, float)
        Road positions the stations cover during the run (m).

    Returns
    -------
    Profile or TwoTrackRoad
        ``road`` itself when both are 0; otherwise measured profiles (one per track).
    """
    if radius == 0.0 and shoe_pitch == 0.0:
        return road
    if isinstance(road, TwoTrackRoad):
        return TwoTrackRoad(
            running_gear_road(road.left, radius, shoe_pitch, extent),
            running_gear_road(road.right, radius, shoe_pitch, extent),
        )
    return wheel_envelope(road, radius, extent, shoe_pitch=shoe_pitch)
