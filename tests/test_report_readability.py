"""The report people read first (issue 12): summary, footer, readable tables and figures.

Physics where there is physics: the phase of known transfer functions against their closed
forms, the Bode plot's static limit (the hull follows the road slope), the summary's natural
frequencies against python-control's poles of the hull model; and the properties the issue
names: no ``inf``/``-0.000``/``e+`` in a table, tables that fit the page, the footer's hash
equal to hashlib's, two builds with identical figures and pages but for the footer.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
import shutil
import subprocess

import control
import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.patches import Rectangle

from tracksusp import frequency as fr
from tracksusp import lti
from tracksusp.active.spec import controllers_for
from tracksusp.design import design_path, load_design, loads_design, m113_design
from tracksusp.linear.bands import critical_speed_bands
from tracksusp.paper.figures import FIG_HEIGHT, FIG_WAVELENGTH
from tracksusp.plots.active import plot_ride_speeds
from tracksusp.plots.frequency import phase_from_low_end, plot_bode, plot_transmissibility
from tracksusp.report import build_report
from tracksusp.report.blocks import Section, Table
from tracksusp.report.limits import PITCH_LIMIT_DEG
from tracksusp.report.provenance import design_hash, git_commit
from tracksusp.report.render import (
    PAGE_WIDTH_PX,
    estimated_width_px,
    format_cell,
    format_number,
    render_html,
    split_wide,
)
from tracksusp.report.sections.active import controller_table
from tracksusp.report.summary import summary_items

SECTIONS = ["vehicle", "paper", "frequency", "ride", "assumptions"]


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A quick report of a copy of the bundled M113 file (so its hash is the copy's)."""
    root = tmp_path_factory.mktemp("readable")
    src = root / "m113_copy.toml"
    shutil.copy(design_path("m113"), src)
    design = load_design(src)
    messages: list[str] = []
    out = root / "rep"
    metrics = build_report(design, out, quick=True, progress=messages.append, sections=SECTIONS)
    return out, metrics, src, messages


# --- phase ------------------------------------------------------------------------------------
def test_phase_unwraps_from_the_low_frequency_end_to_the_closed_form():
    """G = K e^{-jωτ}/(jω) (integrator, delay) has phase −90° − ωτ; G = K jω e^{-jωτ}
    (differentiator) +90° − ωτ: exactly, in degrees, however many turns the delay adds, and
    whatever order the frequencies come in."""
    w = np.geomspace(0.1, 200.0, 700)
    tau = 0.05  # ωτ reaches 10 rad: more than one and a half turns
    cases = [
        (2.5 * np.exp(-1j * w * tau) / (1j * w), -90.0),
        (0.7 * 1j * w * np.exp(-1j * w * tau), 90.0),
        (-3.0 * np.exp(-1j * w * tau) + 0j, 180.0),  # a negative gain: +180°, not −180°
    ]
    for h, at_zero in cases:
        want = at_zero - np.degrees(w * tau)
        assert phase_from_low_end(h) == pytest.approx(want, abs=1e-9)
        rev = phase_from_low_end(h[::-1], w[::-1])
        assert rev == pytest.approx(want[::-1], abs=1e-9)
    # anchoring at the high-frequency end instead is off by whole turns: the test can fail
    h = cases[1][0]
    high = np.degrees(np.unwrap(np.angle(h[::-1])))[::-1]
    assert abs(high[0] - 90.0) >= 359.0


