"""Wheel envelope against closed forms and a brute-force maximum; the OpenCRG reader against
the terrain files' own headers and an ASCII round trip."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tracksusp.errors import DesignError
from tracksusp.road import HalfRound, Iso8608Road, Step
from tracksusp.road.crg import CrgRoad, read_crg
from tracksusp.road.envelope import envelope_heights, wheel_envelope

TERRAIN = Path(__file__).resolve().parents[2] / "shared" / "terrain"
needs_terrain = pytest.mark.skipif(not TERRAIN.is_dir(), reason="../shared/terrain not present")
R_WHEEL = 0.305


def _brute_force(profile, radius, x, n=4001):
    """max over ξ in [x − r, x + r] of h(ξ) + √(r² − (ξ − x)²) − r, on a fine ξ grid."""
    out = np.empty_like(x)
    d = np.linspace(-radius, radius, n)
    cap = np.sqrt(np.clip(radius**2 - d**2, 0.0, None)) - radius
    for i, xi in enumerate(x):
        out[i] = np.max(profile.height(xi + d) + cap)
    return out


def test_envelope_of_a_half_round_is_the_wheel_centre_path():
    """Closed form: a wheel of radius R over a half-round of radius r rides on the circle of
    radius r + R about its centre (HalfRound(wheel_radius=R)). Tolerance: the grid misses the
    contact between points by at most ≈ dx²/(8·ρ_min) with ρ_min = the half-round's radius."""
    bump = HalfRound(0.1, 5.0)
    exact = HalfRound(0.1, 5.0, wheel_radius=R_WHEEL)
    dx = 0.002
    env = wheel_envelope(bump, R_WHEEL, (0.0, 10.0), dx=dx)
    x = np.linspace(0.5, 9.5, 3001)
    tol = dx**2 / (8 * 0.1) + 1e-12
    # the envelope is linear between its grid points: add the chord error of the path
    tol += dx**2 / 8 * (1 / (0.1 + R_WHEEL)) * 2
    assert np.max(np.abs(env.height(x) - exact.height(x))) < 4 * tol


def test_envelope_of_a_step_is_the_circle_over_its_edge():
    """A step of height H at x = 0: the wheel climbs on its edge, z = H + √(r² − x²) − r
    for −√(2rH − H²) ≤ x ≤ 0, 0 before, H after."""
    H = 0.1
    step = Step(H, 0.0, rise_length=0.0)
    dx = 0.001
    env = wheel_envelope(step, R_WHEEL, (-2.0, 2.0), dx=dx)
    x = np.linspace(-1.0, 1.0, 2001)
    reach = math.sqrt(2 * R_WHEEL * H - H * H)
    exact = np.where(
        x >= 0,
        H,
        np.where(x < -reach, 0.0, H + np.sqrt(np.clip(R_WHEEL**2 - x**2, 0, None)) - R_WHEEL),
    )
    # near the corner the circle's slope is reach/(r − H): error ≤ slope·dx
    assert np.max(np.abs(env.height(x) - exact)) < (reach / (R_WHEEL - H)) * dx + 1e-9


def test_envelope_equals_a_brute_force_maximum_on_a_rough_road():
    road = Iso8608Road("E", 60.0, seed=4)
    env = wheel_envelope(road, R_WHEEL, (5.0, 55.0), dx=0.005)
    x = np.linspace(10.0, 50.0, 400)
    ref = _brute_force(road, R_WHEEL, x)
    # grid miss ≤ curvature·dx²/8 plus the linear chord between envelope points
    kappa = 1 / R_WHEEL + np.max(np.abs(np.gradient(road.slope(np.linspace(5, 55, 50001)), 0.001)))
    tol = 2 * kappa * 0.005**2 / 8 + 1e-7
    assert np.max(np.abs(env.height(x) - ref)) < tol
    assert np.all(env.height(x) >= road.height(x) - tol), "the wheel never sinks into the road"


