"""Road profiles and the road excitation seen by the road-wheel stations.

A road is a :class:`Profile`: a function of the longitudinal road position ``x`` (m) with a
vectorised :meth:`~Profile.height` (m) and :meth:`~Profile.slope` (m/m). Both accept a scalar or
an array of any shape and return the same shape. Profiles add (``road + bump`` is a
:class:`SumProfile`), scale (``0.5 * road``) and chain along x (:class:`Sequence`).

Conventions (``/work/shared/REFERENCE.md``): SI inside (m, s), x forward. The CG is at
``x_CG = x0 + V·t`` and station ``i`` (longitudinal offset ``x_i`` from the CG, positive ahead) is
at road position ``x_CG + x_i``; it sees the height ``w_i(t) = w(x0 + V·t + x_i)`` and the
road velocity ``ẇ_i(t) = V·slope(x0 + V·t + x_i)`` (:func:`station_excitation`). The paper's
sine road is ``w(x) = (h/2)·sin(2πx/a)`` with ``h`` the FULL (peak-to-peak) height (:class:`SineRoad`).

Profiles
--------
=========================  ==========================================================  ========
class                      what                                                        extent
=========================  ==========================================================  ========
:class:`Flat`              zero everywhere                                             infinite
:class:`SineRoad`          ``(h/2)·sin(2πx/a + phase)``                                infinite
:class:`Iso8608Road`       ISO 8608 random road by class A..H (sum of sinusoids)       [0, L]
:class:`HalfRound`         semicircular bump, height = radius                          infinite
:class:`TrapezoidalBump`   ramp up, flat top, ramp down                                infinite
:class:`Step`              step up/down (cosine rise over ``rise_length``)             infinite
:class:`Ramp`              linear ramp to a new level                                  infinite
:class:`Pothole`           cosine-shaped dip                                           infinite
:class:`MeasuredProfile`   measured (x, height) table, e.g. from CSV                   [x0, xN]
:class:`SumProfile`        sum of profiles (``a + b``)                                 overlap
:class:`Sequence`          profiles placed one after another                           finite
=========================  ==========================================================  ========

Infinite profiles (obstacles are flat, height 0, away from the obstacle) have ``extent = None``
and ``domain = (-inf, inf)``. Finite ones have ``extent = (x_start, x_end)`` and raise
:class:`~tracksusp.errors.DesignError` when evaluated outside it, unless built with
``outside="flat"`` (hold the end heights, slope 0). ``length`` is ``x_end - x_start`` for finite
profiles and ``None`` for infinite ones -- except :class:`Ramp`, whose ``length`` field is the
ramp's own length (its signature is ``Ramp(height, length, position)``): generic code should use
``extent``. Constructor arguments called ``height`` are stored as the attribute ``h``
(``SineRoad(0.1, 8.0).h == 0.1``), since ``height(x)`` is the evaluation method.

Two tracks
----------
:class:`TwoTrackRoad` holds a left and a right profile (``same``, ``independent`` or an ISO 8608
``correlated`` pair); :func:`station_excitation` then returns both tracks.

Design files
------------
:func:`road_from_table` parses one ``[roads.NAME]`` TOML table into a :class:`RoadCase`
(``name``, ``road``, ``speeds`` in m/s); :func:`parse_roads_section` parses the whole
``[roads]`` section. The format is described in :func:`road_from_table`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import KW_ONLY, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy import fft as _fft
from scipy import special as _special
from scipy.interpolate import CubicSpline

from tracksusp.errors import (
    DesignError,
    check_array,
    check_choice,
    check_finite,
    check_nonnegative,
    check_positive,
)

__all__ = [
    "Profile",
    "SumProfile",
    "Scaled",
    "Sequence",
    "Flat",
    "SineRoad",
    "Iso8608Road",
    "HalfRound",
    "TrapezoidalBump",
    "Step",
    "Ramp",
    "Pothole",
    "MeasuredProfile",
    "TwoTrackRoad",
    "Excitation",
    "TwoTrackExcitation",
    "station_excitation",
    "RoadCase",
    "road_from_table",
    "parse_roads_section",
    "iso8608_gd",
    "ISO8608_CLASSES",
    "ISO8608_CLASS_LIMITS",
    "ISO8608_N0",
    "ISO8608_WAVINESS",
    "ISO8608_BAND",
]

# ---------------------------------------------------------------------------------------------
# ISO 8608 constants
# ---------------------------------------------------------------------------------------------
#: Reference spatial frequency n0 of ISO 8608 (cycles/m).
ISO8608_N0 = 0.1
#: ISO 8608 waviness w (the exponent of ``G_d(n) = G_d(n0)·(n/n0)^-w``).
ISO8608_WAVINESS = 2.0
#: Spatial-frequency band of ISO 8608 (cycles/m): wavelengths 0.35 m to 91 m.
ISO8608_BAND = (0.011, 2.83)
#: Geometric-mean displacement PSD ``G_d(n0)`` of each ISO 8608 class (m³), one-sided.
ISO8608_CLASSES: dict[str, float] = {
    "A": 16e-6,
    "B": 64e-6,
    "C": 256e-6,
    "D": 1024e-6,
    "E": 4096e-6,
    "F": 16384e-6,
    "G": 65536e-6,
    "H": 262144e-6,
}
#: Class limits ``(lower, upper)`` of ``G_d(n0)`` (m³); A has no lower and H no upper limit.
ISO8608_CLASS_LIMITS: dict[str, tuple[float, float]] = {
    "A": (0.0, 32e-6),
    "B": (32e-6, 128e-6),
    "C": (128e-6, 512e-6),
    "D": (512e-6, 2048e-6),
    "E": (2048e-6, 8192e-6),
    "F": (8192e-6, 32768e-6),
    "G": (32768e-6, 131072e-6),
    "H": (131072e-6, math.inf),
}

_OUTSIDE = ("error", "flat")


def iso8608_gd(road_class: str) -> float:
    """Geometric-mean displacement PSD ``G_d(n0)`` of an ISO 8608 road class.

    Parameters
    ----------
    road_class : str
        ``"A"`` .. ``"H"`` (case-insensitive).

    Returns
    -------
    float
        ``G_d(n0)`` in m³ (one-sided PSD in m²/(cycle/m) at ``n0 = 0.1`` cycles/m):
        A 16e-6, B 64e-6, C 256e-6, D 1024e-6, E 4096e-6, F 16384e-6, G 65536e-6, H 262144e-6.
    """
    return ISO8608_CLASSES[_road_class("road_class", road_class)]


def _road_class(name: str, value: Any) -> str:
    if isinstance(value, str) and value.upper() in ISO8608_CLASSES:
        return value.upper()
    return check_choice(name, value, tuple(ISO8608_CLASSES))


# ---------------------------------------------------------------------------------------------
# the base class
# ---------------------------------------------------------------------------------------------
def _as_x(x: Any) -> tuple[np.ndarray, tuple[int, ...]]:
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise DesignError("x", x, "road positions: numbers (m)") from None
    return arr.reshape(-1), arr.shape


def _shaped(values: np.ndarray, shape: tuple[int, ...]) -> Any:
    out = values.reshape(shape)
    return out[()] if shape == () else out


def _is_number(value: Any) -> bool:
    return not isinstance(value, bool) and isinstance(value, (int, float, np.integer, np.floating))


class Profile:
    """Base class of road profiles: height ``w(x)`` (m) and slope ``dw/dx`` (m/m) along x.

    Subclasses implement ``_hs(x, want_h, want_s)`` on a flat float array inside their extent;
    the base class handles shapes, the range check and the ``outside="flat"`` option.

    Attributes
    ----------
    extent : tuple of float or None
        ``(x_start, x_end)`` (m) where the profile is defined, or ``None`` if it is infinite.
    domain : tuple of float
        Where :meth:`height` may be evaluated: ``extent``, or ``(-inf, inf)`` for infinite
        profiles and finite ones built with ``outside="flat"``.
    """

    # -- interface ---------------------------------------------------------------------------
    @property
    def extent(self) -> tuple[float, float] | None:
        return None

    @property
    def domain(self) -> tuple[float, float]:
        ext = self.extent
        if ext is None or getattr(self, "outside", "error") == "flat":
            return (-math.inf, math.inf)
        return ext

    def height(self, x: Any) -> Any:
        """Road height at positions ``x``.

        Parameters
        ----------
        x : float or array_like, any shape
            Road positions (m).

        Returns
        -------
        float or numpy.ndarray, same shape as ``x``
            Height ``w(x)`` (m, up positive).

        Raises
        ------
        DesignError
            If ``x`` is outside a finite profile's extent (and it was not built with
            ``outside="flat"``).
        """
        xa, shape = _as_x(x)
        h, _ = self._evaluate(xa, True, False)
        return _shaped(h, shape)

    def slope(self, x: Any) -> Any:
        """Road slope ``dw/dx`` (m/m) at positions ``x`` (m); same shape as ``x``.

        The road velocity under a wheel moving at speed ``V`` is ``V·slope(x)`` (m/s).
        """
        xa, shape = _as_x(x)
        _, s = self._evaluate(xa, False, True)
        return _shaped(s, shape)

    def height_and_slope(self, x: Any) -> tuple[Any, Any]:
        """Height (m) and slope (m/m) at ``x`` in one pass (faster than two calls)."""
        xa, shape = _as_x(x)
        h, s = self._evaluate(xa, True, True)
        return _shaped(h, shape), _shaped(s, shape)

    # -- algebra ------------------------------------------------------------------------------
    def __add__(self, other: Any) -> Profile:
        if isinstance(other, Profile):
            return SumProfile((*_terms(self), *_terms(other)))
        if _is_number(other) and other == 0:
            return self
        return NotImplemented

    def __radd__(self, other: Any) -> Profile:
        # sum([p1, p2, ...]) starts from 0
        if _is_number(other) and other == 0:
            return self
        return NotImplemented

    def __mul__(self, factor: Any) -> Profile:
        if _is_number(factor):
            return Scaled(self, float(factor))
        return NotImplemented

    __rmul__ = __mul__

    def __neg__(self) -> Profile:
        return Scaled(self, -1.0)

    def __sub__(self, other: Any) -> Profile:
        if isinstance(other, Profile):
            return self + (-other)
        return NotImplemented

    # -- machinery ----------------------------------------------------------------------------
    def _hs(
        self, x: np.ndarray, want_h: bool, want_s: bool
    ) -> tuple[np.ndarray | None, np.ndarray | None]:
        raise NotImplementedError

    def _evaluate(
        self, x: np.ndarray, want_h: bool, want_s: bool
    ) -> tuple[np.ndarray | None, np.ndarray | None]:
        """Evaluate on a flat float array, applying the range check / ``outside`` rule."""
        ext = self.extent
        if ext is None or x.size == 0:
            return self._hs(x, want_h, want_s)
        a, b = ext
        lo, hi = x.min(), x.max()
        if lo >= a and hi <= b:
            return self._hs(x, want_h, want_s)
        tol = 1e-9 * max(1.0, b - a)  # round-off at the ends is not "outside"
        if getattr(self, "outside", "error") == "error":
            if not (lo >= a - tol and hi <= b + tol):
                raise DesignError(
                    "x",
                    f"[{np.nanmin(x):.6g}, {np.nanmax(x):.6g}] m",
                    f"road positions within this {type(self).__name__}'s range "
                    f"[{a:.6g}, {b:.6g}] m (build it with outside='flat' to hold the end heights)",
                )
            return self._hs(np.clip(x, a, b), want_h, want_s)
        h, s = self._hs(np.clip(x, a, b), want_h, want_s)
        if s is not None:
            s = np.where((x >= a - tol) & (x <= b + tol), s, 0.0)
        return h, s


def _terms(p: Profile) -> tuple[Profile, ...]:
    return p.terms if isinstance(p, SumProfile) else (p,)


class _LengthFromExtent:
    """Mixin: ``length`` = extent length, ``None`` for infinite profiles."""

    @property
    def length(self) -> float | None:
        ext = self.extent  # type: ignore[attr-defined]
        return None if ext is None else ext[1] - ext[0]


def _check_outside(value: Any) -> str:
    return check_choice("outside", value, _OUTSIDE)


# ---------------------------------------------------------------------------------------------
# composites
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class SumProfile(_LengthFromExtent, Profile):
    """Sum of profiles: ``height = Σ term.height``, ``slope = Σ term.slope``.

    Usually built with ``+`` (``Iso8608Road(...) + HalfRound(0.15, 20.0)``); sums flatten.

    Parameters
    ----------
    terms : tuple of Profile
        At least one profile. The extent is the overlap of the terms' extents; each term
        applies its own range rule when evaluated.
    """

    terms: tuple[Profile, ...]

    def __post_init__(self) -> None:
        terms = tuple(self.terms)
        if not terms or not all(isinstance(t, Profile) for t in terms):
            raise DesignError("terms", self.terms, "a non-empty sequence of Profile objects")
        object.__setattr__(self, "terms", terms)
        lo, hi = -math.inf, math.inf
        for t in terms:
            d = t.domain
            lo, hi = max(lo, d[0]), min(hi, d[1])
        if lo > hi:
            raise DesignError("terms", terms, "profiles whose ranges overlap")

    @property
    def extent(self) -> tuple[float, float] | None:
        exts = [t.extent for t in self.terms if t.extent is not None]
        if not exts:
            return None
        return (max(e[0] for e in exts), min(e[1] for e in exts))

    @property
    def domain(self) -> tuple[float, float]:
        lo, hi = -math.inf, math.inf
        for t in self.terms:
            d = t.domain
            lo, hi = max(lo, d[0]), min(hi, d[1])
        return (lo, hi)

    def _evaluate(self, x, want_h, want_s):
        h = np.zeros_like(x) if want_h else None
        s = np.zeros_like(x) if want_s else None
        for t in self.terms:
            th, ts = t._evaluate(x, want_h, want_s)
            if want_h:
                h += th
            if want_s:
                s += ts
        return h, s


@dataclass(frozen=True, eq=False)
class Scaled(_LengthFromExtent, Profile):
    """A profile times a constant: ``factor·profile`` (built by ``factor * profile``).

    Parameters
    ----------
    profile : Profile
    factor : float
        Dimensionless multiplier.
    """

    profile: Profile
    factor: float

    def __post_init__(self) -> None:
        if not isinstance(self.profile, Profile):
            raise DesignError("profile", self.profile, "a Profile")
        object.__setattr__(self, "factor", check_finite("factor", self.factor))

    @property
    def extent(self):
        return self.profile.extent

    @property
    def domain(self):
        return self.profile.domain

    def _evaluate(self, x, want_h, want_s):
        h, s = self.profile._evaluate(x, want_h, want_s)
        k = self.factor
        return (None if h is None else k * h), (None if s is None else k * s)


@dataclass(frozen=True, eq=False)
class Sequence(_LengthFromExtent, Profile):
    """Profiles placed one after another along x.

    Segment ``k`` occupies ``[start + Σ_{j<k} L_j, start + Σ_{j≤k} L_j]``; inside it the
    segment's profile is evaluated in its own local coordinate, which starts at the profile's
    ``extent[0]`` (0 for infinite profiles, e.g. an obstacle at ``position=0`` or a sine road).

    Parameters
    ----------
    segments : sequence of Profile or (Profile, float)
        Each segment is a finite profile (its ``length`` is used) or a ``(profile, length)``
        pair (length in m, > 0; required for infinite profiles, at most the profile's length
        for finite ones).
    start : float, default 0.0
        Road position where the first segment starts (m).
    continuous : bool, default True
        Shift each segment vertically so that it starts at the height where the previous one
        ended (a real road has no jumps; a jump would be an infinite road velocity that
        ``slope`` cannot show). With ``False`` each segment keeps its own heights, so the
        sequence may jump at the joins (slope there is that of the segment on the right).
    outside : {"error", "flat"}, default "error"
        Outside ``[start, end]``: raise, or hold the end heights (slope 0).
    """

    segments: tuple
    start: float = 0.0
    continuous: bool = True
    outside: str = "error"
    _bounds: np.ndarray = field(init=False, repr=False)
    _local0: np.ndarray = field(init=False, repr=False)
    _dz: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if isinstance(self.segments, Profile) or not isinstance(self.segments, Iterable):
            raise DesignError("segments", self.segments, "a sequence of profiles or pairs")
        segs: list[tuple[Profile, float]] = []
        for k, item in enumerate(self.segments):
            name = f"segments[{k}]"
            if isinstance(item, Profile):
                prof, length = item, None
            elif isinstance(item, tuple | list) and len(item) == 2 and isinstance(item[0], Profile):
                prof, length = item[0], item[1]
            else:
                raise DesignError(name, item, "a Profile or a (Profile, length) pair")
            ext = prof.extent
            a = ext[0] if ext is not None else 0.0
            if length is None:
                if ext is None:
                    raise DesignError(
                        name, prof, "a (profile, length) pair: this profile is infinite"
                    )
                length = ext[1] - ext[0]
            length = check_positive(f"{name}.length", length, "m")
            dmax = prof.domain[1]
            if a + length > dmax + 1e-9 * max(1.0, length):
                raise DesignError(
                    f"{name}.length", length, f"at most the profile's length {dmax - a:.6g} (m)"
                )
            segs.append((prof, length))
        if not segs:
            raise DesignError("segments", self.segments, "at least one segment")
        object.__setattr__(self, "segments", tuple(segs))
        object.__setattr__(self, "start", check_finite("start", self.start, "m"))
        if not isinstance(self.continuous, bool):
            raise DesignError("continuous", self.continuous, "True or False")
        _check_outside(self.outside)
        lengths = np.array([L for _, L in segs])
        bounds = self.start + np.concatenate([[0.0], np.cumsum(lengths)])
        local0 = np.array([p.extent[0] if p.extent is not None else 0.0 for p, _ in segs])
        dz = np.zeros(len(segs))
        if self.continuous:
            for k in range(1, len(segs)):
                prev, lprev = segs[k - 1]
                end, _ = prev._evaluate(np.array([local0[k - 1] + lprev]), True, False)
                first, _ = segs[k][0]._evaluate(np.array([local0[k]]), True, False)
                dz[k] = dz[k - 1] + end[0] - first[0]
        object.__setattr__(self, "_bounds", bounds)
        object.__setattr__(self, "_local0", local0)
        object.__setattr__(self, "_dz", dz)

    @property
    def extent(self) -> tuple[float, float]:
        return (float(self._bounds[0]), float(self._bounds[-1]))

    @property
    def joins(self) -> np.ndarray:
        """Road positions of the segment boundaries, shape (n_segments + 1,) (m)."""
        return self._bounds.copy()

    def _hs(self, x, want_h, want_s):
        h = np.empty_like(x) if want_h else None
        s = np.empty_like(x) if want_s else None
        n = len(self.segments)
        k = np.searchsorted(self._bounds[1:-1], x, side="right") if n > 1 else np.zeros(x.shape)
        for j, (prof, length) in enumerate(self.segments):
            m = k == j
            if not m.any():
                continue
            local = self._local0[j] + np.clip(x[m] - self._bounds[j], 0.0, length)
            sh, ss = prof._evaluate(local, want_h, want_s)
            if want_h:
                h[m] = sh + self._dz[j]
            if want_s:
                s[m] = ss
        return h, s


# ---------------------------------------------------------------------------------------------
# deterministic profiles
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Flat(_LengthFromExtent, Profile):
    """A flat road: height 0, slope 0 everywhere."""

    def _hs(self, x, want_h, want_s):
        return (np.zeros_like(x) if want_h else None), (np.zeros_like(x) if want_s else None)


@dataclass(frozen=True, init=False)
class SineRoad(_LengthFromExtent, Profile):
    """The paper's sine road ``w(x) = (h/2)·sin(2πx/a + phase)``.

    Parameters
    ----------
    height : float
        ``h``, the FULL (peak-to-peak) height (m), >= 0. The amplitude is ``h/2``.
    wavelength : float
        ``a`` (m), > 0.
    phase : float, default 0.0
        Phase at ``x = 0`` (rad).

    Notes
    -----
    Station ``i`` at speed ``V`` sees ``(h/2)·sin(q·t + 2π·x_i/a + phase)`` with
    ``q = 2πV/a`` (rad/s), the paper's excitation.
    """

    h: float
    wavelength: float
    phase: float

    def __init__(self, height: float, wavelength: float, phase: float = 0.0) -> None:
        object.__setattr__(self, "h", check_nonnegative("height", height, "m"))
        object.__setattr__(self, "wavelength", check_positive("wavelength", wavelength, "m"))
        object.__setattr__(self, "phase", check_finite("phase", phase, "rad"))

    def __repr__(self) -> str:
        return f"SineRoad(height={self.h!r}, wavelength={self.wavelength!r}, phase={self.phase!r})"

    @property
    def amplitude(self) -> float:
        """``h/2`` (m)."""
        return 0.5 * self.h

    @property
    def wavenumber(self) -> float:
        """``2π/a`` (rad/m)."""
        return 2.0 * math.pi / self.wavelength

    def _hs(self, x, want_h, want_s):
        k = self.wavenumber
        arg = k * x + self.phase
        h = self.amplitude * np.sin(arg) if want_h else None
        s = (self.amplitude * k) * np.cos(arg) if want_s else None
        return h, s


# ---------------------------------------------------------------------------------------------
# ISO 8608 random road
# ---------------------------------------------------------------------------------------------
def _gd_integral(gd_n0: float, w: float, n0: float, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """∫_lo^hi G_d(n0)·(n/n0)^-w dn, exactly (m²)."""
    if abs(w - 1.0) < 1e-12:
        return gd_n0 * n0 * np.log(hi / lo)
    c = gd_n0 * n0**w / (1.0 - w)
    return c * (hi ** (1.0 - w) - lo ** (1.0 - w))


class _UniformCubic:
    """Piecewise cubic on a uniform grid ``x_j = j·dx``, evaluated by direct indexing.

    Coefficients per interval (local ``t = (x - x_j)/dx`` in [0, 1]):
    ``y = c0 + t·(c1 + t·(c2 + t·c3))``. Built here as the cubic Hermite interpolant of
    exact nodal values and exact nodal slopes, so height and slope are exact at the grid
    points and the interpolant is C¹ with slope = its exact derivative.
    """

    def __init__(self, dx: float, y: np.ndarray, dydx: np.ndarray):
        n = y.size
        self.dx = dx
        self.inv_dx = 1.0 / dx
        self.n = n
        p0, p1 = y, np.roll(y, -1)  # periodic grid
        m0, m1 = dydx * dx, np.roll(dydx, -1) * dx
        c2 = 3.0 * (p1 - p0) - 2.0 * m0 - m1
        c3 = 2.0 * (p0 - p1) + m0 + m1
        self.c = np.ascontiguousarray(np.stack([p0, m0, c2, c3]))
        self.d = np.ascontiguousarray(np.stack([m0, 2.0 * c2, 3.0 * c3]) * self.inv_dx)

    def __call__(self, x: np.ndarray, want_h: bool, want_s: bool):
        u = x * self.inv_dx
        i = u.astype(np.intp)
        np.minimum(i, self.n - 1, out=i)
        t = u
        t -= i
        h = s = None
        if want_h:
            c0, c1, c2, c3 = self.c
            h = c3.take(i)
            h *= t
            h += c2.take(i)
            h *= t
            h += c1.take(i)
            h *= t
            h += c0.take(i)
        if want_s:
            d1, d2, d3 = self.d
            s = d3.take(i)
            s *= t
            s += d2.take(i)
            s *= t
            s += d1.take(i)
        return h, s


@dataclass(frozen=True, eq=False)
class Iso8608Road(Profile):
    """ISO 8608 random road: a sum of sinusoids with uniform random phases.

    ``h(x) = Σ_i A_i·cos(2π·n_i·x − θ_i)`` on ``0 <= x <= length`` with the one-sided
    displacement PSD ``G_d(n) = G_d(n0)·(n/n0)^-w`` (m³), ``n0 = 0.1`` cycles/m, over the band
    ``n_min <= n <= n_max``.

    Parameters
    ----------
    road_class : {"A", ..., "H"} or None
        ISO 8608 class; ``G_d(n0)`` is the class's geometric mean (C: 256e-6 m³). ``None``
        when ``gd_n0`` is given.
    length : float
        Road length (m), > 0. The road is defined on ``[0, length]``.
    seed : int or None, default None
        Seed of the :class:`numpy.random.Generator` drawing the phases. The same seed and
        parameters give the same road. ``None`` draws fresh entropy, recorded in
        ``seed_used`` so the road can be reproduced.
    gd_n0 : float, optional, keyword-only
        Explicit ``G_d(n0)`` (m³) instead of a class.
    band : (float, float), default ISO8608_BAND = (0.011, 2.83)
        ``(n_min, n_max)`` spatial-frequency band (cycles/m).
    dx : float, optional
        Target synthesis grid spacing (m); default ``1/(8·n_max)`` (0.0442 m for the default
        band: 8 points per shortest wavelength). Must be < ``1/(2·n_max)``. The grid spacing
        actually used (``grid_spacing``) divides the period exactly and is <= ``dx``.
    waviness : float, default 2.0
        ISO 8608 waviness ``w``.
    outside : {"error", "flat"}, default "error"
        Outside ``[0, length]``: raise, or hold the end heights (slope 0).
    phases : array_like, optional
        Explicit line phases ``θ_i`` (rad), one per line (see :meth:`components`); overrides
        ``seed``. Used to build correlated tracks.

    Notes
    -----
    *Lines.* The synthesis period is ``P = max(length, 1/n_min)`` (so ``P = length`` for roads
    longer than 91 m) and the lines are at ``n_k = k/P``. Line ``k`` represents the bin
    ``[(k−½)/P, (k+½)/P]`` clipped to the band, and its amplitude is
    ``A_k = sqrt(2·∫_bin G_d dn)``: the exact bin integral instead of the midpoint rule
    ``sqrt(2·G_d(n_k)·Δn)`` (they differ by ``w(w+1)/24·(Δn/n)²``, < 0.1 % above the first few
    lines). So ``Σ A_k²/2 = ∫_band G_d dn = variance()`` exactly, and because the lines are
    orthogonal over the period, the mean square of the realisation over ``[0, P]`` equals
    ``variance()`` exactly for every seed (no sampling spread).

    *Evaluation.* Height and slope are computed exactly on a uniform grid of spacing
    ``grid_spacing`` by inverse real FFT (the FFT *is* the sum of sinusoids at the grid's
    frequencies ``k/P``), and between grid points by the cubic Hermite interpolant of those
    exact heights and slopes (slope = derivative of the interpolated height, so the road
    velocity is consistent with the height). The interpolation error for a line with ``p``
    grid points per wavelength is about ``(2π/p)⁴/384`` of its amplitude in height and
    ``0.008·(2π/p)³`` of its slope amplitude (p = 8 at ``n_max`` by default: 0.1 % and 0.4 %).
    Evaluation costs a few numpy passes (about 10 ms for 600 000 points).
    """

    road_class: str | None
    length: float
    seed: int | None = None
    _: KW_ONLY
    gd_n0: float | None = None
    band: tuple[float, float] = ISO8608_BAND
    dx: float | None = None
    waviness: float = ISO8608_WAVINESS
    outside: str = "error"
    phases: Any = field(default=None, repr=False)
    _n: np.ndarray = field(init=False, repr=False)
    _amp: np.ndarray = field(init=False, repr=False)
    _theta: np.ndarray = field(init=False, repr=False)
    _period: float = field(init=False, repr=False)
    _grid_dx: float = field(init=False, repr=False)
    _seed_used: int | None = field(init=False, repr=False)
    _cubic: _UniformCubic = field(init=False, repr=False)

    def __post_init__(self) -> None:
        s = object.__setattr__
        if self.gd_n0 is None:
            if self.road_class is None:
                raise DesignError("road_class", None, "an ISO 8608 class 'A'..'H' (or gd_n0)")
            s(self, "road_class", _road_class("road_class", self.road_class))
        else:
            if self.road_class is not None:
                raise DesignError(
                    "gd_n0", self.gd_n0, "None when road_class is given (give one of them)"
                )
            s(self, "gd_n0", check_positive("gd_n0", self.gd_n0, "m³"))
        s(self, "length", check_positive("length", self.length, "m"))
        if self.seed is not None and (
            isinstance(self.seed, bool) or not isinstance(self.seed, int | np.integer)
        ):
            raise DesignError("seed", self.seed, "an integer >= 0 or None")
        if self.seed is not None and self.seed < 0:
            raise DesignError("seed", self.seed, "an integer >= 0 or None")
        band = self.band
        if (
            not isinstance(band, tuple | list | np.ndarray)
            or len(band) != 2
            or not all(_is_number(b) for b in band)
        ):
            raise DesignError("band", band, "(n_min, n_max) in cycles/m, 0 < n_min < n_max")
        n_min, n_max = float(band[0]), float(band[1])
        if not (0.0 < n_min < n_max < math.inf):
            raise DesignError("band", band, "(n_min, n_max) in cycles/m, 0 < n_min < n_max")
        s(self, "band", (n_min, n_max))
        s(self, "waviness", check_positive("waviness", self.waviness))
        _check_outside(self.outside)
        if self.dx is None:
            dx = 1.0 / (8.0 * n_max)
        else:
            dx = check_positive("dx", self.dx, "m")
            if dx >= 0.5 / n_max:
                raise DesignError(
                    "dx",
                    dx,
                    f"< 1/(2·n_max) = {0.5 / n_max:.4g} m (8 points per wavelength advised)",
                )

        period = max(self.length, 1.0 / n_min)
        npts = max(int(math.ceil(period / dx - 1e-9)), 4)
        grid_dx = period / npts
        k_lo = max(int(math.floor(n_min * period - 0.5)) + 1, 1)
        k_hi = int(math.ceil(n_max * period + 0.5)) - 1
        if k_hi >= npts // 2:
            raise DesignError("dx", dx, "a grid fine enough to hold n_max below its Nyquist limit")
        k = np.arange(k_lo, k_hi + 1)
        lo = np.maximum((k - 0.5) / period, n_min)
        hi = np.minimum((k + 0.5) / period, n_max)
        amp = np.sqrt(2.0 * _gd_integral(self.gd, self.waviness, ISO8608_N0, lo, hi))

        if self.phases is not None:
            theta = check_array("phases", self.phases, "rad", ndim=1)
            if theta.size != k.size:
                raise DesignError("phases", self.phases, f"{k.size} phases (one per line)")
            theta = theta.copy()
            seed_used = None
        else:
            seed_used = (
                int(self.seed) if self.seed is not None else np.random.SeedSequence().entropy
            )
            theta = np.random.default_rng(seed_used).uniform(0.0, 2.0 * math.pi, k.size)

        coef = np.zeros(npts // 2 + 1, dtype=complex)
        coef[k] = (0.5 * npts) * amp * np.exp(-1j * theta)
        y = _fft.irfft(coef, n=npts)
        coef[k] *= 1j * 2.0 * math.pi * k / period
        dydx = _fft.irfft(coef, n=npts)

        n = k / period
        for arr in (n, amp, theta):
            arr.setflags(write=False)
        s(self, "_n", n)
        s(self, "_amp", amp)
        s(self, "_theta", theta)
        s(self, "_period", period)
        s(self, "_grid_dx", grid_dx)
        s(self, "_seed_used", seed_used)
        s(self, "_cubic", _UniformCubic(grid_dx, y, dydx))

    # -- description ---------------------------------------------------------------------------
    @property
    def gd(self) -> float:
        """``G_d(n0)`` used (m³)."""
        return self.gd_n0 if self.gd_n0 is not None else ISO8608_CLASSES[self.road_class]

    @property
    def extent(self) -> tuple[float, float]:
        return (0.0, self.length)

    @property
    def seed_used(self) -> int | None:
        """The seed the phases were drawn with (``None`` if ``phases`` were given)."""
        return self._seed_used

    @property
    def period(self) -> float:
        """Synthesis period ``P = max(length, 1/n_min)`` (m); the lines are at ``k/P``."""
        return self._period

    @property
    def grid_spacing(self) -> float:
        """Spacing of the exact synthesis grid (m)."""
        return self._grid_dx

    def components(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The lines of the sum of sinusoids.

        Returns
        -------
        n, amplitude, phase : numpy.ndarray, shape (n_lines,)
            Spatial frequencies (cycles/m), amplitudes ``A_i`` (m) and phases ``θ_i`` (rad):
            ``h(x) = Σ A_i·cos(2π·n_i·x − θ_i)``.
        """
        return self._n.copy(), self._amp.copy(), self._theta.copy()

    def psd(self, n: Any) -> Any:
        """Target one-sided displacement PSD ``G_d(n)`` (m³) at spatial frequencies ``n``.

        Parameters
        ----------
        n : float or array_like
            Spatial frequency (cycles/m).

        Returns
        -------
        float or numpy.ndarray, same shape as ``n``
            ``G_d(n0)·(n/n0)^-w`` inside the band, 0 outside it.
        """
        arr = np.asarray(n, dtype=float)
        n_min, n_max = self.band
        inside = (arr >= n_min) & (arr <= n_max)
        safe = np.where(inside, arr, ISO8608_N0)
        out = np.where(inside, self.gd * (safe / ISO8608_N0) ** (-self.waviness), 0.0)
        return out[()] if out.ndim == 0 else out

    def variance(self) -> float:
        """``∫ G_d(n) dn`` over the band (m²), in closed form.

        For w = 2: ``G_d(n0)·n0²·(1/n_min − 1/n_max)``. Equals the mean square of the
        realisation over one synthesis period exactly (see Notes of the class).
        """
        n_min, n_max = self.band
        return float(
            _gd_integral(self.gd, self.waviness, ISO8608_N0, np.array(n_min), np.array(n_max))
        )

    @property
    def rms(self) -> float:
        """``sqrt(variance())`` (m)."""
        return math.sqrt(self.variance())

    def _hs(self, x, want_h, want_s):
        return self._cubic(x, want_h, want_s)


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
    edges. For time simulation prefer ``wheel_radius`` (0.305 m for the M113 road wheel) or
    a fine time step near the edges.
    """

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


# ---------------------------------------------------------------------------------------------
# measured profiles
# ---------------------------------------------------------------------------------------------
_UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}


@dataclass(frozen=True, eq=False, init=False, repr=False)
class MeasuredProfile(_LengthFromExtent, Profile):
    """A measured road profile: heights at positions ``x``, interpolated.

    Parameters
    ----------
    x : array_like, shape (n,)
        Road positions (m), strictly increasing, finite, n >= 2 (need not be uniform).
    height : array_like, shape (n,)
        Heights (m), finite.
    kind : {"linear", "cubic"}, default "linear"
        ``"linear"``: piecewise linear between the points (no overshoot; the slope is
        piecewise constant and jumps at the points; at a point it is the slope of the
        segment to its right). ``"cubic"``: a not-a-knot cubic spline through the points
        (continuous slope and road velocity; may overshoot noisy data).
    outside : {"error", "flat"}, default "error"
        Outside ``[x[0], x[-1]]``: raise :class:`DesignError`, or hold the end heights
        (slope 0).
    source : str, optional
        Where the data came from (shown in ``repr``).

    Attributes
    ----------
    x, h : numpy.ndarray, shape (n,)
        The points (m), read-only. (The ``height`` argument is stored as ``h``: ``height``
        is the evaluation method.)
    """

    x: np.ndarray = field(repr=False)
    h: np.ndarray = field(repr=False)
    kind: str
    outside: str
    source: str | None
    _seg_slope: np.ndarray = field(repr=False)
    _spline: Any = field(repr=False)

    def __init__(
        self,
        x: Any,
        height: Any,
        *,
        kind: str = "linear",
        outside: str = "error",
        source: str | None = None,
    ) -> None:
        xa = check_array("x", x, "m", ndim=1).copy()
        h = check_array("height", height, "m", ndim=1).copy()
        if xa.size < 2:
            raise DesignError("x", x, "at least 2 points")
        if h.size != xa.size:
            raise DesignError("height", height, f"{xa.size} heights (one per x)")
        bad = np.flatnonzero(np.diff(xa) <= 0.0)
        if bad.size:
            j = int(bad[0]) + 1
            raise DesignError(
                f"x[{j}]", float(xa[j]), f"> x[{j - 1}] = {xa[j - 1]!r} (strictly increasing x)"
            )
        check_choice("kind", kind, ("linear", "cubic"))
        _check_outside(outside)
        if source is not None and not isinstance(source, str):
            raise DesignError("source", source, "a string or None")
        xa.setflags(write=False)
        h.setflags(write=False)
        s = object.__setattr__
        s(self, "x", xa)
        s(self, "h", h)
        s(self, "kind", kind)
        s(self, "outside", outside)
        s(self, "source", source)
        s(self, "_seg_slope", np.diff(h) / np.diff(xa))
        s(self, "_spline", CubicSpline(xa, h) if kind == "cubic" else None)

    def __repr__(self) -> str:
        return (
            f"MeasuredProfile({self.x.size} points, x = [{self.x[0]:.6g}, {self.x[-1]:.6g}] m, "
            f"kind={self.kind!r}, outside={self.outside!r}, source={self.source!r})"
        )

    @property
    def extent(self) -> tuple[float, float]:
        return (float(self.x[0]), float(self.x[-1]))

    def _hs(self, x, want_h, want_s):
        if self._spline is not None:
            h = self._spline(x) if want_h else None
            s = self._spline(x, 1) if want_s else None
            return h, s
        h = np.interp(x, self.x, self.h) if want_h else None
        s = None
        if want_s:
            i = np.searchsorted(self.x, x, side="right") - 1
            np.clip(i, 0, self._seg_slope.size - 1, out=i)
            s = self._seg_slope.take(i)
        return h, s

    @classmethod
    def from_csv(
        cls,
        path: str | Path,
        units: str | tuple[str, str] | None = None,
        *,
        kind: str = "linear",
        outside: str = "error",
    ) -> MeasuredProfile:
        """Read a two-column (x, height) profile from a text/CSV file.

        Format: one point per line, two columns separated by a comma, semicolon, tab or
        spaces; blank lines and lines starting with ``#`` are skipped. An optional header
        line names the columns and may give their units: ``x_m,height_mm``,
        ``x [m], height [mm]`` or ``x (m), height (mm)`` (units ``m``, ``cm``, ``mm``).

        Parameters
        ----------
        path : str or pathlib.Path
            The file.
        units : str or (str, str), optional
            Units of both columns (``"m"`` or ``"mm"``; also ``"cm"``), or ``(x_unit,
            height_unit)``. Needed when the header does not give them; if both give them they
            must agree.
        kind, outside
            As for :class:`MeasuredProfile`.

        Raises
        ------
        DesignError
            Missing/unreadable file, unknown or missing units, a line without two numbers, a
            non-finite value, x not strictly increasing, fewer than 2 points; the message
            names the file, the line (1-based) and the column.
        """
        src = str(path)
        try:
            text = Path(path).read_text(encoding="utf-8-sig")
        except OSError as exc:
            raise DesignError("path", src, f"a readable CSV file ({exc.strerror})") from None
        except UnicodeDecodeError:
            raise DesignError("path", src, "a UTF-8 text file") from None

        arg_units = _parse_units_arg(units)
        header_units: list[str | None] = [None, None]
        names = ["x", "height"]
        xs: list[float] = []
        hs: list[float] = []
        lines: list[int] = []
        seen_content = False
        for lineno, raw in enumerate(text.splitlines(), start=1):
            line = raw.strip()
            if not line or line.startswith("#"):
                continue
            cells = _split_cells(line)
            if not seen_content:
                seen_content = True
                if not all(_looks_numeric(c) for c in cells):
                    if len(cells) != 2:
                        raise DesignError(
                            f"line {lineno}", line, "a header of 2 columns (x, height)", source=src
                        )
                    for col, cell in enumerate(cells):
                        names[col], header_units[col] = _header_cell(cell, lineno, col + 1, src)
                    continue
            if len(cells) != 2:
                raise DesignError(
                    f"line {lineno}", line, f"2 columns (x, height), found {len(cells)}", source=src
                )
            vals = []
            for col, cell in enumerate(cells):
                where = f"line {lineno}, column {col + 1} ({names[col]})"
                try:
                    v = float(cell)
                except ValueError:
                    raise DesignError(where, cell, "a number", source=src) from None
                if not math.isfinite(v):
                    raise DesignError(where, cell, "a finite number", source=src)
                vals.append(v)
            if xs and vals[0] <= xs[-1]:
                raise DesignError(
                    f"line {lineno}, column 1 ({names[0]})",
                    cells[0],
                    f"x strictly increasing (line {lines[-1]} has x = {xs[-1]!r})",
                    source=src,
                )
            xs.append(vals[0])
            hs.append(vals[1])
            lines.append(lineno)
        if len(xs) < 2:
            raise DesignError("data rows", len(xs), "at least 2 (x, height) rows", source=src)

        scale = []
        for col in range(2):
            hu, au = header_units[col], arg_units[col]
            if hu is not None and au is not None and hu != au:
                raise DesignError(
                    "units",
                    units,
                    f"None or units agreeing with the header of {src} ({names[col]} in {hu})",
                )
            unit = hu or au
            if unit is None:
                raise DesignError(
                    "units",
                    units,
                    f"'m' or 'mm': {src} gives no units for column {col + 1} ({names[col]}); "
                    "write them in the header (x_m,height_mm) or pass units=",
                )
            scale.append(_UNITS[unit])
        return cls(
            np.asarray(xs) * scale[0],
            np.asarray(hs) * scale[1],
            kind=kind,
            outside=outside,
            source=src,
        )


def _parse_units_arg(units: Any) -> tuple[str | None, str | None]:
    if units is None:
        return (None, None)
    if isinstance(units, str):
        u = check_choice("units", units, tuple(_UNITS))
        return (u, u)
    if isinstance(units, tuple | list) and len(units) == 2:
        return (
            check_choice("units[0]", units[0], tuple(_UNITS)),
            check_choice("units[1]", units[1], tuple(_UNITS)),
        )
    raise DesignError("units", units, "'m', 'cm', 'mm', a pair of them, or None")


def _split_cells(line: str) -> list[str]:
    if any(d in line for d in ",;\t"):
        cells = [c.strip() for c in re.split(r"[,;\t]", line)]
        while cells and cells[-1] == "":  # trailing delimiter
            cells.pop()
        return cells
    return line.split()


def _looks_numeric(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


_UNIT_RE = re.compile(r"^(?P<name>.*?)\s*(?:\[(?P<b>[^\]]*)\]|\((?P<p>[^)]*)\))\s*$")


def _header_cell(cell: str, lineno: int, col: int, src: str) -> tuple[str, str | None]:
    m = _UNIT_RE.match(cell)
    if m:
        name, unit = m.group("name").strip(), (m.group("b") or m.group("p") or "").strip()
    elif "_" in cell:
        name, _, unit = cell.rpartition("_")
    else:
        return cell.strip(), None
    unit = unit.lower()
    if unit not in _UNITS:
        raise DesignError(
            f"line {lineno}, column {col} (header)", cell, "a unit of m, cm or mm", source=src
        )
    return name.strip() or cell, unit


# ---------------------------------------------------------------------------------------------
# two tracks
# ---------------------------------------------------------------------------------------------
_VM_KAPPA = np.concatenate([[0.0], np.logspace(-6.0, 6.0, 6001)])
_VM_R = _special.i1e(_VM_KAPPA) / _special.i0e(_VM_KAPPA)


def _vonmises_kappa(r: np.ndarray) -> np.ndarray:
    """κ with I1(κ)/I0(κ) = r for 0 <= r < 1 (the von Mises mean resultant length)."""
    kappa = np.interp(r, _VM_R, _VM_KAPPA)
    big = r > _VM_R[-1]
    kappa[big] = 0.5 / (1.0 - r[big])
    for _ in range(2):  # Newton polish: dA/dκ = 1 − A/κ − A²
        ok = (kappa > 1e-8) & ~big
        a = _special.i1e(kappa[ok]) / _special.i0e(kappa[ok])
        da = 1.0 - a / kappa[ok] - a * a
        kappa[ok] = np.maximum(kappa[ok] - (a - r[ok]) / np.maximum(da, 1e-300), 0.0)
    return kappa


@dataclass(frozen=True)
class TwoTrackRoad:
    """The road under the left and the right track.

    Parameters
    ----------
    left, right : Profile
        Road profiles under the left and right track (same x, same conventions).
    """

    left: Profile
    right: Profile

    def __post_init__(self) -> None:
        for name in ("left", "right"):
            if not isinstance(getattr(self, name), Profile):
                raise DesignError(name, getattr(self, name), "a Profile")

    @classmethod
    def same(cls, profile: Profile) -> TwoTrackRoad:
        """Both tracks on the same profile (pure bounce/pitch excitation, no roll)."""
        return cls(profile, profile)

    @classmethod
    def independent(cls, left: Profile, right: Profile) -> TwoTrackRoad:
        """Two given profiles, one per track."""
        return cls(left, right)

    @classmethod
    def correlated(
        cls,
        road_class: str | None,
        length: float,
        correlation: float | Callable[[np.ndarray], Any],
        seed: int | None = None,
        *,
        gd_n0: float | None = None,
        band: tuple[float, float] = ISO8608_BAND,
        dx: float | None = None,
        waviness: float = ISO8608_WAVINESS,
        outside: str = "error",
    ) -> TwoTrackRoad:
        """A left/right pair of ISO 8608 roads with a given left/right correlation.

        Parameters
        ----------
        road_class, length, seed, gd_n0, band, dx, waviness, outside
            As for :class:`Iso8608Road`. The left track is exactly
            ``Iso8608Road(road_class, length, seed, ...)``.
        correlation : float or callable
            ``ρ`` in [−1, 1], the correlation coefficient of the two tracks' heights; or a
            vectorised function ``ρ(n)`` of spatial frequency (cycles/m) giving a
            frequency-dependent correlation (the co-spectrum ratio ``Co_LR(n)/G_d(n)``;
            e.g. high for long waves, low for short ones).

        Notes
        -----
        Model: both tracks have the same lines ``n_i`` and amplitudes ``A_i``, so each has the
        class PSD exactly, line by line. The right track's phases are
        ``θ_i^R = θ_i^L + δ_i`` with ``δ_i`` drawn from a von Mises distribution centred on 0
        (π for ρ < 0) whose mean resultant length is ``E[cos δ_i] = |ρ(n_i)|``. Then the
        co-spectrum is ``ρ(n)·G_d(n)`` in expectation, the quad-spectrum 0, the expected
        correlation coefficient is ``ρ`` (for constant ρ; ``∫ρG/∫G`` in general), and over
        one period the realised coefficient is exactly ``Σ A_i²·cos δ_i / Σ A_i²`` (spread
        ``sqrt(Var(cos δ)·Σ A_i⁴)/Σ A_i²``, dominated by the long waves). ρ = 1 gives
        identical tracks, ρ = 0 independent ones (uniform δ), ρ = −1 mirrored ones.
        """
        left = Iso8608Road(
            road_class,
            length,
            seed,
            gd_n0=gd_n0,
            band=band,
            dx=dx,
            waviness=waviness,
            outside=outside,
        )
        n, _, theta = left.components()
        if callable(correlation):
            rho = check_array("correlation", np.broadcast_to(correlation(n), n.shape), ndim=1)
        else:
            rho = np.full(n.shape, check_finite("correlation", correlation))
        if np.any(np.abs(rho) > 1.0):
            raise DesignError("correlation", correlation, "a correlation in [-1, 1]")
        r = np.abs(rho)
        rng = np.random.default_rng(np.random.SeedSequence(left.seed_used, spawn_key=(1,)))
        kappa = _vonmises_kappa(np.where(r < 1.0, r, 0.0))
        delta = rng.vonmises(0.0, np.maximum(kappa, 0.0))
        delta = np.where(r >= 1.0, 0.0, delta) + np.where(rho < 0.0, math.pi, 0.0)
        right = Iso8608Road(
            None if gd_n0 is not None else left.road_class,
            length,
            None,
            gd_n0=gd_n0,
            band=band,
            dx=dx,
            waviness=waviness,
            outside=outside,
            phases=theta + delta,
        )
        return cls(left, right)

    @property
    def domain(self) -> tuple[float, float]:
        """Overlap of the two tracks' domains (m)."""
        a, b = self.left.domain, self.right.domain
        return (max(a[0], b[0]), min(a[1], b[1]))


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
    if isinstance(road, TwoTrackRoad):
        hl, sl = road.left.height_and_slope(pos)
        if road.right is road.left:
            hr, sr = hl, sl
        else:
            hr, sr = road.right.height_and_slope(pos)
        return TwoTrackExcitation(tt, xs, v, x0, hl, v * sl, hr, v * sr)
    h, s = road.height_and_slope(pos)
    return Excitation(tt, xs, v, x0, h, v * s)