def test_bode_figure_is_in_deg_per_m_and_follows_the_road_slope_at_low_frequency(vehicle):
    """Far below the pitch mode the hull follows the road: pitch = road slope, so per unit
    road height |φ|/h = 2π/λ = 2πf/V and the phase leads the road under the CG by +90°.
    Deviation: dynamic amplification r² and the damping lag 2ζr (r = f/f_pitch ≈ 0.05), and
    the sine's curvature over the wheelbase, (π·L/λ)² — all below 1 % / 3°."""
    speed = 30 / 3.6
    f = np.geomspace(0.05, 8.0, 200)
    whole = fr.transmissibility(vehicle, speed, frequency=f, output="pitch").frd()
    fig = plot_bode([whole], labels=["whole vehicle"], unit="rad/m")
    mag_ax, ph_ax = fig.axes[:2]
    mag = mag_ax.lines[0].get_ydata()
    phase = ph_ax.lines[0].get_ydata()
    assert "deg/m" in mag_ax.get_ylabel()
    assert mag[0] == pytest.approx(np.degrees(2 * np.pi * f[0] / speed), rel=0.01)
    assert phase[0] == pytest.approx(90.0, abs=3.0)
    # the station input at the rear: lifting the rear pitches the nose down, ±180° (not ±540°)
    rear = fr.station_frequency_response(vehicle, vehicle.n_stations, 2 * np.pi * f, "pitch")
    fig = plot_bode([rear], unit="rad/m")
    assert abs(fig.axes[1].lines[0].get_ydata()[0]) == pytest.approx(180.0, abs=3.0)


# --- numbers in tables --------------------------------------------------------------------------
def _parse(text: str) -> float:
    text = text.replace("\u202f", "")
    m = re.fullmatch(r"(-?[\d.]+)(?:×10([⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+))?", text)
    assert m, text
    exp = m.group(2) or "⁰"
    exp = int(exp.translate(str.maketrans("⁻⁰¹²³⁴⁵⁶⁷⁸⁹", "-0123456789")))
    return float(m.group(1)) * 10.0**exp


@settings(max_examples=400, deadline=None)
@given(
    st.floats(allow_nan=False, allow_infinity=False, min_value=-1e30, max_value=1e30),
    st.integers(1, 6),
)
def test_a_formatted_number_reads_back_to_its_value(x, sig):
    """No exponent notation, no negative zero, and the value to ``sig`` significant digits."""
    text = format_number(x, sig)
    assert "e" not in text and "inf" not in text and not re.fullmatch(r"-0(\.0*)?", text)
    back = _parse(text)
    assert back == pytest.approx(x, rel=0.5 * 10.0 ** (1 - sig) * (1 + 1e-9), abs=1e-300)
    if x != 0 and 1e-3 <= abs(x) < 1e6:
        assert "×" not in text


def test_cells_say_what_a_special_value_means():
    assert format_cell(float("nan")) == "–" and format_cell(None) == "–"
    assert format_cell(-0.0004, "{:.3f}") == "0.000"
    assert format_cell(2.729e4, "{:.4g}").replace("\u202f", " ") == "27 290"
    assert format_cell(True) == "yes"
    c = controller_table(controllers_for(m113_design()))
    skyhook = c[c["controller"] == "skyhook"].iloc[0]
    assert "inf" not in skyhook["bandwidth"] and "ideal" in skyhook["bandwidth"]


def test_report_tables_are_readable_and_fit_the_page(built):
    out, _, _, _ = built
    page = (out / "index.html").read_text(encoding="utf-8")
    cells = [re.sub("<[^>]+>", "", c) for c in re.findall(r"<td[^>]*>(.*?)</td>", page)]
    heads = re.findall(r"<th>(.*?)</th>", page)
    assert len(cells) > 200
    for c in cells:
        assert not re.search(r"\binf\b|\bnan\b|-0\.0+(?!\d)|\d[eE][+-]\d", c), c
    for h in heads:
        assert not re.search(r"\b[a-z]{2,}_[a-z]{2,}\b", h), h
    for table in re.findall(r"<table>.*?</table>", page, re.S):
        rows = [
            re.findall(r"<t[dh][^>]*>(.*?)</t[dh]>", r)
            for r in re.findall(r"<tr>(.*?)</tr>", table)
        ]
        frame = pd.DataFrame(rows[1:], columns=rows[0]) if len(rows) > 1 else None
        if frame is not None and frame.columns.is_unique:
            assert estimated_width_px(frame) <= PAGE_WIDTH_PX


