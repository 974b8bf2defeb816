"""The ``response`` and ``chart`` subcommands: numbers that follow from physics, files, errors."""

from __future__ import annotations

import csv
import json
import math

import matplotlib
import pytest

matplotlib.use("Agg")

from tracksusp import analytic  # noqa: E402
from tracksusp.cli import main  # noqa: E402
from tracksusp.frequency import road_amplitude  # noqa: E402


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_response_json_static_limit(capsys):
    """A very long wave: the hull rides the road (bounce 1 m/m, in phase)."""
    data = _json(
        capsys,
        ["response", "--speed-kmh", "36", "--wavelength", "20000", "--output", "bounce", "--json"],
    )
    (row,) = data["rows"]
    assert row["magnitude"] == pytest.approx(1.0, abs=1e-5)
    assert abs(row["phase_deg"]) < 1e-2
    assert row["frequency_hz"] == pytest.approx(10.0 / 20000)


def test_response_height_gives_amplitude_in_degrees(capsys):
    data = _json(
        capsys,
        ["response", "--speed-kmh", "20,40", "--wavelength", "5:10:3", "--height", "0.1", "--json"],
    )
    assert len(data["rows"]) == 6 and data["unit"] == "rad/m"
    for r in data["rows"]:
        assert r["amplitude_deg"] == pytest.approx(math.degrees(r["magnitude"] * 0.05))
        assert math.hypot(r["real"], r["imag"]) == pytest.approx(r["magnitude"])


def test_response_csv_and_plot(tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert (
        main(["response", "--speed-kmh", "10:30:3", "--wavelength", "4,8", "--csv", str(out)]) == 0
    )
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 6 and {"speed_kmh", "wavelength_m", "magnitude", "phase_deg"} <= set(
        rows[0]
    )
    png = tmp_path / "r.png"
    assert (
        main(["response", "--speed-kmh", "20", "--wavelength", "2:40:50", "--plot", str(png)]) == 0
    )
    assert png.read_bytes()[:4] == b"\x89PNG"
    png2 = tmp_path / "s.png"
    assert (
        main(["response", "--speed-kmh", "5:70:30", "--wavelength", "6", "--plot", str(png2)]) == 0
    )
    assert png2.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporaries left


def test_chart_json_bands_satisfy_the_limit(vehicle, capsys):
    data = _json(
        capsys,
        [
            "chart",
            "--height",
            "0.1",
            "--limit-pitch-deg",
            "3",
            "--wavelength",
            "4,5,6",
            "--max-speed-kmh",
            "70",
            "--json",
        ],
    )
    assert data["road_amplitude_m"] == 0.05
    limit = math.radians(3)
    for row in data["rows"]:
        lam = row["wavelength_m"]
        # resonance speed of the pitch mode: f_n·λ in km/h
        assert row["resonance_speeds_kmh"]["pitch"] > 0
        b = row["pitch"]
        assert b["forbidden_kmh"], lam  # the M113 exceeds 3° near pitch resonance on these roads
        for lo, hi in b["forbidden_m_s"]:
            for e in (lo, hi):
                assert road_amplitude(vehicle, e, lam, 0.1) == pytest.approx(limit, rel=1e-6)
            assert road_amplitude(vehicle, 0.5 * (lo + hi), lam, 0.1) > limit


def test_chart_symmetric_resonance_speed_is_paper_frequency(tmp_path, capsys):
    """A design symmetric about the CG: the listed pitch resonance speed is ω_φ/2π·λ."""
    from conftest import symmetric_vehicle

    v = symmetric_vehicle()
    text = "\n".join(
        [
            '[design]\nname = "sym"',
            "[vehicle]",
            f"sprung_mass = {v.sprung_mass}\npitch_inertia = {v.pitch_inertia}",
            f"roll_inertia = {v.roll_inertia}\ntrack_width = {v.track_width}",
            "[vehicle.station_defaults]\nstiffness = 133.0e3",
            *[f"[[vehicle.stations]]\nx = {x}" for x in v.x],
            "[vehicle.dampers]\nstations = [1, 2, 4, 5]\ncompression = 15.85e3\nrebound = 15.85e3",
        ]
    )
    path = tmp_path / "sym.toml"
    path.write_text(text)
    data = _json(capsys, ["chart", str(path), "--wavelength", "8", "--json"])
    f_phi = analytic.pitch_natural_frequency(v) / (2 * math.pi)
    got = data["rows"][0]["resonance_speeds_kmh"]["pitch"]
    assert got == pytest.approx(3.6 * f_phi * 8.0, rel=1e-9)


def test_chart_png_and_text(tmp_path, capsys):
    png = tmp_path / "chart.png"
    assert main(["chart", "--wavelength", "5,10", "--limit-acc", "2.5", "-o", str(png)]) == 0
    out = capsys.readouterr().out
    assert "forbidden" in out and "admissible" in out and "pitch" in out
    assert png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["response", "--speed-kmh", "0"], "--speed-kmh"),
        (["response", "--wavelength", "-3"], "--wavelength"),
        (["response", "--output", "nonsense"], "output"),
        (["response", "--model", "roll+sideways"], "model"),
        (["response", "--height", "0"], "--height"),
        (["chart", "--limit-pitch-deg", "0"], "--limit-pitch-deg"),
        (["chart", "--limit-pitch-deg", "nan"], "--limit-pitch-deg"),
        (["chart", "--height", "-0.1"], "--height"),
        (["chart", "--wavelength", "abc"], "--wavelength"),
        (["chart", "--max-speed-kmh", "0"], "--max-speed-kmh"),
    ],
)
def test_bad_input_is_one_line_exit_2(capsys, argv, needle):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and needle in err and "Traceback" not in err


def test_plot_functions_return_figures(vehicle):
    import numpy as np
    from matplotlib.figure import Figure

    from tracksusp.frequency import station_frequency_response, transmissibility
    from tracksusp.plots.frequency import plot_bode, plot_transmissibility

    curve = transmissibility(vehicle, 10.0, spatial_frequency=np.logspace(-2, 0, 40))
    assert isinstance(plot_transmissibility(curve), Figure)
    frds = [station_frequency_response(vehicle, 1, np.logspace(-1, 2, 50)), curve.frd()]
    fig = plot_bode(frds, labels=["station 1", "whole vehicle"])
    assert isinstance(fig, Figure) and len(fig.axes) == 2