# ---------------------------------------------------------------------------------------------
# design files
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RoadCase:
    """A road case of a design file: a road and the speeds to study it at.

    Attributes
    ----------
    name : str
        The table name (``sine_pitch`` for ``[roads.sine_pitch]``).
    road : Profile or TwoTrackRoad
    speeds : tuple of float
        Speeds (m/s) from the table's ``speed_kmh``; empty if not given.
    description : str
        The table's ``description``, if any.
    """

    name: str
    road: Profile | TwoTrackRoad
    speeds: tuple[float, ...] = ()
    description: str = ""

    @property
    def speeds_kmh(self) -> tuple[float, ...]:
        """``speeds`` in km/h."""
        return tuple(s * 3.6 for s in self.speeds)


# type -> (required keys, optional keys); keys map 1:1 onto constructor arguments
_TYPES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "flat": ((), ()),
    "sine": (("height", "wavelength"), ("phase_deg",)),
    "iso8608": (("length",), ("class", "gd_n0", "seed", "band", "dx", "waviness", "outside")),
    "half_round": (("radius", "position"), ("wheel_radius",)),
    "trapezoid": (("height", "top_length", "ramp_length", "position"), ()),
    "step": (("height", "position"), ("rise_length",)),
    "ramp": (("height", "length", "position"), ()),
    "pothole": (("depth", "width", "position"), ()),
    "csv": (("path",), ("units", "interpolation", "outside")),
    "sequence": (("segments",), ("start", "continuous", "outside")),
    "sum": (("terms",), ()),
}
_CASE_KEYS = ("speed_kmh", "tracks", "correlation", "description")
_ARG_TO_KEY = {"road_class": "class", "kind": "interpolation"}


