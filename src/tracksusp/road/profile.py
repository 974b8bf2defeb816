"""Road profiles: the Profile base (vectorised height and slope), sums, scaled copies, sequences, the flat and sine roads.

Part of :mod:`tracksusp.road` (see its docstring for the conventions).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from tracksusp.errors import (
    DesignError,
    check_choice,
    check_finite,
    check_nonnegative,
    check_positive,
)

# ---------------------------------------------------------------------------------------------
# the base class
# ---------------------------------------------------------------------------------------------
_OUTSIDE = ("error", "flat")

#: The kinds of road a :class:`Profile` subclass may declare in ``road_kind``.
ROAD_KINDS = ("sine", "random", "obstacle", "measured", "flat", "composite")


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
    road_kind : str or None
        Class attribute: what kind of road the class is, one of :data:`ROAD_KINDS`
        (``"sine"``, ``"random"``, ``"obstacle"``, ``"measured"``, ``"flat"``,
        ``"composite"``). Studies use it (through :class:`tracksusp.road.RoadCase`) to choose
        the drive duration, the settling time and the frequency-domain route. A new subclass
        must declare it: a road case refuses a profile whose class leaves it ``None``. (Not
        called ``kind``: :class:`MeasuredProfile` already has a ``kind`` field, its
        interpolation.)
    """

    road_kind: ClassVar[str | None] = None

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

    road_kind: ClassVar[str] = "composite"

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

    @property
    def road_kind(self) -> str | None:  # type: ignore[override]
        """The scaled profile's kind (a scaled obstacle is still an obstacle)."""
        return self.profile.road_kind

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

    road_kind: ClassVar[str] = "composite"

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

    road_kind: ClassVar[str] = "flat"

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

    road_kind: ClassVar[str] = "sine"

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
