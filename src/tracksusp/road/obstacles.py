"""Discrete obstacles: half-round, trapezoidal bump, step, ramp, pothole (exact height and slope).

Part of :mod:`tracksusp.road` (see its docstring for the conventions).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from tracksusp.errors import (
    check_finite,
    check_nonnegative,
    check_positive,
)
from tracksusp.road.profile import Profile, _LengthFromExtent


# ---------------------------------------------------------------------------------------------
# discrete obstacles (height 0 away from the obstacle; `position` = where it starts)
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class HalfRound(_LengthFromExtent, Profile):
    """Semicircular bump of radius ``r`` (height ``r``) starting at ``position``.

    ``w(x) = sqrt(r² − (x − c)²)`` for ``|x − c| < r``, ``c = position + r``; 0 elsewhere.
    Area ``π·r²/2``.

    Parameters
    ----------
    radius : float
        ``r`` (m), > 0.
    position : float
        Road position where the bump starts (m).
    wheel_radius : float, default 0.0
        If > 0, the profile is the path of the centre of a rigid wheel of this radius rolling
        over the bump, minus the radius: ``sqrt((r + R)² − (x − c)²) − R`` for
        ``|x − c| < sqrt(r² + 2rR)`` (it then starts ``sqrt(r² + 2rR) − r`` before
        ``position``). Its slope is bounded (max ``sqrt(r² + 2rR)/R``).

    Notes
    -----
    The exact semicircle's slope ``−(x − c)/sqrt(r² − (x − c)²)`` is unbounded at its two
    edges (like 1/sqrt(distance); the height is continuous, so the integral of the slope is
    finite). It is returned as computed for points strictly inside, and 0 at and beyond the
    edges. A point follower on it gets a damper force ``c·V·w'`` with a finite impulse but
    an unbounded square: its acceleration has no limit as the time step goes to zero, and a
    sample on an edge gives a road velocity of ``1e7`` m/s. So :func:`tracksusp.simulate`
    refuses a bare half-round (:attr:`unbounded_slope`) for point-contact wheels: give it
    ``wheel_radius`` (0.305 m for the M113 road wheel; the wheel-centre path) or drive it
    with ``envelope=True`` (the vehicle's wheel envelope of the bare bump).
    """

    road_kind: ClassVar[str] = "obstacle"

    radius: float
    position: float
    wheel_radius: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", check_positive("radius", self.radius, "m"))
        object.__setattr__(self, "position", check_finite("position", self.position, "m"))
        object.__setattr__(
            self, "wheel_radius", check_nonnegative("wheel_radius", self.wheel_radius, "m")
        )

    @property
    def unbounded_slope(self) -> bool:
        """True for the bare semicircle (``wheel_radius = 0``): vertical at both edges."""
        return self.wheel_radius == 0.0

    @property
    def support(self) -> tuple[float, float]:
        """``(x_start, x_end)`` where the height is non-zero (m)."""
        r, big = self.radius, self.wheel_radius
        c = self.position + r
        half = math.sqrt(r * r + 2.0 * r * big)
        return (c - half, c + half)

    def _hs(self, x, want_h, want_s):
        r, big = self.radius, self.wheel_radius
        rho = r + big
        s_ = x - (self.position + r)
        half2 = r * r + 2.0 * r * big
        inside = s_ * s_ < half2
        root = np.sqrt(np.where(inside, rho * rho - s_ * s_, 1.0))
        h = np.where(inside, root - big, 0.0) if want_h else None
        sl = np.where(inside, -s_ / root, 0.0) if want_s else None
        return h, sl


@dataclass(frozen=True, init=False)
class TrapezoidalBump(_LengthFromExtent, Profile):
    """Trapezoidal bump: linear ramp up, flat top, linear ramp down.

    Starting at ``position``: rises by ``height`` over ``ramp_length``, stays for
    ``top_length``, falls over ``ramp_length``. Area ``height·(top_length + ramp_length)``.

    Parameters
    ----------
    height : float
        Bump height (m), > 0.
    top_length : float
        Length of the flat top (m), >= 0 (0: a triangular bump).
    ramp_length : float
        Horizontal length of each ramp (m), > 0. Slope on the ramps ``±height/ramp_length``
        (the slope jumps at the corners; the value at a corner is the one to its right).
    position : float
        Road position where the up-ramp starts (m).
    """

    road_kind: ClassVar[str] = "obstacle"

    h: float
    top_length: float
    ramp_length: float
    position: float

    def __init__(
        self, height: float, top_length: float, ramp_length: float, position: float
    ) -> None:
        object.__setattr__(self, "h", check_positive("height", height, "m"))
        object.__setattr__(self, "top_length", check_nonnegative("top_length", top_length, "m"))
        object.__setattr__(self, "ramp_length", check_positive("ramp_length", ramp_length, "m"))
        object.__setattr__(self, "position", check_finite("position", position, "m"))

    @property
    def support(self) -> tuple[float, float]:
        """``(x_start, x_end)`` (m)."""
        return (self.position, self.position + 2.0 * self.ramp_length + self.top_length)

    def _hs(self, x, want_h, want_s):
        lr, total = self.ramp_length, 2.0 * self.ramp_length + self.top_length
        u = x - self.position
        h = s = None
        if want_h:
            h = self.h * np.clip(np.minimum(u, total - u) / lr, 0.0, 1.0)
        if want_s:
            k = self.h / lr
            s = np.where(
                (u >= 0) & (u < lr), k, np.where((u >= lr + self.top_length) & (u < total), -k, 0.0)
            )
        return h, s


@dataclass(frozen=True, init=False)
class Step(_LengthFromExtent, Profile):
    """Step of ``height`` (up if > 0, down if < 0) at ``position``.

    With ``rise_length > 0`` (default 0.05 m) the step rises as a half cosine over
    ``[position, position + rise_length]``: ``w = H·(1 − cos(π·u/L))/2``,
    ``u = x − position``, so the slope (max ``π·H/(2L)``) and the road velocity stay finite
    and continuous. With ``rise_length = 0`` the step is exact, ``w = H`` for
    ``x >= position``, and its slope is 0 everywhere: the discontinuity (an infinite road
    velocity) is NOT represented in ``slope``.

    Parameters
    ----------
    height : float
        Step height (m), any finite value.
    position : float
        Road position where the step starts (m).
    rise_length : float, default 0.05
        Horizontal length of the rise (m), >= 0.
    """

    road_kind: ClassVar[str] = "obstacle"

    h: float
    position: float
    rise_length: float

    def __init__(self, height: float, position: float, rise_length: float = 0.05) -> None:
        object.__setattr__(self, "h", check_finite("height", height, "m"))
        object.__setattr__(self, "position", check_finite("position", position, "m"))
        object.__setattr__(self, "rise_length", check_nonnegative("rise_length", rise_length, "m"))

    def _hs(self, x, want_h, want_s):
        u = x - self.position
        big, lr = self.h, self.rise_length
        if lr == 0.0:
            h = np.where(u >= 0.0, big, 0.0) if want_h else None
            return h, (np.zeros_like(x) if want_s else None)
        v = np.clip(u / lr, 0.0, 1.0)
        h = 0.5 * big * (1.0 - np.cos(math.pi * v)) if want_h else None
        s = (0.5 * math.pi * big / lr) * np.sin(math.pi * v) if want_s else None
        return h, s


@dataclass(frozen=True, init=False)
class Ramp(Profile):
    """Linear ramp from 0 at ``position`` to ``height`` at ``position + length``, then level.

    Slope ``height/length`` on the ramp, 0 elsewhere (the value at a corner is the one to its
    right). The profile is infinite (height ``height`` beyond the ramp); note that here
    ``length`` is the ramp's length, not the profile's (use ``extent``, which is ``None``).

    Parameters
    ----------
    height : float
        Rise (m), any finite value (< 0: down ramp).
    length : float
        Horizontal length of the ramp (m), > 0.
    position : float
        Road position where the ramp starts (m).
    """

    road_kind: ClassVar[str] = "obstacle"

    h: float
    length: float
    position: float

    def __init__(self, height: float, length: float, position: float) -> None:
        object.__setattr__(self, "h", check_finite("height", height, "m"))
        object.__setattr__(self, "length", check_positive("length", length, "m"))
        object.__setattr__(self, "position", check_finite("position", position, "m"))

    def _hs(self, x, want_h, want_s):
        u = x - self.position
        h = self.h * np.clip(u / self.length, 0.0, 1.0) if want_h else None
        s = None
        if want_s:
            s = np.where((u >= 0.0) & (u < self.length), self.h / self.length, 0.0)
        return h, s


@dataclass(frozen=True)
class Pothole(_LengthFromExtent, Profile):
    """Cosine-shaped pothole of ``depth`` and ``width`` starting at ``position``.

    ``w(x) = −depth·(1 − cos(2π·u/width))/2`` for ``0 <= u = x − position <= width``, 0
    elsewhere: smooth (continuous slope, max ``π·depth/width``), deepest at the middle.
    Area ``−depth·width/2``. A flat-bottomed hole with vertical walls would have infinite
    road velocity and is not offered; build one from :class:`Step` s if needed.

    Parameters
    ----------
    depth : float
        Depth (m), > 0.
    width : float
        Length along x (m), > 0.
    position : float
        Road position where the hole starts (m).
    """

    road_kind: ClassVar[str] = "obstacle"

    depth: float
    width: float
    position: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "depth", check_positive("depth", self.depth, "m"))
        object.__setattr__(self, "width", check_positive("width", self.width, "m"))
        object.__setattr__(self, "position", check_finite("position", self.position, "m"))

    @property
    def support(self) -> tuple[float, float]:
        """``(x_start, x_end)`` (m)."""
        return (self.position, self.position + self.width)

    def _hs(self, x, want_h, want_s):
        v = np.clip((x - self.position) / self.width, 0.0, 1.0)
        arg = 2.0 * math.pi * v
        h = -0.5 * self.depth * (1.0 - np.cos(arg)) if want_h else None
        s = -(math.pi * self.depth / self.width) * np.sin(arg) if want_s else None
        return h, s
