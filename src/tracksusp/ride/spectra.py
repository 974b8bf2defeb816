"""PSD helpers of the frequency-domain ride route: r.m.s. from a PSD, spatial to temporal PSD.

Every PSD here is **one-sided** (``∫_0^∞ S df`` is the variance), as in ISO 8608 and ISO 2631.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import trapezoid

from tracksusp.errors import DesignError, check_array, check_positive

__all__ = ["spectral_rms", "time_psd_from_spatial", "check_psd_pair"]


def check_psd_pair(f, psd, f_name: str = "f", psd_name: str = "psd"):
    """Validated (frequencies, one-sided PSD) arrays: 1-D, same shape, f increasing, PSD >= 0."""
    ff = check_array(f_name, f, "Hz", ndim=1)
    ss = check_array(psd_name, psd, ndim=1)
    if ff.size < 2:
        raise DesignError(f_name, f, "at least 2 frequencies (Hz)")
    if np.any(ff < 0.0) or np.any(np.diff(ff) <= 0.0):
        raise DesignError(f_name, f, "strictly increasing frequencies >= 0 (Hz)")
    if ss.shape != ff.shape:
        raise DesignError(psd_name, psd, f"an array of the same shape as {f_name} {ff.shape}")
    if np.any(ss < 0.0):
        raise DesignError(psd_name, psd, "a one-sided PSD >= 0")
    return ff, ss


def spectral_rms(f, psd) -> float:
    """R.m.s. from a one-sided PSD: ``sqrt(∫ S(f) df)`` (trapezoidal rule on the grid given).

    Parameters
    ----------
    f : array_like, shape (m,)
        Strictly increasing frequencies (Hz), >= 0.
    psd : array_like, shape (m,)
        One-sided PSD ((unit)²/Hz), so that ``∫_0^∞ S df`` is the variance.

    Returns
    -------
    float
        R.m.s. in the signal's unit.
    """
    ff, ss = check_psd_pair(f, psd)
    return float(np.sqrt(trapezoid(ss, ff)))


def time_psd_from_spatial(n, G_n, speed) -> tuple[np.ndarray, np.ndarray]:
    """Temporal PSD seen at constant speed from a spatial road PSD.

    A road ``h(x)`` traversed at speed ``V`` gives ``h(V·t)``: wavenumber ``n`` (cycles/m)
    becomes frequency ``f = V·n`` (Hz) and, since variance is conserved
    (``S(f)·df = G(n)·dn`` with ``df = V·dn``), ``S(f) = G(n = f/V)/V``. Both PSDs are
    **one-sided** (ISO 8608 convention: ``∫_0^∞ G dn`` is the height variance, m²).

    Parameters
    ----------
    n : array_like, shape (m,)
        Wavenumbers (cycles/m), >= 0, strictly increasing.
    G_n : array_like, shape (m,)
        One-sided displacement PSD G(n) (m²/(cycles/m) = m³).
    speed : float
        Vehicle speed V (m/s), > 0.

    Returns
    -------
    f : ndarray, shape (m,)
        Frequencies ``V·n`` (Hz).
    S_f : ndarray, shape (m,)
        One-sided temporal displacement PSD (m²/Hz).
    """
    nn, gg = check_psd_pair(n, G_n, "n", "G_n")
    v = check_positive("speed", speed, "m/s")
    return nn * v, gg / v
