"""Physics checks for tracksusp.metrics (ISO 2631-1 weightings, vibration measures, absorbed power).

Reference data and where it comes from
--------------------------------------
* ISO 2631-1:1997 Table 3 (principal weightings Wk, Wd, Wf) and Table 4 (additional weightings Wc,
  We, Wj), weighting factors x 1000 at the NOMINAL one-third-octave frequencies. No copy of the
  standard is in reach, so two independent public transcriptions were used, found with the
  project's code search: (a) an ISO 2631-1 analysis script whose ``ISO2631Analyzer`` class
  carries "Tables 3 and 4" (Wk, Wd to 80 Hz, Wf to 4 Hz; Wc, We, Wj to 80 Hz); (b) an
  ``overall_aw_value`` helper listing Wk and Wd from 0.1 to 400 Hz, and a MATLAB Wf study typed
  from a picture of the table (0.02 to 4 Hz). For Wk, Wd and Wf the transcriptions agree with each
  other and with the lead's recollection entry for entry, except that both print the smallest Wf
  and Wd entries with two figures ("0.64", "0.25", "0.31"), where the lead recalled "0.640",
  "0.250". Table 4 has only transcription (a), which has one evident typo (Wj, 4 Hz: "528"; the
  neighbours and ISO 8041-1 give 628), left out below.
* ISO 8041-1:2017 Annex B, Tables B.1 to B.9: design-goal weighting factors at the EXACT band
  centres 10^(n/10) Hz, four significant figures, as transcribed (and checked against the printed
  dB column) in the phonometry project, ``tests/reference_data/vibration.py``.
* ISO 8041-1 Table 1: weighting factors at the 100 rad/s reference frequency (same phonometry file;
  also listed on ZETLAB's frequency-weighting page).
* The absorbed-power filter: Project Chrono ``src/chrono/utils/ChFilters.cpp``,
  ``ChAbsorbed_Power_Vertical::Config`` (its bilinear coefficients).

Findings
--------
* Table 3/4 are computed at the NOMINAL frequencies (0.16, 12.5, 80 Hz ...), not the exact centres
  (0.1585, 12.59, 79.43 Hz): at nominal frequencies every entry agrees to its print rounding; at
  the exact centres the differences reach 2-4 % on the steep skirts. ISO 8041-1 Annex B, on the
  other hand, is at the exact centres, and the same formula meets it to < 1 unit in its 4th figure.
* ISO 2631-1 Table 3 prints Wd = 212 at 10 Hz; the formula gives 201.7, which ISO 8041-1 Table B.3
  confirms (0.2017 at n = 10, where nominal and exact coincide) and which the 1/f trend of Wd
  above 2 Hz requires (253 at 8 Hz, 161 at 12.5 Hz). 212 is a misprint in the table.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy import signal
from scipy.integrate import trapezoid

from tracksusp import metrics as m
from tracksusp.errors import DesignError
from tracksusp.ride.filters import discrete_sections
from tracksusp.ride.iso2631 import _weighting_section_coeffs

# --------------------------------------------------------------------------------------------
# Reference tables
# --------------------------------------------------------------------------------------------

#: Nominal one-third-octave frequencies (Hz), 0.02 Hz to 400 Hz.
NOMINAL = [
    0.02, 0.025, 0.0315, 0.04, 0.05, 0.063, 0.08, 0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5,
    0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0,
    31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0, 250.0, 315.0, 400.0,
]  # fmt: skip

# ISO 2631-1 Tables 3 and 4: (first nominal frequency, factors x 1000 as printed). Strings keep
# the printed precision, which sets the tolerance.
ISO2631_TABLES = {
    "Wk": (0.1, "31.2 48.6 79.0 121 182 263 352 418 459 477 482 484 494 531 631 804 967 1039 "
                "1054 1036 988 902 768 636 513 405 314 246 186 132 88.7 54.0 28.5 15.2 7.90 "
                "3.98 1.95"),
    "Wd": (0.1, "62.4 97.3 158 243 365 530 713 853 944 992 1011 1008 968 890 776 642 512 409 "
                "323 253 212 161 125 100 80.0 63.2 49.4 38.8 29.5 21.1 14.1 8.63 4.55 2.43 1.26 "
                "0.64 0.31"),
    "Wf": (0.02, "24.2 37.7 59.7 97.1 157 267 461 695 895 1006 992 854 619 384 224 116 53.0 23.5 "
                 "9.98 3.77 1.55 0.64 0.25 0.097"),
    "Wc": (0.1, "62.4 97.2 158 243 364 527 708 843 929 972 991 1000 1007 1012 1017 1022 1024 "
                "1013 974 891 776 647 512 409 325 256 199 156 118 84.4"),
    "We": (0.1, "62.5 97.5 159 245 368 536 723 862 939 941 880 772 632 512 409 323 253 202 160 "
                "125 100 80.1 62.5 50.0 39.9 31.6 24.7 19.4 14.8 10.5"),
    "Wj": (0.1, "31.0 48.3 78.5 120 181 262 351 417 458 478 484 485 483 482 489 524 528 793 946 "
                "1017 1030 1026 1018 1012 1007 1001 991 972 931 843"),
}  # fmt: skip

#: Entries left out of the table comparison, with the reason (each has its own test below).
TABLE_EXCLUDED = {
    ("Wd", 10.0): "ISO 2631-1 misprint (212 for 202); see test_wd_10hz_misprint",
    ("Wj", 4.0): "transcription typo (528 for 628); single source",
}

# ISO 8041-1:2017 Annex B: (first band number n, factors at 10^(n/10) Hz, 4 significant figures).
ISO8041_ANNEX_B = {
    "Wk": (-10, "0.03121 0.04931 0.07756 0.1207 0.1832 0.2644 0.3504 0.4188 0.4588 0.4767 0.4825 "
                "0.4846 0.4935 0.5308 0.6335 0.8071 0.9648 1.039 1.054 1.037 0.9884 0.8989 0.7743 "
                "0.6373 0.5103 0.4031 0.316 0.2451 0.1857 0.1339 0.08873 0.05311 0.02922 0.01528 "
                "0.007795 0.003935 0.001978"),
    "Wd": (-10, "0.06242 0.09867 0.1553 0.242 0.3682 0.533 0.7097 0.854 0.9443 0.9914 1.011 1.007 "
                "0.9707 0.8913 0.7733 0.6398 0.5143 0.4081 0.3226 0.255 0.2017 0.1597 0.1266 "
                "0.1004 0.07958 0.06299 0.04965 0.03872 0.02946 0.0213 0.01414 0.008478 0.004668 "
                "0.002442 0.001246 0.0006293 0.0003164"),
    "Wf": (-17, "0.02407 0.03803 0.06021 0.09619 0.1575 0.2675 0.4537 0.6951 0.9 1.004 0.9928 "
                "0.8501 0.6149 0.3884 0.2225 0.1157 0.05434 0.02352 0.009705 0.003916 0.001566"),
    "Wc": (-10, "0.06238 0.09858 0.1551 0.2415 0.3669 0.5302 0.7042 0.8442 0.9292 0.9716 0.991 1.0 "
                "1.006 1.012 1.017 1.023 1.024 1.013 0.9739 0.8941 0.7762 0.6425 0.5166 0.4098 "
                "0.3236 0.2549 0.2002 0.1557 0.1182 0.08538 0.05665 0.03394 0.01868 0.009772 "
                "0.004987 0.002518 0.001266"),
    "We": (-10, "0.06252 0.09893 0.156 0.2435 0.3715 0.5394 0.7198 0.8635 0.9389 0.9423 0.8798 "
                "0.7683 0.6372 0.5127 0.407 0.3218 0.2543 0.2012 0.1594 0.1263 0.1002 0.07954 "
                "0.06314 0.05011 0.03975 0.03147 0.02481 0.01935 0.01473 0.01065 0.007071 "
                "0.004239 0.002334 0.001221 0.0006232 0.0003147 0.0001582"),
    "Wj": (-10, "0.03099 0.04897 0.07703 0.1199 0.1821 0.263 0.3489 0.4176 0.4585 0.4776 0.4844 "
                "0.4851 0.4832 0.4819 0.4889 0.5246 0.6251 0.7948 0.947 1.016 1.03 1.026 1.019 "
                "1.012 1.006 1.0 0.9911 0.972 0.9304 0.8465 0.7075 0.5338 0.37 0.2437 0.1565 "
                "0.09951 0.06297"),
}  # fmt: skip

#: ISO 8041-1 Table 1: weighting factor at the 100 rad/s reference frequency.
ISO8041_TABLE1_100RAD = {"Wc": 0.5145, "Wd": 0.1261, "We": 0.06287, "Wj": 1.019}

NAMES = ("Wk", "Wd", "Wf", "Wc", "We", "Wj")


def _table_rows(name):
    f0, text = ISO2631_TABLES[name]
    i0 = NOMINAL.index(f0)
    return [(NOMINAL[i0 + k], v) for k, v in enumerate(text.split())]


def _half_unit(printed: str) -> float:
    """Half a unit in the last printed digit of a decimal string."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return 0.5 * 10.0**-decimals


