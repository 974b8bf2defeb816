"""Sweep speed: a 1000-case frequency-domain sweep and a time-domain sweep on 1 and 2 workers.

Run: ``python benchmarks/bench_study.py``. Reports medians of repeated runs (the machine is
shared and noisy) and writes nothing; copy the figures into benchmarks/RESULTS.md (## study).

1. Frequency domain: 10 stiffness scales × 10 damper coefficients × 10 speeds on an ISO 8608
   class C road (1000 cases, every PSD-route metric), serial and on a 2-process pool; against
   the obvious alternative, the same metrics with one ``tracksusp.frequency.road_response`` call
   per output (``method="road_response"``).
2. Time domain: 8 nonlinear 240 s drives (class D, 4 stiffness scales × 2 speeds), 1 worker
   against 2 worker processes, each timing in a fresh Python process so that neither side
   profits from plants already built in memory.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time

import numpy as np

import tracksusp
from tracksusp.ride import spectral_ride_metrics
from tracksusp.study import sweep
from tracksusp.vehicle import scale_stiffness, with_damper


def timed(func, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = func()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), times, out


def time_child(mode: str) -> None:
    """One time-domain sweep (run in a child process); prints its wall time (s)."""
    v = tracksusp.m113()
    t0 = time.perf_counter()
    df = sweep(
        v,
        {"stiffness_scale": [0.6, 0.8, 1.0, 1.2]},
        speeds=[6.0, 12.0],
        roads="D",
        domain="time",
        model="nonlinear",
        duration=240.0,
        settle=2.0,
        executor=mode,
        workers=2 if mode == "process" else None,
        progress=False,
    )
    print(f"{time.perf_counter() - t0:.4f} {df['aw_driver'].sum():.12g}")


def main() -> int:
    v = tracksusp.m113()
    params = {"stiffness_scale": np.linspace(0.5, 1.5, 10), "damping": np.linspace(5e3, 40e3, 10)}
    speeds = np.linspace(2.0, 20.0, 10)

    def freq(executor, workers=None):
        return lambda: sweep(
            v, params, speeds=speeds, roads="C", executor=executor, workers=workers, progress=False
        )

    print("1000-case frequency-domain sweep (class C, all PSD-route metrics)")
    t_ser, all_ser, df = timed(freq("serial"), 5)
    print(
        f"  serial, batched phasors : median {t_ser:.3f} s  {[round(x, 3) for x in all_ser]}  ({len(df)} rows)"
    )
    t_pool, all_pool, df2 = timed(freq("process", 2), 5)
    print(f"  2 processes             : median {t_pool:.3f} s  {[round(x, 3) for x in all_pool]}")
    same = df.drop(columns=[]).equals(df2)
    print(f"  identical tables        : {same}")

    # the obvious alternative: one road_response call per output, per case (100 cases, x10)
    sub = [
        (s, d, V) for s in params["stiffness_scale"][:1] for d in params["damping"] for V in speeds
    ]

    def alt():
        for s, d, V in sub:
            spectral_ride_metrics(
                with_damper(scale_stiffness(v, s), d), "C", V, n_points=600, method="road_response"
            )

    def batched():
        for s, d, V in sub:
            spectral_ride_metrics(with_damper(scale_stiffness(v, s), d), "C", V, n_points=600)

    t_alt, _, _ = timed(alt, 3)
    t_bat, _, _ = timed(batched, 3)
    print(
        f"  per-output road_response: {10 * t_alt:.3f} s per 1000 cases (100 timed) vs batched "
        f"{10 * t_bat:.3f} s: {t_alt / t_bat:.1f}x"
    )

    print(
        "time-domain sweep: 8 nonlinear drives of 240 s (class D, rigid wheels, 1 kHz output), "
        "each timing in a fresh process (cold in-memory plant cache for both)"
    )
    res = {}
    for mode in ("serial", "process"):
        runs = []
        for _ in range(3):
            out = subprocess.run(
                [sys.executable, __file__, "--time-child", mode],
                capture_output=True,
                text=True,
                check=True,
            )
            runs.append(float(out.stdout.split()[0]))
        res[mode] = runs
    t1, t2 = statistics.median(res["serial"]), statistics.median(res["process"])
    print(f"  1 worker   : median {t1:.2f} s  {[round(x, 2) for x in res['serial']]}")
    print(f"  2 workers  : median {t2:.2f} s  {[round(x, 2) for x in res['process']]}")
    print(f"  speed-up   : {t1 / t2:.2f}x")
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--time-child":
        time_child(sys.argv[2])
        sys.exit(0)
    sys.exit(main())
