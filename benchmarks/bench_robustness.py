"""The robustness study's report grid (tracksusp.study.robustness.QUICK_GRID on m113_active):
serial, on 2 worker processes, and the obvious alternative (every row simulated, no sharing of
the runs a perturbation cannot reach). Wall and CPU seconds, medians of ``REPEATS`` runs.

    PYTHONPATH=src python benchmarks/bench_robustness.py
"""

from __future__ import annotations

import os
import statistics
import time

import pandas as pd

import tracksusp.study.robustness as rb
from tracksusp.design import load_design

REPEATS = 2


def timed(fn):
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w0, time.process_time() - c0


def main() -> None:
    design = load_design("m113_active")
    grid = rb.QUICK_GRID
    rb.robustness_table(design, grid, ["lqr"])  # warm: compiled plants, linear models
    print(f"load average at start: {os.getloadavg()[0]:.2f}; rows {rb.grid_size(design, grid)}")
    results = {}
    modes = {
        "serial": dict(executor="serial"),
        "2 processes": dict(executor="process", workers=2),
    }
    ref = None
    for name, kw in modes.items():
        walls, cpus = [], []
        for _ in range(REPEATS):
            table, w, c = timed(lambda kw=kw: rb.robustness_table(design, grid, **kw))
            walls.append(w)
            cpus.append(c)
        if ref is None:
            ref = table
        else:
            pd.testing.assert_frame_equal(table, ref)
        results[name] = (statistics.median(walls), statistics.median(cpus))
    share = rb._share_key
    rb._share_key = lambda run, ctrl, vehicle: id(run)  # every row its own simulation
    try:
        walls, cpus = [], []
        for _ in range(REPEATS):
            table, w, c = timed(lambda: rb.robustness_table(design, grid, executor="serial"))
            walls.append(w)
            cpus.append(c)
        pd.testing.assert_frame_equal(table, ref)
        results["serial, no sharing"] = (statistics.median(walls), statistics.median(cpus))
    finally:
        rb._share_key = share
    print(f"load average at end: {os.getloadavg()[0]:.2f}")
    print("| mode | wall (s) | CPU of this process (s) |")
    print("|---|---|---|")
    for name, (w, c) in results.items():
        print(f"| {name} | {w:.1f} | {c:.1f} |")


if __name__ == "__main__":
    main()