# --------------------------------------------------------------------------------------------
# 1. Weighting factors against the tables
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", NAMES)
def test_weighting_matches_iso2631_tables_at_nominal_frequencies(name):
    # Tolerance: half a unit in the printed last digit (the table's own rounding: 3 significant
    # figures, 2 for the smallest entries) plus 0.1 % of the value for the rounding of the
    # Annex A parameters themselves (Q to two decimals). That is tighter than a blanket 1 %
    # everywhere except the two-figure entries, where print rounding alone allows up to 2 %.
    worst = 0.0
    for f, printed in _table_rows(name):
        if (name, f) in TABLE_EXCLUDED:
            continue
        table = float(printed)
        value = 1000.0 * m.weighting_factor(name, f)
        tol = _half_unit(printed) + 1e-3 * table
        assert abs(value - table) <= tol, (name, f, printed, value)
        worst = max(worst, abs(value / table - 1.0))
    # Measured: 0.92 % (Wf, 3.15 Hz, printed "0.25"); at most 0.39 % for every 3-figure entry
    # (Wc, 63 Hz, printed "118").
    assert worst < 1e-2


@pytest.mark.parametrize("name", NAMES)
def test_weighting_matches_iso8041_annex_b_at_exact_band_centres(name):
    # Four printed figures: the formula must land within half a unit of the 4th figure.
    n0, text = ISO8041_ANNEX_B[name]
    table = np.array([float(v) for v in text.split()])
    f = 10.0 ** (np.arange(n0, n0 + table.size) / 10.0)
    value = m.weighting_factor(name, f)
    half_unit = 0.5 * 10.0 ** (np.floor(np.log10(table)) - 3)
    assert np.all(np.abs(value - table) <= half_unit * 1.001), name
    assert np.max(np.abs(value / table - 1.0)) < 5e-4  # measured 4.7e-4 (Wc)


