"""The paper package: its public spellings, its layering, and where the paper departs from the
exact models (the paper's amplitude against the 1-DOF and coupled pitch models)."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

import tracksusp.analytic
import tracksusp.study
from tracksusp.paper import analytic, figures, study

SRC = Path(__file__).resolve().parents[1] / "src" / "tracksusp"


def test_public_spellings_are_the_paper_modules():
    for name in tracksusp.analytic.__all__:
        assert getattr(tracksusp.analytic, name) is getattr(analytic, name)
    # the paper's study lives in tracksusp.paper.study only: the study machinery is below it
    for name in ("paper_figure", "paper_study", "PaperCase", "PAPER_CASE", "FigureData", "FIGURES"):
        assert not hasattr(tracksusp.study, name)
        assert name in study.__all__


def _imports(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return out


def test_layering_of_paper_and_report():
    """The paper and the report never import the CLI; only callers import report.build; the
    study machinery does not import the paper at import time."""
    for folder in ("paper", "report"):
        for path in (SRC / folder).rglob("*.py"):
            mods = _imports(path)
            assert not any(m.startswith(("tracksusp.cli", "tracksusp.commands")) for m in mods), (
                path
            )
            if folder == "report" and path.name not in ("__init__.py", "build.py"):
                assert "tracksusp.report.build" not in mods, path
    code = (
        "import sys, tracksusp.study; "
        "assert 'tracksusp.paper.study' not in sys.modules; "
        "import tracksusp.paper.study"
    )
    subprocess.run([sys.executable, "-c", code], check=True, env=_env())
    # the paper's study imported first (before tracksusp.study) works too
    subprocess.run([sys.executable, "-c", "import tracksusp.paper.study"], check=True, env=_env())


def _env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(SRC.parent) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def test_paper_against_exact_symmetric_layout_agrees(sym_vehicle):
    """For a layout symmetric about the CG the coupling b vanishes and the paper's E and D are
    exact: the paper, the 1-DOF pitch model and the coupled model give one amplitude."""
    rows = figures.paper_against_exact(sym_vehicle, speeds_kmh=(15.0, 30.0, 45.0))
    for r in rows:
        assert r.one_dof == pytest.approx(r.coupled, rel=1e-9)
        assert r.paper == pytest.approx(r.coupled, rel=1e-9)
        assert abs(r.paper_error) < 1e-9


def test_paper_against_exact_m113_differs_by_a_few_percent(vehicle):
    rows = figures.paper_against_exact(vehicle, speeds_kmh=(20.0, 30.0))
    assert [r.speed_kmh for r in rows] == [20.0, 30.0]
    for r in rows:
        assert r.paper == pytest.approx(
            analytic.forced_pitch_amplitude(vehicle, r.speed_kmh / 3.6, 8.0, 0.1)
        )
        assert 1e-3 < abs(r.paper_error) < 0.1


def test_real_characteristics_vehicle(vehicle):
    real, borrowed = figures.real_characteristics_vehicle(vehicle)
    assert borrowed and all(st.spring_force is not None for st in real.stations)
    again, borrowed_again = figures.real_characteristics_vehicle(real)
    assert again is real and not borrowed_again
