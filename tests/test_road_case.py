"""The one road case, the one --road grammar, the one PSD law, the one corner excitation.

Issue 10: ``RoadCase`` (road/case.py) replaces the design's RoadCase, the sweep's SweepRoad and the
comparison's RoadSpec; ``parse_road`` (road/spec.py) is the grammar of every ``--road``; the
drive-duration rule is :meth:`RoadCase.duration` with a :class:`DriveRule`.
"""

from __future__ import annotations

import inspect
import math
import pathlib
import re
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest

import tracksusp.road as R
from tracksusp.cli import main
from tracksusp.design import m113, m113_design
from tracksusp.errors import DesignError
from tracksusp.geometry import hull_geometry
from tracksusp.road import RoadCase, parse_road

SRC = pathlib.Path(R.__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def vehicle():
    return m113()


# ---------------------------------------------------------------------------------------------
# kinds
# ---------------------------------------------------------------------------------------------
def test_every_profile_class_declares_its_kind():
    expect = {
        R.Flat: "flat",
        R.SineRoad: "sine",
        R.Iso8608Road: "random",
        R.MeasuredProfile: "measured",
        R.CrgRoad: "measured",
        R.HalfRound: "obstacle",
        R.TrapezoidalBump: "obstacle",
        R.Step: "obstacle",
        R.Ramp: "obstacle",
        R.Pothole: "obstacle",
        R.SumProfile: "composite",
        R.Sequence: "composite",
    }
    for cls, kind in expect.items():
        assert cls.road_kind == kind, cls
        assert kind in R.ROAD_KINDS
    # every concrete Profile subclass of the package is listed
    subclasses = {c for c in _all_subclasses(R.Profile) if c.__module__.startswith("tracksusp.")}
    assert subclasses - {R.Scaled} == set(expect)


def _all_subclasses(cls):
    out = set()
    for c in cls.__subclasses__():
        out |= {c} | _all_subclasses(c)
    return out


def test_composites_take_their_parts_kind():
    sine = R.SineRoad(0.1, 8.0)
    assert (0.5 * sine).road_kind == "sine"
    assert (2.0 * R.HalfRound(0.1, 5.0)).road_kind == "obstacle"
    assert RoadCase("s", 0.5 * sine).kind == "sine"
    iso = R.Iso8608Road("C", 100.0, seed=1)
    assert R.TwoTrackRoad.same(iso).road_kind == "random"
    assert R.TwoTrackRoad.independent(iso, R.Flat()).road_kind == "composite"
    assert RoadCase("sum", iso + R.HalfRound(0.1, 5.0)).kind == "composite"


def test_new_profile_class_without_kind_is_refused_loudly():
    @dataclass(frozen=True)
    class Washboard(R.Profile):
        def _hs(self, x, want_h, want_s):
            return np.zeros_like(x), np.zeros_like(x)

    road = Washboard()
    assert road.height(1.0) == 0.0  # still a profile: it simulates
    with pytest.raises(DesignError, match="road_kind"):
        RoadCase("wb", road)
    with pytest.raises(DesignError, match="road_kind"):
        R.road_kind(road)

    @dataclass(frozen=True)
    class Bumpy(R.Profile):
        road_kind: ClassVar[str] = "obstacle"
        position: float = 3.0

        def _hs(self, x, want_h, want_s):
            return np.zeros_like(x), np.zeros_like(x)

    case = RoadCase("bumpy", Bumpy())
    assert case.kind == "obstacle" and case.end == 4.0 and case.obstacle_start == 3.0

    @dataclass(frozen=True)
    class Odd(R.Profile):
        road_kind: ClassVar[str] = "wiggly"

        def _hs(self, x, want_h, want_s):
            return np.zeros_like(x), np.zeros_like(x)

    with pytest.raises(DesignError, match="one of sine"):
        RoadCase("odd", Odd())


def test_road_case_fields_and_validation():
    bump = R.HalfRound(0.15, 10.0, wheel_radius=0.305)
    case = RoadCase("bump", bump, (10 / 3.6, 20 / 3.6), "a bump")
    assert case.kind == "obstacle" and case.end == pytest.approx(bump.support[1])
    assert case.obstacle_start == 10.0 and case.extent is None
    assert case.speeds_kmh == pytest.approx((10.0, 20.0))
    assert RoadCase("c", R.Iso8608Road("C", 50.0, seed=1)).extent == (0.0, 50.0)
    assert RoadCase("s", R.Step(0.1, 4.0)).end == 5.0  # steps: 1 m past the position
    assert RoadCase("f", R.Flat()).end == math.inf
    # kind and end can be overridden (what the comparison's RoadSpec allowed)
    assert RoadCase("x", R.Flat(), kind="obstacle", end=12.0).end == 12.0
    for bad in ((0.0,), (-1.0,), (math.nan,)):
        with pytest.raises(DesignError, match="speeds"):
            RoadCase("x", R.Flat(), bad)
    with pytest.raises(DesignError, match="kind"):
        RoadCase("x", R.Flat(), kind="bumpy")
    with pytest.raises(DesignError, match="road"):
        RoadCase("x", "not a road")
    with pytest.raises(DesignError, match="a sine road"):
        _ = case.wavelength
    # repr unchanged from the old design RoadCase (a design's repr is part of a sweep's hash)
    assert repr(case).startswith("RoadCase(name='bump', road=HalfRound(") and "kind" not in repr(
        case
    )


def test_design_tables_build_road_cases(vehicle):
    roads = m113_design().roads
    assert {n: c.kind for n, c in roads.items()} == {
        "sine_8m": "sine",
        "class_c": "random",
        "class_d": "random",
        "bump": "obstacle",
    }
    assert all(type(c) is RoadCase for c in roads.values())
    from tracksusp.road.tables import RoadCase as Old

    assert Old is RoadCase
    cases = R.parse_roads_section(
        {
            "two": {"type": "iso8608", "class": "C", "length": 100.0, "tracks": "correlated"}
            | {"correlation": 0.5, "seed": 3},
            "ind": {"tracks": "independent", "left": {"type": "flat"}, "right": {"type": "flat"}},
            "one": {"type": "flat"},
        }
    )
    assert (cases["two"].tracks, cases["two"].correlation) == ("correlated", 0.5)
    assert (cases["ind"].tracks, cases["ind"].correlation) == ("independent", None)
    assert (cases["one"].tracks, cases["one"].correlation) == (None, None)


# ---------------------------------------------------------------------------------------------
# the drive rule equals what each old caller computed
# ---------------------------------------------------------------------------------------------
def _old_compare_kind(road):  # active/compare.py _kind, verbatim
    name = type(road).__name__
    if name == "SineRoad":
        return "sine"
    if name in ("Iso8608Road", "MeasuredProfile", "TwoTrackRoad"):
        return "random"
    return "obstacle"


def _old_compare_end(road):  # active/compare.py _end, verbatim
    sup = getattr(road, "support", None)
    if sup is not None:
        return float(sup[1])
    pos = getattr(road, "position", None)
    return float(pos) + 1.0 if pos is not None else math.inf


def _old_compare_duration(road, speed, quick, vehicle):  # active/compare.py _duration
    kind, end = _old_compare_kind(road), _old_compare_end(road)
    if kind == "obstacle" and math.isfinite(end):
        span = end + float(np.max(vehicle.x) - np.min(vehicle.x))
        return float(np.ceil((span / speed + (3.0 if quick else 5.0)) / 0.02) * 0.02)
    return 8.0 if quick else 25.0


def _old_compare_settle(road, duration):  # active/compare.py _settle and its cap
    kind = _old_compare_kind(road)
    return min(4.0 if kind == "sine" else 0.0 if kind == "obstacle" else 2.0, 0.5 * duration)


def _old_report_duration(road, speed, quick):  # report_sections.py _case_duration
    position = getattr(road, "position", None)
    if position is not None:
        return float(min(30.0, (position + 15.0) / speed))
    return 10.0 if quick else 40.0


def _old_drive_length(vehicle, speed, duration):  # study/cases.py drive_length
    x = vehicle.x
    x0 = float(-x.min()) + 1.0
    return x0, x0 + speed * duration + float(x.max()) + 1.0


ROADS = [
    R.SineRoad(0.1, 8.0),
    R.Iso8608Road("C", 300.0, seed=1),
    R.HalfRound(0.15, 10.0, wheel_radius=0.305),
    R.HalfRound(0.1, 3.0),
    R.TrapezoidalBump(0.1, 1.0, 0.5, 7.0),
    R.Step(0.1, 5.0),
    R.Ramp(0.1, 2.0, 5.0),
    R.Pothole(0.05, 0.6, 8.0),
    R.MeasuredProfile([0.0, 50.0, 100.0], [0.0, 0.01, 0.0]),
]


@pytest.mark.parametrize("road", ROADS, ids=lambda r: type(r).__name__)
@pytest.mark.parametrize("quick", [False, True])
def test_duration_rule_equals_the_old_callers(vehicle, road, quick):
    case = RoadCase("r", road)
    length = float(np.max(vehicle.x) - np.min(vehicle.x))
    for v in (1.0, 10 / 3.6, 20 / 3.6, 13.7):
        t = case.duration(v, length, quick)
        assert t == _old_compare_duration(road, v, quick, vehicle)
        assert case.settle(t) == _old_compare_settle(road, t)
        t = case.duration(v, length, quick, rule=R.REPORT_DRIVE)
        assert t == _old_report_duration(road, v, quick)
        assert case.settle(t, R.REPORT_DRIVE) == min(2.0, 0.2 * t)
        for dur in (5.0, 30.0, 60.0):
            assert case.drive_length(vehicle.x, v, dur) == _old_drive_length(vehicle, v, dur)


def test_study_drive_length_is_the_road_one(vehicle):
    from tracksusp.study.cases import drive_length

    assert drive_length(vehicle, 7.0, 30.0) == _old_drive_length(vehicle, 7.0, 30.0)
    assert "_road.drive_length" in inspect.getsource(drive_length)


def test_realise_equals_the_old_build_profile():
    case = RoadCase.iso8608("c", "C")
    road = case.realise(length=250.0, seed=7)
    ref = R.Iso8608Road("C", 250.0, seed=7)
    x = np.linspace(0.0, 250.0, 1001)
    np.testing.assert_array_equal(road.height(x), ref.height(x))
    gd = RoadCase.iso8608("g", gd_n0=3e-4, band=(0.02, 2.0), waviness=2.5)
    ref = R.Iso8608Road(None, 90.0, seed=2, gd_n0=3e-4, band=(0.02, 2.0), waviness=2.5)
    np.testing.assert_array_equal(
        gd.realise(length=90.0, seed=2).height(x[:300]), ref.height(x[:300])
    )
    sine = RoadCase.sine("s", 0.1, 8.0)
    assert sine.realise(length=1.0, seed=0) is sine.road


# ---------------------------------------------------------------------------------------------
# one PSD law
# ---------------------------------------------------------------------------------------------
def test_psd_law_has_one_implementation():
    n = np.geomspace(0.005, 5.0, 200)
    case = RoadCase.iso8608("c", "C")
    np.testing.assert_array_equal(case.psd(n), R.iso8608_psd(n, 256e-6, 2.0, R.ISO8608_BAND))
    assert case.psd is not None and "self.road.psd" in inspect.getsource(RoadCase.psd)
    from tracksusp.study import roads as study_roads

    assert study_roads.SweepRoad is RoadCase
    # the law G_d(n0)·(n/n0)^-w is written once in road/ and study/
    law = re.compile(r"/\s*(ISO8608_N0|_road\.ISO8608_N0|n0)\)\s*\*\*\s*\(?-")
    hits = [
        p.relative_to(SRC).as_posix()
        for folder in ("road", "study")
        for p in (SRC / folder).glob("*.py")
        if law.search(p.read_text())
    ]
    assert hits == ["road/iso8608.py"]


def test_uniform_cubic_uses_the_one_hermite():
    from tracksusp.road import iso8608

    src = inspect.getsource(iso8608._UniformCubic.__init__)
    assert "hermite_coefficients" in src
    # same numbers as the formulas it replaced
    rng = np.random.default_rng(3)
    y, s = rng.normal(size=50), rng.normal(size=50)
    cub = iso8608._UniformCubic(0.05, y, s)
    p0, p1, m0, m1 = y, np.roll(y, -1), s * 0.05, np.roll(s, -1) * 0.05
    np.testing.assert_array_equal(cub.c[2], 3.0 * (p1 - p0) - 2.0 * m0 - m1)
    np.testing.assert_array_equal(cub.c[3], 2.0 * (p0 - p1) + m0 + m1)


# ---------------------------------------------------------------------------------------------
# the --road grammar
# ---------------------------------------------------------------------------------------------
def test_grammar_accepted_forms(vehicle, tmp_path):
    roads = m113_design().roads
    c = parse_road("class_c", design_roads=roads)
    assert c is roads["class_c"]
    c = parse_road("class_c", design_roads=roads, speed=5.0)
    assert c.speeds == (5.0,) and c.road is roads["class_c"].road
    for spec in ("iso:C", "C", "c", "iso:c"):
        case = parse_road(spec)
        assert case.kind == "random" and case.road_class == "C" and case.name == spec
    case = parse_road("iso:D,seed=4,length=300")
    assert (case.road.road_class, case.road.seed, case.road.length) == ("D", 4, 300.0)
    case = parse_road("iso:B", speed=10.0, duration=20.0, vehicle=vehicle)
    assert case.road.length == math.ceil(10.0 * 20.0 + float(np.ptp(vehicle.x)) + 10.0)
    assert case.road.seed == 1 and case.speeds == (10.0,)
    case = parse_road("sine:h=0.1,a=8")
    assert (case.road.h, case.road.wavelength, case.road.phase) == (0.1, 8.0, 0.0)
    case = parse_road("sine:h=0.1,a=8,phase=90")
    assert case.road.phase == pytest.approx(math.pi / 2)
    case = parse_road("bump:h=0.15", wheel_radius=0.3)
    assert (case.road.radius, case.road.position, case.road.wheel_radius) == (0.15, 10.0, 0.3)
    case = parse_road("bump:r=0.1,x=4,wheel=0.25")
    assert (case.road.radius, case.road.position, case.road.wheel_radius) == (0.1, 4.0, 0.25)
    assert case.kind == "obstacle"
    assert parse_road("flat").kind == "flat"
    csv = tmp_path / "p.csv"
    csv.write_text("x_m,height_mm\n0,0\n10,5\n20,0\n")
    case = parse_road(f"csv:{csv}")
    assert case.kind == "measured" and case.road.height(10.0) == pytest.approx(0.005)
    assert "iso:CLASS" in R.ROAD_SPEC_HELP and "sine:h=H,a=A" in R.ROAD_SPEC_HELP


REFUSED = [
    ("iso:", "class letter"),
    ("iso:Q", "class A..H"),
    ("iso:C,seed=1.7", "integer seed"),
    ("iso:C,seed=-1", "integer seed"),
    ("iso:C,length=inf", "finite"),
    ("iso:C,length=-5", "positive length"),
    ("iso:C,colour=red", "unknown key 'colour'"),
    ("iso:C,", "key=value pairs"),
    ("sine:0.1:8", "sine:h=0.1,a=8"),
    ("sine:h=0.1", "missing a="),
    ("sine:h=0.1,a=8,b=2", "unknown key 'b'"),
    ("sine:h=nan,a=8", "finite"),
    ("sine:h=0.1,a=x", "a number for a="),
    ("sine:h=0.1,a=8,a=9", "repeated 'a'"),
    ("sine:h=0.1,a=0", "wavelength"),
    ("bump:x=3", "height h="),
    ("bump:h=0.1,r=0.1", "height h="),
    ("bump:h=0.1,y=3", "unknown key 'y'"),
    ("csv:/no/such/file.csv", "existing CSV file"),
    ("flat:1", "road spec"),
    ("wobbly", "road spec"),
]


@pytest.mark.parametrize("spec, expected", REFUSED)
def test_grammar_refused_forms(spec, expected):
    with pytest.raises(DesignError) as err:
        parse_road(spec, wheel_radius=0.3)
    assert err.value.field == "--road" and err.value.value == spec
    assert expected in str(err.value)


def test_bump_needs_a_wheel_radius():
    with pytest.raises(DesignError, match="wheel=RW"):
        parse_road("bump:h=0.1")


@pytest.mark.parametrize("spec, expected", REFUSED)
@pytest.mark.parametrize("command", ["simulate", "sweep"])
def test_cli_refuses_bad_road_in_one_line(tmp_path, capsys, command, spec, expected):
    argv = [command, "--road", spec, "--speed-kmh", "20"]
    if command == "sweep":
        argv += ["-o", str(tmp_path / "x.csv"), "--workers", "1"]
    else:
        argv += ["--duration", "0.5"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--road" in err and expected in err


def test_cli_sweep_refuses_a_fixed_realisation(tmp_path, capsys):
    rc = main(["sweep", "--road", "iso:C,seed=3", "--speed-kmh", "20", "-o", str(tmp_path / "x")])
    assert rc == 2 and "drawn per case" in capsys.readouterr().err


def test_cli_sweep_accepts_the_grammar(tmp_path, capsys):
    out = tmp_path / "r.csv"
    argv = ["sweep", "--speed-kmh", "20", "--metrics", "aw_driver", "--workers", "1"]
    for spec in ("C", "iso:C", "class_d"):
        argv += ["--road", spec]
    assert main([*argv, "-o", str(out), "--json"]) == 0
    import json

    rows = json.loads(capsys.readouterr().out)["rows"]
    by = {r["road"]: r["aw_driver_m_s2"] for r in rows}
    assert set(by) == {"C", "iso:C", "class_d"}
    assert by["C"] == by["iso:C"]  # the same road, one grammar
    assert by["class_d"] > by["C"]


def test_cli_simulate_accepts_the_grammar(capsys):
    for spec in ("iso:C,seed=2", "C", "bump:h=0.1,x=3", "sine:h=0.02,a=8,phase=30", "flat"):
        rc = main(["simulate", "--road", spec, "--speed-kmh", "20", "--duration", "0.5", "--json"])
        assert rc == 0, spec
        assert f'"road": "{spec}"' in capsys.readouterr().out


def test_cli_help_shows_the_grammar(capsys):
    for command in ("simulate", "sweep", "compare"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        assert "road specs:" in capsys.readouterr().out


# ---------------------------------------------------------------------------------------------
# station excitation in one place
# ---------------------------------------------------------------------------------------------
def _roads_for_corners():
    iso = R.Iso8608Road("C", 200.0, seed=1)
    iso2 = R.Iso8608Road("C", 200.0, seed=2)
    return [
        R.SineRoad(0.1, 8.0, 0.3),
        iso,
        R.HalfRound(0.15, 10.0, wheel_radius=0.305),
        R.TwoTrackRoad.same(iso),
        R.TwoTrackRoad.independent(iso, iso2),
    ]


def test_corner_excitation_matches_station_excitation(vehicle):
    geo = hull_geometry(vehicle, ("bounce", "pitch", "roll"))
    iso, iso2 = R.Iso8608Road("C", 200.0, seed=1), R.Iso8608Road("C", 200.0, seed=2)
    road = R.TwoTrackRoad.independent(iso, iso2)
    t = np.linspace(0.0, 4.0, 41)
    w, wd = R.corner_excitation(road, geo, vehicle.x, 8.0, t, 3.0)
    ex = R.station_excitation(road, vehicle.x, 8.0, t, x0=3.0)
    left = [c for c in range(geo.n_corners) if geo.side[c] == "left"]
    right = [c for c in range(geo.n_corners) if geo.side[c] == "right"]
    np.testing.assert_array_equal(w[:, left], ex.w_left[:, geo.station[left]])
    np.testing.assert_array_equal(wd[:, right], ex.wdot_right[:, geo.station[right]])
    lumped = hull_geometry(vehicle)
    w, _ = R.corner_excitation(road, lumped, vehicle.x, 8.0, t, 3.0)
    np.testing.assert_allclose(w, 0.5 * (ex.w_left + ex.w_right)[:, lumped.station])


def test_corner_excitation_errors(vehicle):
    geo = hull_geometry(vehicle)
    with pytest.raises(DesignError, match="road shorter than the drive"):
        R.corner_excitation(R.Iso8608Road("C", 20.0, seed=1), geo, vehicle.x, 10.0, [0, 5], 3.0)

    @dataclass(frozen=True)
    class NanRoad(R.Profile):
        road_kind: ClassVar[str] = "flat"

        def _hs(self, x, want_h, want_s):
            return np.full_like(x, np.nan), np.zeros_like(x)

    with pytest.raises(DesignError, match="non-finite height"):
        R.corner_excitation(NanRoad(), geo, vehicle.x, 10.0, [0.0, 1.0])


# ---------------------------------------------------------------------------------------------
# the M113 wheel radius
# ---------------------------------------------------------------------------------------------
def test_road_package_has_no_m113_wheel_radius():
    hits = [
        p.name
        for p in (SRC / "road").glob("*.py")
        if re.search(r"(?<![\d.])0\.305(?!\d)", re.sub(r'""".*?"""', "", p.read_text(), flags=re.S))
    ]
    assert hits == []