@settings(max_examples=30, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    r1=st.floats(0.05, 0.3),
    extra=st.floats(0.0, 0.3),
    shift=st.floats(-1.0, 1.0),
)
def test_envelope_properties(seed, r1, extra, shift):
    """Never below the profile, monotone in the radius (d/dr[√(r² − d²) − r] ≥ 0), and
    adding a constant height shifts it by that constant."""
    h = np.random.default_rng(seed).normal(scale=0.05, size=400)
    dx = 0.01
    e1 = envelope_heights(h, dx, r1)
    e2 = envelope_heights(h, dx, r1 + extra)
    assert np.all(e1 >= h) and np.all(e2 >= e1 - 1e-15)
    np.testing.assert_allclose(envelope_heights(h + shift, dx, r1), e1 + shift, atol=1e-12)
    np.testing.assert_array_equal(envelope_heights(h, dx, 0.0), h)


def test_a_wheel_fills_a_short_wavelength():
    """A 0.1 m wavelength under a 0.305 m wheel: the envelope is almost flat at the crests."""
    x = np.arange(0, 20, 0.001)
    h = 0.02 * np.sin(2 * np.pi * x / 0.1)
    env = envelope_heights(h, 0.001, R_WHEEL)
    inner = slice(1000, -1000)
    # the wheel bridges crest to crest: sag = r − √(r² − (λ/2)²) below the crest height
    sag = R_WHEEL - math.sqrt(R_WHEEL**2 - 0.05**2)
    assert env[inner].min() > 0.02 - sag - 1e-5
    assert env[inner].max() <= 0.02 + 1e-12


def test_envelope_refuses_bad_input():
    with pytest.raises(DesignError, match="dx"):
        envelope_heights(np.zeros(5), 0.0, 0.3)
    with pytest.raises(DesignError, match="radius"):
        envelope_heights(np.zeros(5), 0.01, -1.0)
    with pytest.raises(DesignError, match="height"):
        envelope_heights(np.array([0.0, np.nan]), 0.01, 0.3)
    with pytest.raises(DesignError, match="extent"):
        wheel_envelope(Iso8608Road("C", 100.0, seed=1) + Step(0.0, 0.0), 0.3, (5.0, 1.0))


# ---------------------------------------------------------------------------------------------
# OpenCRG
# ---------------------------------------------------------------------------------------------
@needs_terrain
@pytest.mark.parametrize(
    ("name", "header_rms_in", "tol"),
    [("1in", 0.96944, 0.015), ("2in", 1.7441, 0.003), ("4in", 3.3005, 0.003)],
)
def test_rms_courses_reproduce_their_header_roughness(name, header_rms_in, tol):
    """The header's detrended RMS over the undulated 304.8 m from u = 100 m (the 1 in file's
    own data give 0.957 in: 1.3 % below its header, as the terrain README notes)."""
    d = read_crg(TERRAIN / f"detrended_rms_course_{name}.crg")
    assert d.u[0] == 0.0 and d.u[-1] == pytest.approx(504.75) and d.u[1] == pytest.approx(0.05)
    assert d.z.shape == (10096, 3)
    np.testing.assert_array_equal(d.z[:, 0], d.z[:, 2])  # identical long sections
    z = d.section("centre")
    sel = (d.u >= 100.0) & (d.u <= 404.8)
    rms_in = np.std(z[sel]) / 0.0254
    assert rms_in == pytest.approx(header_rms_in, rel=tol)
    assert f"Detrended RMS = {header_rms_in}" in " ".join(d.comments)


@needs_terrain
@pytest.mark.parametrize("inches", [2, 4, 8, 12, 16, 20])
def test_half_rounds_have_the_height_and_shape_of_their_name(inches):
    road = CrgRoad(TERRAIN / f"halfround_{inches}in.crg")
    H = inches * 0.0254
    assert road.extent == (0.0, 100.0) and road.grid_spacing == pytest.approx(0.01)
    assert road.h.max() == pytest.approx(H, abs=0.002 * H + 1e-4)
    bump = road.x[road.h > 0]
    # a half-round of radius H: width 2H (to a grid step each side), area πH²/2
    assert bump.max() - bump.min() == pytest.approx(2 * H, abs=0.021)
    area = np.trapezoid(road.h, road.x)
    assert area == pytest.approx(math.pi * H * H / 2, rel=0.03 + 0.01 / H * 0.01)


