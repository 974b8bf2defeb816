"""Road evaluation speed: tracksusp's ISO 8608 road against scipy CubicSpline on the same grid.

Run: ``python benchmarks/bench_road.py``. Prints medians of repeated runs (the machine is noisy).
"""

from __future__ import annotations

import statistics
import time

import numpy as np
from scipy.interpolate import CubicSpline

from tracksusp.road import Iso8608Road


def median_time(fn, repeat=15):
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    road = Iso8608Road("C", 1200.0, seed=1)
    x = np.random.default_rng(0).uniform(0, 1200, 600_000)
    grid = np.arange(0.0, 1200.0 + road.grid_spacing, road.grid_spacing)
    spline = CubicSpline(grid, road.height(grid))
    dspline = spline.derivative()
    ours = median_time(lambda: road.height_and_slope(x))
    ref = median_time(lambda: (spline(x), dspline(x)))
    print("## road\n")
    print("600 000 random points on a 1200 m class C road, height and slope, median of 15:\n")
    print("| method | median (ms) |\n|---|---|")
    print(f"| tracksusp Iso8608Road.height_and_slope | {1e3 * ours:.1f} |")
    print(f"| scipy CubicSpline (+ derivative) on the same grid | {1e3 * ref:.1f} |")
    print(f"\nratio: {ref / ours:.1f}x")


if __name__ == "__main__":
    main()
