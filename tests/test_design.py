"""Design files: the bundled M113 matches its sources, and malformed files name the field."""

from __future__ import annotations

import dataclasses
import math
import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import numpy as np
import pytest

import tracksusp
from tracksusp.design import (
    Design,
    bundled_designs,
    design_path,
    dumps_toml,
    load_design,
    loads_design,
    m113_design,
    save_design,
)
from tracksusp.vehicle import scale_stiffness, with_damper, with_dampers_on

M113_TEXT = design_path("m113").read_text()


def test_bundled_m113_carries_the_sourced_numbers(vehicle):
    assert vehicle.sprung_mass == 7819.24 and vehicle.pitch_inertia == 27287.61
    assert vehicle.roll_inertia == 13983.08 and vehicle.track_width == 2.159
    assert [s.x for s in vehicle.stations] == [1.3085, 0.6415, -0.0255, -0.692, -1.3585]
    assert all(s.stiffness == 133e3 for s in vehicle.stations)
    assert vehicle.damper_stations == (1, 2, 5)
    d = vehicle.stations[0].damper
    assert (d.compression, d.rebound) == (11.9e3, 19.8e3)
    assert d.average == pytest.approx(15.85e3)  # the paper's Table 1 rounds it to 15.9
    assert vehicle.driver.x == 2.006
    # every assumed value is declared as such
    assumed = m113_design().assumptions
    for key in ("unsprung_mass", "contact_stiffness", "jounce_travel", "rebound_travel"):
        assert f"vehicle.station_defaults.{key}" in assumed
    for line in M113_TEXT.splitlines():
        if any(
            line.strip().startswith(k)
            for k in ("unsprung_mass", "contact_stiffness", "jounce_travel", "rebound_travel")
        ):
            assert "assumption" in line


def test_public_names():
    v = tracksusp.m113()
    assert isinstance(v, tracksusp.Vehicle)
    assert issubclass(tracksusp.DesignError, ValueError)
    assert tracksusp.load_design(design_path("m113")).vehicle == v
    assert "m113" in bundled_designs()


def test_every_bundled_design_loads():
    for name in bundled_designs():
        v = load_design(name).vehicle
        assert v.n_stations >= 2


def test_variants():
    v = tracksusp.m113()
    soft = scale_stiffness(v, 0.5)
    assert all(s.stiffness == 66.5e3 for s in soft.stations)
    sym = with_damper(v, 10e3)
    assert all(s.damper.compression == s.damper.rebound == 10e3 for s in sym.stations if s.damper)
    every = with_dampers_on(v, range(1, 6))
    assert every.damper_stations == (1, 2, 3, 4, 5)
    assert dataclasses.replace(v, sprung_mass=9000.0).sprung_mass == 9000.0


def _mutate(old: str, new: str) -> str:
    assert old in M113_TEXT, old
    return M113_TEXT.replace(old, new, 1)


MALFORMED = [
    # (description, text, field named in the message)
    ("unknown top-level key", M113_TEXT + "\n[vehicles]\nx = 1\n", "vehicles"),
    (
        "unknown vehicle key",
        _mutate("track_width = 2.159", "track_width = 2.159\nwheelbase = 3"),
        "vehicle.wheelbase",
    ),
    ("missing sprung mass", _mutate("sprung_mass = 7819.24", ""), "vehicle.sprung_mass"),
    (
        "negative mass",
        _mutate("sprung_mass = 7819.24", "sprung_mass = -7819.24"),
        "vehicle.sprung_mass",
    ),
    (
        "zero inertia",
        _mutate("pitch_inertia = 27287.61", "pitch_inertia = 0"),
        "vehicle.pitch_inertia",
    ),
    (
        "string where number",
        _mutate("roll_inertia = 13983.08", 'roll_inertia = "big"'),
        "vehicle.roll_inertia",
    ),
    ("nan", _mutate("track_width = 2.159", "track_width = nan"), "vehicle.track_width"),
    (
        "inf stiffness",
        _mutate("stiffness = 133.0e3", "stiffness = inf"),
        "vehicle.station_defaults.stiffness",
    ),
    (
        "zero station stiffness",
        _mutate("x = -0.692 ", "x = -0.692\nstiffness = 0.0 "),
        "vehicle.stations[4].stiffness",
    ),
    (
        "negative damping",
        _mutate("rebound = 19.8e3", "rebound = -19.8e3"),
        "vehicle.dampers.rebound",
    ),
    (
        "damper on missing station",
        _mutate("stations = [1, 2, 5]", "stations = [1, 2, 6]"),
        "vehicle.dampers.stations[2]",
    ),
    ("duplicate position", _mutate("x = 0.6415", "x = 1.3085"), "vehicle.stations[2].x"),
    (
        "one station only",
        M113_TEXT.split("[[vehicle.stations]]")[0]
        + "[[vehicle.stations]]\nx = 1.0\n"
        + "[vehicle.dampers]"
        + M113_TEXT.split("[vehicle.dampers]")[1].replace("[1, 2, 5]", "[1]"),
        "vehicle.stations",
    ),
    ("bool as number", _mutate("track_width = 2.159", "track_width = true"), "vehicle.track_width"),
    (
        "unknown station key",
        _mutate("x = -0.0255", "x = -0.0255\nstifness = 1e5"),
        "vehicle.stations[3].stifness",
    ),
    ("broken TOML", _mutate("sprung_mass = 7819.24", "sprung_mass = = 7819.24"), "line"),
    (
        "crew name not identifier",
        _mutate('name = "driver"', 'name = "the driver"'),
        "vehicle.crew[1].name",
    ),
    ("stations out of order", _mutate("x = 1.3085 ", "x = -2.0 "), "vehicle.stations"),
    (
        "negative travel",
        _mutate("jounce_travel = 0.15", "jounce_travel = -0.15"),
        "vehicle.station_defaults.jounce_travel",
    ),
]


