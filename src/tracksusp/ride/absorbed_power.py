"""Absorbed power (US Army WES / NRMM): the vertical seat-acceleration filter and its power.

The driver's absorbed power ``P = mean(y²)`` (W) with ``y`` the seat acceleration in ft/s²
through ``H(s) = 14.5·s·(s + 44)/((s + 63)·(s² + 24·s + 750))``; NRMM's ride limit is 6 W.
In the time domain the filter runs as two Tustin sections, each pre-warped at its own frequency
(:mod:`tracksusp.ride.filters`); in the frequency domain ``P = ∫ |H|²·S df``. Discretisation
error in P for content up to 10 Hz: 2.0 % at 200 Hz sampling, 0.33 % at 500 Hz, 0.08 % at
1 kHz (tests/test_metrics.py).
"""

from __future__ import annotations

import math

import control
import numpy as np
from scipy.integrate import trapezoid

from tracksusp.errors import check_positive
from tracksusp.ride.filters import (
    check_signal,
    discrete_sections,
    run_sos,
    sample_interval,
    sections_to_sos,
    settle_index,
)
from tracksusp.ride.spectra import check_psd_pair

__all__ = [
    "FT_PER_M",
    "ABSORBED_POWER_LIMIT_W",
    "absorbed_power_filter",
    "discrete_absorbed_power_filter",
    "absorbed_power",
    "absorbed_power_from_psd",
]

_TWO_PI = 2.0 * math.pi

#: Feet per metre (1 ft = 0.3048 m exactly).
FT_PER_M = 1.0 / 0.3048

#: NRMM ride limit: the speed at which the driver's absorbed power reaches 6 W (REFERENCE.md).
ABSORBED_POWER_LIMIT_W = 6.0

# H(s) = 14.5·s·(s + 44) / ((s + 63)·(s² + 24·s + 750)), input ft/s², output y with y² in W,
# split as [14.5·s/(s + 63)]·[(s + 44)/(s² + 24·s + 750)] for the discretisation.
_AP_SECTIONS = [
    (np.array([0.0, 14.5, 0.0]), np.array([0.0, 1.0, 63.0]), 63.0, "AP_1"),
    (np.array([0.0, 1.0, 44.0]), np.array([1.0, 24.0, 750.0]), math.sqrt(750.0), "AP_2"),
]


def absorbed_power_filter() -> control.TransferFunction:
    """Vertical absorbed-power filter ``H(s) = 14.5·s·(s + 44)/((s + 63)·(s² + 24·s + 750))``.

    Input: vertical seat acceleration in **ft/s²**; output ``y`` such that the absorbed power is
    ``mean(y²)`` in W (US Army WES / NRMM; the filter whose bilinear discretisation Project
    Chrono's ``ChAbsorbed_Power_Vertical`` implements).

    Returns
    -------
    control.TransferFunction
        Input ``"a_ft"``, output ``"y"``, name ``"absorbed_power"``.
    """
    num = np.polymul([14.5, 0.0], [1.0, 44.0])
    den = np.polymul([1.0, 63.0], [1.0, 24.0, 750.0])
    return control.tf(num, den, name="absorbed_power", inputs="a_ft", outputs="y")


def discrete_absorbed_power_filter(dt: float) -> control.StateSpace:
    """The discrete absorbed-power filter :func:`absorbed_power` applies at step ``dt``.

    :func:`absorbed_power_filter` as two sections, ``14.5·s/(s + 63)`` and
    ``(s + 44)/(s² + 24·s + 750)``, each Tustin-discretised pre-warped at its own frequency
    (63 rad/s, √750 rad/s) and connected in series.

    Parameters
    ----------
    dt : float
        Sample interval (s); ``1/dt`` must exceed 20.1 Hz.

    Returns
    -------
    control.StateSpace
        Discrete, input ``"a_ft"`` (ft/s²), output ``"y"`` (``mean(y²)`` in W).
    """
    dt = check_positive("dt", dt, "s")
    parts = [
        control.tf2ss(tf_d)
        for tf_d in discrete_sections(_AP_SECTIONS, dt, "the absorbed-power filter")
    ]
    total = control.series(*parts)
    return control.ss(
        total.A,
        total.B,
        total.C,
        total.D,
        dt,
        name="absorbed_power_discrete",
        inputs="a_ft",
        outputs="y",
    )


def absorbed_power(t, acceleration, *, settle: float = 0.5) -> float:
    """Absorbed power (W) of a vertical seat acceleration (US Army WES / NRMM).

    The acceleration is converted to ft/s², filtered by :func:`absorbed_power_filter`
    (Tustin, each section pre-warped at its own frequency, 63 rad/s and √750 rad/s), and the
    power is ``P = mean(y²)`` over the record from ``t[0] + settle`` on.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniformly spaced sample times (s); the rate must exceed 20.1 Hz (63 rad/s below
        Nyquist). Discretisation error in P for content up to 10 Hz: 2.0 % at 200 Hz
        sampling, 0.33 % at 500 Hz, 0.08 % at 1 kHz (module notes).
    acceleration : array_like, shape (n,)
        Vertical seat acceleration (m/s²). A constant offset (gravity) is harmless: the filter
        blocks DC and starts in steady state for the first sample.
    settle : float, default 0.5
        Initial time (s) excluded from the mean. The default skips the filter's start
        transient: its slowest pole pair decays as ``e^(−12 t)``, so after 0.5 s the transient is
        below 0.25 % of its initial amplitude, while NRMM's absorbed power is a steady-state
        figure for a terrain. Use ``settle=0`` to average the whole record (as Chrono does).

    Returns
    -------
    float
        Absorbed power (W); compare with :data:`ABSORBED_POWER_LIMIT_W` (6 W).
    """
    x = check_signal("acceleration", acceleration)
    dt = sample_interval(t, x.size, "acceleration")
    i0 = settle_index(settle, dt, x.size)
    sos = sections_to_sos(discrete_sections(_AP_SECTIONS, dt, "the absorbed-power filter"))
    y = run_sos(sos, x * FT_PER_M)[i0:]
    return float(np.mean(y * y))


def _ap_gain_squared(f: np.ndarray) -> np.ndarray:
    s = 1j * _TWO_PI * f
    h = 14.5 * s * (s + 44.0) / ((s + 63.0) * (s * s + 24.0 * s + 750.0))
    return np.abs(h) ** 2


def absorbed_power_from_psd(f, psd) -> float:
    """Absorbed power (W) from a one-sided vertical seat-acceleration PSD.

    ``P = ∫ |H(j2πf)|²·S_ft(f) df`` with ``S_ft = S·(ft/m)²`` the PSD in (ft/s²)²/Hz and H
    :func:`absorbed_power_filter` (the stationary value :func:`absorbed_power` estimates).

    Parameters
    ----------
    f : array_like, shape (m,)
        Strictly increasing frequencies (Hz), >= 0.
    psd : array_like, shape (m,)
        One-sided acceleration PSD ((m/s²)²/Hz).

    Returns
    -------
    float
        Absorbed power (W).
    """
    ff, ss = check_psd_pair(f, psd)
    return float(trapezoid(_ap_gain_squared(ff) * ss * FT_PER_M**2, ff))
