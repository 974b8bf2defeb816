"""A second bundled vehicle through the CLI (issue 12): the 6-wheel Marder, and the same vehicle
without an ``[active]`` table (the case that hung the report: default actuators from the
vehicle), through ``compare --quick``, ``ride-speed`` and ``report --quick``, run as a user
would (``python -m tracksusp.cli``), with physical checks on what they print.

CI time (2-core machine, unloaded; user + system time of the subprocesses): compare about 10 s,
ride-speed about 3 s, report --quick about 75 s (54 s wall).
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import tracksusp
from tracksusp.design import load_design
from tracksusp.vehicle import GRAVITY

SRC = Path(tracksusp.__file__).resolve().parents[1]
DESIGNS = Path(tracksusp.__file__).resolve().parent / "designs"


def cli(*args, timeout=600) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(SRC) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    return subprocess.run(
        [sys.executable, "-m", "tracksusp.cli", *map(str, args)],
        capture_output=True,
        text=True,
        env=env,
        timeout=timeout,
    )


@pytest.fixture(scope="module")
def six_wheel(tmp_path_factory) -> Path:
    """The bundled Marder without its ``[active]`` table (issue 12's 6-wheel design)."""
    text = (DESIGNS / "marder.toml").read_text()
    text = re.sub(r"\n\[active\]\n.*?\n\n", "\n\n", text, flags=re.S)
    text = re.sub(r'\n"active\.force_limit" = [^\n]*', "", text)
    text = text.replace('name = "marder"', 'name = "six_wheel"')
    assert "[active]" not in text
    path = tmp_path_factory.mktemp("six_wheel") / "six_wheel.toml"
    path.write_text(text)
    return path


def _static_loads(vehicle) -> np.ndarray:
    """Static station loads per side of the rigid hull on linear springs, by hand: vertical
    and moment balance about the CG give the bounce and pitch deflection."""
    k = np.array([s.stiffness for s in vehicle.stations])
    x = np.array([s.x for s in vehicle.stations])
    K = 2 * np.array([[k.sum(), (k * x).sum()], [(k * x).sum(), (k * x * x).sum()]])
    z, phi = np.linalg.solve(K, [vehicle.sprung_mass * GRAVITY, 0.0])
    return k * (z + phi * x)


def test_compare_quick_six_wheel_default_actuators(six_wheel, tmp_path):
    """``compare --quick`` on the 6-wheel design with default actuators: exit 0; the actuator
    force never exceeds 1.3 x the largest static station load (computed here); LQR and MPC
    reduce pitch acceleration against passive; the LQG with default settings is worse than
    passive on the sine road at 30 km/h (more absorbed power) and that row carries a warning,
    printed below the table, while on class D it helps and is not flagged."""
    csv = tmp_path / "table.csv"
    r = cli("compare", six_wheel, "--quick", "--road", "sine_8m", "--road", "class_d", "--controllers", "lqr,lqg,mpc",
            "--csv", csv)  # fmt: skip
    assert r.returncode == 0, r.stderr
    t = pd.read_csv(csv, keep_default_na=False, na_values=[""])
    t["warning"] = t["warning"].fillna("")
    limit = 1.3 * float(np.max(_static_loads(load_design(six_wheel).vehicle)))
    assert t["force_peak"].max() <= limit * (1 + 1e-6)
    assert t["force_peak"].max() > 0.5 * limit  # the actuators are used, near their bound
    passive = t[t.controller == "passive"].set_index(["road", "speed_kmh"])
    for ctrl in ("lqr", "mpc"):
        rows = t[t.controller == ctrl]
        ref = passive.loc[list(zip(rows.road, rows.speed_kmh, strict=True)), "pitch_acc_rms"]
        assert np.all(rows.pitch_acc_rms.to_numpy() < ref.to_numpy())
    worse = t[(t.controller == "lqg") & (t.road == "sine_8m") & (t.speed_kmh.round() == 30)]
    assert len(worse) == 1
    w = worse.iloc[0]
    assert w.absorbed_power > 2 * passive.loc[("sine_8m", w.speed_kmh), "absorbed_power"]
    assert w.warning.startswith("worse than passive")
    good = t[(t.controller == "lqg") & (t.road == "class_d")]
    p_ref = passive.loc[list(zip(good.road, good.speed_kmh, strict=True)), "absorbed_power"]
    assert np.all(good.absorbed_power.to_numpy() < 0.5 * p_ref.to_numpy())
    assert (good.warning == "").all()
    printed = [ln for ln in r.stdout.splitlines() if ln.startswith("warning: ")]
    assert any("lqg" in ln and "sine_8m at 30 km/h" in ln for ln in printed)
    assert not any("class_d" in ln and "lqg" in ln for ln in printed)
    assert "qp_handovers" in t and (t.qp_handovers >= 0).all()


def test_ride_speed_six_wheel(six_wheel):
    """``ride-speed --json`` on the 6-wheel design: exit 0; every speed is inside the searched
    range, or null with status ``not_reached`` (class A: too smooth for 6 W below the top
    speed); the 6 W speed falls as the road gets rougher."""
    r = cli("ride-speed", six_wheel, "--road", "A", "--road", "D", "--road", "F", "--json")
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)["rows"]
    assert rows
    for row in rows:
        lo, hi = row["speed_min_kmh"], row["speed_max_kmh"]
        if row["status"] == "found":
            assert lo - 1e-9 <= row["speed_kmh"] <= hi + 1e-9
        else:
            assert row["speed_kmh"] is None or not math.isfinite(row["speed_kmh"])
            assert row["status"] in ("not_reached", "exceeded")
    six = {row["road_class"]: row for row in rows if row["criterion"] == "6 W"}
    assert six["A"]["status"] == "not_reached"
    assert six["D"]["status"] == six["F"]["status"] == "found"
    assert six["F"]["speed_kmh"] < six["D"]["speed_kmh"]


