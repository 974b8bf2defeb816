"""ISO 2631-1 whole-body vibration: frequency weightings, a_w, VDV, MTVV and statistics.

Everything in this module is **signal-level**: plain arrays in (time in s, acceleration in
m/s², frequency in Hz, one-sided PSDs in (m/s²)²/Hz), plain numbers or arrays out. The
absorbed power lives in :mod:`tracksusp.ride.absorbed_power`, PSD helpers in
:mod:`tracksusp.ride.spectra`, the metrics of a whole drive in :mod:`tracksusp.ride.drive` and
:mod:`tracksusp.ride.spectral`.

Contents
--------
ISO 2631-1 frequency weightings
    :func:`iso2631_weighting`, :func:`iso2631_sections`, :func:`weighting_factor`,
    :func:`discrete_weighting`, :data:`ISO2631_WEIGHTINGS`.
Signal statistics
    :func:`rms`, :func:`peak`, :func:`crest_factor`.
ISO 2631-1 time-domain measures
    :func:`weighted_signal`, :func:`weighted_rms`, :func:`running_rms`, :func:`mtvv`,
    :func:`vdv`.
Frequency-domain route
    :func:`weighted_rms_from_psd`.

Discretisation of the filters
-----------------------------
Time-domain weighting runs the continuous filter as a cascade of second-order sections, each
discretised with the **bilinear (Tustin) transform pre-warped at the section's own
characteristic frequency** (python-control ``sample_system(..., "tustin",
prewarp_frequency=...)``), so every corner (f1, f2, f4, the f5–f6 step) sits exactly where the
standard puts it; the filter is applied with :func:`scipy.signal.sosfilt`. The residual error is
the frequency warping between the corners. Largest relative magnitude error over the
one-third-octave bands (measured, tests/test_metrics.py keeps these honest):

=========================  ========  ========  ========
sampling rate               250 Hz    500 Hz    1 kHz
Wk, bands up to 20 Hz       1.1 %     0.26 %    0.064 %
Wk, 80 Hz band              −26 %     −5.7 %    −1.4 %
Wd, Wc, We up to 20 Hz      2.0 %     0.49 %    0.12 %
=========================  ========  ========  ========

Wf: 2.4 % (20 Hz sampling), 0.39 % (50 Hz), 0.10 % (100 Hz) over the bands up to 1 Hz. The
absorbed-power filter (power, bands up to 10 Hz): 2.0 % (200 Hz), 0.33 % (500 Hz), 0.08 %
(1 kHz). Sample at 500 Hz or more for ride work. Pre-warping needs every characteristic
frequency below the Nyquist frequency, so a sampling rate of at most twice the upper band limit
f2 (100 Hz for Wk, Wd, Wc, We, Wj) is refused with :class:`~tracksusp.errors.DesignError`.
:func:`discrete_weighting` returns the discrete filter actually used, to check its response
(the discretisation itself: :mod:`tracksusp.ride.filters`).

Filter start: the filter state is initialised to the steady state for a constant input equal
to the first sample (every filter here blocks DC, so a constant offset such as gravity in a
raw accelerometer signal produces no start transient); the remaining transient of the
oscillatory content is the caller's to skip (``settle=``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
from scipy.integrate import trapezoid

from tracksusp.errors import DesignError, check_array, check_choice, check_positive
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
    # ISO 2631-1 frequency weightings
    "WeightingParameters",
    "ISO2631_WEIGHTINGS",
    "iso2631_weighting",
    "iso2631_sections",
    "weighting_factor",
    "discrete_weighting",
    # signal statistics
    "rms",
    "peak",
    "crest_factor",
    # ISO 2631-1 time-domain measures
    "weighted_signal",
    "weighted_rms",
    "running_rms",
    "mtvv",
    "vdv",
    # frequency-domain route
    "weighted_rms_from_psd",
]

_INF = math.inf
_TWO_PI = 2.0 * math.pi

# =============================================================================================
# ISO 2631-1 frequency weightings
# =============================================================================================


@dataclass(frozen=True)
class WeightingParameters:
    """Parameters of one ISO 2631-1 (Annex A) / ISO 8041 frequency weighting.

    ``math.inf`` for a frequency means the factor it belongs to is 1 (absent). Q1 = Q2 = 1/√2
    (Butterworth band limits) for every weighting here; the gain K is 1.

    Attributes
    ----------
    f1, f2 : float
        High-pass and low-pass band-limit corner frequencies (Hz).
    f3, f4 : float
        Acceleration–velocity transition frequencies (Hz); Q4 its quality factor.
    f5, f6 : float
        Upward-step frequencies (Hz); Q5, Q6 their quality factors.
    use : str
        What the weighting is for, in words.
    """

    f1: float
    f2: float
    f3: float
    f4: float
    Q4: float
    f5: float
    Q5: float
    f6: float
    Q6: float
    use: str


#: ISO 2631-1:1997 Annex A (Table A.2) parameters. Wk, Wd, Wf: REFERENCE.md (instrument manuals
#: quoting ISO 8041; Project Chrono ``ChFilters.cpp``). Wc, We, Wj: ISO 8041 Table 3 as quoted
#: in the Larson Davis HVM200 reference manual, Table 3.1. All six reproduce the ISO 8041-1
#: Annex B design-goal factors to their 4 printed figures (tests/test_metrics.py).
ISO2631_WEIGHTINGS: dict[str, WeightingParameters] = {
    "Wk": WeightingParameters(
        0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, "vertical (z), seat surface"
    ),
    "Wd": WeightingParameters(
        0.4, 100.0, 2.0, 2.0, 0.63, _INF, 1.0, _INF, 1.0, "horizontal (x, y), seat surface"
    ),
    "Wf": WeightingParameters(
        0.08, 0.63, _INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, "motion sickness, vertical"
    ),
    "Wc": WeightingParameters(
        0.4, 100.0, 8.0, 8.0, 0.63, _INF, 1.0, _INF, 1.0, "seat back, fore-and-aft (x)"
    ),
    "We": WeightingParameters(
        0.4, 100.0, 1.0, 1.0, 0.63, _INF, 1.0, _INF, 1.0, "rotational (rx, ry, rz), seat"
    ),
    "Wj": WeightingParameters(
        0.4, 100.0, _INF, _INF, 1.0, 3.75, 0.91, 5.32, 0.91, "vertical, recumbent, under the head"
    ),
}

_SQRT2 = math.sqrt(2.0)


def _weighting_params(name) -> WeightingParameters:
    return ISO2631_WEIGHTINGS[check_choice("name", name, ISO2631_WEIGHTINGS)]


def _weighting_section_coeffs(name) -> list[tuple[np.ndarray, np.ndarray, float, str]]:
    """(num, den, prewarp ω in rad/s, label) of each factor, polynomials in s, degree <= 2."""
    p = _weighting_params(name)
    w1, w2, w3, w4, w5, w6 = (_TWO_PI * f for f in (p.f1, p.f2, p.f3, p.f4, p.f5, p.f6))
    sections = [
        # H_h = s² / (s² + √2·ω1·s + ω1²)
        (np.array([1.0, 0.0, 0.0]), np.array([1.0, _SQRT2 * w1, w1**2]), w1, "H_h"),
        # H_l = 1 / (1 + √2·s/ω2 + s²/ω2²) = ω2² / (s² + √2·ω2·s + ω2²)
        (np.array([0.0, 0.0, w2**2]), np.array([1.0, _SQRT2 * w2, w2**2]), w2, "H_l"),
    ]
    if math.isfinite(w4):
        # H_t = (1 + s/ω3) / (1 + s/(Q4·ω4) + s²/ω4²), multiplied through by ω4²
        slope = 0.0 if not math.isfinite(w3) else w4**2 / w3
        sections.append(
            (np.array([0.0, slope, w4**2]), np.array([1.0, w4 / p.Q4, w4**2]), w4, "H_t")
        )
    elif math.isfinite(w3):  # pragma: no cover - no standard weighting has this form
        raise DesignError("name", name, "a weighting with f4 finite whenever f3 is")
    if math.isfinite(w5):
        # H_s = (1 + s/(Q5ω5) + s²/ω5²)/(1 + s/(Q6ω6) + s²/ω6²)·(ω5/ω6)²
        #     = (s² + ω5/Q5·s + ω5²) / (s² + ω6/Q6·s + ω6²)
        sections.append(
            (
                np.array([1.0, w5 / p.Q5, w5**2]),
                np.array([1.0, w6 / p.Q6, w6**2]),
                math.sqrt(w5 * w6),
                "H_s",
            )
        )
    return sections


def iso2631_sections(name: str) -> tuple[control.TransferFunction, ...]:
    """The factors of an ISO 2631-1 weighting as separate transfer functions.

    Parameters
    ----------
    name : {"Wk", "Wd", "Wf", "Wc", "We", "Wj"}
        Weighting name.

    Returns
    -------
    tuple of control.TransferFunction
        ``(H_h, H_l[, H_t][, H_s])``: high-pass and low-pass band limits, the
        acceleration–velocity transition (absent for Wj) and the upward step (absent for Wd,
        Wc, We). Their product is :func:`iso2631_weighting`.
    """
    return tuple(
        control.tf(num, den, name=f"{name}_{label}", inputs="u", outputs="y")
        for num, den, _, label in _weighting_section_coeffs(name)
    )


def iso2631_weighting(name: str) -> control.TransferFunction:
    """ISO 2631-1 frequency weighting as a continuous transfer function.

    ``W(s) = H_h(s)·H_l(s)·H_t(s)·H_s(s)`` from the Annex A parameters
    (:data:`ISO2631_WEIGHTINGS`), from acceleration to frequency-weighted acceleration
    (both m/s², or any one unit: W is dimensionless).

    Parameters
    ----------
    name : {"Wk", "Wd", "Wf", "Wc", "We", "Wj"}
        ``"Wk"`` vertical seat, ``"Wd"`` horizontal seat, ``"Wf"`` motion sickness (principal
        weightings); ``"Wc"`` seat back, ``"We"`` rotational, ``"Wj"`` recumbent head
        (additional weightings).

    Returns
    -------
    control.TransferFunction
        SISO, input ``"a"``, output ``"a_w"``, system name ``name``.

    Raises
    ------
    DesignError
        Unknown ``name``.

    Examples
    --------
    >>> W = iso2631_weighting("Wk")
    >>> round(abs(W(2j * math.pi * 6.3)), 3)
    1.054
    """
    num = np.array([1.0])
    den = np.array([1.0])
    for b, a, _, _ in _weighting_section_coeffs(name):
        num = np.polymul(num, b)
        den = np.polymul(den, a)
    return control.tf(np.trim_zeros(num, "f"), den, name=name, inputs="a", outputs="a_w")


def weighting_factor(name: str, f) -> np.ndarray | float:
    """Weighting factor ``|W(j·2πf)|`` of an ISO 2631-1 weighting.

    Parameters
    ----------
    name : {"Wk", "Wd", "Wf", "Wc", "We", "Wj"}
        Weighting name.
    f : array_like
        Frequencies (Hz), any shape, >= 0.

    Returns
    -------
    ndarray or float
        Dimensionless factor, same shape as ``f`` (a float for scalar ``f``).
    """
    freq = check_array("f", f, "Hz")
    if freq.size and np.any(freq < 0.0):
        raise DesignError("f", f, "frequencies >= 0 (Hz)")
    s = 1j * _TWO_PI * freq
    h = np.ones_like(s)
    for b, a, _, _ in _weighting_section_coeffs(name):
        h = h * np.polyval(b, s) / np.polyval(a, s)
    out = np.abs(h)
    return float(out) if out.ndim == 0 else out


def discrete_weighting(name: str, dt: float) -> control.StateSpace:
    """The discrete-time weighting filter :func:`weighted_signal` applies at step ``dt``.

    Each factor of :func:`iso2631_weighting` is discretised with the Tustin transform pre-warped
    at its own characteristic frequency (f1, f2, f4 and √(f5·f6)), and the factors are connected
    in series. It is returned as a state-space cascade, not one transfer function: multiplied out,
    the 8th-order polynomials have their roots crowded near z = 1 (corners at 0.1 % of the sampling
    rate) and evaluating them loses digits, whereas the cascade keeps full precision.

    Parameters
    ----------
    name : {"Wk", "Wd", "Wf", "Wc", "We", "Wj"}
        Weighting name.
    dt : float
        Sample interval (s); ``1/dt`` must exceed ``2·f2``.

    Returns
    -------
    control.StateSpace
        Discrete (``dt`` set), input ``"a"``, output ``"a_w"``; ``sys(z)`` gives its response.
    """
    dt = check_positive("dt", dt, "s")
    parts = [
        control.tf2ss(tf_d) for tf_d in discrete_sections(_weighting_section_coeffs(name), dt, name)
    ]
    total = control.series(*parts)
    return control.ss(
        total.A, total.B, total.C, total.D, dt, name=f"{name}_discrete", inputs="a", outputs="a_w"
    )


# =============================================================================================
# Signal statistics
# =============================================================================================


def rms(a) -> float:
    """Root mean square of a uniformly sampled signal, ``sqrt(mean(a²))``.

    Parameters
    ----------
    a : array_like, shape (n,)
        Signal samples (any unit; the result has the same unit).
    """
    x = check_signal("a", a)
    return float(np.sqrt(np.mean(x * x)))


def peak(a) -> float:
    """Largest absolute sample value, ``max |a|`` (same unit as ``a``)."""
    x = check_signal("a", a)
    return float(np.max(np.abs(x)))


def crest_factor(a_w) -> float:
    """Crest factor ``max|a_w| / rms(a_w)`` (dimensionless; ISO 2631-1 uses it to decide whether
    the r.m.s. method suffices, up to a crest factor of 9).

    Parameters
    ----------
    a_w : array_like, shape (n,)
        Frequency-weighted acceleration (m/s²), e.g. from :func:`weighted_signal`.

    Raises
    ------
    DesignError
        The signal is identically zero.
    """
    x = check_signal("a_w", a_w)
    r = float(np.sqrt(np.mean(x * x)))
    if r == 0.0:
        raise DesignError("a_w", a_w, "a signal that is not identically zero")
    return float(np.max(np.abs(x))) / r


# =============================================================================================
# ISO 2631-1 time-domain measures
# =============================================================================================


def weighted_signal(t, a, name: str) -> np.ndarray:
    """Frequency-weighted acceleration ``a_w(t)`` (ISO 2631-1 weighting ``name``).

    The weighting is run causally as cascaded second-order sections, each discretised by the
    Tustin transform pre-warped at its own corner frequency (see the module notes for the
    accuracy), starting in steady state for a constant input equal to ``a[0]``.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniformly spaced sample times (s); ``1/Δt`` must exceed twice the weighting's upper
        band limit f2 (200 Hz for Wk, Wd, Wc, We, Wj; 1.26 Hz for Wf).
    a : array_like, shape (n,)
        Acceleration (m/s²).
    name : {"Wk", "Wd", "Wf", "Wc", "We", "Wj"}
        Weighting.

    Returns
    -------
    ndarray, shape (n,)
        Weighted acceleration (m/s²), including the filter's start transient.

    Raises
    ------
    DesignError
        Non-uniform or too coarse ``t``, mismatched ``a``, unknown ``name``.
    """
    x = check_signal("a", a)
    dt = sample_interval(t, x.size)
    sos = sections_to_sos(discrete_sections(_weighting_section_coeffs(name), dt, name))
    return run_sos(sos, x)


def weighted_rms(t, a, name: str, *, settle: float = 0.0) -> float:
    """Frequency-weighted r.m.s. acceleration ``a_w`` (the ISO 2631-1 basic evaluation method).

    ``a_w = [ (1/T) ∫ a_w(t)² dt ]^½`` over the record from ``t[0] + settle`` to its end,
    evaluated as the mean of the weighted samples.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniformly spaced sample times (s); see :func:`weighted_signal` for the rate needed.
    a : array_like, shape (n,)
        Unweighted acceleration (m/s²).
    name : {"Wk", "Wd", "Wf", "Wc", "We", "Wj"}
        Weighting.
    settle : float, default 0
        Initial time (s) excluded from the average, to skip the filter's start transient. The
        default keeps the whole record, as the standard's definition does; no single default fits
        all weightings (Wk settles in about 5 s, Wf needs about 60 s).

    Returns
    -------
    float
        ``a_w`` (m/s²).
    """
    x = check_signal("a", a)
    dt = sample_interval(t, x.size)
    i0 = settle_index(settle, dt, x.size)
    y = weighted_signal(t, x, name)[i0:]
    return float(np.sqrt(np.mean(y * y)))


def running_rms(t, a_w, tau: float = 1.0) -> np.ndarray:
    """ISO 2631-1 running r.m.s. with linear integration.

    ``a_w(t0) = [ (1/τ) ∫_{t0−τ}^{t0} a_w(t)² dt ]^½``, the integral taken as ``Δt`` times the sum
    of the ``N = round(τ/Δt)`` most recent squared samples, divided by ``N·Δt``. Before ``t[0]``
    the signal is taken as zero (an instrument switched on at ``t[0]``), so the first ``N − 1``
    values cover a partly empty window.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniformly spaced sample times (s).
    a_w : array_like, shape (n,)
        Frequency-weighted acceleration (m/s²).
    tau : float, default 1
        Integration time (s); the standard recommends 1 s.

    Returns
    -------
    ndarray, shape (n,)
        Running r.m.s. (m/s²) at each sample time.
    """
    x = check_signal("a_w", a_w)
    dt = sample_interval(t, x.size, "a_w")
    tau = check_positive("tau", tau, "s")
    n_win = max(1, int(round(tau / dt)))
    csum = np.concatenate([[0.0], np.cumsum(x * x)])
    idx = np.arange(1, x.size + 1)
    window_sum = csum[idx] - csum[np.maximum(idx - n_win, 0)]
    return np.sqrt(np.maximum(window_sum, 0.0) / n_win)


def mtvv(t, a_w, tau: float = 1.0) -> float:
    """Maximum transient vibration value, ``max_t0 a_w(t0)`` of :func:`running_rms` (m/s²).

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniformly spaced sample times (s).
    a_w : array_like, shape (n,)
        Frequency-weighted acceleration (m/s²).
    tau : float, default 1
        Running r.m.s. integration time (s).
    """
    return float(np.max(running_rms(t, a_w, tau)))


def vdv(t, a_w) -> float:
    """Fourth-power vibration dose value ``VDV = [∫ a_w(t)⁴ dt]^¼`` (m/s^1.75; ISO 2631-1).

    The integral is ``Δt·Σ a_w⁴`` over the samples given (slice off a start transient first).

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniformly spaced sample times (s).
    a_w : array_like, shape (n,)
        Frequency-weighted acceleration (m/s²).
    """
    x = check_signal("a_w", a_w)
    dt = sample_interval(t, x.size, "a_w")
    return float((dt * np.sum(x**4)) ** 0.25)


# =============================================================================================
# Frequency-domain route
# =============================================================================================


def weighted_rms_from_psd(f, psd, name: str) -> float:
    """Weighted r.m.s. from a one-sided acceleration PSD: ``a_w = sqrt(∫ |W(j2πf)|²·S(f) df)``.

    Parameters
    ----------
    f : array_like, shape (m,)
        Strictly increasing frequencies (Hz), >= 0; the grid should resolve W and S.
    psd : array_like, shape (m,)
        One-sided acceleration PSD ((m/s²)²/Hz).
    name : {"Wk", "Wd", "Wf", "Wc", "We", "Wj"}
        Weighting.

    Returns
    -------
    float
        ``a_w`` (m/s²), the stationary value :func:`weighted_rms` estimates from a record.
    """
    ff, ss = check_psd_pair(f, psd)
    w = weighting_factor(name, ff)
    return float(np.sqrt(trapezoid(w * w * ss, ff)))
