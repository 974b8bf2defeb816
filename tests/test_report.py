"""The report: every referenced figure exists and is non-empty; metrics.json equals the API."""

from __future__ import annotations

import json
import math
import re

import pytest

from tracksusp import analytic
from tracksusp.cli import main
from tracksusp.design import m113_design
from tracksusp.frequency import critical_speed_bands, resonance_speeds
from tracksusp.linear.modes import modes
from tracksusp.report import build_report
from tracksusp.report.limits import PITCH_LIMIT_DEG
from tracksusp.report.sections import SECTIONS

QUICK_SECTIONS = ["vehicle", "paper", "frequency", "assumptions"]


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory, vehicle):
    out = tmp_path_factory.mktemp("report") / "m113"
    metrics = build_report(m113_design(), out, quick=True, progress=None, sections=QUICK_SECTIONS)
    return out, metrics


def test_every_figure_the_html_references_exists(quick_report):
    out, _ = quick_report
    page = (out / "index.html").read_text()
    refs = set(re.findall(r"(?:src|href)='(figures/[^']+|data/[^']+)'", page))
    refs |= set(re.findall(r'href="(data/[^"]+)"', page))
    assert any(r.endswith(".png") for r in refs) and any(r.endswith(".csv") for r in refs)
    for ref in refs:
        path = out / ref
        assert path.is_file(), ref
        assert path.stat().st_size > 0, ref
    md = (out / "report.md").read_text()
    for ref in re.findall(r"\]\((figures/[^)]+)\)", md):
        assert (out / ref).stat().st_size > 0
    assert not list(out.parent.glob(".m113.tmp.*")), "temporary folder left behind"


def test_metrics_json_equals_the_api(quick_report, vehicle):
    out, returned = quick_report
    m = json.loads((out / "metrics.json").read_text())
    p = m["paper"]
    assert p["pitch_natural_frequency_hz"] == pytest.approx(
        analytic.pitch_natural_frequency(vehicle) / (2 * math.pi), rel=1e-12
    )
    assert p["pitch_damping_rate"] == pytest.approx(analytic.pitch_damping_rate(vehicle), rel=1e-12)
    for name, mode in ((mo.name, mo) for mo in modes(vehicle)):
        assert p["coupled_modes"][name]["zeta"] == pytest.approx(mode.damping_ratio, rel=1e-12)
    assert p["decrement_to_mu"]["4.0"] == pytest.approx(
        analytic.damping_from_decrement(vehicle, 4.0)
    )
    f = m["frequency"]
    lam = f["band_wavelengths"]
    rs = {r.mode: r for r in resonance_speeds(vehicle, lam)}
    assert f["resonance_speeds_kmh"]["pitch"]["speed_kmh"] == pytest.approx(
        list(3.6 * rs["pitch"].speed)
    )
    bands = critical_speed_bands(
        vehicle, lam, f["height"], math.radians(PITCH_LIMIT_DEG), "pitch", max_speed=70 / 3.6
    )
    for got, b in zip(f["pitch_forbidden_kmh"], bands, strict=True):
        want = [3.6 * e for band in b.forbidden for e in band]
        assert [e for band in got for e in band] == pytest.approx(want, abs=1e-9)
    assert m["vehicle"]["stations_x"] == list(vehicle.x)
    # the design's sine road case (a Design field, not part of the vehicle) reaches the report
    sine = m113_design().roads["sine_8m"].road
    assert set(f["road_cases"]) == {"sine_8m"}
    b = critical_speed_bands(
        vehicle, sine.wavelength, sine.h, math.radians(PITCH_LIMIT_DEG), "pitch", max_speed=70 / 3.6
    )
    want = [3.6 * e for band in b.forbidden for e in band]
    got = [e for band in f["road_cases"]["sine_8m"]["forbidden_kmh"] for e in band]
    assert got == pytest.approx(want, abs=1e-9)


def test_rebuilding_gives_byte_identical_figures(quick_report, vehicle, tmp_path):
    """Regenerating a report does not rewrite figures whose content did not change (issue 12):
    fixed SVG hash salt, no dates in SVG or PNG."""
    first, _ = quick_report
    again = tmp_path / "m113"
    build_report(m113_design(), again, quick=True, progress=None, sections=QUICK_SECTIONS)
    names = sorted(p.name for p in (first / "figures").iterdir())
    assert any(n.endswith(".svg") for n in names) and any(n.endswith(".png") for n in names)
    assert names == sorted(p.name for p in (again / "figures").iterdir())
    for name in names:
        a = (first / "figures" / name).read_bytes()
        assert a == (again / "figures" / name).read_bytes(), name
    assert b"<dc:date>" not in (first / "figures" / "layout.svg").read_bytes()


def test_interrupted_build_keeps_the_last_good_report(tmp_path, vehicle, monkeypatch):
    out = tmp_path / "rep"
    build_report(vehicle, out, quick=True, progress=None, sections=["vehicle"])
    before = (out / "index.html").read_text()

    def boom(ctx):
        raise KeyboardInterrupt

    monkeypatch.setitem(SECTIONS, "paper", boom)
    with pytest.raises(KeyboardInterrupt):
        build_report(vehicle, out, quick=True, progress=None, sections=["vehicle", "paper"])
    assert (out / "index.html").read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]


def test_report_cli_bad_design_is_one_line(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[vehicle]\nsprung_mass = -1\n")
    assert main(["report", str(bad), "-o", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "vehicle." in err[0]