def _write_ascii_copy(src: Path, dst: Path) -> None:
    raw = src.read_bytes()
    data = read_crg(src)
    head_end = raw.index(b"\n$$$$")
    head = raw[:head_end].decode("latin-1").replace("#:KRBI", "#:LDFI")
    lines = "\n".join(" ".join(f"{v:.9e}" for v in row) for row in data.z)
    dst.write_text(head + "\n" + "$" * 60 + "\n" + lines + "\n", encoding="latin-1")


@needs_terrain
def test_ascii_crg_reads_like_the_binary_one(tmp_path):
    src = TERRAIN / "halfround_8in.crg"
    dst = tmp_path / "hr8_ascii.crg"
    _write_ascii_copy(src, dst)
    a, b = read_crg(src), read_crg(dst)
    np.testing.assert_array_equal(a.u, b.u)
    np.testing.assert_allclose(b.z, a.z, rtol=1e-8, atol=0)


@needs_terrain
def test_broken_crg_files_are_refused(tmp_path):
    src = (TERRAIN / "halfround_2in.crg").read_bytes()
    cut = tmp_path / "cut.crg"
    cut.write_bytes(src[: len(src) // 2])
    with pytest.raises(DesignError, match="values"):
        read_crg(cut)
    nohead = tmp_path / "nohead.crg"
    nohead.write_bytes(b"hello\n" * 10)
    with pytest.raises(DesignError, match="crg"):
        read_crg(nohead)
    curved = tmp_path / "curved.crg"
    curved.write_bytes(
        src.replace(b"reference_line_end_phi    =   0.0", b"reference_line_end_phi    =   0.1")
    )
    with pytest.raises(DesignError, match="straight"):
        read_crg(curved)
    with pytest.raises(DesignError, match="existing"):
        read_crg(tmp_path / "missing.crg")


def test_simulate_envelope_runs_on_the_wheel_envelope():
    """``simulate(..., envelope=True)`` drives every station on the wheel envelope of the
    road, computed once over the stretch the stations cover: the same run on the
    precomputed envelope profile is identical; on a road with dips narrower than the wheel
    (class E up to 20 cycles/m) the envelope run differs from the profile run, and the stations never
    see a road below the profile (the envelope is an upper bound)."""
    import tracksusp

    v = tracksusp.m113()
    road = Iso8608Road("E", length=120.0, seed=3, band=(0.011, 20.0))
    V, T = 5.0, 10.0
    x = np.asarray(v.x)
    x0 = -float(np.min(x))  # the default start: the rear station on x = 0
    env = wheel_envelope(road, v.wheel_radius, (x0 + np.min(x), x0 + np.max(x) + V * T))
    a = tracksusp.simulate(v, road, V, T, envelope=True)
    b = tracksusp.simulate(v, env, V, T, start=x0)
    c = tracksusp.simulate(v, road, V, T)
    np.testing.assert_array_equal(a["pitch"], b["pitch"])
    # between its grid points the envelope is linear: below a profile of curvature κ by at
    # most κ·dx²/8 (and the grid maximum misses the same again)
    dx = road.grid_spacing
    xg = np.arange(0.0, 60.0, dx)
    kappa = np.max(np.abs(np.diff(road.height(xg), 2))) / dx**2
    assert np.all(a.stack("w") >= c.stack("w") - kappa * dx**2 / 4)
    assert np.max(np.abs(a["pitch"] - c["pitch"])) > 1e-3 * np.max(np.abs(c["pitch"]))
    assert a.meta["envelope"] and a.meta["wheel_radius"] == v.wheel_radius
