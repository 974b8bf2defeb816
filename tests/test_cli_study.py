"""``tracksusp sweep`` and ``tracksusp ride-speed``: outputs, one-line errors, interrupt/resume."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from tracksusp.cli import main


def test_sweep_writes_csv_and_plot(tmp_path, capsys):
    out, png = tmp_path / "r.csv", tmp_path / "r.png"
    rc = main(
        [
            "sweep",
            "--param",
            "stiffness_scale=0.5:1.5:3",
            "--speed-kmh",
            "10:60:6",
            "--road",
            "C",
            "--metrics",
            "aw_driver,absorbed_power_driver",
            "-o",
            str(out),
            "--plot",
            str(png),
            "--workers",
            "1",
        ]
    )
    assert rc == 0
    df = pd.read_csv(out)
    assert len(df) == 18 and {"stiffness_scale", "speed_kmh", "aw_driver"} <= set(df.columns)
    assert png.stat().st_size > 1000
    assert "18 cases" in capsys.readouterr().out


def test_sweep_json_and_sine_road(tmp_path, capsys):
    rc = main(
        [
            "sweep",
            "--param",
            "road_height=0.02,0.04",
            "--road",
            "sine:h=0.05,a=5",
            "--speed-kmh",
            "20",
            "--metrics",
            "pitch_amp",
            "-o",
            str(tmp_path / "s.csv"),
            "--json",
        ]
    )
    assert rc == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert [r["road_height"] for r in rows] == [0.02, 0.04]
    # the linear model: amplitude proportional to the road height
    assert rows[1]["pitch_amp_rad"] == pytest.approx(2 * rows[0]["pitch_amp_rad"], rel=1e-12)


@pytest.mark.parametrize(
    "args, field",
    [
        (["--param", "stifness_scale=1"], "param = 'stifness_scale'"),
        (["--param", "stiffness_scale=0.5:x"], "--param stiffness_scale"),
        (["--param", "stiffness_scale=-1"], "stiffness_scale"),
        (["--param", "stiffness_scale"], "--param"),
        (["--speed-kmh", "0:10:3"], "--speed-kmh"),
        (["--road", "Q"], "road"),
        (["--road", "sine:0.1"], "--road"),
        (["--workers", "0"], "--workers"),
    ],
)
def test_sweep_bad_input_is_one_line(tmp_path, capsys, args, field):
    base = {"--speed-kmh": "10", "--road": "C"}
    argv = ["sweep", *args]
    for k, v in base.items():
        if k not in args:
            argv += [k, v]
    rc = main([*argv, "-o", str(tmp_path / "x.csv")])
    err = capsys.readouterr().err
    assert rc == 2
    assert len(err.strip().splitlines()) == 1 and field in err


def test_interrupted_sweep_keeps_rows_and_resumes(tmp_path, capsys, monkeypatch):
    import importlib

    sweeps = importlib.import_module("tracksusp.study.sweeps")
    real = sweeps.evaluate_case
    out = tmp_path / "r.csv"
    argv = [
        "sweep",
        "--param",
        "stiffness_scale=0.5:1.5:5",
        "--speed-kmh",
        "20",
        "--road",
        "D",
        "-o",
        str(out),
        "--workers",
        "1",
    ]

    def flaky(ctx, case):
        if case.index == 3:
            raise KeyboardInterrupt
        return real(ctx, case)

    monkeypatch.setattr(sweeps, "evaluate_case", flaky)
    assert main(argv) == 130
    assert "3 of 5 cases kept" in capsys.readouterr().err
    assert len(pd.read_csv(out)) == 3
    monkeypatch.setattr(sweeps, "evaluate_case", real)
    assert main([*argv, "--resume"]) == 0
    done = pd.read_csv(out)
    assert list(done["case"]) == [0, 1, 2, 3, 4]
    fresh = tmp_path / "fresh.csv"
    assert main([*argv[:-4], "-o", str(fresh), "--workers", "1"]) == 0
    pd.testing.assert_frame_equal(done, pd.read_csv(fresh))


def test_ride_speed_table_json_and_chart(tmp_path, capsys):
    png = tmp_path / "rs.png"
    rc = main(
        [
            "ride-speed",
            "--compare",
            "m113_soft",
            "--road",
            "C",
            "--road",
            "D",
            "--road",
            "E",
            "--criteria",
            "ap=6,aw=0.63",
            "--json",
            "--plot",
            str(png),
        ]
    )
    assert rc == 0
    data = json.loads(capsys.readouterr().out)
    rows = data["rows"]
    assert {r["design"] for r in rows} == {"m113", "m113_soft"}
    assert len(rows) == 2 * 3 * 2
    d = {(r["design"], r["road_class"], r["criterion"]): r for r in rows}
    # rougher roads lower every ride-limited speed
    assert d[("m113", "E", "6 W")]["speed_m_s"] < d[("m113", "D", "6 W")]["speed_m_s"]
    assert png.stat().st_size > 1000
    rc = main(["ride-speed", "--road", "D"])
    assert rc == 0 and "6 W" in capsys.readouterr().out


def test_ride_speed_bad_input(capsys):
    assert main(["ride-speed", "--criteria", "foo=3"]) == 2
    assert "criterion" in capsys.readouterr().err
    assert main(["ride-speed", "--road", "Z"]) == 2
    assert "road" in capsys.readouterr().err
