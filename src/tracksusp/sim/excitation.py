"""The road under every corner of a hull model while driving at constant speed.

:func:`corner_road` gives the road height and velocity under each corner of a
:class:`~tracksusp.geometry.HullGeometry` (a bounce–pitch model's lumped corners see the mean
of the two tracks). It repeats the contract of :func:`tracksusp.road.station_excitation` per
corner rather than per station; the road package is adding the per-corner function, and this
module then becomes a call to it (one station-excitation implementation).
"""

from __future__ import annotations

import math

import numpy as np

from tracksusp.errors import DesignError
from tracksusp.geometry import HullGeometry
from tracksusp.road import Flat, Profile, TwoTrackRoad

__all__ = ["corner_road", "road_profile", "road_name", "default_start"]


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


def corner_road(
    road, geo: HullGeometry, station_x: np.ndarray, speed: float, t, start: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Road height and velocity under every corner of ``geo`` at times ``t``.

    Parameters
    ----------
    road : Profile or TwoTrackRoad
    geo : HullGeometry
        Corners (lumped corners of a bounce–pitch model see the mean of the two tracks).
    station_x : ndarray, shape (n_stations,)
        Station positions from the CG (m).
    speed : float
        V (m/s).
    t : array_like, shape (n_t,)
        Times (s).
    start : float
        Road position of the CG at t = 0 (m).

    Returns
    -------
    w, wdot : ndarray, shape (n_t, n_corners)
        m and m/s.

    Raises
    ------
    DesignError
        Road shorter than the drive, or non-finite heights/slopes.
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    pos = start + speed * t[:, None] + np.asarray(station_x, dtype=float)[None, :]
    lo, hi = road.domain
    if pos.size:
        tol = 1e-9 * max(1.0, float(np.max(np.abs(pos))))
        if pos.min() < lo - tol or pos.max() > hi + tol:
            raise DesignError(
                "road",
                f"covering [{lo:.6g}, {hi:.6g}] m",
                f"a road covering the drive [{pos.min():.6g}, {pos.max():.6g}] m (road shorter "
                "than the drive: lengthen the road, shorten the duration, or move the start)",
            )
        pos = np.clip(pos, lo, hi)

    def hs(profile):
        h, s = profile.height_and_slope(pos)
        return np.asarray(h, dtype=float), speed * np.asarray(s, dtype=float)

    if isinstance(road, TwoTrackRoad):
        wl, wdl = hs(road.left)
        wr, wdr = (wl, wdl) if road.right is road.left else hs(road.right)
    else:
        wl, wdl = hs(road)
        wr, wdr = wl, wdl
    cols_w, cols_wd = [], []
    for c in range(geo.n_corners):
        k = geo.station[c]
        side = geo.side[c]
        if side == "left":
            cols_w.append(wl[:, k])
            cols_wd.append(wdl[:, k])
        elif side == "right":
            cols_w.append(wr[:, k])
            cols_wd.append(wdr[:, k])
        else:
            cols_w.append(0.5 * (wl[:, k] + wr[:, k]))
            cols_wd.append(0.5 * (wdl[:, k] + wdr[:, k]))
    w = np.stack(cols_w, axis=1)
    wd = np.stack(cols_wd, axis=1)
    if not (np.all(np.isfinite(w)) and np.all(np.isfinite(wd))):
        bad = np.argwhere(~(np.isfinite(w) & np.isfinite(wd)))[0]
        raise DesignError(
            "road",
            f"non-finite height at t = {t[bad[0]]:.6g} s under corner {geo.suffix[bad[1]]}",
            "finite road heights and slopes along the drive (NaN in the profile?)",
        )
    return w, wd
