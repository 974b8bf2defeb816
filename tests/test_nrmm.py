"""The NRMM ride and shock tests: the metrics against independent computations and limits."""

from __future__ import annotations

import math
import re
import shutil

import numpy as np
import pytest
from scipy import signal

from tracksusp.design import load_design
from tracksusp.errors import DesignError
from tracksusp.road.envelope import wheel_envelope
from tracksusp.road.measured import MeasuredProfile
from tracksusp.sim import simulate
from tracksusp.study import nrmm as N

INCH = 0.0254


@pytest.fixture(scope="module")
def courses():
    return {c.name: c for c in N.terrain_courses(N.default_terrain_folder())}


@pytest.fixture(scope="module")
def m113():
    return load_design("m113").vehicle


def test_packaged_terrain_has_every_course(courses):
    assert sorted(c for c in courses if "rms" in c) == [
        f"detrended_rms_course_{k}in" for k in (1, 2, 4)
    ]
    heights = sorted(c.size for c in courses.values() if c.kind == "shock")
    # half-round height (= radius) H in the file name, in inches
    np.testing.assert_allclose(np.array(heights) / INCH, [2, 4, 8, 12, 16, 20], rtol=1e-3)


def test_ride_course_rms_matches_its_header(courses):
    """The std of the centre section over u = 100..404.8 m reproduces the header's detrended
    RMS. The header was computed by KRC/Chrono on the raw data before resampling to 0.05 m:
    the files' own values (README: 0.957, 1.741, 3.303 in) are within 1.3 % of it."""
    for c in courses.values():
        if c.kind != "ride":
            continue
        text = " ".join(c.road.data.comments)
        header_in = float(re.search(r"Detrended RMS = ([0-9.]+) in", text).group(1))
        start = float(re.search(r"starts at = ([0-9.]+) m", text).group(1))
        length = float(re.search(r"surface = ([0-9.]+) m", text).group(1))
        assert c.section == pytest.approx((start, start + length))
        assert c.size / INCH == pytest.approx(header_in, rel=0.015)


def _window_power_lsim(vehicle, road, speed, dt):
    """Absorbed power by the definition, computed independently: drive from LEAD_IN before
    the section until the driver leaves it, filter the driver's vertical acceleration (ft/s²)
    through the WES transfer function 14.5 s (s + 44) / ((s + 63)(s² + 24 s + 750)) with
    scipy.signal.lsim (exact for a linearly interpolated input), mean square while the driver
    is over the section."""
    u0, u1 = N.RIDE_SECTION
    start = u0 - N.LEAD_IN - float(vehicle.x.max())
    duration = math.ceil((u1 - start - vehicle.driver.x) / speed / dt) * dt
    traj = simulate(vehicle, road, speed, duration, model="nonlinear", wheels="rigid",
                    dt=dt, start=start)  # fmt: skip
    a = np.asarray(traj["acc_driver"], dtype=float)
    t = np.asarray(traj.t, dtype=float)
    num = np.polymul([14.5, 0.0], [1.0, 44.0])
    den = np.polymul([1.0, 63.0], [1.0, 24.0, 750.0])
    _, y, _ = signal.lsim((num, den), (a - a[0]) / 0.3048, t - t[0])
    t_in = (u0 - start - vehicle.driver.x) / speed
    sel = t - t[0] >= t_in - 1e-9
    return float(np.mean(y[sel] ** 2))


def test_ride_course_power_equals_an_independent_filter(m113, courses):
    """ride_course_power (Tustin sections pre-warped, 1 kHz) against lsim of the continuous
    filter on the same trajectory window. The two discretisations differ by the Tustin
    frequency warping, (ωT)²/12 relative in |H|² at the worst for content at ω: the rigid-wheel
    drive carries its power below ~10 Hz, (2π·10·1e-3)²/12 = 0.33 %; 1 % allows for content
    up to 17 Hz."""
    c = courses["detrended_rms_course_2in"]
    speed, dt = 20 / 3.6, 1e-3
    road = wheel_envelope(c.road, m113.wheel_radius, c.road.extent)
    p = N.ride_course_power(m113, c, speed, wheels="rigid", track=False, dt=dt)
    q = _window_power_lsim(m113, road, speed, dt)
    assert p > 0.1  # a real signal on this course
    assert p == pytest.approx(q, rel=0.01)


def test_flat_course_gives_zero_power(m113, courses):
    """On a flat course the vehicle stays at its static equilibrium: no acceleration, no power
    (unsprung wheels and the envelope too)."""
    c = courses["detrended_rms_course_1in"]
    x = np.linspace(0.0, 505.0, 1011)
    flat = N.NrmmCourse("flat", "ride", c.path, 0.0, N.RIDE_SECTION,
                        MeasuredProfile(x, np.zeros_like(x), outside="flat"))  # fmt: skip
    for wheels in ("rigid", "unsprung"):
        p = N.ride_course_power(m113, flat, 30 / 3.6, wheels=wheels, envelope=False)
        assert p < 1e-12


