"""Bad CLI input is refused at parse time with one line and exit 2; a closed pipe is quiet.

Each case crashed with a traceback before (issue 12): a figure name without a known suffix
(``chart -o mychart``; ``--plot run.xyz`` in five commands, the sweep after writing its CSV)
and ``tracksusp info --json | head -1`` (broken pipe).
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from tracksusp.cli import main

BAD_FIGURE = [
    ["chart", "-o", "{out}"],
    ["response", "--speed-kmh", "20", "--wavelength", "8", "--plot", "{out}"],
    ["simulate", "--duration", "1", "--plot", "{out}"],
    ["sweep", "--param", "stiffness_scale=1", "--road", "C", "-o", "{csv}", "--plot", "{out}"],
    ["ride-speed", "--plot", "{out}"],
    ["nrmm", "--plot", "{out}"],
]


@pytest.mark.parametrize("argv", BAD_FIGURE, ids=lambda a: a[0])
@pytest.mark.parametrize("name", ["mychart", "run.xyz", "figure."])
def test_a_figure_name_without_a_known_suffix_is_refused_before_computing(
    tmp_path, capsys, argv, name
):
    out, csv = tmp_path / name, tmp_path / "sweep.csv"
    args = [a.format(out=out, csv=csv) for a in argv]
    with pytest.raises(SystemExit) as info:
        main(args)
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "figure file name" in err[0]
    assert not out.exists() and not csv.exists(), "nothing is written"


def test_a_closed_pipe_ends_quietly():
    """``tracksusp info --json | head -1``: exit 0, no traceback, no error line."""
    code = (
        "import sys; from tracksusp.cli import main; "
        "import os; r, w = os.pipe(); os.close(r); os.dup2(w, 1); "
        "sys.stdout = os.fdopen(1, 'w', buffering=1); sys.exit(main(['info', '--json']))"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "Traceback" not in run.stderr and "error" not in run.stderr