def test_iso2631_tables_use_nominal_not_exact_frequencies():
    # On the steep skirts the nominal/exact distinction is far larger than the print rounding:
    # the table agrees with the formula at the nominal frequency and not at the exact centre.
    for name, f_nominal, n, printed in [
        ("Wk", 0.16, -8, "79.0"),
        ("Wk", 80.0, 19, "132"),
        ("Wd", 0.125, -9, "97.3"),
        ("Wf", 0.8, -1, "53.0"),
        ("Wf", 1.25, 1, "9.98"),
    ]:
        table = float(printed) / 1000.0
        at_nominal = m.weighting_factor(name, f_nominal)
        at_exact = m.weighting_factor(name, 10.0 ** (n / 10.0))
        assert abs(at_nominal / table - 1.0) < 3e-3
        assert abs(at_exact / table - 1.0) > 1e-2


def test_wd_10hz_misprint():
    w = m.weighting_factor("Wd", 10.0)
    assert w == pytest.approx(0.2017, abs=0.5e-4)  # ISO 8041-1 Table B.3, n = 10
    assert abs(1000.0 * w / 212.0 - 1.0) > 0.04  # ISO 2631-1 Table 3 prints 212
    # Wd falls as 1/f above 2 Hz, and 10 Hz is the geometric mean of 8 and 12.5 Hz, so the 10 Hz
    # entry should be the geometric mean of its printed neighbours, 253 and 161: 201.8
    assert 1000.0 * w == pytest.approx(math.sqrt(253.0 * 161.0), rel=0.01)


@pytest.mark.parametrize("name", sorted(ISO8041_TABLE1_100RAD))
def test_reference_frequency_factor_iso8041_table1(name):
    f_ref = 100.0 / (2.0 * math.pi)
    assert m.weighting_factor(name, f_ref) == pytest.approx(ISO8041_TABLE1_100RAD[name], abs=0.5e-3)


@pytest.mark.parametrize("name", NAMES)
def test_transfer_function_agrees_with_factors_and_sections(name):
    f = np.logspace(-2, 2.5, 40)
    s = 2j * np.pi * f
    W = m.iso2631_weighting(name)
    assert W.input_labels == ["a"] and W.output_labels == ["a_w"]
    np.testing.assert_allclose(np.abs(W(s)), m.weighting_factor(name, f), rtol=1e-9)
    prod = np.ones_like(s)
    for section in m.iso2631_sections(name):
        prod = prod * section(s)
    np.testing.assert_allclose(prod, W(s), rtol=1e-9)
    # Asymptotes: a band-pass whose upper limit is a 2nd-order low-pass at f2
    p = m.ISO2631_WEIGHTINGS[name]
    assert m.weighting_factor(name, 1e-3 * p.f1) < 1e-5
    assert m.weighting_factor(name, 30.0 * p.f2) < 2e-3


def test_upward_step_gain_is_the_ratio_f5_over_f6_squared():
    # H_s rises from (f5/f6)² at low frequency to 1 at high frequency
    for name in ("Wk", "Wf", "Wj"):
        p = m.ISO2631_WEIGHTINGS[name]
        step = m.iso2631_sections(name)[-1]
        assert abs(step(0.0)) == pytest.approx((p.f5 / p.f6) ** 2, rel=1e-12)
        assert abs(step(2j * np.pi * 1e4 * p.f6)) == pytest.approx(1.0, rel=1e-6)