def test_shock_peak_vanishes_at_very_low_speed(m113, courses):
    """Rigid wheels creeping over a half-round: the hull follows the road quasi-statically, so
    the spring-driven dynamic acceleration vanishes (∝ v², the path curvature times v²); what
    remains is the damper's force step c·v·Δslope where the wheel envelope meets the obstacle
    (a kink of slope √((r + H)² − r²)/r), linear in v. So the peak → 0 ∝ v: the 2.5 g limit is
    far away and halving the speed halves the peak (to 10 %)."""
    c = courses["halfround_4in"]
    slow = N.obstacle_shock(m113, c, 0.125 / 3.6, wheels="rigid", track=False)
    slower = N.obstacle_shock(m113, c, 0.0625 / 3.6, wheels="rigid", track=False)
    assert slow < 0.01 * N.SHOCK_LIMIT_G
    assert slow / slower == pytest.approx(2.0, rel=0.1)


def test_shock_peak_grows_with_obstacle_height(m113, courses):
    peaks = [
        N.obstacle_shock(m113, courses[f"halfround_{h}in"], 10 / 3.6, wheels="rigid")
        for h in (2, 4, 8, 12)
    ]
    assert all(b > a for a, b in zip(peaks, peaks[1:], strict=False))


@pytest.fixture(scope="module")
def two_halfrounds(tmp_path_factory):
    folder = tmp_path_factory.mktemp("terrain")
    for h in (2, 20):
        shutil.copy(N.default_terrain_folder() / f"halfround_{h}in.crg", folder)
    return folder


def test_speed_range_edge_statuses(m113, two_halfrounds):
    """Searched over 40-100 km/h: the 20 in half-round is above 2.5 g already at 40 km/h
    (exceeded, speed null, value the peak at 40 km/h); the 2 in one stays below it up to
    100 km/h (not reached, value the largest peak on the grid, below 2.5 g)."""
    r = N.nrmm(m113, two_halfrounds, speed_range_kmh=(40.0, 100.0), tol_kmh=1.0,
               wheels="rigid", executor="serial")  # fmt: skip
    assert r.ride.empty
    row = r.shock.set_index("course")
    hi = row.loc["halfround_20in"]
    assert hi.status == "exceeded" and math.isnan(hi.speed_kmh)
    c20 = N.terrain_courses(two_halfrounds)[1]
    assert hi.peak_g == pytest.approx(N.obstacle_shock(m113, c20, 40 / 3.6, wheels="rigid"))
    assert hi.peak_g >= N.SHOCK_LIMIT_G
    lo = row.loc["halfround_2in"]
    assert lo.status == "not_reached" and math.isnan(lo.speed_kmh) and lo.peak_g < 2.5
    assert (lo.speed_min_kmh, lo.speed_max_kmh) == pytest.approx((40.0, 100.0))
    d = r.to_dict()
    assert d["speed_range_kmh"] == pytest.approx([40.0, 100.0])
    assert all(s["speed_kmh"] is None for s in d["shock"])


def test_every_schedule_gives_the_plain_scans_answers(m113, two_halfrounds):
    """Drives spread over a pool (as they are needed, or the whole grid first) are the same
    first_crossing: identical statuses and speeds as one plain serial scan per course, and
    the "drives" schedule runs exactly the plain scan's drives."""
    cs = N.terrain_courses(two_halfrounds)
    opts = {"wheels": "rigid", "envelope": True, "track": False}
    rng = (0.5 / 3.6, 60 / 3.6)
    b = N.nrmm_searches(m113, cs, rng, 0.5 / 3.6, 6, opts, executor="serial", schedule="courses")
    a = N.nrmm_searches(m113, cs, rng, 0.5 / 3.6, 6, opts, executor="serial", schedule="grid")
    d = N.nrmm_searches(m113, cs, rng, 0.5 / 3.6, 6, opts, executor="process", workers=2)
    for x in (a, d):
        assert [r.status for r in x] == [r.status for r in b]
        assert [r.speed for r in x] == [r.speed for r in b]
    assert [r.evaluations for r in d] == [r.evaluations for r in b]
    found = [x for x in a if x.status == "found"]
    assert found  # the 20 in half-round reaches 2.5 g in 0.5-60 km/h
    c20 = cs[1]
    # the limit is met at the speed found: the peak there is 2.5 g (Brent's tolerance: the
    # bracket of 0.5 km/h around it straddles the limit)
    v = found[0].speed
    below = N.obstacle_shock(m113, c20, v - 0.5 / 3.6, wheels="rigid", track=False)
    above = N.obstacle_shock(m113, c20, v + 0.5 / 3.6, wheels="rigid", track=False)
    assert min(below, above) <= N.SHOCK_LIMIT_G <= max(below, above)


def test_missing_terrain_folder_is_a_design_error(tmp_path):
    with pytest.raises(DesignError, match="terrain"):
        N.terrain_courses(tmp_path / "nowhere")
    with pytest.raises(DesignError, match="terrain"):
        N.terrain_courses(tmp_path)  # exists, no course files
