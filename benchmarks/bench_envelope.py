"""Wheel envelope: tracksusp's vectorised envelope against a plain per-point maximum.

A 300 m ISO 8608 class D course sampled at 1 cm (30 001 points) under the M113's 0.305 m road
wheel: :func:`tracksusp.road.envelope_heights` (one vector maximum per offset inside the wheel,
61 of them) against the obvious alternative, a Python loop taking the maximum over the wheel's
span at every point (timed on 2 000 points and scaled). Medians of 15 / 3 runs; the results
must agree exactly. Run: ``python benchmarks/bench_envelope.py``.
"""

from __future__ import annotations

import time

import numpy as np

from tracksusp.road import Iso8608Road, envelope_heights, wheel_envelope

R, DX, LENGTH = 0.305, 0.01, 300.0


def median(fn, n):
    ts = []
    for _ in range(n):
        t = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t)
    return float(np.median(ts)), out


def loop_envelope(h, dx, r, idx):
    k = int(np.floor(r / dx + 1e-12))
    offs = np.arange(-k, k + 1)
    cap = np.sqrt(np.maximum(r * r - (offs * dx) ** 2, 0.0)) - r
    out = np.empty(len(idx))
    for j, i in enumerate(idx):
        lo, hi = max(i - k, 0), min(i + k, len(h) - 1)
        best = -np.inf
        for o in range(lo - i, hi - i + 1):
            best = max(best, h[i + o] + cap[o + k])
        out[j] = best
    return out


def main():
    road = Iso8608Road("D", 320.0, seed=1)
    x = np.arange(0.0, LENGTH + DX / 2, DX)
    h = road.height(x)
    t_vec, z = median(lambda: envelope_heights(h, DX, R), 15)
    t_prof, _ = median(lambda: wheel_envelope(road, R, (0.0, LENGTH), dx=DX), 7)
    idx = np.arange(1000, 3000)
    t_loop, zl = median(lambda: loop_envelope(h, DX, R, idx), 3)
    t_loop_all = t_loop * len(h) / len(idx)
    assert np.array_equal(zl, z[idx])
    print(f"{len(h)} points, wheel radius {R} m, step {DX} m")
    print(f"envelope_heights (vectorised): {1e3 * t_vec:.2f} ms")
    print(
        f"wheel_envelope (sampling the profile + envelope + profile object): {1e3 * t_prof:.2f} ms"
    )
    print(f"Python per-point loop: {t_loop_all:.2f} s (scaled from {len(idx)} points)")
    print(f"ratio loop / vectorised: {t_loop_all / t_vec:.0f}x; identical results")


if __name__ == "__main__":
    main()