def _rekey(keypath: str, exc: DesignError) -> DesignError:
    head = exc.field.split("[")[0].split(".")[0]
    key = _ARG_TO_KEY.get(head, head)
    return DesignError(f"{keypath}.{key}{exc.field[len(head) :]}", exc.value, exc.expected)


def _need_table(value: Any, keypath: str) -> Mapping:
    if not isinstance(value, Mapping):
        raise DesignError(keypath, value, "a table (a [section] or an inline { ... } table)")
    return value


def _check_keys(table: Mapping, keypath: str, allowed: Iterable[str], what: str) -> None:
    allowed = tuple(allowed)
    for key in table:
        if key not in allowed:
            raise DesignError(
                f"{keypath}.{key}",
                table[key],
                f"one of the keys {', '.join(allowed)} (unknown key for {what})",
            )


def _string(table: Mapping, key: str, keypath: str) -> str:
    value = table[key]
    if not isinstance(value, str):
        raise DesignError(f"{keypath}.{key}", value, "a string")
    return value


def _parse_profile(
    table: Any, keypath: str, base_dir: Path, extra: tuple[str, ...] = ()
) -> Profile:
    table = _need_table(table, keypath)
    if "type" not in table:
        raise DesignError(
            f"{keypath}.type", None, f"a road type, one of {', '.join(_TYPES)} (missing key)"
        )
    kind = table["type"]
    check_choice(f"{keypath}.type", kind, tuple(_TYPES))
    required, optional = _TYPES[kind]
    _check_keys(table, keypath, ("type", *required, *optional, *extra), f"type = {kind!r}")
    for key in required:
        if key not in table:
            raise DesignError(f"{keypath}.{key}", None, f"a value (required for type = {kind!r})")
    args = {k: table[k] for k in (*required, *optional) if k in table}
    try:
        return _build(kind, args, table, keypath, base_dir)
    except DesignError as exc:
        if exc.field.startswith(keypath) or exc.source is not None:
            raise
        raise _rekey(keypath, exc) from None