def test_unknown_weighting_is_a_design_error():
    with pytest.raises(DesignError) as err:
        m.iso2631_weighting("Wx")
    assert err.value.field == "name"
    with pytest.raises(DesignError):
        m.weighting_factor("Wk", [-1.0, 1.0])


# --------------------------------------------------------------------------------------------
# 2. Discretisation accuracy (the numbers quoted in the module docstring)
# --------------------------------------------------------------------------------------------


def _discrete_error(name, fs, f):
    sys_d = m.discrete_weighting(name, 1.0 / fs)
    h = np.array([sys_d(np.exp(2j * np.pi * fk / fs)) for fk in f]).ravel()
    return np.abs(h) / m.weighting_factor(name, np.asarray(f)) - 1.0


@pytest.mark.parametrize(
    ("name", "fs", "f_max", "bound"),
    [
        ("Wk", 250.0, 20.0, 0.0115),
        ("Wk", 500.0, 20.0, 0.0027),
        ("Wk", 1000.0, 20.0, 0.00066),
        ("Wd", 250.0, 20.0, 0.0205),
        ("Wd", 500.0, 20.0, 0.0050),
        ("Wd", 1000.0, 20.0, 0.0013),
        ("We", 250.0, 20.0, 0.0205),
        ("Wc", 500.0, 20.0, 0.0050),
        ("Wf", 20.0, 1.0, 0.0245),
        ("Wf", 50.0, 1.0, 0.0040),
        ("Wf", 100.0, 1.0, 0.0010),
    ],
)
def test_discretisation_error_as_documented(name, fs, f_max, bound):
    f = [fk for fk in NOMINAL if 0.02 <= fk <= f_max]
    err = _discrete_error(name, fs, f)
    assert np.max(np.abs(err)) <= bound


def test_discretisation_80hz_band_as_documented():
    for fs, expected in [(250.0, -0.2636), (500.0, -0.0568), (1000.0, -0.0140)]:
        assert _discrete_error("Wk", fs, [80.0])[0] == pytest.approx(expected, abs=1e-3)


def test_discrete_filter_corners_are_exact_after_prewarping():
    # Tustin pre-warped at f2 puts the upper band limit at exactly -3 dB even near Nyquist
    fs = 250.0
    sections = discrete_sections(_weighting_section_coeffs("Wk"), 1.0 / fs, "Wk")
    lowpass = sections[1]
    assert abs(lowpass(np.exp(2j * np.pi * 100.0 / fs))) == pytest.approx(
        1 / math.sqrt(2), rel=1e-9
    )


def test_sample_rate_below_twice_f2_is_refused():
    t = np.arange(0.0, 10.0, 1.0 / 150.0)
    with pytest.raises(DesignError) as err:
        m.weighted_signal(t, np.sin(t), "Wk")
    assert err.value.field == "t"
    assert "200" in str(err.value)
    # Wf's band limit is 0.63 Hz: 150 Hz is plenty
    m.weighted_signal(t, np.sin(t), "Wf")


# --------------------------------------------------------------------------------------------
# 3. Time-domain measures on signals with closed-form answers
# --------------------------------------------------------------------------------------------

FS = 1000.0
DT = 1.0 / FS


def _sine(f, amplitude=1.0, duration=30.0, fs=FS):
    n = int(round(duration * fs))
    t = np.arange(n) / fs
    return t, amplitude * np.sin(2.0 * np.pi * f * t)


@pytest.mark.parametrize("f", [0.5, 1.0, 2.0, 4.0, 8.0, 16.0])
def test_weighted_rms_of_a_sine_wk(f):
    # a_w of A·sin(2πft) after the transient is A/√2·|W(f)|. Settle 10 s: the slowest Wk pole
    # pair (the 0.4 Hz high-pass, decay rate 2π·0.4/√2 = 1.78 1/s) is then down by e^-17.8.
    # Tolerance 7e-4: the documented discretisation error at 1 kHz up to 20 Hz (0.064 %).
    A = 2.5
    t, a = _sine(f, A)
    a_w = m.weighted_rms(t, a, "Wk", settle=10.0)
    assert a_w == pytest.approx(A / math.sqrt(2) * m.weighting_factor("Wk", f), rel=7e-4)
    # and exactly the discrete filter's gain (plumbing of the filter and of settle=)
    sys_d = m.discrete_weighting("Wk", DT)
    gain_d = abs(sys_d(np.exp(2j * np.pi * f * DT)))
    assert a_w == pytest.approx(A / math.sqrt(2) * gain_d, rel=1e-7)