def test_report_quick_six_wheel(tmp_path):
    """``report --quick`` on the bundled Marder: exit 0, and the natural frequencies in
    metrics.json are the undamped modes of the rigid hull on its springs (computed here from
    mass, pitch inertia, station stiffness and position) and the modes python-control finds
    in the linear model."""
    import control

    from tracksusp.linear import linear_model

    out = tmp_path / "rep"
    r = cli("report", "marder", "--quick", "-o", out, timeout=1200)
    assert r.returncode == 0, r.stderr[-2000:]
    metrics = json.loads((out / "metrics.json").read_text())["paper"]
    v = load_design("marder").vehicle
    k = np.array([s.stiffness for s in v.stations])
    x = np.array([s.x for s in v.stations])
    K = 2 * np.array([[k.sum(), (k * x).sum()], [(k * x).sum(), (k * x * x).sum()]])
    M = np.diag([v.sprung_mass, v.pitch_inertia])
    f0 = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(M, K)).real)) / (2 * np.pi)
    np.testing.assert_allclose(sorted(metrics["coupled_undamped_hz"]), f0, rtol=1e-9)
    wn, _, _ = control.damp(linear_model(v).system, doprint=False)
    fn = np.unique(np.round(wn / (2 * np.pi), 9))
    for mode in ("pitch", "bounce"):
        assert np.min(np.abs(fn - metrics["coupled_modes"][mode]["f_n_hz"])) < 1e-6


def test_static_loads_by_hand_match_the_design_sanity_check():
    """The hand-computed static loads carry the vehicle's weight (both sides) with no moment
    about the CG: the check the default actuator size above relies on."""
    v = load_design("marder").vehicle
    loads = _static_loads(v)
    x = np.array([s.x for s in v.stations])
    assert abs(2 * loads.sum() - v.sprung_mass * GRAVITY) < 1e-9 * v.sprung_mass * GRAVITY
    assert abs(2 * (loads * x).sum()) < 1e-9 * v.sprung_mass * GRAVITY * np.abs(x).max()
