"""``tracksusp nrmm``: exit codes, the table's not-found notation, the JSON and CSV shapes."""

from __future__ import annotations

import json
import shutil

import pandas as pd
import pytest

from tracksusp.cli import main
from tracksusp.study.nrmm import default_terrain_folder


@pytest.fixture(scope="module")
def terrain(tmp_path_factory):
    folder = tmp_path_factory.mktemp("terrain")
    for h in (2, 20):
        shutil.copy(default_terrain_folder() / f"halfround_{h}in.crg", folder)
    return folder


def test_bad_design_exits_2(capsys):
    assert main(["nrmm", "no_such_design"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error" in err


def test_missing_terrain_exits_2(tmp_path, capsys):
    assert main(["nrmm", "m113", "--terrain", str(tmp_path / "nowhere")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--terrain" in err


def test_bad_tolerance_exits_2(capsys):
    assert main(["nrmm", "m113", "--tol-kmh", "0"]) == 2
    assert "--tol-kmh" in capsys.readouterr().err


def test_json_csv_and_plot(terrain, tmp_path, capsys):
    out_csv = tmp_path / "csv"
    plot = tmp_path / "nrmm.png"
    rc = main(["nrmm", "m113", "--terrain", str(terrain), "--rigid", "--tol-kmh", "2",
               "--workers", "1", "--json", "--csv", str(out_csv), "--plot", str(plot)])  # fmt: skip
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert d["model"].startswith("nonlinear, rigid wheels, wheel envelope r = 0.305 m")
    assert d["ride_limit_w"] == 6.0 and d["shock_limit_g"] == 2.5
    assert d["speed_range_kmh"] == [2.0, 100.0] and d["tol_kmh"] == 2.0
    assert d["command"] == "nrmm" and d["design"] == "m113"
    assert not [r for r in d["rows"] if r["test"] == "ride"]
    rows = {r["course"]: r for r in d["rows"] if r["test"] == "shock"}
    assert set(rows["halfround_2in"]) >= {"height_m", "height_in", "height_mm", "status",
                                          "speed_kmh", "speed_min_kmh", "speed_max_kmh", "peak_g"}  # fmt: skip
    # not reached on the 2 in half-round: null speed with the searched range
    assert rows["halfround_2in"]["status"] == "not_reached"
    assert rows["halfround_2in"]["speed_kmh"] is None
    assert rows["halfround_20in"]["status"] == "found"
    assert 2.0 < rows["halfround_20in"]["speed_kmh"] < 100.0
    shock = pd.read_csv(out_csv / "nrmm_shock.csv")
    assert list(shock["course"]) == ["halfround_2in", "halfround_20in"]
    assert plot.stat().st_size > 10_000


def test_table_prints_not_reached_as_above_the_range(terrain, capsys):
    rc = main(["nrmm", "m113", "--terrain", str(terrain), "--rigid", "--tol-kmh", "2",
               "--workers", "1", "--csv", str(terrain / "out.csv")])  # fmt: skip
    assert rc == 0
    out = capsys.readouterr().out
    line = next(s for s in out.splitlines() if s.startswith("halfround_2in"))
    assert "> 100" in line and " inf" not in line and " 0.0 " not in line
    one = pd.read_csv(terrain / "out.csv")
    assert set(one["test"]) == {"shock"} and one["speed_kmh"].isna().sum() == 1
