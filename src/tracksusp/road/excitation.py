"""Road height and velocity under every station at constant speed (station i at x_CG + x_i).

Part of :mod:`tracksusp.road` (see its docstring for the conventions). The one place the road
under the vehicle is evaluated: :func:`station_excitation` per station and track (analyses),
:func:`corner_excitation` per corner of a station geometry (the simulation models).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tracksusp.errors import (
    DesignError,
    check_array,
    check_finite,
    check_positive,
)
from tracksusp.road.profile import Profile
from tracksusp.road.two_track import TwoTrackRoad


# ---------------------------------------------------------------------------------------------
# station excitation
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Excitation:
    """Road input under each station on one track.

    Attributes
    ----------
    t : numpy.ndarray, shape (n_t,)
        Times (s).
    station_x : numpy.ndarray, shape (n_s,)
        Station offsets from the CG (m, + ahead).
    speed : float
        Forward speed ``V`` (m/s).
    x0 : float
        CG road position at ``t = 0`` (m).
    w : numpy.ndarray, shape (n_t, n_s)
        Road height under station i at time t (m): ``w(x0 + V·t + x_i)``.
    wdot : numpy.ndarray, shape (n_t, n_s)
        Road velocity ``dw/dt = V·slope(x0 + V·t + x_i)`` (m/s).
    """

    t: np.ndarray
    station_x: np.ndarray
    speed: float
    x0: float
    w: np.ndarray
    wdot: np.ndarray


@dataclass(frozen=True, eq=False)
class TwoTrackExcitation:
    """Road input under each station on both tracks (arrays of shape (n_t, n_s), m and m/s).

    Attributes
    ----------
    t, station_x, speed, x0
        As in :class:`Excitation`.
    w_left, wdot_left, w_right, wdot_right : numpy.ndarray, shape (n_t, n_s)
        Height (m) and road velocity (m/s) under each station, left and right track.
    """

    t: np.ndarray
    station_x: np.ndarray
    speed: float
    x0: float
    w_left: np.ndarray
    wdot_left: np.ndarray
    w_right: np.ndarray
    wdot_right: np.ndarray

    @property
    def left(self) -> Excitation:
        return Excitation(self.t, self.station_x, self.speed, self.x0, self.w_left, self.wdot_left)

    @property
    def right(self) -> Excitation:
        return Excitation(
            self.t, self.station_x, self.speed, self.x0, self.w_right, self.wdot_right
        )


def station_excitation(
    road: Profile | TwoTrackRoad,
    station_x: Any,
    speed: float,
    t: Any,
    *,
    x0: float = 0.0,
) -> Excitation | TwoTrackExcitation:
    """Road height and road velocity under each station while driving at constant speed.

    Station ``i`` is at road position ``x0 + V·t + x_i`` and sees ``w = w(x0 + V·t + x_i)``,
    ``ẇ = V·slope(x0 + V·t + x_i)``. On the paper's sine road this is
    ``(h/2)·sin(q·t + 2π·x_i/a)``, ``q = 2πV/a``.

    Parameters
    ----------
    road : Profile or TwoTrackRoad
        The road (one track) or both tracks.
    station_x : float or array_like, shape (n_s,)
        Station offsets from the CG (m, positive ahead).
    speed : float
        Forward speed ``V`` (m/s), > 0.
    t : float or array_like, shape (n_t,)
        Times (s).
    x0 : float, default 0.0
        Road position of the CG at ``t = 0`` (m). With the default the rear stations start
        behind ``x = 0``, so a road defined from 0 (an ISO 8608 road) needs ``x0 >= −min x_i``.

    Returns
    -------
    Excitation
        For a profile: ``w`` (m) and ``wdot`` (m/s), shape (n_t, n_s).
    TwoTrackExcitation
        For a :class:`TwoTrackRoad`: ``w_left, wdot_left, w_right, wdot_right``, each
        (n_t, n_s).

    Raises
    ------
    DesignError
        ``speed <= 0``, non-finite inputs, or a finite road that does not cover the drive
        (from ``x0 + V·min t + min x_i`` to ``x0 + V·max t + max x_i``): "road shorter than
        the drive".
    """
    if not isinstance(road, Profile | TwoTrackRoad):
        raise DesignError("road", road, "a Profile or a TwoTrackRoad")
    xs = np.atleast_1d(check_array("station_x", station_x, "m"))
    if xs.ndim != 1 or xs.size == 0:
        raise DesignError("station_x", station_x, "a 1-D array of station offsets (m)")
    v = check_positive("speed", speed, "m/s")
    tt = np.atleast_1d(check_array("t", t, "s"))
    if tt.ndim != 1:
        raise DesignError("t", t, "a 1-D array of times (s)")
    x0 = check_finite("x0", x0, "m")
    if tt.size:
        need = (x0 + v * tt.min() + xs.min(), x0 + v * tt.max() + xs.max())
        dom = road.domain
        tol = 1e-9 * max(1.0, need[1] - need[0])
        if need[0] < dom[0] - tol or need[1] > dom[1] + tol:
            raise DesignError(
                "road",
                f"covering [{dom[0]:.6g}, {dom[1]:.6g}] m",
                f"a road covering the drive [{need[0]:.6g}, {need[1]:.6g}] m "
                "(road shorter than the drive: lengthen the road, shorten t, or move the start x0)",
            )
    pos = (x0 + v * tt)[:, None] + xs[None, :]
    wl, wdl, wr, wdr = _tracks(road, pos, v)
    if isinstance(road, TwoTrackRoad):
        return TwoTrackExcitation(tt, xs, v, x0, wl, wdl, wr, wdr)
    return Excitation(tt, xs, v, x0, wl, wdl)


def _tracks(road: Profile | TwoTrackRoad, pos: np.ndarray, speed: float):
    """Heights (m) and road velocities (m/s) at road positions ``pos`` on both tracks.

    One track: the same arrays for left and right. The road velocity is ``V·slope``.
    """
    if isinstance(road, TwoTrackRoad):
        hl, sl = road.left.height_and_slope(pos)
        if road.right is road.left:
            hr, sr = hl, sl
        else:
            hr, sr = road.right.height_and_slope(pos)
        return hl, speed * sl, hr, speed * sr
    h, s = road.height_and_slope(pos)
    wd = speed * s
    return h, wd, h, wd


def corner_excitation(
    road: Profile | TwoTrackRoad,
    geometry: Any,
    station_x: Any,
    speed: float,
    t: Any,
    start: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Road height and velocity under every corner of a station geometry at times ``t``.

    A corner on the left (right) track sees that track's road; a lumped corner of a
    bounce–pitch model (side ``"both"``) sees the mean of the two tracks.

    Parameters
    ----------
    road : Profile or TwoTrackRoad
    geometry : HullGeometry
        The corners (:func:`tracksusp.geometry.hull_geometry`): uses ``n_corners``,
        ``station`` (0-based station index per corner), ``side`` (``"left"``, ``"right"`` or
        lumped) and ``suffix`` (for the error message).
    station_x : array_like, shape (n_stations,)
        Station positions from the CG (m, + ahead).
    speed : float
        V (m/s).
    t : array_like, shape (n_t,)
        Times (s).
    start : float, default 0.0
        Road position of the CG at t = 0 (m).

    Returns
    -------
    w, wdot : numpy.ndarray, shape (n_t, n_corners)
        Heights (m) and road velocities ``V·slope`` (m/s).

    Raises
    ------
    DesignError
        Road shorter than the drive (a station leaves ``road.domain``; round-off of
        ``1e-9·max|x|`` is tolerated and clipped), or non-finite heights/slopes.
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
    wl, wdl, wr, wdr = _tracks(road, pos, speed)
    wl, wdl = np.asarray(wl, dtype=float), np.asarray(wdl, dtype=float)
    wr, wdr = np.asarray(wr, dtype=float), np.asarray(wdr, dtype=float)
    cols_w, cols_wd = [], []
    for c in range(geometry.n_corners):
        k = geometry.station[c]
        side = geometry.side[c]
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
            f"non-finite height at t = {t[bad[0]]:.6g} s under corner {geometry.suffix[bad[1]]}",
            "finite road heights and slopes along the drive (NaN in the profile?)",
        )
    return w, wd