@pytest.mark.parametrize("f", [0.1, 0.16, 0.3, 0.5])
def test_weighted_rms_of_a_sine_wf(f):
    # Wf at 100 Hz sampling (documented error 0.10 % up to 1 Hz); its slowest poles (the 0.08 Hz
    # high-pass, 0.36 1/s) need a 60 s settle. 100 s of measurement holds whole periods.
    A = 0.8
    t, a = _sine(f, A, duration=160.0, fs=100.0)
    a_w = m.weighted_rms(t, a, "Wf", settle=60.0)
    assert a_w == pytest.approx(A / math.sqrt(2) * m.weighting_factor("Wf", f), rel=1.2e-3)


def test_vdv_of_a_sine_closed_form():
    # ∫_0^T (B sin ωt)^4 dt = 3T/8·B^4 over whole periods, so VDV = (3/8)^¼·B·T^¼, B = A·|W(f)|
    f, A, settle, T = 4.0, 1.7, 10.0, 20.0
    t, a = _sine(f, A, duration=settle + T)
    y = m.weighted_signal(t, a, "Wk")
    i0 = int(round(settle * FS))
    B = A * m.weighting_factor("Wk", f)
    assert m.vdv(t[i0:], y[i0:]) == pytest.approx((3 / 8) ** 0.25 * B * T**0.25, rel=7e-4)
    # and VDV/(a_w·T^¼) = (3/8)^¼·√2 = 1.1067 for a sine, whatever the amplitude
    ratio = m.vdv(t[i0:], y[i0:]) / (m.rms(y[i0:]) * T**0.25)
    assert ratio == pytest.approx((3 / 8) ** 0.25 * math.sqrt(2), rel=1e-9)