def test_a_wide_table_is_split_with_its_key_columns_repeated():
    frame = pd.DataFrame({f"quantity number {k} (unit)": [1.2345e4, -3.0] for k in range(14)})
    frame.insert(0, "controller", ["lqr", "mpc"])
    parts = split_wide(Table("t", frame, "wide", keys=1))
    assert len(parts) >= 2
    assert all(p.frame.columns[0] == "controller" for p in parts)
    assert all(estimated_width_px(p.frame) <= PAGE_WIDTH_PX for p in parts)
    shown = [c for p in parts for c in p.frame.columns[1:]]
    assert shown == list(frame.columns[1:])


# --- summary, footer, progress ----------------------------------------------------------------
def test_summary_frequencies_are_the_hull_models_poles(built, vehicle):
    """python-control's own damping analysis of the hull StateSpace gives the summary's
    natural frequencies and damping ratios."""
    out, metrics, _, _ = built
    s = metrics["summary"]
    wn, zeta, _ = control.damp(lti.hull_model(vehicle), doprint=False)
    osc = zeta < 1
    pairs = sorted(
        set(zip(np.round(wn[osc] / (2 * np.pi), 12), np.round(zeta[osc], 12), strict=True))
    )
    got = sorted(
        zip(s["natural_frequencies_hz"].values(), s["damping_ratios"].values(), strict=True)
    )
    assert len(got) == len(pairs) == 2
    for (f_got, z_got), (f_want, z_want) in zip(got, pairs, strict=True):
        assert f_got == pytest.approx(f_want, rel=1e-9)
        assert z_got == pytest.approx(z_want, rel=1e-9)
    page = (out / "index.html").read_text(encoding="utf-8")
    box = re.search(r"<div class='summary'>(.*?)</div>", page, re.S).group(1)
    assert page.index("<div class='summary'>") < page.index("<nav>")
    for f_hz in s["natural_frequencies_hz"].values():
        assert f"{f_hz:.3g} Hz" in box
    bands = critical_speed_bands(
        vehicle, FIG_WAVELENGTH, FIG_HEIGHT, math.radians(PITCH_LIMIT_DEG), "pitch", 70 / 3.6
    )
    for lo, hi in bands.forbidden:
        assert f"{3.6 * lo:.1f}–{3.6 * hi:.1f}" in box
    assert "6 W ride-limited speed" in box


def test_footer_hash_is_the_design_files_sha256(built):
    out, metrics, src, _ = built
    want = hashlib.sha256(src.read_bytes()).hexdigest()
    assert metrics["report"]["design_sha256"] == want
    page = (out / "index.html").read_text(encoding="utf-8")
    footer = page[page.index("<footer>") :]
    assert want in footer and "tracksusp version" in footer and "git commit" in footer
    assert re.search(r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC", footer)
    assert want in (out / "report.md").read_text(encoding="utf-8")
    # the bundled design: named the same wherever tracksusp is installed
    bundled = hashlib.sha256(design_path("m113").read_bytes()).hexdigest()
    assert design_hash(m113_design()) == (bundled, "bundled m113.toml")
    # a design read from text: the hash of its canonical TOML; a design made in code: none
    text = design_path("m113").read_text(encoding="utf-8")
    d = loads_design(text)
    assert design_hash(d) == (hashlib.sha256(d.to_toml().encode()).hexdigest(), "canonical TOML")
    assert design_hash(d.replace(document={}, source=""))[0] == "none"


def test_git_commit_never_fails(tmp_path):
    assert git_commit(tmp_path) == "unknown"  # not a checkout
    assert git_commit(tmp_path / "missing") == "unknown"
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=False
        )
    except OSError:
        pytest.skip("no git")
    if head.returncode == 0:
        assert git_commit(".").split()[0] == head.stdout.strip()


