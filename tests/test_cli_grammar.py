"""One CLI grammar (issue 12): one road spec, one list/range syntax, no abbreviations, one
``--json`` shape, the same flag names in every command.

Each test failed on the code before (two road grammars; ``--speeds-kmh`` beside
``--speed-kmh`` and ``--wavelengths`` beside ``--wavelength``; ``60:10`` taken as one speed;
``--speed 20`` taken as ``--speed-kmh 20``; ``--json`` a list in one command and an object in
the next, speeds in m/s under ``speed``).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import tracksusp
from tracksusp.cli import build_parser, main
from tracksusp.commands._common import MAX_VALUES, parse_values, unit_key
from tracksusp.errors import DesignError
from tracksusp.road import CrgRoad, Iso8608Road, SineRoad, parse_road
from tracksusp.study.nrmm import default_terrain_folder


def _one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert "Traceback" not in err[0]
    return err[0]


def _parse_error(argv, capsys) -> str:
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    return _one_error_line(capsys)


# ---------------------------------------------------------------------------------------------
# no abbreviations, no second name for a flag
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--speed", "20", "--duration", "1"],  # was --speed-kmh 20
        ["response", "--wave", "8"],  # was --wavelength 8
        ["sweep", "--road", "C", "--speed", "20", "-o", "x.csv"],
        ["chart", "--limit-pitch", "3"],  # was --limit-pitch-deg 3
    ],
)
def test_an_abbreviated_option_is_refused(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line = _parse_error(argv, capsys)
    assert "unrecognized arguments" in line
    assert not list(tmp_path.iterdir()), "nothing is written"


def test_no_parser_allows_abbreviations():
    parser = build_parser()
    subs = next(a for a in parser._actions if a.dest == "command").choices
    assert not parser.allow_abbrev
    assert subs and all(not p.allow_abbrev for p in subs.values())


@pytest.mark.parametrize(
    "argv, new",
    [
        (["compare", "--speeds-kmh", "20"], "--speed-kmh"),
        (["compare", "--roads", "bump"], "--road"),
        (["chart", "--wavelengths", "8"], "--wavelength"),
        (["ride-speed", "--classes", "C,D"], "--road"),
    ],
)
def test_a_removed_flag_points_to_its_replacement(argv, new, capsys):
    line = _parse_error(argv, capsys)
    assert f"{argv[1]} is gone: use {new}" in line


def test_every_command_that_takes_speeds_calls_them_speed_kmh():
    parser = build_parser()
    subs = next(a for a in parser._actions if a.dest == "command").choices
    for name in ("response", "simulate", "sweep", "compare"):
        flags = {
            f for a in subs[name]._actions for f in a.option_strings if a.help != "==SUPPRESS=="
        }
        assert "--speed-kmh" in flags and "--speeds-kmh" not in flags, name
    for name in ("response", "chart"):
        flags = {
            f for a in subs[name]._actions for f in a.option_strings if a.help != "==SUPPRESS=="
        }
        assert "--wavelength" in flags and "--wavelengths" not in flags, name


# ---------------------------------------------------------------------------------------------
# one list/range syntax
# ---------------------------------------------------------------------------------------------
def test_ranges_follow_linspace_and_integer_steps():
    """The grammar itself (unchanged from before; kept beside the refusals it now adds)."""
    assert np.array_equal(parse_values("10:60:11", "--x"), np.linspace(10, 60, 11))
    assert np.array_equal(parse_values("2:40", "--x"), np.arange(2.0, 41.0))
    assert np.array_equal(parse_values("0.5:1.5", "--x"), np.linspace(0.5, 1.5, 20))
    assert np.array_equal(parse_values("20,40,5", "--x"), [20.0, 40.0, 5.0])


@pytest.mark.parametrize(
    "text, needle",
    [
        ("60:10", "stop > start"),
        ("20:20", "stop > start"),
        ("10:60:1", "count >= 2"),
        ("10:60:2.5", "count >= 2"),
        ("10:60:100000000", f"at most {MAX_VALUES:,} values"),
        ("1:1e12", f"at most {MAX_VALUES:,} values"),
    ],
)
def test_bad_ranges_are_refused_naming_the_flag(text, needle):
    with pytest.raises(DesignError, match="--speed-kmh") as info:
        parse_values(text, "--speed-kmh")
    assert needle in str(info.value)


@pytest.mark.parametrize(
    "argv",
    [
        ["response", "--speed-kmh", "60:10", "--wavelength", "8"],
        ["sweep", "--road", "C", "--speed-kmh", "60:10", "-o", "{tmp}/s.csv"],
        ["chart", "--wavelength", "40:2"],
        ["simulate", "--speed-kmh", "60:10", "--duration", "1"],
    ],
    ids=lambda a: a[0],
)
def test_a_descending_range_is_refused_in_every_command(argv, tmp_path, capsys):
    args = [a.format(tmp=tmp_path) for a in argv]
    assert main(args) == 2
    line = _one_error_line(capsys)
    assert "stop > start" in line
    assert not (tmp_path / "s.csv").exists()


# ---------------------------------------------------------------------------------------------
# one road spec
# ---------------------------------------------------------------------------------------------
def _simulate_json(capsys, *argv) -> dict:
    assert main(["simulate", *argv, "--json"]) == 0
    (row,) = json.loads(capsys.readouterr().out)["rows"]
    return row


def test_a_crg_road_spec_drives_the_file_it_names(capsys):
    """``crg:PATH`` (new): the run over the 8 in half-round of the NRMM terrain equals the
    library run over ``CrgRoad(PATH)``, and a bump that tall moves the hull."""
    path = default_terrain_folder() / "halfround_8in.crg"
    row = _simulate_json(
        capsys, "--road", f"crg:{path}", "--speed-kmh", "30", "--duration", "8", "--dt", "0.002"
    )
    v = tracksusp.m113()
    traj = tracksusp.simulate(v, CrgRoad(path), 30 / 3.6, 8.0, dt=0.002)
    assert row["pitch_peak_deg"] == pytest.approx(math.degrees(np.abs(traj["pitch"]).max()))
    assert row["pitch_peak_deg"] > 0.1


def test_the_sine_phase_is_honoured(capsys):
    """``phase=90`` (degrees) is the road ``(h/2)·cos(2πx/a)``: the CLI run equals the library
    run on SineRoad(h, a, π/2) and differs from phase 0 (a phase that is ignored would not)."""
    v = tracksusp.m113()
    args = ["--speed-kmh", "20", "--duration", "2", "--dt", "0.002"]
    r90 = _simulate_json(capsys, "--road", "sine:h=0.1,a=8,phase=90", *args)
    r0 = _simulate_json(capsys, "--road", "sine:h=0.1,a=8", *args)
    road = SineRoad(0.1, 8.0, math.pi / 2)
    assert road.height(0.0) == pytest.approx(0.05)
    traj = tracksusp.simulate(v, road, 20 / 3.6, 2.0, dt=0.002)
    rms = math.degrees(float(np.sqrt(np.mean(traj["pitch"] ** 2))))
    assert r90["pitch_rms_deg"] == pytest.approx(rms, rel=1e-12)
    assert abs(r90["pitch_rms_deg"] - r0["pitch_rms_deg"]) > 1e-3 * r0["pitch_rms_deg"]


def test_the_iso_seed_is_honoured(capsys):
    v = tracksusp.m113()
    args = ["--speed-kmh", "30", "--duration", "3", "--dt", "0.002"]
    r2 = _simulate_json(capsys, "--road", "iso:D,seed=2", *args)
    r3 = _simulate_json(capsys, "--road", "iso:D,seed=3", *args)
    case = parse_road("iso:D,seed=2", speed=30 / 3.6, duration=3.0, vehicle=v)
    assert isinstance(case.road, Iso8608Road)
    traj = tracksusp.simulate(v, case.road, 30 / 3.6, 3.0, dt=0.002)
    assert r2["bounce_rms_m"] == pytest.approx(float(np.sqrt(np.mean(traj["bounce"] ** 2))))
    assert r2["bounce_rms_m"] != r3["bounce_rms_m"]


@pytest.mark.parametrize(
    "spec, needle",
    [
        ("iso:", "class letter"),
        ("iso:C,seed=1.7", "integer seed"),
        ("iso:C,seed=-1", "integer seed"),
        ("iso:C,colour=red", "unknown key 'colour'"),
        ("iso:C:3", "iso:C,seed=3"),
        ("sine:0.1:8", "sine:h=0.1,a=8"),
        ("sine:h=0.1,a=8,phase=abc", "phase="),
        ("sine:h=0.1,a=8,phase=nan", "finite"),
        ("sine:h=0.1,a=8,foo=1", "unknown key 'foo'"),
        ("crg:", "crg:PATH"),
        ("crg:nosuch.crg", "existing OpenCRG file"),
    ],
)
def test_a_bad_road_spec_is_refused_in_every_command(spec, needle, tmp_path, capsys):
    for argv in (
        ["simulate", "--road", spec, "--duration", "1"],
        ["sweep", "--road", spec, "--speed-kmh", "20", "-o", str(tmp_path / "s.csv")],
        ["compare", "--road", spec, "--speed-kmh", "20", "--quick"],
        ["ride-speed", "--road", spec],
    ):
        assert main(argv) == 2, argv
        line = _one_error_line(capsys)
        assert "--road" in line and needle in line, (argv, line)
    assert not (tmp_path / "s.csv").exists()


def test_compare_takes_any_road_spec(capsys):
    """``compare --road iso:D,seed=3``: a road that is not one of the design's (the old
    ``--roads`` took design names only). Passive and LQR rows at the given speed."""
    argv = ["compare", "--road", "iso:D,seed=3", "--speed-kmh", "30", "--quick",
            "--controllers", "lqr", "--model", "linear", "--wheels", "rigid", "--json"]  # fmt: skip
    assert main(argv) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [r["controller"] for r in doc["rows"]] == ["passive", "lqr"]
    assert {r["road"] for r in doc["rows"]} == {"iso:D,seed=3"}
    assert all(r["speed_kmh"] == pytest.approx(30.0) for r in doc["rows"])


# ---------------------------------------------------------------------------------------------
# one --json shape
# ---------------------------------------------------------------------------------------------
JSON_COMMANDS = [
    ["info"],
    ["response", "--speed-kmh", "20,40", "--wavelength", "8"],
    ["chart", "--wavelength", "5,8"],
    ["simulate", "--duration", "1"],
    ["sweep", "--road", "C", "--speed-kmh", "20,40", "--workers", "1", "-o", "{tmp}/s.csv"],
    ["ride-speed", "--road", "D"],
]


@pytest.mark.parametrize("argv", JSON_COMMANDS, ids=lambda a: a[0])
def test_every_json_is_one_object_with_rows_command_and_design(argv, tmp_path, capsys):
    assert main([a.format(tmp=tmp_path) for a in argv] + ["--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert isinstance(doc, dict)
    assert doc["command"] == argv[0] and doc["design"] == "m113"
    assert isinstance(doc["rows"], list) and doc["rows"]
    assert all(isinstance(r, dict) for r in doc["rows"])
    for row in doc["rows"]:
        assert "speed" not in row, "a speed names its unit"
        for key, value in row.items():
            if isinstance(value, float):
                assert unit_key(key) == key, f"{key}: unit missing from the name"


def test_json_units_in_key_names_are_the_units_of_the_values(tmp_path, capsys):
    """The names say the units: f = V/λ (Hz from km/h and m) in the response rows;
    speed_m_s · 3.6 = speed_kmh and a pitch r.m.s. in rad in the sweep rows (the sweep's
    CSV keeps its own column names, SI)."""
    assert main(["response", "--speed-kmh", "20,40", "--wavelength", "5,8", "--json"]) == 0
    for r in json.loads(capsys.readouterr().out)["rows"]:
        assert r["frequency_hz"] == pytest.approx(r["speed_kmh"] / 3.6 / r["wavelength_m"])
    out = tmp_path / "s.csv"
    argv = ["sweep", "--road", "sine:h=0.1,a=8", "--speed-kmh", "20", "--workers", "1",
            "-o", str(out), "--metrics", "pitch_amp", "--json"]  # fmt: skip
    assert main(argv) == 0
    (row,) = json.loads(capsys.readouterr().out)["rows"]
    assert row["speed_m_s"] * 3.6 == pytest.approx(row["speed_kmh"])
    amp = tracksusp.frequency.road_amplitude(tracksusp.m113(), 20 / 3.6, 8.0, 0.1)
    assert row["pitch_amp_rad"] == pytest.approx(amp, rel=1e-6)


@pytest.mark.parametrize(
    "key, named",
    [
        ("pitch_rms", "pitch_rms_rad"),
        ("acc_driver_rms", "acc_driver_rms_m_s2"),
        ("absorbed_power_driver", "absorbed_power_driver_w"),
        ("defl_rms[3]", "defl_rms_m[3]"),
        ("speed", "speed_m_s"),
        ("force_rms", "force_rms_n"),
        ("speed_kmh", "speed_kmh"),
        ("stroke_use[2]", "stroke_use[2]"),
        ("pitch_acc_reduction", "pitch_acc_reduction"),
    ],
)
def test_unit_key(key, named):
    assert unit_key(key) == named
