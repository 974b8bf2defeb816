"""Discrete-time ride filters and the checks of sampled signals they share.

Time-domain weighting (:mod:`tracksusp.ride.iso2631`) and the absorbed-power filter
(:mod:`tracksusp.ride.absorbed_power`) run a continuous filter as a cascade of second-order
sections, each discretised with the **bilinear (Tustin) transform pre-warped at the section's
own characteristic frequency** (python-control ``sample_system(..., "tustin",
prewarp_frequency=...)``), applied with :func:`scipy.signal.sosfilt` starting in steady state
for a constant input equal to the first sample. Pre-warping needs every characteristic
frequency below the Nyquist frequency; a coarser sampling is refused with
:class:`~tracksusp.errors.DesignError`.
"""

from __future__ import annotations

import math

import control
import numpy as np
from scipy import signal

from tracksusp.errors import DesignError, check_array, check_nonnegative

__all__ = [
    "discrete_sections",
    "sections_to_sos",
    "run_sos",
    "check_signal",
    "sample_interval",
    "settle_index",
]

_TWO_PI = 2.0 * math.pi


def discrete_sections(sections, dt: float, what: str) -> list[control.TransferFunction]:
    """Tustin-discretise each (num, den, ω_prewarp, label) section, pre-warped at its ω.

    Parameters
    ----------
    sections : list of (ndarray, ndarray, float, str)
        Numerator and denominator polynomials in s (degree <= 2), pre-warp frequency (rad/s)
        and a label, per section.
    dt : float
        Sample interval (s).
    what : str
        The filter's name, for the error message.

    Raises
    ------
    DesignError
        A characteristic frequency at or above the Nyquist frequency.
    """
    nyquist = math.pi / dt  # rad/s
    w_max = max(w for _, _, w, _ in sections)
    if w_max >= nyquist:
        rate = 1.0 / dt
        need = w_max / math.pi
        raise DesignError(
            "t",
            f"samples at {rate:.6g} Hz",
            f"a sampling rate above {need:.6g} Hz for {what} (its highest characteristic "
            f"frequency, {w_max / _TWO_PI:.6g} Hz, must lie below the Nyquist frequency); "
            "resample, or use the frequency-domain route",
        )
    out = []
    for b, a, w, label in sections:
        tf_c = control.tf(np.trim_zeros(b, "f"), np.trim_zeros(a, "f"), name=label)
        out.append(control.sample_system(tf_c, dt, method="tustin", prewarp_frequency=w))
    return out


def sections_to_sos(tfs: list[control.TransferFunction]) -> np.ndarray:
    """The discrete sections as a :func:`scipy.signal.sosfilt` array, shape (n_sections, 6)."""
    rows = []
    for tf_d in tfs:
        num, den = control.tfdata(tf_d)
        b = np.atleast_1d(np.asarray(num[0][0], dtype=float))
        a = np.atleast_1d(np.asarray(den[0][0], dtype=float))
        # equal-degree polynomials in z -> coefficients of z^-1, padded to a biquad row
        order = max(len(a), len(b)) - 1
        b = np.concatenate([np.zeros(order + 1 - len(b)), b])
        a = np.concatenate([np.zeros(order + 1 - len(a)), a])
        b = np.concatenate([b, np.zeros(3 - len(b))])
        a = np.concatenate([a, np.zeros(3 - len(a))])
        rows.append(np.concatenate([b / a[0], a / a[0]]))
    return np.array(rows)


def run_sos(sos: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Filter ``x`` through ``sos``, starting in steady state for a constant input ``x[0]``."""
    zi = signal.sosfilt_zi(sos) * x[0]
    y, _ = signal.sosfilt(sos, x, zi=zi)
    return y


def check_signal(field: str, value) -> np.ndarray:
    """A non-empty 1-D float array of samples, or :class:`DesignError` naming ``field``."""
    arr = check_array(field, value, "m/s²", ndim=1)
    if arr.size == 0:
        raise DesignError(field, value, "a non-empty 1-D array (m/s²)")
    return arr


def sample_interval(t, n: int, field: str = "a") -> float:
    """Check that ``t`` is uniformly sampled with ``n`` samples; return the step (s)."""
    tt = check_array("t", t, "s", ndim=1)
    if tt.size < 2:
        raise DesignError("t", t, "at least 2 uniformly spaced sample times (s)")
    if tt.size != n:
        raise DesignError(field, f"{n} samples", f"one sample per time in t ({tt.size})")
    steps = np.diff(tt)
    dt = (tt[-1] - tt[0]) / (tt.size - 1)
    if dt <= 0.0 or np.any(steps <= 0.0):
        raise DesignError("t", t, "strictly increasing sample times (s)")
    if np.max(np.abs(steps - dt)) > 1e-6 * dt:
        raise DesignError(
            "t",
            t,
            f"uniformly spaced sample times (s): steps vary by more than 1e-6·Δt (Δt = {dt:.6g} s)",
        )
    return float(dt)


def settle_index(settle, dt: float, n: int) -> int:
    """Index of the first sample at or after ``settle`` (s) into a record of ``n`` samples."""
    settle = check_nonnegative("settle", settle, "s")
    i0 = int(math.ceil(settle / dt - 1e-6))
    if i0 >= n:
        raise DesignError(
            "settle", settle, f"a time (s) shorter than the record ({(n - 1) * dt:.6g} s)"
        )
    return i0
