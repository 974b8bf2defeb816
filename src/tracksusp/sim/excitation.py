"""The simulation's view of its road argument: the profile to drive, its name for the
record, the default start position, and the two checks that the sampled road is one the
integrator can follow. The road under every corner is
:func:`tracksusp.road.corner_excitation` (the one station-excitation implementation).

Point contact and unbounded slope. The integrators see the road under each corner through its
height ``w`` and road velocity ``ẇ = V·w'`` at the output samples, joined by the cubic Hermite
(:mod:`tracksusp.road.hermite`). A profile whose slope is unbounded -- a bare
:class:`~tracksusp.road.HalfRound` (``wheel_radius = 0``), vertical at both edges, ``w'`` like
``1/sqrt(distance)`` -- makes that ill-posed under point-contact wheels: the damper (or tyre)
force ``c·V·w'`` has a finite impulse but an unbounded square, so acceleration and absorbed
power do not converge as ``dt → 0``, and a sample on (or next to) an edge gives a road velocity
of ``1e7`` m/s and a cubic reaching ``±1e4`` m between two samples. A real wheel never follows
such an edge: its centre follows the wheel-centre path (``HalfRound(..., wheel_radius=R)``) or
the wheel envelope (``envelope=True``), whose slope is bounded. So
:func:`check_point_contact` refuses a bare half-round under point contact, and
:func:`check_road_interpolation` refuses any sampled road whose interpolating cubic leaves the
profile by more than the road's height range (:data:`INTERPOLATION_TOLERANCE`), the sign of a
slope the samples cannot represent.
"""

from __future__ import annotations

import math

import numpy as np

from tracksusp.errors import DesignError
from tracksusp.geometry import HullGeometry
from tracksusp.road import (
    Flat,
    HalfRound,
    Profile,
    Scaled,
    Sequence,
    SumProfile,
    TwoTrackRoad,
    corner_excitation,
    hermite_coefficients,
)
from tracksusp.road.envelope import wheel_envelope

__all__ = [
    "road_profile",
    "road_name",
    "default_start",
    "running_gear_road",
    "check_point_contact",
    "check_road_interpolation",
    "hermite_excess",
    "INTERPOLATION_TOLERANCE",
    "BARE_HALF_ROUND_FIX",
]

#: What to do with a bare half-round under point contact (the ``expected`` of the refusal).
BARE_HALF_ROUND_FIX = (
    "a road with a bounded slope under point-contact wheels: a bare half-round (wheel_radius "
    "= 0) is vertical at its edges, so the road velocity V·w' and the damper force are "
    "unbounded and the run does not converge in dt; give it the wheel-centre path "
    "(HalfRound(..., wheel_radius=R), bump:...,wheel=R, wheel_radius in a design's half_round "
    "road; R the road-wheel radius) or drive it on the wheel envelope (envelope=True)"
)

#: Largest excess, as a fraction of the road's height range over the drive (all corners), by
#: which the cubic joining two road samples may leave the profile
#: (:func:`check_road_interpolation`): a cubic off the road by more than the road's whole
#: height range is not an interpolation error but a wrong slope. Measured (M113 and Marder):
#: sine, ISO 8608 C-E, half-rounds with a wheel radius, trapezoid, step, pothole and ramp at
#: 1-10 ms stay below 0.08; Chrono's measured half-rounds without the envelope reach 0.25 at
#: 50 km/h and 2 ms (the excess grows like V·dt across their steep edge cells) and 1.3 at
#: 10 ms, where one sample interval (0.14 m) is wider than the 2 in bump; a sample on a bare
#: half-round's edge gives 1e4-8e4 (Marder, 20 km/h, 0.25-2 ms).
INTERPOLATION_TOLERANCE = 1.0

#: Floor of that tolerance (m), for roads of (nearly) no height range.
INTERPOLATION_FLOOR = 1.0e-6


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


def _bare_half_round(road) -> HalfRound | None:
    """The first bare half-round (``wheel_radius = 0``) in ``road``, through sums, scalings,
    sequences and both tracks; ``None`` if there is none."""
    if isinstance(road, HalfRound):
        return road if road.unbounded_slope else None
    if isinstance(road, TwoTrackRoad):
        parts = (road.left, road.right)
    elif isinstance(road, SumProfile):
        parts = road.terms
    elif isinstance(road, Scaled):
        parts = (road.profile,)
    elif isinstance(road, Sequence):
        parts = tuple(p for p, _ in road.segments)
    else:
        return None
    for p in parts:
        found = _bare_half_round(p)
        if found is not None:
            return found
    return None


def check_point_contact(road, envelope: bool) -> None:
    """Refuse a road with an unbounded slope for point-contact wheels (see the module docstring).

    Parameters
    ----------
    road : Profile or TwoTrackRoad
        The road as given (before any wheel envelope).
    envelope : bool
        The wheels roll on the wheel envelope (which bounds the slope): nothing to refuse.

    Raises
    ------
    DesignError
        ``road`` (the value: the bare :class:`~tracksusp.road.HalfRound`, also inside a sum,
        scaling, sequence or one track), with what to do (:data:`BARE_HALF_ROUND_FIX`).
    """
    if envelope:
        return
    bare = _bare_half_round(road)
    if bare is not None:
        raise DesignError("road", bare, BARE_HALF_ROUND_FIX)