def _build(kind: str, a: dict, table: Mapping, keypath: str, base_dir: Path) -> Profile:
    if kind == "flat":
        return Flat()
    if kind == "sine":
        phase = math.radians(check_finite("phase_deg", a.get("phase_deg", 0.0), "deg"))
        return SineRoad(a["height"], a["wavelength"], phase)
    if kind == "iso8608":
        if ("class" in a) == ("gd_n0" in a):
            raise DesignError(
                f"{keypath}.class",
                a.get("class"),
                "an ISO 8608 class 'A'..'H' or gd_n0 (one of them)",
            )
        band = a.get("band", ISO8608_BAND)
        if isinstance(band, list):
            band = tuple(band)
        return Iso8608Road(
            a.get("class"),
            a["length"],
            a.get("seed"),
            gd_n0=a.get("gd_n0"),
            band=band,
            dx=a.get("dx"),
            waviness=a.get("waviness", ISO8608_WAVINESS),
            outside=a.get("outside", "error"),
        )
    if kind == "half_round":
        return HalfRound(a["radius"], a["position"], a.get("wheel_radius", 0.0))
    if kind == "trapezoid":
        return TrapezoidalBump(a["height"], a["top_length"], a["ramp_length"], a["position"])
    if kind == "step":
        return Step(a["height"], a["position"], a.get("rise_length", 0.05))
    if kind == "ramp":
        return Ramp(a["height"], a["length"], a["position"])
    if kind == "pothole":
        return Pothole(a["depth"], a["width"], a["position"])
    if kind == "csv":
        rel = _string(table, "path", keypath)
        path = Path(rel) if Path(rel).is_absolute() else Path(base_dir) / rel
        if not path.is_file():
            raise DesignError(f"{keypath}.path", rel, f"an existing CSV file (looked for {path})")
        units = a.get("units")
        if isinstance(units, list):
            units = tuple(units)
        return MeasuredProfile.from_csv(
            path,
            units,
            kind=a.get("interpolation", "linear"),
            outside=a.get("outside", "error"),
        )
    if kind == "sequence":
        segs = table["segments"]
        if not isinstance(segs, list) or not segs:
            raise DesignError(f"{keypath}.segments", segs, "a non-empty array of road tables")
        items: list[Any] = []
        for k, seg in enumerate(segs):
            kp = f"{keypath}.segments[{k}]"
            prof = _parse_profile(seg, kp, base_dir, extra=("segment_length",))
            if "segment_length" in seg:
                items.append((prof, check_positive(f"{kp}.segment_length", seg["segment_length"])))
            elif prof.extent is None:
                raise DesignError(
                    f"{kp}.segment_length", None, "a length (m): this segment's road is infinite"
                )
            else:
                items.append(prof)
        try:
            return Sequence(
                items,
                start=a.get("start", 0.0),
                continuous=a.get("continuous", True),
                outside=a.get("outside", "error"),
            )
        except DesignError as exc:
            if exc.field.startswith("segments["):  # e.g. segments[2].length
                idx, _, rest = exc.field.partition("].")
                raise DesignError(
                    f"{keypath}.{idx}].segment_length", exc.value, exc.expected
                ) from None
            raise
    if kind == "sum":
        terms = table["terms"]
        if not isinstance(terms, list) or not terms:
            raise DesignError(f"{keypath}.terms", terms, "a non-empty array of road tables")
        profiles = [
            _parse_profile(t, f"{keypath}.terms[{k}]", base_dir) for k, t in enumerate(terms)
        ]
        return SumProfile(tuple(profiles))
    raise AssertionError(kind)  # pragma: no cover


