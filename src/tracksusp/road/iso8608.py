"""ISO 8608 random roads: class constants and Iso8608Road (sum of sinusoids on an exact inverse-FFT grid).

Part of :mod:`tracksusp.road` (see its docstring for the conventions).
"""

from __future__ import annotations

import math
from dataclasses import KW_ONLY, dataclass, field
from typing import Any, ClassVar

import numpy as np
from scipy import fft as _fft

from tracksusp.errors import (
    DesignError,
    check_array,
    check_choice,
    check_positive,
)
from tracksusp.road.hermite import hermite_coefficients
from tracksusp.road.profile import Profile, _check_outside, _is_number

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


def iso8608_psd(n: Any, gd_n0: float, waviness: float = 2.0, band=None) -> Any:
    """The ISO 8608 displacement PSD law ``G_d(n) = G_d(n0)·(n/n0)^-w`` (m³), 0 outside ``band``.

    The one implementation of the law: :meth:`Iso8608Road.psd` calls it, and road cases
    (:class:`tracksusp.road.RoadCase`) use their Iso8608Road's ``psd``.

    Parameters
    ----------
    n : float or array_like
        Spatial frequency (cycles/m).
    gd_n0 : float
        ``G_d(n0)`` at ``n0 = 0.1`` cycles/m (m³).
    waviness : float
        w (2 for the standard's classes).
    band : (float, float), optional
        ``(n_min, n_max)`` (cycles/m); default :data:`ISO8608_BAND`.

    Returns
    -------
    float or numpy.ndarray, same shape as ``n``
    """
    n_min, n_max = ISO8608_BAND if band is None else band
    arr = np.asarray(n, dtype=float)
    inside = (arr >= n_min) & (arr <= n_max)
    safe = np.where(inside, arr, ISO8608_N0)
    out = np.where(inside, gd_n0 * (safe / ISO8608_N0) ** (-waviness), 0.0)
    return out[()] if out.ndim == 0 else out


def _road_class(name: str, value: Any) -> str:
    if isinstance(value, str) and value.upper() in ISO8608_CLASSES:
        return value.upper()
    return check_choice(name, value, tuple(ISO8608_CLASSES))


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
    points and the interpolant is C¹ with slope = its exact derivative. The coefficients are
    :func:`tracksusp.road.hermite.hermite_coefficients` on the unit interval (``h = 1``, end
    derivatives ``dy/dt = dx·dy/dx``); only the evaluation by direct indexing lives here.
    """

    def __init__(self, dx: float, y: np.ndarray, dydx: np.ndarray):
        n = y.size
        self.dx = dx
        self.inv_dx = 1.0 / dx
        self.n = n
        p0, p1 = y, np.roll(y, -1)  # periodic grid
        m0, m1 = dydx * dx, np.roll(dydx, -1) * dx
        c0, c1, c2, c3 = hermite_coefficients(p0, m0, p1, m1, 1.0)
        self.c = np.ascontiguousarray(np.stack([c0, c1, c2, c3]))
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

    road_kind: ClassVar[str] = "random"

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

    #: The parameters that define a realisation (with its phases), for ``==`` and ``hash``.
    _KEY_FIELDS: ClassVar[tuple[str, ...]] = (
        "road_class", "length", "seed", "gd_n0", "band", "dx", "waviness", "outside",
    )  # fmt: skip

    def __eq__(self, other) -> bool:
        """Value equality: the same parameters and the same realisation (wavenumbers,
        amplitudes, phases), so two designs read from the same file compare equal."""
        if type(other) is not type(self):
            return NotImplemented
        return all(getattr(self, k) == getattr(other, k) for k in self._KEY_FIELDS) and all(
            np.array_equal(getattr(self, k), getattr(other, k)) for k in ("_n", "_amp", "_theta")
        )

    def __hash__(self) -> int:
        return hash(tuple(getattr(self, k) for k in self._KEY_FIELDS))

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
        return iso8608_psd(n, self.gd, self.waviness, self.band)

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