def hermite_excess(y0, m0, y1, m1, h: float):
    """How far the cubic Hermite on one interval leaves the range of its two end values.

    The cubic through ``y0, m0`` at ``s = 0`` and ``y1, m1`` at ``s = h``
    (:func:`tracksusp.road.hermite_coefficients`) has at most two turning points; the one
    furthest outside ``[min(y0, y1), max(y0, y1)]`` gives the excess.

    Parameters
    ----------
    y0, m0, y1, m1 : numpy.ndarray, same shape
        End values (m) and end derivatives (m per unit of ``s``).
    h : float
        Interval length (> 0).

    Returns
    -------
    excess, s_at, y_at : numpy.ndarray, same shape
        Excess (m, >= 0; 0 when the cubic stays within its ends), where it is (in ``[0, h]``)
        and the cubic's value there (m).
    """
    y0, m0, y1, m1 = (np.asarray(v, dtype=float) for v in (y0, m0, y1, m1))
    a0, a1, a2, a3 = hermite_coefficients(y0, m0, y1, m1, h)
    lo, hi = np.minimum(y0, y1), np.maximum(y0, y1)
    excess = np.zeros_like(y0)
    s_at = np.zeros_like(y0)
    y_at = y0.copy()
    # turning points: a1 + 2·a2·s + 3·a3·s² = 0 (the stable pair of roots; the linear root
    # when a3 vanishes)
    qa, qb, qc = 3.0 * a3, 2.0 * a2, a1
    disc = qb * qb - 4.0 * qa * qc
    q = -0.5 * (qb + np.copysign(np.sqrt(np.maximum(disc, 0.0)), qb))
    with np.errstate(divide="ignore", invalid="ignore"):
        r1 = np.where(qa != 0.0, q / qa, -qc / qb)
        r2 = np.where(q != 0.0, qc / q, np.nan)
    for r in (r1, r2):
        ok = (disc >= 0.0) & np.isfinite(r) & (r > 0.0) & (r < h)
        rs = np.where(ok, r, 0.0)
        y = a0 + rs * (a1 + rs * (a2 + rs * a3))
        e = np.where(ok, np.maximum(y - hi, lo - y), 0.0)
        better = e > excess
        excess = np.where(better, e, excess)
        s_at = np.where(better, rs, s_at)
        y_at = np.where(better, y, y_at)
    return excess, s_at, y_at


def check_road_interpolation(road, geometry, station_x, speed, t, start, w, wdot) -> None:
    """Refuse sampled road inputs whose interpolating cubic leaves the profile (module docstring).

    The tolerance is ``INTERPOLATION_TOLERANCE ×`` the range of ``w`` over the drive (all
    corners), at least :data:`INTERPOLATION_FLOOR`. The cubic on an interval stays within
    ``h/4 · max(|ẇ0 − d|, |ẇ1 − d|)`` of its chord (``d`` the chord's slope); on the intervals
    where that bound exceeds the tolerance the cubic's excess beyond its two ends is computed
    (:func:`hermite_excess`), and where that too exceeds it the profile is evaluated where the
    cubic is furthest out. The profile's range over the interval contains that height and both
    ends; a cubic beyond it by more than the tolerance means the sampled slope is not the
    road's (an unbounded slope sampled at, or next to, a vertical edge; or a feature narrower
    than one sample interval), and the run is refused. Smooth roads cost one pass of a few
    array operations.

    Parameters
    ----------
    road : Profile or TwoTrackRoad
        The road the corners follow (after any envelope).
    geometry, station_x, speed, t, start
        As in :func:`tracksusp.road.corner_excitation` (``t`` uniform).
    w, wdot : numpy.ndarray, shape (n_t, n_corners)
        Its result.

    Raises
    ------
    DesignError
        ``road`` (the value: the road), with the corner, the time, the road velocity, and the
        cubic's and the profile's heights there.
    """
    t = np.asarray(t, dtype=float)
    if t.size < 2:
        return
    dt = float(t[1] - t[0])
    span = float(np.max(w) - np.min(w))
    tol = max(INTERPOLATION_TOLERANCE * span, INTERPOLATION_FLOOR)
    d = np.diff(w, axis=0)
    d /= dt
    thr = 4.0 * tol / dt  # h/4 · |ẇ − d| > tol
    dev = wdot[:-1] - d
    np.abs(dev, out=dev)
    near = dev > thr
    np.subtract(wdot[1:], d, out=dev)
    np.abs(dev, out=dev)
    near |= dev > thr
    k, c = np.nonzero(near)
    if k.size == 0:
        return
    y0, y1 = w[k, c], w[k + 1, c]
    excess, s_at, y_at = hermite_excess(y0, wdot[k, c], y1, wdot[k + 1, c], dt)
    out = excess > tol
    if not out.any():
        return
    k, c, y0, y1, s_at, y_at = k[out], c[out], y0[out], y1[out], s_at[out], y_at[out]
    f_at = corner_excitation(road, geometry, station_x, speed, t[k] + s_at, start)[0]
    f_at = f_at[np.arange(k.size), c]
    lo = np.minimum(np.minimum(y0, y1), f_at)
    hi = np.maximum(np.maximum(y0, y1), f_at)
    beyond = np.maximum(y_at - hi, lo - y_at)
    j = int(np.argmax(beyond))
    if beyond[j] > tol:
        kk, cc = int(k[j]), int(c[j])
        raise DesignError(
            "road",
            road,
            f"road samples the cubic Hermite can join: at t = {t[kk]:.6g} s under corner "
            f"{geometry.suffix[cc]} the sampled road velocity is {wdot[kk, cc]:.3g} m/s and the "
            f"cubic to the next sample reaches {y_at[j]:.3g} m where the road is at "
            f"{f_at[j]:.3g} m (tolerance {tol:.3g} m, {INTERPOLATION_TOLERANCE:g} × the road's "
            "height range): the profile's slope is unbounded or not resolved there; give the "
            "road a bounded slope (a wheel-centre path, envelope=True) or a smaller dt",
        )
