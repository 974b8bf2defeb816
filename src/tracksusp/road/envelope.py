"""The road-wheel envelope: what a rigid wheel of radius r rests on.

A road wheel of radius ``r`` whose centre is above road position ``x`` touches the profile
``h`` where the circle first meets it, so its centre height minus ``r`` is the *envelope*

    z_c(x) = max over |ξ − x| ≤ r of [ h(ξ) + √(r² − (ξ − x)²) ] − r.

The envelope is never below the profile, equals it where the profile's curvature is gentler
than the wheel's (and the profile is smooth), fills dips narrower than the wheel and rounds
the edges of steps and bumps (a 0.305 m wheel cannot follow a 0.1 m wavelength). It is not a
linear operation on the road: the frequency-domain route uses the profile itself, and the
report shows the difference.

:func:`envelope_heights` works on a uniform grid, vectorised over the grid (a loop over the
``2K + 1`` offsets inside the wheel, ``K = ⌊r/dx⌋``): a 300 m course at 1 cm with the
M113's 0.305 m wheel is 61 vector maxima over 30 000 points. :func:`wheel_envelope` samples
any profile on such a grid and returns the envelope as a measured profile.
"""

from __future__ import annotations

import math

import numpy as np

from tracksusp.errors import DesignError, check_nonnegative, check_positive
from tracksusp.road.measured import MeasuredProfile
from tracksusp.road.profile import Profile

__all__ = ["envelope_heights", "bridged_heights", "wheel_envelope", "DEFAULT_ENVELOPE_STEP"]

#: Grid step (m) on which :func:`wheel_envelope` samples a profile unless told otherwise.
DEFAULT_ENVELOPE_STEP = 0.01


def envelope_heights(height, dx: float, radius: float) -> np.ndarray:
    """Envelope of a profile sampled on a uniform grid, for a wheel of ``radius``.

    Parameters
    ----------
    height : array_like, shape (n,)
        Profile heights at ``x_j = x_0 + j·dx`` (m).
    dx : float
        Grid step (m), > 0.
    radius : float
        Wheel radius r (m), >= 0 (0 returns the heights).

    Returns
    -------
    numpy.ndarray, shape (n,)
        ``z_c`` at the grid points (m): the maximum over the grid points within ``r`` of
        ``h(ξ) + √(r² − (ξ − x)²) − r``. Beyond the ends the profile is held at its end values.
        Between grid points a smooth profile's true maximum is missed by at most
        ``≈ κ·dx²/8`` (κ the curvature of ``h`` + circle at the contact).
    """
    h = np.asarray(height, dtype=float)
    if h.ndim != 1 or h.size == 0 or not np.all(np.isfinite(h)):
        raise DesignError("height", f"array of shape {h.shape}", "finite heights, shape (n,)")
    dx = check_positive("dx", dx, "m")
    radius = check_nonnegative("radius", radius, "m")
    k_max = int(math.floor(radius / dx + 1e-12))
    caps = [
        math.sqrt(max(radius * radius - (k * dx) ** 2, 0.0)) - radius for k in range(1, k_max + 1)
    ]
    return _window_max(h, caps)


def _window_max(h: np.ndarray, caps) -> np.ndarray:
    """``max over |j| ≤ K of h[i + j] + cap_|j|`` (cap_0 = 0, ends held), one vector maximum
    per offset: the wheel envelope (circular caps) and shoe bridging (zero caps)."""
    k_max = len(caps)
    if k_max == 0:
        return h.copy()
    n = h.size
    padded = np.concatenate([np.full(k_max, h[0]), h, np.full(k_max, h[-1])])
    out = h.copy()  # offset 0: cap 0
    for k, cap in enumerate(caps, start=1):
        ahead = padded[k_max + k : k_max + k + n]
        behind = padded[k_max - k : k_max - k + n]
        np.maximum(out, np.maximum(ahead, behind) + cap, out=out)
    return out


def bridged_heights(height, dx: float, shoe_pitch: float) -> np.ndarray:
    """Road under a track's shoes: the running maximum of ``height`` over a shoe of
    ``shoe_pitch`` (:func:`tracksusp.track.shoe_bridging`, which calls this).

    Parameters
    ----------
    height : array_like, shape (n,)
        Profile on a uniform grid of step ``dx`` (m).
    dx : float
        Grid step (m).
    shoe_pitch : float
        Shoe length p (m); 0 returns the heights.

    Returns
    -------
    numpy.ndarray, shape (n,)
        ``max over |ξ − x| ≤ p/2 of h(ξ)`` (ends held).
    """
    h = np.asarray(height, dtype=float)
    dx = check_positive("dx", dx, "m")
    k = int(math.floor(0.5 * check_nonnegative("shoe_pitch", shoe_pitch, "m") / dx + 1e-12))
    return _window_max(h, [0.0] * k)


def wheel_envelope(
    profile: Profile,
    radius: float,
    extent: tuple[float, float] | None = None,
    dx: float | None = None,
    shoe_pitch: float = 0.0,
) -> Profile:
    """The envelope of ``profile`` for a wheel of ``radius``, as a measured profile.

    Parameters
    ----------
    profile : Profile
        The road under one track.
    radius : float
        Road-wheel radius r (m); 0 returns ``profile`` itself.
    extent : (float, float), optional
        Road positions to cover (m); default the profile's extent (required for an infinite
        profile). The profile is sampled ``r`` beyond both ends so the envelope is exact there.
    dx : float, optional
        Grid step (m); default :data:`DEFAULT_ENVELOPE_STEP`, or the profile's own grid step
        when that is finer (``grid_spacing`` of an ISO 8608 road).
    shoe_pitch : float, optional
        Track shoe length p (m): the sampled profile is first bridged by the shoes
        (:func:`bridged_heights`, the running maximum over p), then enveloped.
        0 (default): no bridging.

    Returns
    -------
    Profile
        A :class:`~tracksusp.road.MeasuredProfile` (linear between the grid points) of the
        envelope, held flat beyond its ends.
    """
    radius = check_nonnegative("radius", radius, "m")
    shoe_pitch = check_nonnegative("shoe_pitch", shoe_pitch, "m")
    if radius == 0.0 and shoe_pitch == 0.0:
        return profile
    if extent is None:
        extent = profile.extent
        if extent is None:
            raise DesignError("extent", None, "road positions (start, end) for an infinite road")
    lo, hi = (float(e) for e in extent)
    if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
        raise DesignError("extent", extent, "finite (start, end) with end > start (m)")
    if dx is None:
        dx = DEFAULT_ENVELOPE_STEP
        own = getattr(profile, "grid_spacing", None)
        if isinstance(own, float) and 0 < own < dx:
            dx = own
    dx = check_positive("dx", dx, "m")
    n = int(math.ceil((hi - lo) / dx)) + 1
    if n > 50_000_000:
        raise DesignError("dx", dx, f"a grid step giving at most 5e7 points over {hi - lo:g} m")
    pad = int(math.ceil((radius + 0.5 * shoe_pitch) / dx)) + 1
    x = lo + dx * np.arange(-pad, n + pad)
    d0, d1 = profile.domain
    h = profile.height(np.clip(x, d0, d1))
    if shoe_pitch > 0.0:
        h = bridged_heights(h, dx, shoe_pitch)
    z = envelope_heights(h, dx, radius)
    return MeasuredProfile(
        x[pad : pad + n],
        z[pad : pad + n],
        outside="flat",
        source=f"envelope of {type(profile).__name__}, wheel radius {radius:g} m, step {dx:g} m"
        + (f", shoe pitch {shoe_pitch:g} m" if shoe_pitch > 0.0 else ""),
    )
