"""Ctrl-C stops a parallel run within 2 s and stops its workers; a killed parent leaves no
workers behind (issue 12: Ctrl-C took 73 s, SIGKILL orphaned ~1 GB of workers)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

pytestmark = pytest.mark.skipif(sys.platform != "linux", reason="process semantics of Linux")

SCRIPT = textwrap.dedent(
    """
    import os, sys, time
    sys.path.insert(0, {folder!r})
    import slowcase
    from tracksusp.study.engine import SweepInterrupted, make_cases, run_cases

    cases = make_cases({{"x": list(range(8))}})
    try:
        run_cases(slowcase.slow, cases, executor="process", workers=2, out={csv!r},
                  progress=False, checkpoint=0.0)
    except SweepInterrupted as exc:
        print("interrupted", len(exc.results), flush=True)
        sys.exit(130)
    """
)

CASE = textwrap.dedent(
    """
    import os, time

    def slow(case):
        with open(os.path.join({folder!r}, f"worker_{{os.getpid()}}"), "w") as f:
            f.write(str(os.getppid()))
        if case.values["x"] == 0:
            return {{"y": 0.0}}  # one case finishes at once
        time.sleep(60)
        return {{"y": 1.0}}
    """
)


def _start(tmp_path):
    (tmp_path / "slowcase.py").write_text(CASE.format(folder=str(tmp_path)))
    script = tmp_path / "run.py"
    script.write_text(SCRIPT.format(folder=str(tmp_path), csv=str(tmp_path / "out.csv")))
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        workers = [int(p.name.split("_")[1]) for p in tmp_path.glob("worker_*")]
        if len(set(workers)) >= 2:
            time.sleep(0.5)  # both workers inside a 60 s case
            return proc, sorted(set(workers))
        time.sleep(0.05)
    proc.kill()
    pytest.fail("workers did not start")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie is dead
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split()[2] != "Z"
    except OSError:
        return False


def _wait_dead(pids, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end and any(_alive(p) for p in pids):
        time.sleep(0.05)
    return [p for p in pids if _alive(p)]


def test_ctrl_c_stops_the_run_and_its_workers_within_two_seconds(tmp_path):
    proc, workers = _start(tmp_path)
    t0 = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=30)
    elapsed = time.monotonic() - t0
    assert proc.returncode == 130
    assert elapsed < 2.0, f"took {elapsed:.1f} s to stop"
    assert out.startswith("interrupted")
    assert _wait_dead(workers, 2.0) == [], "workers left running"
    assert (tmp_path / "out.csv").read_text().count("\n") >= 2, "finished rows are kept"


def test_a_killed_parent_leaves_no_workers(tmp_path):
    proc, workers = _start(tmp_path)
    proc.kill()  # SIGKILL: no chance to clean up
    proc.wait(timeout=10)
    assert _wait_dead(workers, 5.0) == [], "workers outlived their parent"
