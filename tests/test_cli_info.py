"""``tracksusp info`` and the CLI's error contract (one line, exit code 2)."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from tracksusp import analytic
from tracksusp.cli import main
from tracksusp.linear.modes import modes


def test_info_json_matches_the_api(capsys, vehicle):
    assert main(["info", "--json", "--decrement", "4"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["paper"]["pitch_natural_frequency_hz"] == pytest.approx(
        analytic.pitch_natural_frequency(vehicle) / (2 * math.pi)
    )
    assert data["decrement"]["damper_coefficient_Ns_per_m"] == pytest.approx(
        analytic.damping_from_decrement(vehicle, 4.0)
    )
    by_mode = {m["mode"]: m for m in data["rows"]}
    for m in modes(vehicle):
        assert by_mode[m.name]["damping_ratio"] == pytest.approx(m.damping_ratio)


def test_info_text_output(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "pitch" in out and "Hz" in out and "static deflection" in out


@pytest.mark.parametrize(
    "argv",
    [
        ["info", "missing.toml"],
        ["info", "--decrement", "0.5"],
        ["info", "--decrement", "abc"],
        ["nosuchcommand"],
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv):
    proc = subprocess.run(
        [sys.executable, "-m", "tracksusp.cli", *argv], capture_output=True, text=True
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "Traceback" not in proc.stderr


def test_version_and_help(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    assert "tracksusp" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["info", "--help"])
    assert "examples:" in capsys.readouterr().out