def test_progress_lines_carry_elapsed_seconds(built):
    *_, messages = built
    times = [float(re.match(r"\s*(\d+\.\d) s  ", m).group(1)) for m in messages]
    assert times == sorted(times)
    for name in SECTIONS:
        assert any(re.search(rf"section {name} done in \d+\.\d s", m) for m in messages)


def test_two_builds_differ_only_in_the_footers_date_and_elapsed_time(built, tmp_path):
    out, _, src, _ = built
    again = tmp_path / "again"
    build_report(load_design(src), again, quick=True, progress=None, sections=SECTIONS)
    figs = sorted(p.name for p in (out / "figures").iterdir())
    assert figs == sorted(p.name for p in (again / "figures").iterdir())
    for name in figs:
        assert (out / "figures" / name).read_bytes() == (again / "figures" / name).read_bytes()
    for page in ("index.html", "report.md"):
        a, b = ((d / page).read_text(encoding="utf-8") for d in (out, again))
        strip = re.compile(r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC|\d+ s \(quick mode\)")
        assert strip.sub("", a) == strip.sub("", b)
    ma, mb = (json.loads((d / "metrics.json").read_text()) for d in (out, again))
    for m in (ma, mb):
        m["report"].pop("date"), m["report"].pop("elapsed_s")
    assert ma == mb


# --- figures and boxes --------------------------------------------------------------------------
def test_not_reached_bars_stay_inside_the_searched_range():
    rs = pd.DataFrame(
        {
            "road_class": ["D", "D", "E", "E"],
            "controller": ["passive", "lqr", "passive", "lqr"],
            "speed_kmh": [54.6, math.inf, 11.1, 59.1],
            "status": ["found", "not_reached", "found", "found"],
        }
    )
    fig = plot_ride_speeds(rs, speed_range_kmh=(3.6, 90.0))
    ax = fig.axes[0]
    bars = [p for p in ax.patches if isinstance(p, Rectangle)]
    heights = sorted(round(b.get_height(), 6) for b in bars)
    assert heights == [11.1, 54.6, 59.1, 90.0]
    assert any("not" in t.get_text() and "reached" in t.get_text() for t in ax.texts)
    # the legend sits outside the axes
    assert fig.legends and not ax.get_legend()


def test_a_warning_is_a_visible_box():
    s = Section("x")
    s.warning("LQG worse than passive on class_c at 20 km/h (21.7 W against 3.1 W)")
    page = render_html([s], "t", "")
    assert "class='warning'" in page and "21.7 W" in page


def test_each_controller_is_described_by_its_own_actuators():
    """The skyhook's semi-active dampers are not the LQR's actuators (issue 12: §5 showed the
    skyhook's stations 1, 2, 5 for every controller)."""
    design = load_design(design_path("m113_active"))
    ctrls = controllers_for(design)
    table = controller_table(ctrls)
    assert len(table) == len(ctrls)
    rows = dict(zip(ctrls, (r for _, r in table.iterrows()), strict=True))
    for name, c in ctrls.items():
        row = rows[name]
        assert row["controller"].split()[0] == name
        if c.actuator is None:
            assert row["stations (both sides)"] == "none"
            continue
        assert row["stations (both sides)"] == ", ".join(map(str, c.actuator.stations))
        assert float(row["force limit (kN)"]) == pytest.approx(
            c.actuator.force_limit / 1e3, rel=5e-3
        )
        assert c.wheels in row["design model"]
    assert rows["lqr"]["stations (both sides)"] != rows["skyhook"]["stations (both sides)"]


def test_summary_names_the_controller_with_the_largest_mean_reduction():
    """Chosen by the mean absorbed-power reduction over the road cases; a controller within
    half a percentage point is named beside it; passive is never a candidate."""
    rows = [
        {"controller": "passive", "absorbed_power_reduction": 0.0, "pitch_acc_reduction": 0.0},
        {"controller": "lqr", "absorbed_power_reduction": 0.90, "pitch_acc_reduction": 0.8},
        {"controller": "lqr", "absorbed_power_reduction": 0.70, "pitch_acc_reduction": 0.6},
        {"controller": "mpc", "absorbed_power_reduction": 0.99, "pitch_acc_reduction": 0.5},
        {"controller": "mpc", "absorbed_power_reduction": 0.604, "pitch_acc_reduction": 0.5},
        {"controller": "skyhook", "absorbed_power_reduction": 0.3, "pitch_acc_reduction": 0.2},
        {"controller": "skyhook", "absorbed_power_reduction": 0.3, "pitch_acc_reduction": 0.2},
    ]
    items, record = summary_items({"active": {"comparison": rows}})
    assert record["best_controller"] == "lqr"  # 0.80 against mpc 0.797 and skyhook 0.30
    assert record["best_reduction"] == pytest.approx(0.80)
    assert record["best_pitch_acc_reduction"] == pytest.approx(0.70)
    text = dict(items)["Best controller"]
    assert "80 %" in text and "70 %" in text and "mpc within half a percentage point" in text


def test_transmissibility_against_wavelength_unwraps_from_the_long_wavelengths(vehicle):
    """On a wavelength axis the low-frequency end is the longest wavelength: there the hull
    follows the road slope and the pitch phase is +90° (r = V/(λ f_pitch) ≈ 0.2 at 40 m and
    30 km/h: damping lag 2ζr/(1 − r²) ≈ 8°); unwrapping from the short-wavelength end instead
    adds whole turns."""
    lam = np.linspace(2.0, 40.0, 200)
    c = fr.transmissibility(vehicle, 30 / 3.6, wavelength=lam, output="pitch")
    fig = plot_transmissibility(c)
    phase = fig.axes[1].lines[0].get_ydata()
    r = (30 / 3.6) / (lam[-1] * 1.057)
    lag = math.degrees(math.atan(2 * 0.354 * r / (1 - r**2)))
    assert phase[-1] == pytest.approx(90.0, abs=1.5 * lag)
    assert -180.0 < phase[-1] <= 180.0


def test_summary_names_the_best_semi_active_law_and_the_least_robust_controller():
    """The summary box reads the sections' own numbers: the semi-active law with the largest
    mean absorbed-power reduction (means taken here), the controller with the largest worst
    ratio to nominal, and the smallest disk margin with its case."""
    from tracksusp.report.summary import summary_items

    rows = [
        {
            "kind": "semi-active",
            "controller": "a",
            "absorbed_power_reduction": 0.5,
            "dissipated_power": 1e3,
        },
        {
            "kind": "semi-active",
            "controller": "a",
            "absorbed_power_reduction": 0.7,
            "dissipated_power": 2e3,
        },
        {
            "kind": "semi-active",
            "controller": "b",
            "absorbed_power_reduction": 0.55,
            "dissipated_power": 3e3,
        },
        {
            "kind": "active",
            "controller": "lqr",
            "absorbed_power_reduction": 0.99,
            "dissipated_power": 0.0,
        },
    ]
    metrics = {
        "semiactive": {"comparison": rows},
        "robustness": {
            "worst_pitch_acc_ratio": {"passive": 1.0, "lqr": 2.9, "skyhook": 1.3},
            "min_disk_margin": {"lqr/nominal": 0.74, "lqg/troops": 0.42},
            "unstable_loops": 0,
            "failed_runs": 0,
        },
    }
    items, record = summary_items(metrics)
    text = dict(items)
    assert (
        record["best_semi_active"] == "a"
        and abs(record["best_semi_active_reduction"] - 0.6) < 1e-12
    )
    assert (
        "**a**" in text["Best semi-active damper law"]
        and "1.0–2.0 kW" in text["Best semi-active damper law"]
    )
    assert "**lqr** ×2.90" in text["Robustness"] and "**skyhook** ×1.30" in text["Robustness"]
    assert "α = 0.42 (lqg, troops)" in text["Robustness"]