def test_running_rms_of_a_stationary_sine():
    f, A, settle = 5.0, 1.2, 10.0
    t, a = _sine(f, A, duration=30.0)
    y = m.weighted_signal(t, a, "Wk")
    i0 = int(round(settle * FS))
    a_w = m.rms(y[i0:])
    run = m.running_rms(t[i0:], y[i0:], tau=1.0)
    full = run[int(FS) - 1 :]  # windows wholly inside the record
    # τ = 1 s holds exactly 5 periods: the running r.m.s. is a_w at every instant
    np.testing.assert_allclose(full, a_w, rtol=1e-9)
    # before τ the window is partly empty (instrument started at t[0]): sqrt(k/N)·a_w roughly
    assert run[int(FS) // 4] < 0.6 * a_w
    # MTVV of a stationary signal is its a_w, and never less
    assert m.mtvv(t[i0:], y[i0:]) == pytest.approx(a_w, rel=1e-9)


def test_running_rms_ripple_bound_for_a_window_with_partial_periods():
    # mean of sin²(ωt) over a window τ: 1/2 − [sin 2ωt]/(4ωτ) → the running r.m.s. of a sine
    # deviates from B/√2 by at most ~1/(2ωτ) (relative). At 5.3 Hz, τ = 1 s: 1.50 %.
    f, tau = 5.3, 1.0
    t, a = _sine(f, 1.0, duration=12.0)
    run = m.running_rms(t, a, tau)[int(tau * FS) :]
    dev = np.max(np.abs(run * math.sqrt(2) - 1.0))
    bound = 1.0 / (2.0 * 2.0 * np.pi * f * tau)
    assert 0.5 * bound < dev <= 1.01 * bound  # the ripple is real and within the bound


def test_mtvv_catches_a_transient_that_a_w_dilutes():
    # 2 s of a 4 Hz burst inside 60 s of silence: MTVV = burst r.m.s.; a_w = burst·sqrt(2/60)
    t = np.arange(int(60 * FS)) / FS
    burst = (t >= 20.0) & (t < 22.0)
    a_w = np.where(burst, np.sin(2 * np.pi * 4.0 * t), 0.0)
    assert m.mtvv(t, a_w) == pytest.approx(1 / math.sqrt(2), rel=1e-3)
    assert m.rms(a_w) == pytest.approx(1 / math.sqrt(2) * math.sqrt(2 / 60), rel=1e-3)


def test_crest_factor_peak_rms_of_a_sine():
    t, a = _sine(3.0, 2.0, duration=10.0)
    assert m.peak(a) == pytest.approx(2.0, rel=1e-4)
    assert m.rms(a) == pytest.approx(2.0 / math.sqrt(2), rel=1e-9)
    assert m.crest_factor(a) == pytest.approx(math.sqrt(2), rel=1e-4)


def test_constant_offset_is_harmless():
    # gravity in a raw accelerometer channel: every weighting blocks DC and the filter starts in
    # steady state for the first sample, so a_w and absorbed power do not see it
    t, a = _sine(2.0, 1.0)
    assert m.weighted_rms(t, a + 9.81, "Wk", settle=10.0) == pytest.approx(
        m.weighted_rms(t, a, "Wk", settle=10.0), rel=1e-9
    )
    assert m.absorbed_power(t, a + 9.81) == pytest.approx(m.absorbed_power(t, a), rel=1e-9)


# --------------------------------------------------------------------------------------------
# 4. Absorbed power
# --------------------------------------------------------------------------------------------


def _chrono_coefficients(T):
    """Project Chrono ChAbsorbed_Power_Vertical::Config, transcribed from its source."""
    b0 = 29.0 * T * (22.0 * T + 1.0)
    b1 = 29.0 * T * (22.0 * T - 1.0)
    a0 = (63.0 * T + 2.0) * (375.0 * T * T + 24.0 * T + 2.0)
    a1 = (63.0 * T - 2.0) * (375.0 * T * T + 24.0 * T + 2.0) + (63.0 * T + 2.0) * (
        750.0 * T * T - 4.0
    )
    a2 = (63.0 * T + 2.0) * (375.0 * T * T - 24.0 * T + 2.0) + (63.0 * T - 2.0) * (
        750.0 * T * T - 4.0
    )
    a3 = (63.0 * T - 2.0) * (375.0 * T * T - 24.0 * T + 2.0)
    return np.array([b0, b1, -b0, -b1]) / a0, np.array([a0, a1, a2, a3]) / a0


def test_absorbed_power_filter_is_the_one_chrono_discretises():
    H = m.absorbed_power_filter()
    assert H.input_labels == ["a_ft"]
    for T in (1e-3, 5e-3):
        num, den = H.num[0][0], H.den[0][0]
        b, a = signal.bilinear(num, den, fs=1.0 / T)
        b_ch, a_ch = _chrono_coefficients(T)
        np.testing.assert_allclose(b, b_ch, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(a, a_ch, rtol=1e-12)


@pytest.mark.parametrize("f", [1.0, 2.0, 4.5, 8.0])
def test_absorbed_power_of_a_sine(f):
    # Steady state y = |H(j2πf)|·A_ft·sin(ωt + φ), so P = mean(y²) = |H|²·A_ft²/2 with
    # A_ft = A/0.3048. Tolerance: documented discretisation error at 1 kHz up to 10 Hz (0.08 %).
    A = 1.5
    t, a = _sine(f, A, duration=20.0)
    P = m.absorbed_power(t, a, settle=2.0)  # 18 s of whole periods for every f here
    H = m.absorbed_power_filter()
    expected = abs(H(2j * np.pi * f)) ** 2 * (A / 0.3048) ** 2 / 2.0
    assert P == pytest.approx(expected, rel=8e-4)


def test_absorbed_power_default_settle_skips_the_transient_only():
    t, a = _sine(3.0, 1.0, duration=20.5)
    P_default = m.absorbed_power(t, a)  # settle 0.5 s -> 20 s = 60 whole periods
    P_late = m.absorbed_power(t, a, settle=10.5)
    # What is left after 0.5 s is a transient of relative amplitude e^(-12·0.5) = 0.25 % decaying
    # at 12 1/s: its cross term with the steady output adds at most 2·0.0025·(1/12 s)/20 s = 2e-5
    assert P_default == pytest.approx(P_late, rel=1e-4)
    # keeping the start transient (settle=0, first 20 s = 60 whole periods) is visible: -0.6 %
    P_all = m.absorbed_power(t[:20000], a[:20000], settle=0.0)
    assert -0.01 < P_all / P_late - 1.0 < -0.003


def test_six_watt_level():
    # No published anchor (a stated sinusoid and its absorbed power) was found to check the scale
    # against; this pins the constant and the sine amplitude that reaches it at 4 Hz.
    assert m.ABSORBED_POWER_LIMIT_W == 6.0
    H = m.absorbed_power_filter()
    A6 = math.sqrt(2 * 6.0) * 0.3048 / abs(H(2j * np.pi * 4.0))
    t, a = _sine(4.0, A6, duration=10.5)
    assert m.absorbed_power(t, a) == pytest.approx(6.0, rel=1e-3)


# --------------------------------------------------------------------------------------------
# 5. Frequency-domain route against the time route (band-limited Gaussian noise)
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def noise_case():
    """Gaussian white noise through a 0.5-12 Hz Butterworth band-pass, with its exact PSD."""
    fs, duration = 500.0, 600.0
    rng = np.random.default_rng(20240611)
    n = int(duration * fs)
    sigma = 1.0
    e = rng.normal(0.0, sigma, n)
    sos_bp = signal.butter(2, [0.5, 12.0], btype="bandpass", fs=fs, output="sos")
    x = signal.sosfilt(sos_bp, e)
    t = np.arange(n) / fs
    f = np.linspace(0.0, fs / 2, 200001)
    _, h = signal.sosfreqz(sos_bp, worN=f, fs=fs)
    psd = 2.0 * sigma**2 / fs * np.abs(h) ** 2  # one-sided PSD of the discrete output
    return t, x, f, psd, fs


def _relative_std_of_mean_square(f, s_out, duration):
    """Std of (1/T)∫y² dt relative to its mean, for stationary Gaussian y with one-sided PSD S.

    Var = (1/T)∫ S(f)² df (two-sided R(τ)² integrated), so rel. std = sqrt(∫S²/T)/∫S.
    """
    return math.sqrt(trapezoid(s_out**2, f) / duration) / trapezoid(s_out, f)


def test_weighted_rms_psd_route_equals_time_route(noise_case):
    t, x, f, psd, fs = noise_case
    settle = 10.0
    a_time = m.weighted_rms(t, x, "Wk", settle=settle)
    a_psd = m.weighted_rms_from_psd(f, psd, "Wk")
    s_w = m.weighting_factor("Wk", f) ** 2 * psd
    rel_std = 0.5 * _relative_std_of_mean_square(f, s_w, t[-1] - settle)  # a_w = sqrt(mean sq)
    tol = 4.0 * rel_std + 0.0027  # 4σ plus the documented discretisation error at 500 Hz
    assert abs(a_time / a_psd - 1.0) <= tol
    assert rel_std < 0.01  # the comparison is meaningful (measured 0.57 %)
    # the unweighted r.m.s. as a sanity check of the PSD normalisation
    rel_std_x = 0.5 * _relative_std_of_mean_square(f, psd, t[-1])
    assert abs(m.rms(x) / m.spectral_rms(f, psd) - 1.0) <= 4.0 * rel_std_x


def test_absorbed_power_psd_route_equals_time_route(noise_case):
    t, x, f, psd, fs = noise_case
    settle = 0.5
    p_time = m.absorbed_power(t, x, settle=settle)
    p_psd = m.absorbed_power_from_psd(f, psd)
    H = m.absorbed_power_filter()
    s_y = np.abs(H(2j * np.pi * f)) ** 2 * psd / 0.3048**2
    rel_std = _relative_std_of_mean_square(f, s_y, t[-1] - settle)
    # discretisation bias, exactly: the expected time-route value uses the discrete response
    fc, sc = f[::20], psd[::20]  # 25 mHz grid is plenty for a ratio of two smooth integrals
    h_d = m.discrete_absorbed_power_filter(1 / fs)(np.exp(2j * np.pi * fc / fs)).ravel()
    bias = trapezoid(np.abs(h_d) ** 2 * sc, fc) / trapezoid(
        np.abs(H(2j * np.pi * fc)) ** 2 * sc, fc
    )
    bias -= 1.0
    assert abs(bias) < 0.01
    assert abs(p_time / p_psd - 1.0 - bias) <= 4.0 * rel_std
    assert rel_std < 0.02


def test_time_psd_from_spatial_iso8608_class_c():
    # ISO 8608: G(n) = G(n0)·(n/n0)^-2 with n0 = 0.1 cycles/m; at speed V, S(f) = G(n0)·n0²·V/f²
    G0, n0, V = 256e-6, 0.1, 12.0
    n = np.linspace(0.011, 2.83, 4000)
    G = G0 * (n / n0) ** -2
    f, S = m.time_psd_from_spatial(n, G, V)
    np.testing.assert_allclose(f, V * n)
    np.testing.assert_allclose(S, G0 * n0**2 * V / f**2, rtol=1e-12)
    # the height variance is the same however fast it is driven over
    assert m.spectral_rms(f, S) == pytest.approx(m.spectral_rms(n, G), rel=1e-12)


def test_time_psd_from_spatial_matches_a_synthesised_road():
    # ISO 8608 sum of sinusoids h(x) = Σ sqrt(2·G(n_i)·Δn)·cos(2π n_i x − θ_i) sampled at x = V t:
    # its r.m.s. over the band equals spectral_rms of the converted PSD over the same band.
    rng = np.random.default_rng(7)
    V, dn = 10.0, 0.005
    n = np.arange(0.05, 1.0, dn)
    G = 64e-6 * (n / 0.1) ** -2
    amp = np.sqrt(2.0 * G * dn)
    theta = rng.uniform(0, 2 * np.pi, n.size)
    t = np.arange(0.0, 1.0 / (dn * V), 1.0 / 200.0)  # one full period of the lowest spacing
    h = (amp[:, None] * np.cos(2 * np.pi * n[:, None] * V * t[None, :] - theta[:, None])).sum(0)
    f, S = m.time_psd_from_spatial(n, G, V)
    variance_psd = np.sum(S) * (dn * V)  # the same rectangle rule the synthesis uses
    assert m.rms(h) ** 2 == pytest.approx(variance_psd, rel=1e-9)


# --------------------------------------------------------------------------------------------
# 6. Property-based: linearity and scaling
# --------------------------------------------------------------------------------------------

_T_PROP = np.arange(4000) / 500.0  # 8 s at 500 Hz
_BASE = np.random.default_rng(3).normal(size=_T_PROP.size)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(c=st.floats(min_value=-1e3, max_value=1e3).filter(lambda v: abs(v) > 1e-3))
def test_weighted_rms_scales_linearly_and_power_quadratically(c):
    a_w = m.weighted_rms(_T_PROP, _BASE, "Wk")
    assert m.weighted_rms(_T_PROP, c * _BASE, "Wk") == pytest.approx(abs(c) * a_w, rel=1e-9)
    P = m.absorbed_power(_T_PROP, _BASE)
    assert m.absorbed_power(_T_PROP, c * _BASE) == pytest.approx(c * c * P, rel=1e-9)
    y = m.weighted_signal(_T_PROP, _BASE, "Wk")
    assert m.vdv(_T_PROP, c * y) == pytest.approx(abs(c) * m.vdv(_T_PROP, y), rel=1e-9)


@settings(max_examples=20, deadline=None)
@given(
    c1=st.floats(min_value=-10, max_value=10),
    c2=st.floats(min_value=-10, max_value=10),
)
def test_weighting_is_linear_superposition(c1, c2):
    x1 = _BASE
    x2 = np.sin(2 * np.pi * 3.0 * _T_PROP)
    y = m.weighted_signal(_T_PROP, c1 * x1 + c2 * x2, "Wd")
    y_sum = c1 * m.weighted_signal(_T_PROP, x1, "Wd") + c2 * m.weighted_signal(_T_PROP, x2, "Wd")
    np.testing.assert_allclose(y, y_sum, rtol=1e-9, atol=1e-9 * (abs(c1) + abs(c2) + 1))


@settings(max_examples=30, deadline=None)
@given(
    k=st.integers(min_value=1, max_value=6),
    seed=st.integers(min_value=0, max_value=2**32 - 1),
    scale=st.floats(min_value=1e-3, max_value=1e3),
)
def test_mtvv_is_never_below_a_w(k, seed, scale):
    # When the record tiles into whole windows of τ, the overall mean square is the mean of the
    # window mean squares, so max over windows (MTVV) >= a_w.
    fs, tau = 100.0, 1.0
    n = int(k * tau * fs)
    x = scale * np.random.default_rng(seed).standard_t(3, size=n)  # heavy tails: shocks
    t = np.arange(n) / fs
    assert m.mtvv(t, x, tau) >= m.rms(x) * (1 - 1e-12)


@settings(max_examples=20, deadline=None)
@given(c=st.floats(min_value=1e-3, max_value=1e3))
def test_psd_routes_scale(c):
    f = np.linspace(0.0, 50.0, 501)
    S = 1.0 / (1.0 + (f / 5.0) ** 4)
    assert m.weighted_rms_from_psd(f, c * c * S, "Wk") == pytest.approx(
        c * m.weighted_rms_from_psd(f, S, "Wk"), rel=1e-12
    )
    assert m.absorbed_power_from_psd(f, c * S) == pytest.approx(
        c * m.absorbed_power_from_psd(f, S), rel=1e-12
    )


# --------------------------------------------------------------------------------------------
# 7. Errors are for people
# --------------------------------------------------------------------------------------------


def test_bad_arguments_name_the_argument():
    t = np.arange(1000) / 500.0
    a = np.sin(t)
    t_bad = t.copy()
    t_bad[10] += 1e-4
    cases = [
        (lambda: m.weighted_rms(t_bad, a, "Wk"), "t"),
        (lambda: m.weighted_rms(t[::-1], a, "Wk"), "t"),
        (lambda: m.weighted_rms(t, a[:-1], "Wk"), "a"),
        (lambda: m.weighted_rms(t, a, "Wq"), "name"),
        (lambda: m.weighted_rms(t, a, "Wk", settle=5.0), "settle"),
        (lambda: m.weighted_rms(t, a, "Wk", settle=-1.0), "settle"),
        (lambda: m.absorbed_power(t, a[:10]), "acceleration"),
        (lambda: m.running_rms(t, a, tau=0.0), "tau"),
        (lambda: m.vdv(t, np.r_[a[:-1], np.nan]), "a_w"),
        (lambda: m.crest_factor(np.zeros(10)), "a_w"),
        (lambda: m.spectral_rms([0.0, 2.0, 1.0], [1.0, 1.0, 1.0]), "f"),
        (lambda: m.spectral_rms([0.0, 1.0], [1.0, -1.0]), "psd"),
        (lambda: m.time_psd_from_spatial([0.1, 0.2], [1.0, 1.0], 0.0), "speed"),
        (lambda: m.time_psd_from_spatial([0.1, 0.2], [1.0], 3.0), "G_n"),
        (lambda: m.discrete_weighting("Wk", -1.0), "dt"),
    ]
    for call, field in cases:
        with pytest.raises(DesignError) as err:
            call()
        assert err.value.field == field, (field, str(err.value))
        assert isinstance(err.value, ValueError)