def _speeds(value: Any, keypath: str) -> tuple[float, ...]:
    if isinstance(value, list):
        return tuple(
            check_positive(f"{keypath}[{i}]", v, "km/h") / 3.6 for i, v in enumerate(value)
        )
    return (check_positive(keypath, value, "km/h") / 3.6,)


def road_from_table(table: Mapping, keypath: str, base_dir: str | Path | None = None) -> RoadCase:
    """Parse one road table of a design file into a :class:`RoadCase`.

    Parameters
    ----------
    table : dict
        The TOML table (``doc["roads"]["class_c"]``).
    keypath : str
        Its key path (``"roads.class_c"``), used in error messages; the last component is
        the case name.
    base_dir : str or pathlib.Path, optional
        Folder that a ``csv`` road's ``path`` is relative to (the design file's folder);
        default the current directory.

    Returns
    -------
    RoadCase
        ``name``, ``road`` (a :class:`Profile`, or a :class:`TwoTrackRoad` when ``tracks`` is
        given), ``speeds`` (m/s, from ``speed_kmh``; empty tuple if absent), ``description``.

    Raises
    ------
    DesignError
        Unknown key, missing key, wrong type or value; the field is the key path
        (``roads.class_c.class``).

    Notes
    -----
    Format (SI: m; ``speed_kmh`` in km/h, ``phase_deg`` in degrees)::

        [roads.NAME]
        type = "..."              # see below (omit when giving left/right tables)
        speed_kmh = [20, 40, 60]  # optional, a number or a list: speeds to study this road at
        description = "..."       # optional
        tracks = "same"           # optional: "same" | "independent" | "correlated"
        correlation = 0.8         # with tracks = "correlated" (type = "iso8608" only)

    ============  ======================================================  ======================
    type          required keys                                           optional keys
    ============  ======================================================  ======================
    flat          --                                                      --
    sine          height (full, peak-to-peak), wavelength                 phase_deg (0)
    iso8608       length, and class ("A".."H") or gd_n0 (m³)              seed, band = [n_min,
                                                                          n_max] (cycles/m), dx,
                                                                          waviness (2), outside
    half_round    radius, position                                        wheel_radius (0)
    trapezoid     height, top_length, ramp_length, position               --
    step          height, position                                        rise_length (0.05)
    ramp          height, length, position                                --
    pothole       depth, width, position                                  --
    csv           path (relative to the design file)                      units ("m"|"mm"|"cm" or
                                                                          [x, height]),
                                                                          interpolation
                                                                          ("linear"|"cubic"),
                                                                          outside
    sequence      segments = [ {type=..., segment_length=...}, ... ]      start (0), continuous
                                                                          (true), outside
    sum           terms = [ {type=...}, ... ]                             --
    ============  ======================================================  ======================

    ``outside`` is ``"error"`` (default) or ``"flat"``. A sequence segment is a road table
    (no ``speed_kmh``/``tracks``) plus ``segment_length`` (m), required for infinite roads.

    Two tracks:

    * ``tracks = "same"``: both tracks on the road described (any type).
    * ``tracks = "independent"`` with ``type = "iso8608"``: the left track is that road, the
      right an independent realisation (seed derived from ``seed``). Or, without ``type``,
      give one road table per track: ``left = {type = ...}``, ``right = {type = ...}``.
    * ``tracks = "correlated"`` with ``type = "iso8608"`` and ``correlation`` (ρ in [−1, 1]):
      :meth:`TwoTrackRoad.correlated`.
    """
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    table = _need_table(table, keypath)
    name = keypath.rsplit(".", 1)[-1]
    speeds: tuple[float, ...] = ()
    if "speed_kmh" in table:
        speeds = _speeds(table["speed_kmh"], f"{keypath}.speed_kmh")
    description = ""
    if "description" in table:
        description = _string(table, "description", keypath)
    tracks = None
    if "tracks" in table:
        tracks = check_choice(
            f"{keypath}.tracks", table["tracks"], ("same", "independent", "correlated")
        )
    if "correlation" in table and tracks != "correlated":
        raise DesignError(
            f"{keypath}.correlation",
            table["correlation"],
            "no correlation unless tracks = 'correlated'",
        )

    if "left" in table or "right" in table:
        _check_keys(table, keypath, ("left", "right", *_CASE_KEYS), "a left/right road")
        if tracks not in (None, "independent"):
            raise DesignError(
                f"{keypath}.tracks", tracks, "'independent' (or nothing) with left/right tables"
            )
        for side in ("left", "right"):
            if side not in table:
                raise DesignError(f"{keypath}.{side}", None, "a road table (both left and right)")
        road: Profile | TwoTrackRoad = TwoTrackRoad.independent(
            _parse_profile(table["left"], f"{keypath}.left", base),
            _parse_profile(table["right"], f"{keypath}.right", base),
        )
        return RoadCase(name, road, speeds, description)

    body = {k: v for k, v in table.items() if k not in _CASE_KEYS}
    profile = _parse_profile(body, keypath, base)
    if tracks is None:
        road = profile
    elif tracks == "same":
        road = TwoTrackRoad.same(profile)
    else:
        if not isinstance(profile, Iso8608Road):
            raise DesignError(
                f"{keypath}.tracks",
                tracks,
                "'same' for this type ('independent' needs type = 'iso8608' or left/right "
                "tables, 'correlated' needs type = 'iso8608')",
            )
        if tracks == "independent":
            rho: Any = 0.0
        else:
            if "correlation" not in table:
                raise DesignError(
                    f"{keypath}.correlation",
                    None,
                    "a correlation in [-1, 1] (tracks = 'correlated')",
                )
            rho = table["correlation"]
            if not _is_number(rho) or not -1.0 <= float(rho) <= 1.0:
                raise DesignError(f"{keypath}.correlation", rho, "a correlation in [-1, 1]")
        road = TwoTrackRoad.correlated(
            profile.road_class,
            profile.length,
            float(rho),
            profile.seed_used,
            gd_n0=profile.gd_n0,
            band=profile.band,
            dx=profile.dx,
            waviness=profile.waviness,
            outside=profile.outside,
        )
    return RoadCase(name, road, speeds, description)


def parse_roads_section(
    section: Mapping,
    keypath: str = "roads",
    base_dir: str | Path | None = None,
    vehicle: Any = None,
) -> dict[str, RoadCase]:
    """Parse a design file's ``[roads]`` section: ``{name: RoadCase}``.

    Parameters
    ----------
    section : dict
        ``doc["roads"]``: one table per road case (see :func:`road_from_table`).
    keypath : str, default "roads"
    base_dir : str or pathlib.Path, optional
        Folder relative ``csv`` paths are resolved against (the design file's folder).
    vehicle : optional
        Unused (the signature the design loader calls).
    """
    section = _need_table(section, keypath)
    return {
        str(name): road_from_table(tab, f"{keypath}.{name}", base_dir)
        for name, tab in section.items()
    }
