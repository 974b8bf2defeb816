"""Tests of tracksusp.road: road profiles, ISO 8608 synthesis, excitation, CSV and design tables.

Physics first: spectra, variances, correlations and closed-form obstacle geometry, with every
statistical tolerance derived in the test that uses it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import optimize, signal, special

from tracksusp.errors import DesignError
from tracksusp.road import (
    ISO8608_BAND,
    ISO8608_CLASSES,
    Excitation,
    Flat,
    HalfRound,
    Iso8608Road,
    MeasuredProfile,
    Pothole,
    Ramp,
    RoadCase,
    Scaled,
    Sequence,
    SineRoad,
    Step,
    SumProfile,
    TrapezoidalBump,
    TwoTrackExcitation,
    TwoTrackRoad,
    iso8608_gd,
    parse_roads_section,
    road_from_table,
    station_excitation,
)

M113_X = np.array([1.3085, 0.6415, -0.0255, -0.692, -1.3585])  # REFERENCE.md, mean of sides


def _integrate(p, a, b, n=400_001):
    x = np.linspace(a, b, n)
    return np.trapezoid(p.height(x), x)


def _central_diff(p, x, eps):
    return (p.height(x + eps) - p.height(x - eps)) / (2.0 * eps)


def _grid(road: Iso8608Road) -> np.ndarray:
    """The exact synthesis grid over one period."""
    n = int(round(road.period / road.grid_spacing))
    return np.arange(n) * road.grid_spacing


# ---------------------------------------------------------------------------------------------
# ISO 8608: constants, PSD, variance
# ---------------------------------------------------------------------------------------------
def test_iso8608_class_constants():
    # geometric means of REFERENCE.md, 1e-6 m³; each class is 4x the previous (2 bits per class)
    expected = dict(zip("ABCDEFGH", [16, 64, 256, 1024, 4096, 16384, 65536, 262144], strict=True))
    for cls, g in expected.items():
        assert iso8608_gd(cls) == pytest.approx(g * 1e-6, rel=1e-12)
        assert ISO8608_CLASSES[cls] == pytest.approx(g * 1e-6, rel=1e-12)
    assert iso8608_gd("c") == iso8608_gd("C")
    road = Iso8608Road("C", 500.0, seed=1)
    assert road.psd(0.1) == pytest.approx(256e-6, rel=1e-12)
    assert road.psd(0.2) == pytest.approx(256e-6 / 4, rel=1e-12)  # w = 2
    np.testing.assert_array_equal(road.psd(np.array([0.005, 3.0])), [0.0, 0.0])  # out of band


def test_iso_variance_closed_form_and_lines():
    road = Iso8608Road("C", 1200.0, seed=4)
    n1, n2 = ISO8608_BAND
    g0, n0 = 256e-6, 0.1
    # ∫ G0 (n/n0)^-2 dn = G0 n0² (1/n1 − 1/n2)
    exact = g0 * n0**2 * (1.0 / n1 - 1.0 / n2)
    assert road.variance() == pytest.approx(exact, rel=1e-12)
    assert road.rms == pytest.approx(math.sqrt(exact), rel=1e-12)
    # the lines' power Σ A²/2 is the band integral (exact bin integrals, not a midpoint sum)
    n, amp, _ = road.components()
    assert np.sum(amp**2) / 2 == pytest.approx(exact, rel=1e-10)
    assert n.min() >= n1 - 0.5 / road.period and n.max() <= n2 + 0.5 / road.period
    # and the amplitudes are those of the ISO formula sqrt(2 G(n) Δn) away from the band edges
    mid = (n > 2 * n1) & (n < n2 / 1.01)
    midpoint = np.sqrt(2 * road.psd(n[mid]) / road.period)
    np.testing.assert_allclose(amp[mid], midpoint, rtol=2e-3)


def test_iso_mean_square_over_a_period_is_exact_for_every_seed():
    # Over one full period the cross terms of Σ A_i cos(2π n_i x − θ_i) integrate to zero
    # (orthogonality, also on the uniform grid below Nyquist), so the mean square equals
    # Σ A_i²/2 = ∫G dn whatever the phases: zero spread.
    for seed in range(5):
        road = Iso8608Road("B", 800.0, seed=seed)
        assert np.mean(road.height(_grid(road)) ** 2) == pytest.approx(road.variance(), rel=1e-9)


def test_iso_mean_square_over_a_window_has_the_derived_spread():
    # Over a window [0, W] shorter than the period, the mean square
    #   s² = (1/W) ∫ h² dx = Σ_jk A_j A_k/2 · [Re(e^{-i(θj−θk)} I(nj−nk)) + Re(e^{-i(θj+θk)} I(nj+nk))]
    # with I(f) = (1/W) ∫_0^W e^{i2πfx} dx, |I(f)| = |sinc(fW)|. Its mean over uniform phases
    # is Σ A²/2 = variance(); the terms with random phase combinations are uncorrelated
    # (distinct characters of the phase torus), giving
    #   Var s² = Σ_{j<k} A_j²A_k² (|I(nj−nk)|² + |I(nj+nk)|²)/2 + Σ_k A_k⁴ |I(2nk)|²/8.
    length, window, seeds = 400.0, 200.0, 12
    road0 = Iso8608Road("C", length, seed=0)
    n, amp, _ = road0.components()
    a2 = amp**2

    def mag2(f):
        return np.sinc(f * window) ** 2

    pair = np.outer(a2, a2) * (mag2(n[:, None] - n[None, :]) + mag2(n[:, None] + n[None, :])) / 2
    sigma = math.sqrt(np.triu(pair, 1).sum() + np.sum(a2**2 * mag2(2 * n)) / 8)
    # 200 m window: the long waves make the spread large (~22 % of the variance)
    assert 0.1 < sigma / road0.variance() < 0.4
    x = np.arange(0.0, window, 0.02) + 0.01  # midpoint rule of (1/W)∫, band-limited integrand
    dev = []
    for seed in range(seeds):
        ms = np.mean(Iso8608Road("C", length, seed=seed).height(x) ** 2)
        dev.append((ms - road0.variance()) / sigma)
    dev = np.array(dev)
    assert np.all(np.abs(dev) < 5.0)
    # mean of 12 standardised deviations: sd 1/sqrt(12) = 0.29; allow 4 sd
    assert abs(dev.mean()) < 4.0 / math.sqrt(seeds)


def test_iso_class_c_welch_psd_matches_class_psd():
    # Welch estimate, Hann window, non-overlapping segments of T = 204.8 m, S seeds of 2048 m:
    # K = 10 segments per seed. For a Gaussian process each bin's estimate is G·χ²_{2KS}/(2KS)
    # (relative variance 1/(KS)); adjacent Hann bins are correlated (periodogram correlation
    # |(−1/4·1/2 + 1/2·(−1/4))/(1/16 + 1/4 + 1/16)|² = 4/9, next-but-one 1/36), so the
    # average of the ratio over M bins has relative sd
    #   σ = sqrt((1 + 2·4/9 + 2/36)/(M·K·S)) = sqrt(1.944/(M·K·S)).
    # A sum of sinusoids with fixed amplitudes fluctuates less than a Gaussian process (its
    # fourth moment is smaller), so σ is an upper bound (0.7σ measured over 200 seeds).
    # Bias: the Hann spectral window has second moment 1/(3T²) (Parseval on w' ), and
    # G''/G = w(w+1)/n² = 6/n², so the relative bias is ≈ 1/(nT)² ≤ 0.25 % for n ≥ 0.1.
    # Tolerance per band: 4σ + 1/(n_lo·T)².
    length, dxs, nper, seeds = 2048.0, 0.1, 2048, 8
    seg_t = nper * dxs
    k_per_seed = int(length / dxs) // nper
    x = np.arange(int(length / dxs)) * dxs
    bands = [(0.1, 0.2), (0.2, 0.4), (0.4, 0.8), (0.8, 1.6), (0.1, 2.0)]
    sums = np.zeros(len(bands))
    f = None
    for seed in range(seeds):
        road = Iso8608Road("C", length, seed=100 + seed)
        f, p = signal.welch(
            road.height(x), fs=1 / dxs, window="hann", nperseg=nper, noverlap=0, detrend=False
        )
        for j, (lo, hi) in enumerate(bands):
            m = (f >= lo) & (f < hi)
            sums[j] += np.mean(p[m] / road.psd(f[m]))
    ratios = sums / seeds
    for (lo, hi), ratio in zip(bands, ratios, strict=True):
        n_bins = int(np.sum((f >= lo) & (f < hi)))
        sigma = math.sqrt(1.944 / (n_bins * k_per_seed * seeds))
        tol = 4 * sigma + 1 / (lo * seg_t) ** 2
        assert abs(ratio - 1) < tol, (lo, hi, ratio, tol)
    # the wide band pins the level well: a class-limit (x2) or rad/m (x2π) slip is far outside
    assert abs(ratios[-1] - 1) < 0.04


def test_iso_interpolant_matches_the_direct_sum_of_sinusoids():
    # Between grid points the road is the cubic Hermite interpolant of exact heights and
    # slopes. Error bounds (spacing Δ): |h − p| ≤ Δ⁴/384·max|h''''| and
    # |h' − p'| ≤ √3/216·Δ³·max|h''''|, with max|h''''| ≤ Σ A_i (2π n_i)⁴.
    road = Iso8608Road("C", 300.0, seed=7)
    n, amp, th = road.components()
    x = np.random.default_rng(0).uniform(0, 300.0, 3000)
    arg = 2 * np.pi * n * x[:, None] - th
    direct_h = (amp * np.cos(arg)).sum(axis=1)
    direct_s = -(amp * 2 * np.pi * n * np.sin(arg)).sum(axis=1)
    d4 = np.sum(amp * (2 * np.pi * n) ** 4)
    dx = road.grid_spacing
    round_off = 1e-12
    assert np.max(np.abs(road.height(x) - direct_h)) <= dx**4 / 384 * d4 + round_off
    assert np.max(np.abs(road.slope(x) - direct_s)) <= math.sqrt(3) / 216 * dx**3 * d4 + round_off
    # and in practice far inside the bound: height error < 0.1 % of the rms
    assert np.max(np.abs(road.height(x) - direct_h)) < 1e-3 * road.rms


def test_iso_reproducible_and_seeded():
    a = Iso8608Road("D", 300.0, seed=11)
    b = Iso8608Road("D", 300.0, seed=11)
    c = Iso8608Road("D", 300.0, seed=12)
    x = np.linspace(0, 300, 1001)
    np.testing.assert_array_equal(a.height(x), b.height(x))
    assert not np.allclose(a.height(x), c.height(x))
    fresh = Iso8608Road("D", 300.0)
    again = Iso8608Road("D", 300.0, seed=fresh.seed_used)
    np.testing.assert_array_equal(fresh.height(x), again.height(x))
    # class D is class C scaled by 2 in amplitude (4x in PSD), same phases for the same seed
    np.testing.assert_allclose(
        Iso8608Road("D", 300.0, seed=3).height(x), 2 * Iso8608Road("C", 300.0, seed=3).height(x)
    )
    explicit = Iso8608Road(None, 300.0, seed=3, gd_n0=1024e-6)
    np.testing.assert_allclose(explicit.height(x), Iso8608Road("D", 300.0, seed=3).height(x))


def test_iso_short_road_keeps_the_band():
    # a road shorter than 1/n_min: the period is extended to 1/n_min so the band is complete
    road = Iso8608Road("C", 30.0, seed=1)
    assert road.period == pytest.approx(1 / ISO8608_BAND[0])
    n, amp, _ = road.components()
    assert np.sum(amp**2) / 2 == pytest.approx(road.variance(), rel=1e-10)
    assert road.extent == (0.0, 30.0)


def test_iso_argument_errors():
    with pytest.raises(DesignError, match="road_class"):
        Iso8608Road("Z", 100.0)
    with pytest.raises(DesignError, match="road_class"):
        Iso8608Road(None, 100.0)
    with pytest.raises(DesignError, match="gd_n0"):
        Iso8608Road("C", 100.0, gd_n0=1e-4)
    with pytest.raises(DesignError, match="length"):
        Iso8608Road("C", -1.0)
    with pytest.raises(DesignError, match="band"):
        Iso8608Road("C", 100.0, band=(2.0, 1.0))
    with pytest.raises(DesignError, match="dx"):
        Iso8608Road("C", 100.0, dx=0.5)
    with pytest.raises(DesignError, match="seed"):
        Iso8608Road("C", 100.0, seed=-3)
    with pytest.raises(DesignError, match="seed"):
        Iso8608Road("C", 100.0, seed=1.5)
    road = Iso8608Road("C", 100.0, seed=1)
    with pytest.raises(DesignError, match=r"x = .*range \[0, 100\]"):
        road.height(np.array([50.0, 101.0]))
    flat = Iso8608Road("C", 100.0, seed=1, outside="flat")
    assert flat.height(150.0) == pytest.approx(flat.height(100.0))
    assert flat.slope(150.0) == 0.0
    assert flat.domain == (-math.inf, math.inf)


# ---------------------------------------------------------------------------------------------
# slope is the derivative of height, for every profile
# ---------------------------------------------------------------------------------------------
PROFILES = {
    "sine": SineRoad(0.1, 8.0, 0.3),
    "iso": Iso8608Road("C", 200.0, seed=5),
    "half_round_wheel": HalfRound(0.15, 20.0, wheel_radius=0.305),
    "trapezoid": TrapezoidalBump(0.1, 0.5, 0.3, 10.0),
    "step": Step(0.2, 30.0, 0.4),
    "ramp": Ramp(-0.3, 2.0, 40.0),
    "pothole": Pothole(0.08, 0.6, 50.0),
    "measured_cubic": MeasuredProfile(
        np.linspace(0, 200, 41), 0.05 * np.sin(np.linspace(0, 200, 41) / 7), kind="cubic"
    ),
    "sum": Iso8608Road("B", 200.0, seed=2) + HalfRound(0.1, 60.0, wheel_radius=0.3),
    "sequence": Sequence([(Flat(), 20.0), Iso8608Road("C", 100.0, seed=3), (SineRoad(0.1, 8), 80)]),
}


@pytest.mark.parametrize("name", sorted(PROFILES))
def test_slope_is_the_derivative_of_height(name):
    p = PROFILES[name]
    # uniform points, plus dense ones over the obstacles (at 10, 20, 30, 40, 50, 60 m)
    dense = [np.linspace(c - 0.5, c + 2.5, 600) for c in (10.0, 20.0, 30.0, 40.0, 50.0, 60.0)]
    x = np.concatenate([np.random.default_rng(1).uniform(1.0, 199.0, 4000), *dense])
    eps = 1e-5
    fd = _central_diff(p, x, eps)
    s = p.slope(x)
    # away from kinks (trapezoid/ramp corners, measured-profile points for linear) the
    # central difference is exact to O(eps²·w'''); a point within eps of a kink can differ by
    # up to the slope jump, so compare the bulk and bound the rest
    close = np.abs(fd - s) <= 1e-6 + 1e-6 * np.abs(s)
    assert np.mean(close) > 0.999, name
    h, s2 = p.height_and_slope(x)
    np.testing.assert_array_equal(s2, s)
    np.testing.assert_array_equal(h, p.height(x))


def test_iso_slope_integrates_to_height():
    # ∫ slope dx over [a, b] = h(b) − h(a) (the slope is the interpolant's exact derivative)
    road = Iso8608Road("C", 300.0, seed=9)
    x = np.linspace(10.0, 60.0, 500_001)
    s = road.slope(x)
    assert np.trapezoid(s, x) == pytest.approx(road.height(60.0) - road.height(10.0), abs=1e-9)


def test_shapes_are_preserved():
    for p in PROFILES.values():
        assert np.ndim(p.height(20.5)) == 0
        assert p.slope(np.full((3, 4, 2), 25.0)).shape == (3, 4, 2)
        assert p.height(np.zeros((0,)) + 30).shape == (0,)


# ---------------------------------------------------------------------------------------------
# obstacles against closed forms
# ---------------------------------------------------------------------------------------------
def test_half_round_height_and_area():
    r, pos = 0.15, 20.0
    bump = HalfRound(r, pos)
    assert bump.height(pos + r) == pytest.approx(r)
    assert bump.height(pos - 0.01) == 0.0 and bump.height(pos + 2 * r + 0.01) == 0.0
    # x² + w² = r² around the centre: a semicircle
    x = np.linspace(pos, pos + 2 * r, 101)
    np.testing.assert_allclose((x - pos - r) ** 2 + bump.height(x) ** 2, r**2, atol=1e-15)
    assert _integrate(bump, pos - 1, pos + 1, 2_000_001) == pytest.approx(
        math.pi * r**2 / 2, rel=1e-5
    )
    # the semicircle's slope is finite everywhere it is sampled (0 at the edges by convention)
    assert np.all(np.isfinite(bump.slope(np.array([pos, pos + 2 * r, pos + 1e-12]))))


def test_half_round_wheel_envelope_is_the_rigid_wheel_centre_path():
    # A wheel of radius R whose centre is at (x, R + w(x)) touches the bump (circle of radius r
    # about (c, 0)) without penetrating: distance to (c, 0) >= r + R, with equality on contact.
    r, big, pos = 0.15, 0.305, 20.0
    env = HalfRound(r, pos, wheel_radius=big)
    c = pos + r
    x = np.linspace(c - 1.0, c + 1.0, 20001)
    dist = np.hypot(x - c, big + env.height(x))
    assert np.all(dist >= r + big - 1e-12)
    lo, hi = env.support
    contact = (x > lo) & (x < hi)
    np.testing.assert_allclose(dist[contact], r + big, rtol=1e-12)
    assert env.height(c) == pytest.approx(r)
    assert hi - lo == pytest.approx(2 * math.sqrt(r**2 + 2 * r * big))
    assert np.max(np.abs(env.slope(x))) <= math.sqrt(r**2 + 2 * r * big) / big + 1e-9


def test_trapezoid_height_area_and_slopes():
    h, top, ramp, pos = 0.12, 0.5, 0.3, 10.0
    bump = TrapezoidalBump(h, top, ramp, pos)
    assert bump.height(pos + ramp + top / 2) == pytest.approx(h)
    assert _integrate(bump, pos - 1, pos + 3) == pytest.approx(h * (top + ramp), rel=1e-6)
    assert bump.slope(pos + ramp / 2) == pytest.approx(h / ramp)
    assert bump.slope(pos + ramp + top + ramp / 2) == pytest.approx(-h / ramp)
    assert bump.slope(pos + ramp + top / 2) == 0.0
    tri = TrapezoidalBump(h, 0.0, ramp, pos)
    assert _integrate(tri, pos - 1, pos + 2) == pytest.approx(h * ramp, rel=1e-6)


def test_step_ramp_pothole_closed_forms():
    step = Step(0.2, 5.0, rise_length=0.1)
    assert step.height(4.99) == 0.0 and step.height(5.1) == pytest.approx(0.2)
    assert step.height(5.05) == pytest.approx(0.1)  # half way up the half-cosine
    assert np.max(step.slope(np.linspace(4, 6, 20001))) == pytest.approx(
        math.pi * 0.2 / 0.2, rel=1e-6
    )
    sharp = Step(-0.1, 5.0, rise_length=0.0)
    assert sharp.height(5.0) == -0.1 and sharp.height(4.999) == 0.0
    assert np.all(sharp.slope(np.linspace(4, 6, 101)) == 0.0)  # documented: jump not in slope
    assert Step(0.2, 5.0).rise_length == 0.05  # default rise keeps road velocity finite

    ramp = Ramp(0.3, 2.0, 1.0)
    assert ramp.height(2.0) == pytest.approx(0.15) and ramp.height(10.0) == pytest.approx(0.3)
    assert ramp.slope(1.5) == pytest.approx(0.15) and ramp.slope(3.5) == 0.0
    assert ramp.extent is None

    hole = Pothole(0.1, 0.6, 4.0)
    assert hole.height(4.3) == pytest.approx(-0.1)
    assert hole.height(3.9) == 0.0 and hole.height(4.7) == 0.0
    assert _integrate(hole, 3, 6) == pytest.approx(-0.1 * 0.6 / 2, rel=1e-6)


def test_obstacle_argument_errors():
    with pytest.raises(DesignError, match="radius"):
        HalfRound(0.0, 1.0)
    with pytest.raises(DesignError, match="ramp_length"):
        TrapezoidalBump(0.1, 0.2, 0.0, 1.0)
    with pytest.raises(DesignError, match="top_length"):
        TrapezoidalBump(0.1, -0.2, 0.1, 1.0)
    with pytest.raises(DesignError, match="rise_length"):
        Step(0.1, 1.0, -0.01)
    with pytest.raises(DesignError, match="depth"):
        Pothole(-0.1, 0.5, 1.0)
    with pytest.raises(DesignError, match="position"):
        Ramp(0.1, 1.0, math.nan)
    with pytest.raises(DesignError, match="height"):
        SineRoad(-0.1, 8.0)
    with pytest.raises(DesignError, match="wavelength"):
        SineRoad(0.1, "8")


# ---------------------------------------------------------------------------------------------
# sums, scaling, sequences (hypothesis)
# ---------------------------------------------------------------------------------------------
finite = st.floats(-50.0, 50.0, allow_nan=False)
heights = st.floats(0.0, 0.5, allow_nan=False)
waves = st.floats(0.5, 30.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(
    h1=heights,
    a1=waves,
    h2=heights,
    a2=waves,
    k=st.floats(-3, 3),
    xs=st.lists(finite, min_size=1, max_size=20),
)
def test_sum_and_scale_are_linear(h1, a1, h2, a2, k, xs):
    p, q = SineRoad(h1, a1), SineRoad(h2, a2, 1.0)
    bump = TrapezoidalBump(0.1, 0.3, 0.2, 0.0)
    x = np.array(xs)
    total = p + k * q + bump
    assert isinstance(total, SumProfile) and len(total.terms) == 3  # sums flatten
    np.testing.assert_allclose(
        total.height(x), p.height(x) + k * q.height(x) + bump.height(x), atol=1e-14
    )
    np.testing.assert_allclose(
        total.slope(x), p.slope(x) + k * q.slope(x) + bump.slope(x), atol=1e-12
    )
    diff = p - q
    np.testing.assert_allclose(diff.height(x), p.height(x) - q.height(x), atol=1e-14)
    assert isinstance(k * q, Scaled)
    assert sum([p, q]).height(1.0) == pytest.approx(p.height(1.0) + q.height(1.0))


segment_kinds = st.sampled_from(["sine", "iso", "ramp", "step", "flat"])


def _segment(kind, length, seed):
    if kind == "sine":
        return (SineRoad(0.1, 7.3, 0.4), length)
    if kind == "iso":
        return Iso8608Road("D", length, seed=seed)
    if kind == "ramp":
        return (Ramp(0.2, 1.5, 0.5), length)
    if kind == "step":
        return (Step(-0.05, 0.2, 0.3), length)
    return (Flat(), length)


@settings(max_examples=40, deadline=None)
@given(
    kinds=st.lists(segment_kinds, min_size=1, max_size=5),
    lengths=st.lists(st.floats(2.0, 40.0), min_size=5, max_size=5),
    start=st.floats(-20.0, 20.0),
    seed=st.integers(0, 1000),
)
def test_sequence_is_continuous_and_places_segments(kinds, lengths, start, seed):
    segs = [_segment(k, L, seed + i) for i, (k, L) in enumerate(zip(kinds, lengths, strict=False))]
    seq = Sequence(segs, start=start)
    joins = seq.joins
    assert seq.extent == pytest.approx((start, start + sum(lengths[: len(kinds)])))
    # continuity at every join: |h(j+ε) − h(j−ε)| <= 2ε·max|slope| (no jump)
    eps = 1e-7
    inner = joins[1:-1]
    if inner.size:
        jump = np.abs(seq.height(inner + eps) - seq.height(inner - eps))
        smax = np.max(np.abs(seq.slope(np.concatenate([inner - eps, inner + eps]))))
        assert np.all(jump <= 2 * eps * (smax + 1) + 1e-12)
    # inside segment k the shape is the segment's own, shifted: differences of heights agree
    for k, (p, length) in enumerate(seq.segments):
        local0 = p.extent[0] if p.extent is not None else 0.0
        u = np.linspace(0.1, 0.9, 7) * length
        got = seq.height(joins[k] + u)
        want = p.height(local0 + u)
        np.testing.assert_allclose(got - got[0], want - want[0], atol=1e-12)
    with pytest.raises(DesignError, match="range"):
        seq.height(joins[-1] + 1.0)


def test_sequence_errors_and_discontinuous_option():
    with pytest.raises(DesignError, match=r"segments\[0\]"):
        Sequence([SineRoad(0.1, 8.0)])  # infinite profile without a length
    with pytest.raises(DesignError, match=r"segments\[0\]\.length"):
        Sequence([(Iso8608Road("C", 50.0, seed=1), 80.0)])  # longer than the road
    seq = Sequence([(Flat(), 5.0), (Step(0.1, 0.0, 0.0), 5.0)], continuous=False)
    assert seq.height(7.0) == pytest.approx(0.1)
    assert seq.length == 10.0


# ---------------------------------------------------------------------------------------------
# excitation
# ---------------------------------------------------------------------------------------------
def test_sine_excitation_is_the_papers():
    h, a, v = 0.1, 8.0, 12.0
    t = np.linspace(0.0, 3.0, 3001)
    ex = station_excitation(SineRoad(h, a), M113_X, v, t)
    assert isinstance(ex, Excitation)
    assert ex.w.shape == ex.wdot.shape == (t.size, M113_X.size)
    q = 2 * np.pi * v / a
    arg = q * t[:, None] + 2 * np.pi * M113_X[None, :] / a
    np.testing.assert_allclose(ex.w, h / 2 * np.sin(arg), atol=1e-15)
    np.testing.assert_allclose(ex.wdot, h / 2 * q * np.cos(arg), atol=1e-13)
    # wdot is the time derivative of w (central differences, error q³·(h/2)·dt²/6)
    dt = t[1] - t[0]
    fd = (ex.w[2:] - ex.w[:-2]) / (2 * dt)
    assert np.max(np.abs(fd - ex.wdot[1:-1])) <= q**3 * h / 2 * dt**2 / 6 * 1.01


def test_iso_excitation_delays_between_stations():
    # the rear station sees what the front station saw (x_1 − x_5)/V earlier
    road = Iso8608Road("C", 300.0, seed=2)
    v = 10.0
    lag = (M113_X[0] - M113_X[-1]) / v
    t = np.linspace(0.0, 20.0, 2001)
    ex = station_excitation(road, M113_X, v, t, x0=2.0)
    later = station_excitation(road, M113_X, v, t + lag, x0=2.0)
    np.testing.assert_allclose(later.w[:, -1], ex.w[:, 0], atol=1e-14)
    np.testing.assert_allclose(later.wdot[:, -1], ex.wdot[:, 0], atol=1e-12)
    np.testing.assert_allclose(ex.wdot, v * road.slope(2.0 + v * t[:, None] + M113_X), rtol=1e-12)


def test_excitation_checks():
    road = Iso8608Road("C", 100.0, seed=1)
    t = np.linspace(0.0, 5.0, 51)
    with pytest.raises(DesignError, match="road shorter than the drive"):
        station_excitation(road, M113_X, 10.0, t)  # rear station starts at x = −1.36
    with pytest.raises(DesignError, match="road shorter than the drive"):
        station_excitation(road, M113_X, 30.0, t, x0=2.0)  # runs off the end
    ok = station_excitation(road, M113_X, 10.0, t, x0=2.0)
    assert ok.w.shape == (51, 5)
    with pytest.raises(DesignError, match="speed"):
        station_excitation(SineRoad(0.1, 8.0), M113_X, 0.0, t)
    with pytest.raises(DesignError, match="speed"):
        station_excitation(SineRoad(0.1, 8.0), M113_X, -3.0, t)
    with pytest.raises(DesignError, match="t"):
        station_excitation(SineRoad(0.1, 8.0), M113_X, 3.0, [0.0, math.nan])
    # a finite road made infinite with outside="flat" is not checked
    flat_end = Iso8608Road("C", 100.0, seed=1, outside="flat")
    assert station_excitation(flat_end, M113_X, 30.0, t).w.shape == (51, 5)


def test_two_track_excitation():
    left, right = SineRoad(0.1, 8.0), SineRoad(0.05, 4.0)
    t = np.linspace(0, 2, 11)
    ex = station_excitation(TwoTrackRoad.independent(left, right), M113_X, 5.0, t)
    assert isinstance(ex, TwoTrackExcitation)
    pos = 5.0 * t[:, None] + M113_X
    np.testing.assert_allclose(ex.w_left, left.height(pos))
    np.testing.assert_allclose(ex.w_right, right.height(pos))
    np.testing.assert_allclose(ex.wdot_right, 5.0 * right.slope(pos))
    assert ex.right.w.shape == (11, 5)
    same = station_excitation(TwoTrackRoad.same(left), M113_X, 5.0, t)
    np.testing.assert_array_equal(same.w_left, same.w_right)


# ---------------------------------------------------------------------------------------------
# correlated tracks
# ---------------------------------------------------------------------------------------------
def _vm_kappa(rho):
    """κ with I1(κ)/I0(κ) = ρ, solved independently of the module."""
    return optimize.brentq(lambda k: special.i1e(k) / special.i0e(k) - rho, 1e-12, 1e7)


def _corr(pair):
    x = _grid(pair.left)
    a, b = pair.left.height(x), pair.right.height(x)
    return np.mean(a * b) / math.sqrt(np.mean(a * a) * np.mean(b * b))


@pytest.mark.parametrize("rho", [0.0, 0.5, 0.9])
def test_correlated_pair_has_correlation_rho(rho):
    # Model: same lines and amplitudes; right phases θ + δ, δ ~ von Mises with E[cos δ] = ρ.
    # Over a full period the realised coefficient is exactly r = Σ A²cos δ / Σ A², so
    # E r = ρ and sd(r) = sqrt(Var(cos δ)·Σ A⁴)/Σ A², Var(cos δ) = (1 + I2(κ)/I0(κ))/2 − ρ².
    seeds = 12
    rs = []
    for seed in range(seeds):
        pair = TwoTrackRoad.correlated("C", 1200.0, rho, seed=seed)
        n, amp, th_l = pair.left.components()
        n_r, amp_r, th_r = pair.right.components()
        np.testing.assert_array_equal(amp, amp_r)  # identical spectra, line by line
        r = _corr(pair)
        a2 = amp**2
        assert r == pytest.approx(np.sum(a2 * np.cos(th_r - th_l)) / np.sum(a2), abs=1e-9)
        rs.append(r)
        # the left track is the plain ISO road of that seed
        x = np.linspace(0, 1200, 101)
        np.testing.assert_array_equal(
            pair.left.height(x), Iso8608Road("C", 1200.0, seed=seed).height(x)
        )
        assert pair.right.variance() == pair.left.variance()
    kappa = _vm_kappa(rho) if rho > 0 else 0.0
    var_cos = (1 + special.ive(2, kappa) / special.ive(0, kappa)) / 2 - rho**2
    sd = math.sqrt(var_cos * np.sum(a2**2)) / np.sum(a2)
    assert abs(np.mean(rs) - rho) < 4 * sd / math.sqrt(seeds), (np.mean(rs), sd)


def test_correlated_limits_and_frequency_dependent():
    x = np.linspace(0, 500, 2001)
    same = TwoTrackRoad.correlated("C", 500.0, 1.0, seed=1)
    np.testing.assert_allclose(same.left.height(x), same.right.height(x), atol=1e-15)
    mirror = TwoTrackRoad.correlated("C", 500.0, -1.0, seed=1)
    np.testing.assert_allclose(mirror.left.height(x), -mirror.right.height(x), atol=1e-15)
    # frequency-dependent ρ(n): long waves common, short waves independent
    pair = TwoTrackRoad.correlated("C", 2000.0, lambda n: np.where(n < 0.2, 0.95, 0.0), seed=3)
    n, amp, th_l = pair.left.components()
    th_r = pair.right.components()[2]
    c = np.cos(th_r - th_l)
    short = n >= 0.2
    # mean of cos δ over M lines: sd sqrt(Var/M), Var(cos δ) = 1/2 for uniform δ
    assert abs(c[short].mean()) < 4 * math.sqrt(0.5 / short.sum())
    assert c[~short].mean() > 0.85
    with pytest.raises(DesignError, match="correlation"):
        TwoTrackRoad.correlated("C", 500.0, 1.5)


# ---------------------------------------------------------------------------------------------
# measured profiles and CSV
# ---------------------------------------------------------------------------------------------
def test_measured_profile_interpolation_and_range():
    x = np.array([0.0, 1.0, 3.0, 4.0])
    h = np.array([0.0, 0.02, -0.02, 0.0])
    lin = MeasuredProfile(x, h)
    assert lin.height(2.0) == pytest.approx(0.0)
    assert lin.slope(2.0) == pytest.approx(-0.02)
    assert lin.length == 4.0
    with pytest.raises(DesignError, match="range"):
        lin.height(4.5)
    held = MeasuredProfile(x, h, outside="flat")
    assert held.height(-3.0) == 0.0 and held.slope(10.0) == 0.0
    cub = MeasuredProfile(x, h, kind="cubic")
    np.testing.assert_allclose(cub.height(x), h, atol=1e-15)
    with pytest.raises(DesignError, match=r"x\[2\]"):
        MeasuredProfile([0, 1, 1], [0, 0, 0])
    with pytest.raises(DesignError, match="at least 2"):
        MeasuredProfile([0], [0])
    with pytest.raises(DesignError, match="height"):
        MeasuredProfile([0, 1], [0, math.inf])
    with pytest.raises(DesignError, match="kind"):
        MeasuredProfile([0, 1], [0, 1], kind="quadratic")


@pytest.mark.parametrize(
    "header, units, scale",
    [
        ("x_m,height_mm", None, 1e-3),
        ("x [m], height [mm]", None, 1e-3),
        ("x (m); height (m)", None, 1.0),
        ("x\theight", "mm", 1e-3),
        ("", "m", 1.0),
        ("x_m,height_mm", ("m", "mm"), 1e-3),
    ],
)
def test_csv_units(tmp_path, header, units, scale):
    xscale = 1e-3 if units == "mm" else 1.0
    sep = "\t" if "\t" in header else (";" if ";" in header else ",")
    rows = [f"{x}{sep}{h}" for x, h in [(0, 5), (10, 15), (20, -5)]]
    text = "# measured with a profilometer\n" + (header + "\n" if header else "") + "\n".join(rows)
    path = tmp_path / "prof.csv"
    path.write_text(text + "\n")
    p = MeasuredProfile.from_csv(path, units)
    np.testing.assert_allclose(p.x, np.array([0, 10, 20]) * xscale)
    np.testing.assert_allclose(p.h, np.array([5, 15, -5]) * scale)
    assert p.source == str(path)


@pytest.mark.parametrize(
    "text, units, match",
    [
        ("x_m,height_mm\n0,1\n1,abc\n", None, r"line 3, column 2 \(height\) = 'abc'"),
        ("x_m,height_mm\n0,1\n2,1\n1,1\n", None, r"line 4, column 1 \(x\).*strictly increasing"),
        ("x_m,height_mm\n0,1\n1,nan\n", None, r"line 3, column 2.*finite"),
        ("x_m,height_mm\n0,1\n", None, "at least 2"),
        ("x_m,height_mm\n0,1,2\n1,2,3\n", None, r"line 2.*2 columns"),
        ("x_m,height_in\n0,1\n1,2\n", None, r"line 1, column 2 \(header\)"),
        ("0,1\n1,2\n", None, "gives no units"),
        ("x_m,height_mm\n0,1\n1,2\n", "m", "agreeing with the header"),
        ("x_m,height_mm\n0,1\n1,2\n", "inch", "units"),
    ],
)
def test_csv_errors_name_file_line_and_column(tmp_path, text, units, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(DesignError, match=match) as info:
        MeasuredProfile.from_csv(path, units)
    if "line" in match or "at least" in match:
        assert str(path) in str(info.value)


def test_csv_missing_file(tmp_path):
    with pytest.raises(DesignError, match="path"):
        MeasuredProfile.from_csv(tmp_path / "nope.csv", "m")


# ---------------------------------------------------------------------------------------------
# design-file tables
# ---------------------------------------------------------------------------------------------
def test_design_tables_build_the_right_roads(tmp_path):
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "p.csv").write_text("x_m,height_mm\n0,0\n100,10\n")
    section = {
        "sine_pitch": {"type": "sine", "height": 0.1, "wavelength": 8.0, "speed_kmh": [20, 40]},
        "class_c": {"type": "iso8608", "class": "C", "length": 1200.0, "seed": 1},
        "bump": {"type": "half_round", "radius": 0.15, "position": 20.0, "speed_kmh": 10},
        "trap": {
            "type": "trapezoid",
            "height": 0.1,
            "top_length": 0.5,
            "ramp_length": 0.2,
            "position": 5,
        },
        "step": {"type": "step", "height": 0.1, "position": 3.0},
        "ramp": {"type": "ramp", "height": 0.2, "length": 2.0, "position": 3.0},
        "hole": {"type": "pothole", "depth": 0.1, "width": 0.6, "position": 3.0},
        "meas": {"type": "csv", "path": "data/p.csv", "interpolation": "cubic"},
        "seq": {
            "type": "sequence",
            "segments": [
                {"type": "flat", "segment_length": 10.0},
                {"type": "iso8608", "class": "B", "length": 100.0, "seed": 2},
            ],
        },
        "combo": {
            "type": "sum",
            "terms": [
                {"type": "iso8608", "class": "B", "length": 100.0, "seed": 2},
                {"type": "half_round", "radius": 0.1, "position": 50.0},
            ],
        },
        "roll": {
            "type": "iso8608",
            "class": "C",
            "length": 500.0,
            "seed": 3,
            "tracks": "correlated",
            "correlation": 0.6,
        },
        "indep": {
            "type": "iso8608",
            "class": "C",
            "length": 500.0,
            "seed": 3,
            "tracks": "independent",
        },
        "same": {"type": "sine", "height": 0.1, "wavelength": 8.0, "tracks": "same"},
        "one_side": {
            "left": {"type": "half_round", "radius": 0.1, "position": 5.0},
            "right": {"type": "flat"},
            "speed_kmh": [15],
        },
    }
    cases = parse_roads_section(section, "roads", tmp_path)
    assert set(cases) == set(section)
    assert all(isinstance(c, RoadCase) for c in cases.values())
    sp = cases["sine_pitch"]
    assert sp.name == "sine_pitch" and isinstance(sp.road, SineRoad)
    assert sp.speeds == pytest.approx((20 / 3.6, 40 / 3.6))
    assert sp.speeds_kmh == pytest.approx((20, 40))
    assert cases["bump"].speeds == pytest.approx((10 / 3.6,))
    assert cases["class_c"].speeds == ()
    x = np.linspace(0, 1200, 11)
    np.testing.assert_array_equal(
        cases["class_c"].road.height(x), Iso8608Road("C", 1200.0, seed=1).height(x)
    )
    assert cases["meas"].road.height(50.0) == pytest.approx(0.005)
    assert cases["meas"].road.kind == "cubic"
    assert cases["seq"].road.extent == (0.0, 110.0)
    assert isinstance(cases["combo"].road, SumProfile)
    for name in ("roll", "indep", "same", "one_side"):
        assert isinstance(cases[name].road, TwoTrackRoad)
    assert cases["same"].road.left is cases["same"].road.right
    assert (
        cases["one_side"].road.left.height(5.1) > 0
        and cases["one_side"].road.right.height(5.1) == 0
    )
    assert cases["indep"].road.left.height(100.0) != cases["indep"].road.right.height(100.0)
    # sine phase in degrees at the edge
    case = road_from_table(
        {"type": "sine", "height": 0.2, "wavelength": 4.0, "phase_deg": 90}, "roads.s"
    )
    assert case.road.height(0.0) == pytest.approx(0.1)


@pytest.mark.parametrize(
    "table, field",
    [
        ({"type": "iso8608", "class": "Z", "length": 100.0}, "roads.r.class"),
        ({"type": "iso8608", "class": 3, "length": 100.0}, "roads.r.class"),
        ({"type": "iso8608", "length": 100.0}, "roads.r.class"),
        ({"type": "iso8608", "class": "C"}, "roads.r.length"),
        ({"type": "iso8608", "class": "C", "length": "long"}, "roads.r.length"),
        ({"type": "iso8608", "class": "C", "length": 100.0, "seed": True}, "roads.r.seed"),
        ({"type": "iso8608", "class": "C", "length": 100.0, "band": [2, 1]}, "roads.r.band"),
        ({"type": "iso8608", "class": "C", "length": 100.0, "dx": 1.0}, "roads.r.dx"),
        ({"type": "sine", "height": 0.1}, "roads.r.wavelength"),
        ({"type": "sine", "height": 0.1, "wavelength": 8, "amplitude": 1}, "roads.r.amplitude"),
        ({"type": "sine", "height": -0.1, "wavelength": 8}, "roads.r.height"),
        (
            {"type": "sine", "height": 0.1, "wavelength": 8, "speed_kmh": [10, -1]},
            "roads.r.speed_kmh[1]",
        ),
        (
            {"type": "sine", "height": 0.1, "wavelength": 8, "speed_kmh": "fast"},
            "roads.r.speed_kmh",
        ),
        ({"type": "sinus", "height": 0.1, "wavelength": 8}, "roads.r.type"),
        ({"height": 0.1, "wavelength": 8}, "roads.r.type"),
        ({"type": "half_round", "radius": "big", "position": 2}, "roads.r.radius"),
        ({"type": "step", "height": 0.1, "position": 1, "rise_length": -1}, "roads.r.rise_length"),
        ({"type": "csv", "path": "nope.csv"}, "roads.r.path"),
        ({"type": "csv", "path": 3}, "roads.r.path"),
        (
            {"type": "sequence", "segments": [{"type": "flat"}]},
            "roads.r.segments[0].segment_length",
        ),
        (
            {
                "type": "sequence",
                "segments": [
                    {"type": "flat", "segment_length": 1},
                    {"type": "step", "position": 0},
                ],
            },
            "roads.r.segments[1].height",
        ),
        ({"type": "sequence", "segments": "flat"}, "roads.r.segments"),
        (
            {"type": "sum", "terms": [{"type": "ramp", "height": 1, "length": 0, "position": 0}]},
            "roads.r.terms[0].length",
        ),
        ({"type": "sine", "height": 0.1, "wavelength": 8, "tracks": "both"}, "roads.r.tracks"),
        (
            {
                "type": "step",
                "height": 0.1,
                "position": 1,
                "tracks": "correlated",
                "correlation": 0.5,
            },
            "roads.r.tracks",
        ),
        (
            {"type": "iso8608", "class": "C", "length": 100.0, "tracks": "correlated"},
            "roads.r.correlation",
        ),
        (
            {
                "type": "iso8608",
                "class": "C",
                "length": 100.0,
                "tracks": "correlated",
                "correlation": 2.0,
            },
            "roads.r.correlation",
        ),
        (
            {"type": "iso8608", "class": "C", "length": 100.0, "correlation": 0.5},
            "roads.r.correlation",
        ),
        ({"left": {"type": "flat"}}, "roads.r.right"),
        ({"left": {"type": "flat"}, "right": {"type": "bump"}}, "roads.r.right.type"),
        ({"left": {"type": "flat"}, "right": {"type": "flat"}, "tracks": "same"}, "roads.r.tracks"),
        ("sine", "roads.r"),
    ],
)
def test_design_table_errors_name_the_key_path(table, field):
    with pytest.raises(DesignError) as info:
        road_from_table(table, "roads.r")
    assert info.value.field == field, str(info.value)


def test_design_csv_errors_keep_file_and_line(tmp_path):
    (tmp_path / "p.csv").write_text("x_m,height_mm\n0,0\n0,1\n")
    with pytest.raises(DesignError, match=r"p\.csv: line 3, column 1"):
        road_from_table({"type": "csv", "path": "p.csv"}, "roads.m", base_dir=tmp_path)
    (tmp_path / "q.csv").write_text("0,0\n1,1\n")
    with pytest.raises(DesignError) as info:
        road_from_table({"type": "csv", "path": "q.csv"}, "roads.m", base_dir=tmp_path)
    assert info.value.field == "roads.m.units"
