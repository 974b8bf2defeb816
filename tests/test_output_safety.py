"""Nothing is lost: output names, `-o` targets, stale temporaries, file modes, `--resume`.

Each test here failed on the code before the data-loss fix (a design name used as a path
deleted that folder; ``report -o FILE`` replaced the file; ``--resume`` on another sweep's
CSV or on a CSV cut mid-row dropped rows or kept a half row as done).
"""

from __future__ import annotations

import functools
import os
import stat
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tracksusp.cli import main
from tracksusp.design import design_path, loads_design
from tracksusp.errors import DesignError
from tracksusp.fileio import MARKER, atomic_directory, check_output_folder, safe_folder_name
from tracksusp.report import build_report
from tracksusp.study.engine import make_cases, run_cases, sweep_id


def _m113_text_named(name: str) -> str:
    text = design_path("m113").read_text()
    return text.replace('name = "m113"', f'name = "{name}"', 1)


@pytest.mark.parametrize("name", ["/tmp/victim", "../../victim", "a.b", "x/y", "", " m113"])
def test_a_design_name_that_is_a_path_is_refused(name):
    text = _m113_text_named(name)
    assert f'name = "{name}"' in text
    with pytest.raises(DesignError, match="design.name"):
        loads_design(text)


def test_report_of_a_path_named_design_touches_nothing(tmp_path, capsys, monkeypatch):
    victim = tmp_path / "victim"
    victim.mkdir()
    (victim / "thesis.tex").write_text("years of work")
    design = tmp_path / "evil.toml"
    design.write_text(_m113_text_named(str(victim)))
    monkeypatch.chdir(tmp_path)
    assert main(["report", str(design), "--quick"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "design.name" in err
    assert (victim / "thesis.tex").read_text() == "years of work"


@given(st.text(max_size=40))
def test_safe_folder_name_is_one_harmless_component(name):
    out = safe_folder_name(name)
    assert out and out not in (".", "..")
    assert "/" not in out and "\\" not in out and "\0" not in out
    assert Path(out).name == out and not out.startswith(".")


def test_report_refuses_a_file_as_output_before_computing(tmp_path, capsys):
    target = tmp_path / "notes.txt"
    target.write_text("keep me")
    assert main(["report", "-o", str(target), "--quick"]) == 2
    err = capsys.readouterr().err
    assert "--output" in err and "file" in err
    assert target.read_text() == "keep me"


def test_report_refuses_a_foreign_folder_unless_forced(tmp_path, capsys, vehicle):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "data.csv").write_text("1,2,3\n")
    assert main(["report", "-o", str(folder), "--quick"]) == 2
    assert "--force" in capsys.readouterr().err
    assert (folder / "data.csv").read_text() == "1,2,3\n"
    with pytest.raises(DesignError, match="output"):
        build_report(vehicle, folder, quick=True, progress=None, sections=["vehicle"])
    build_report(vehicle, folder, quick=True, progress=None, sections=["vehicle"], force=True)
    assert (folder / "index.html").is_file() and (folder / MARKER).is_file()
    assert not (folder / "data.csv").exists()
    # a tracksusp output is replaced without --force
    build_report(vehicle, folder, quick=True, progress=None, sections=["vehicle"])
    assert (folder / MARKER).is_file()


def test_the_folder_of_the_committed_report_counts_as_a_tracksusp_output():
    committed = Path(__file__).resolve().parents[1] / "reports" / "m113"
    if not committed.is_dir():
        pytest.skip("no committed report in this tree")
    assert check_output_folder(committed) == committed


def test_stale_temporaries_of_killed_runs_are_removed(tmp_path):
    dead = 2**22 + 12345  # above Linux's pid_max: never a live process
    stale_tmp = tmp_path / f".rep.tmp.{dead}.abcd"
    stale_old = tmp_path / f".rep.old.{dead}"
    live = tmp_path / f".rep.tmp.{os.getpid()}.keep"
    for d in (stale_tmp, stale_old, live):
        d.mkdir()
        (d / "x").write_text("partial")
    with atomic_directory(tmp_path / "rep") as tmp:
        (tmp / "a.txt").write_text("new")
    assert not stale_tmp.exists() and not stale_old.exists()
    assert live.exists(), "a temporary of a running process must be left alone"
    assert (tmp_path / "rep" / "a.txt").read_text() == "new"


@pytest.mark.parametrize("mask", [0o022, 0o027])
def test_output_modes_follow_the_umask(tmp_path, mask):
    old = os.umask(mask)
    try:
        with atomic_directory(tmp_path / "rep") as tmp:
            (tmp / "sub").mkdir()
            (tmp / "sub" / "f.txt").write_text("x")
        csv = tmp_path / "s.csv"
        run_cases(_square, make_cases({"x": [1, 2]}), executor="serial", out=csv, progress=False)
    finally:
        os.umask(old)
    mode = lambda p: stat.S_IMODE(p.stat().st_mode)  # noqa: E731
    assert mode(tmp_path / "rep") == 0o777 & ~mask
    assert mode(tmp_path / "rep" / "sub") == 0o777 & ~mask
    assert mode(tmp_path / "rep" / "sub" / "f.txt") == 0o666 & ~mask
    assert mode(csv) == 0o666 & ~mask


def _square(case):
    return {"x2": float(case.values["x"]) ** 2}


def test_resume_refuses_another_sweeps_csv_and_leaves_it_alone(tmp_path):
    out = tmp_path / "a.csv"
    run_cases(_square, make_cases({"x": [1, 2, 3]}, seed=1), executor="serial", out=out)
    before = out.read_bytes()
    other = make_cases({"x": [4, 5]}, seed=1)
    assert sweep_id(other) != pd.read_csv(out)["sweep"].iloc[0]
    with pytest.raises(DesignError, match="resume"):
        run_cases(_square, other, executor="serial", out=out, resume=True)
    assert out.read_bytes() == before


def test_resume_refuses_a_csv_of_another_program(tmp_path):
    out = tmp_path / "a.csv"
    out.write_text("time,value\n0,1\n")
    with pytest.raises(DesignError, match="resume"):
        run_cases(_square, make_cases({"x": [1]}), executor="serial", out=out, resume=True)
    assert out.read_text() == "time,value\n0,1\n"


@pytest.mark.parametrize("cut", [1, 5, 12])
def test_resume_recomputes_a_row_cut_mid_write(tmp_path, cut):
    cases = make_cases({"x": [1, 2, 3, 4]}, seed=3)
    full = tmp_path / "full.csv"
    fresh = run_cases(_square, cases, executor="serial", out=full, progress=False)
    data = full.read_bytes()
    cut_file = tmp_path / "cut.csv"
    cut_file.write_bytes(data[: len(data) - cut])  # a kill during the last row's write
    calls = []

    def counting(case):
        calls.append(case.index)
        return _square(case)

    resumed = run_cases(counting, cases, executor="serial", out=cut_file, resume=True)
    assert calls == [3], "only the cut row is recomputed"
    assert not resumed.isna().any().any()
    np.testing.assert_allclose(resumed["x2"], fresh["x2"])
    pd.testing.assert_frame_equal(pd.read_csv(cut_file), pd.read_csv(full))


def test_cli_resume_on_a_foreign_csv_exits_2_and_keeps_it(tmp_path, capsys):
    out = tmp_path / "r.csv"
    base = ["sweep", "--param", "stiffness_scale=0.8:1.2:2", "--road", "D", "-o", str(out)]
    assert main([*base, "--speed-kmh", "20", "--workers", "1"]) == 0
    before = out.read_bytes()
    assert main([*base, "--speed-kmh", "30", "--workers", "1", "--resume"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "resume" in err
    assert out.read_bytes() == before


def test_sweep_output_that_is_a_folder_is_refused(tmp_path):
    with pytest.raises(DesignError, match="folder"):
        run_cases(functools.partial(_square), make_cases({"x": [1]}), out=tmp_path)


# ---------------------------------------------------------------------------------------------
# physical sanity of a design (issue 12: garbage accepted with exit 0)
# ---------------------------------------------------------------------------------------------
def _m113_text() -> str:
    return design_path("m113").read_text()


def test_all_stations_ahead_of_the_cg_are_refused():
    text = _m113_text()
    for old, new in (("x = 1.3085", "x = 4.3085"), ("x = 0.6415", "x = 3.6415"),
                     ("x = -0.0255", "x = 2.9745"), ("x = -0.692", "x = 2.308"),
                     ("x = -1.3585", "x = 1.6415")):  # fmt: skip
        text = text.replace(old, new, 1)
    with pytest.raises(DesignError, match="behind the centre of gravity"):
        loads_design(text)


def test_springs_too_weak_for_the_hull_are_refused():
    """133 N/m instead of 133 kN/m: the linear rest state would sink the hull ~58 m
    (m·g / Σ2C), far beyond any travel; the check names the springs, the pitch and the
    compression."""
    text = _m113_text().replace("stiffness = 133.0e3", "stiffness = 133.0", 1)
    with pytest.raises(DesignError, match="springs that carry the hull"):
        loads_design(text)


def test_stations_bunched_together_are_refused():
    """Five stations within 4 µm of each other: the pitch stiffness Σ2C·x² all but vanishes, a
    pitch mode near 0 Hz."""
    text = _m113_text()
    for old, new in (("x = 1.3085", "x = 0.000002"), ("x = 0.6415", "x = 0.000001"),
                     ("x = -0.0255", "x = 0.0"), ("x = -0.692", "x = -0.000001"),
                     ("x = -1.3585", "x = -0.000002")):  # fmt: skip
        text = text.replace(old, new, 1)
    with pytest.raises(DesignError, match="0.1 Hz"):
        loads_design(text)


def test_a_hull_that_flips_is_a_numerical_failure_not_numbers(capsys):
    """An initial pitch of 1e6° and class H at 500 km/h were printed as results (r.m.s.
    1,000,440°; 701° of pitch): beyond ±45° the run is refused, naming the angle and time."""
    import math

    import tracksusp
    from tracksusp.errors import NumericalError
    from tracksusp.road import Iso8608Road

    v = tracksusp.m113()
    with pytest.raises(NumericalError, match="beyond ±45°"):  # an AttitudeError
        tracksusp.simulate(v, None, 10.0, 2.0, "nonlinear", phi0=math.radians(1e6))
    with pytest.raises(NumericalError, match="pitched"):
        tracksusp.simulate(v, Iso8608Road("H", 3000.0, seed=1), 500 / 3.6, 5.0, "nonlinear")
    rc = main(["simulate", "--road", "iso:H", "--speed-kmh", "500", "--duration", "5",
               "--model", "nonlinear"])  # fmt: skip
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 3 and len(err) == 1 and "45°" in err[0]


def test_a_folder_that_cannot_be_made_is_refused_before_computing(tmp_path):
    """/proc takes no new folders, even for root (``os.access`` says it may): the report is
    refused at once (exit 2, one line), nothing computed; a read-only folder likewise."""
    import subprocess
    import sys
    import time

    t0 = time.monotonic()
    r = subprocess.run(
        [sys.executable, "-m", "tracksusp.cli", "report", "--quick", "-o", "/proc/tracksusp_x"],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "writable" in r.stderr and time.monotonic() - t0 < 30.0
    from tracksusp.fileio import check_output_folder

    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        if os.geteuid() != 0:  # root ignores the mode bits; /proc above covers root
            with pytest.raises(DesignError, match="writable"):
                check_output_folder(ro / "rep")
    finally:
        ro.chmod(0o700)