@pytest.mark.parametrize("desc,text,field", MALFORMED, ids=[m[0] for m in MALFORMED])
def test_malformed_design_is_rejected_naming_the_field(desc, text, field):
    with pytest.raises(tracksusp.DesignError) as info:
        loads_design(text, source="bad.toml")
    msg = str(info.value)
    assert field in msg, msg
    assert msg.startswith("bad.toml: ")
    assert "expected" in msg


def test_broken_toml_reports_line_number():
    text = _mutate("sprung_mass = 7819.24", "sprung_mass = = 7819.24")
    line = next(k for k, t in enumerate(text.splitlines(), 1) if t.startswith("sprung_mass = ="))
    with pytest.raises(tracksusp.DesignError, match=f"line {line}"):
        loads_design(text)


def test_missing_file_is_a_design_error(tmp_path):
    with pytest.raises(tracksusp.DesignError, match="readable"):
        load_design(tmp_path / "nope.toml")


def test_spring_and_damper_tables_are_validated():
    good = M113_TEXT.replace(
        "[vehicle.dampers]",
        "[vehicle.spring]\ndeflection = [0.0, 0.05, 0.1]\nforce = [0.0, 6e3, 13e3]\n\n"
        "[vehicle.dampers]",
    )
    v = loads_design(good).vehicle
    assert v.stations[2].spring_force == (0.0, 6e3, 13e3)
    bad = good.replace("force = [0.0, 6e3, 13e3]", "force = [0.0, 13e3, 6e3]")
    with pytest.raises(tracksusp.DesignError, match=r"vehicle.spring.force\[3\]"):
        loads_design(bad)
    bad = good.replace("force = [0.0, 6e3, 13e3]", "force = [0.0, 6e3]")
    with pytest.raises(tracksusp.DesignError, match=r"vehicle.spring.force"):
        loads_design(bad)


def test_m113_ships_in_the_wheel(tmp_path):
    """tracksusp.m113() must work from an installed wheel: the design is package data.

    The wheel is built from a copy of the sources so the working tree gets no build/ folder.
    """
    root = Path(__file__).resolve().parents[1]
    src = tmp_path / "src_copy"
    shutil.copytree(
        root / "src", src / "src", ignore=shutil.ignore_patterns("__pycache__", "*.egg-info")
    )
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(root / name, src / name)
    out = tmp_path / "wheel"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(out), str(src)],
        check=True,
    )
    wheel = next(out.glob("tracksusp-*.whl"))
    with zipfile.ZipFile(wheel) as zf:
        names = zf.namelist()
        assert "tracksusp/designs/m113.toml" in names
        assert zf.read("tracksusp/designs/m113.toml").decode() == M113_TEXT


# ---------------------------------------------------------------------------------------------
# the Design: what a design file holds besides the vehicle, and its way back to TOML
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", bundled_designs())
def test_every_bundled_design_round_trips_through_toml(name, tmp_path):
    """load -> write -> load gives an equal Design (vehicle, roads with their random-road
    realisations, actuators, controllers, study, sources, assumptions, derived running gear)."""
    design = load_design(name)
    path = save_design(design, tmp_path / f"{name}.toml")
    # relative measured-road paths resolve against the original folder
    again = loads_design(path.read_text(encoding="utf-8"), base_dir=design_path(name).parent)
    assert again == design
    assert again.document == design.document
    for key, case in design.roads.items():
        x = np.linspace(0.0, 50.0, 101)
        road = case.road
        if hasattr(road, "height") and getattr(road, "extent", None) is None:
            np.testing.assert_array_equal(again.roads[key].road.height(x), road.height(x))


def test_design_sections_are_typed_fields():
    d = load_design("m113_active")
    assert isinstance(d, Design) and d.name == "m113_active" == d.vehicle.name
    assert d.actuators is not None and d.actuators.force_limit > 0
    assert set(d.controllers) >= {"lqr", "mpc"}
    assert d.description and d.sources and d.assumptions
    plain = m113_design()
    assert plain.actuators is None and plain.controllers == {} and plain.running_gear is None
    assert set(plain.roads) == {"sine_8m", "class_c", "class_d", "bump"}
    assert load_design("m113_chrono").running_gear is not None
    assert not hasattr(plain.vehicle, "extras")
    # a Design made in code has nothing to write
    with pytest.raises(tracksusp.DesignError, match="design.document"):
        Design(plain.vehicle).to_toml()
    # a design changed after reading is not written from its stale tables
    soft = plain.replace(vehicle=scale_stiffness(plain.vehicle, 0.5))
    with pytest.raises(tracksusp.DesignError, match="changed after reading"):
        soft.to_toml()


def test_toml_writer_round_trips_awkward_values():
    doc = {
        "a": 1,
        "b": -0.1,
        "c": 1e-300,
        "d": math.inf,
        "e": -math.inf,
        "s": 'quote " backslash \\ newline \n tab \t bell \x07 é',
        "flag": False,
        "list": [1.5, 2, "x", [1, 2]],
        "inline": [{"k": 1}, 2],
        "key with space": "v",
        "t": {"x": 1, "u": {"deep": [0.1, 0.2]}, "rows": [{"i": 1}, {"i": 2, "sub": {"z": 3}}]},
    }
    back = tomllib.loads(dumps_toml(doc))
    assert back == doc
    nan_back = tomllib.loads(dumps_toml({"n": math.nan}))
    assert math.isnan(nan_back["n"])
    with pytest.raises(tracksusp.DesignError, match="x.y"):
        dumps_toml({"x": {"y": object()}})
