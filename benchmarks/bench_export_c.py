"""Exported C controllers: time per step inside C against the Python controller's step.

Problem: that of ``bench_mpc.py`` (issue 6) — the M113 bounce–pitch hull, rigid wheels, 5
actuators (both sides) with a 10 Hz lag (9 states), preview 3 m ahead of the front road wheel
(37 heights), |u| ≤ 1.5 kN (low on purpose: the force bound binds on about a quarter of the
steps); MPC horizon N = 50 at dt = 0.02 s; 500-step closed loop on an ISO 8608 class D road at
30 km/h on the exactly sampled design model. Exported with ``tracksusp.export`` and compiled
with ``cc -std=c99 -O2 -Wall -Werror -pedantic -shared -fPIC`` (no -march, no fast-math).

Timed:

* **inside C** — a small C harness (compiled with the controller) calls ``ctrl_step`` for the
  recorded closed-loop inputs in order (so the warm starts are those of the closed loop) and
  reads ``clock_gettime(CLOCK_MONOTONIC)`` around each call; three passes;
* **through ctypes** — the same step from Python via :class:`CController` (what the tests
  use): in the closed loop (the Python controller runs between two C steps, so the C data
  come from a cold cache) and replayed alone; the bare ctypes call (``ctrl_sizeof``) apart;
* **Python** — ``controller.step(measurement)`` on the same states (the Python controller's
  whole step: state and preview from the measurement, solve, clip).

    python benchmarks/bench_export_c.py
    python benchmarks/bench_export_c.py --saturated   # and a saturated case (no floor)
"""

from __future__ import annotations

import argparse
import ctypes
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))

from tracksusp.active.lqr import LQR  # noqa: E402
from tracksusp.active.mpc import MPC  # noqa: E402
from tracksusp.controller import ActuatorSpec  # noqa: E402
from tracksusp.design import as_design, m113  # noqa: E402
from tracksusp.export import write_controller  # noqa: E402
from tracksusp.export.ctypes_wrapper import (  # noqa: E402
    CController,
    compile_shared,
    replay_measurement,
)
from tracksusp.road import Iso8608Road  # noqa: E402

SPEED = 30 / 3.6
N_STEPS = 500
FORCE_LIMIT = 1.5e3
PASSES = 3
FLOORS_US = {"mpc": 100.0, "lqr": 5.0}

HARNESS = r"""
#define _POSIX_C_SOURCE 199309L
#include <time.h>
#include "controller.h"

int bench_run(ctrl_t *c, int n, const double *x, const double *xi, double *force, double *ns,
              int *status)
{
    int k;
    struct timespec t0, t1;
    for (k = 0; k < n; ++k) {
        clock_gettime(CLOCK_MONOTONIC, &t0);
        status[k] = ctrl_step(c, x + (long)k * CTRL_NX, xi + (long)k * CTRL_NXI,
                              force + (long)k * CTRL_NU);
        clock_gettime(CLOCK_MONOTONIC, &t1);
        ns[k] = (double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec);
    }
    return 0;
}
"""


def closed_loop(py, cc, road):
    """Closed loop with the C force; records inputs, C forces, ctypes and Python step times."""
    m = py.model
    py.reset()
    cc.init()

    def height(x):
        return road.height_and_slope(np.asarray(x, dtype=float))[0]

    x0 = 10.0 - float(np.min(m.corner_x))
    dx = SPEED * m.dt
    X = np.zeros(m.n_x)
    rec = {k: [] for k in ("X", "xi", "u_c", "u_py", "t_ctypes", "t_py", "n_active")}
    for k in range(N_STEPS):
        xcg = x0 + k * dx

        meas = replay_measurement(m, X, k, xcg, height, SPEED)
        w0 = height(xcg + m.corner_x)
        xi = height(xcg + cc.preview_x)
        t0 = time.perf_counter()
        u, _ = cc.step(X, xi)
        t1 = time.perf_counter()
        u_py = py.step(meas)
        t2 = time.perf_counter()
        rec["X"].append(X.copy())
        rec["xi"].append(xi)
        rec["u_c"].append(u)
        rec["u_py"].append(np.asarray(u_py, dtype=float))
        rec["t_ctypes"].append(t1 - t0)
        rec["t_py"].append(t2 - t1)
        rec["n_active"].append(cc.stats()["n_active"])
        w1 = height(xcg + dx + m.corner_x)
        X = m.Phi @ X + m.Gamma @ u + m.E0 @ w0 + m.E1 @ w1
    return {k: np.array(v) for k, v in rec.items()}


def inside_c(folder: Path, rec) -> tuple[np.ndarray, np.ndarray]:
    """Per-step times (s) of ``ctrl_step`` inside C over PASSES replays, and the forces."""
    (folder / "bench_harness.c").write_text(HARNESS)
    lib_path = compile_shared(
        folder, sources=("controller.c", "bench_harness.c"), output="libbench.so"
    )
    lib = ctypes.CDLL(str(lib_path))
    lib.ctrl_sizeof.restype = ctypes.c_int
    buf = ctypes.create_string_buffer(lib.ctrl_sizeof())
    dp = ctypes.POINTER(ctypes.c_double)
    X = np.ascontiguousarray(rec["X"])
    xi = np.ascontiguousarray(rec["xi"])
    F = np.zeros(rec["u_c"].shape)
    ns = np.zeros(N_STEPS)
    status = np.zeros(N_STEPS, dtype=np.int32)
    times = []
    for _ in range(PASSES):
        lib.ctrl_init(buf)
        lib.bench_run(
            buf, N_STEPS, X.ctypes.data_as(dp), xi.ctypes.data_as(dp), F.ctypes.data_as(dp),
            ns.ctypes.data_as(dp), status.ctypes.data_as(ctypes.POINTER(ctypes.c_int)),
        )  # fmt: skip
        times.append(ns.copy() * 1e-9)
    return np.concatenate(times), F


def call_overhead(cc: CController, n: int = 20000) -> float:
    """Median time of a bare ctypes call (``ctrl_sizeof``), s."""
    f = cc.lib.ctrl_sizeof
    t = np.empty(n)
    for i in range(n):
        t0 = time.perf_counter()
        f()
        t[i] = time.perf_counter() - t0
    return float(np.median(t))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "--saturated",
        action="store_true",
        help="also the Marder (6 stations, 2 kN): most forces at the bound (no floor)",
    )
    args = parser.parse_args()
    v = m113()
    act = ActuatorSpec((1, 2, 3, 4, 5), FORCE_LIMIT, 10.0, replaces_damper=True)
    road = Iso8608Road("D", length=800.0, seed=2)
    ctrls = {
        "lqr": (LQR(v, act, preview=3.0, wheels="rigid"), FORCE_LIMIT),
        "mpc": (MPC(v, act, preview=3.0, horizon=50, wheels="rigid"), FORCE_LIMIT),
    }
    if args.saturated:
        marder = as_design("marder").vehicle
        sat = ActuatorSpec(tuple(range(1, marder.n_stations + 1)), 2e3, 10.0, True)
        ctrls["mpc, Marder 2 kN"] = (
            MPC(marder, sat, preview=3.0, horizon=50, wheels="rigid"),
            sat.force_limit,
        )
    print(f"load average at start: {os.getloadavg()[0]:.2f}")
    rows = []
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        for name, (py, limit) in ctrls.items():
            folder = Path(tmp) / name
            write_controller(py, SPEED, folder)
            t0 = time.perf_counter()
            cc = CController(compile_shared(folder))
            t_cc = time.perf_counter() - t0
            rec = closed_loop(py, cc, road)
            t_c, F = inside_c(folder, rec)
            same = np.array_equal(F, rec["u_c"])
            diff = np.max(np.abs(rec["u_c"] - rec["u_py"]) / (np.abs(rec["u_py"]) + limit))
            over = call_overhead(cc)
            cc.init()
            t_rep = []
            for X, xi in zip(rec["X"], rec["xi"], strict=True):
                t0 = time.perf_counter()
                cc.step(X, xi)
                t_rep.append(time.perf_counter() - t0)
            med_rep = float(np.median(t_rep))
            med_c = float(np.median(t_c))
            med_py = float(np.median(rec["t_py"]))
            med_ct = float(np.median(rec["t_ctypes"]))
            n_slack = 0 if name == "lqr" else py.layout.n_z - py.layout.u_index.size
            binding = np.tile(rec["n_active"] > n_slack, PASSES)
            med_bind = float(np.median(t_c[binding])) if binding.any() else float("nan")
            size = (folder / "controller.c").stat().st_size
            rows.append(
                (name, med_c, np.percentile(t_c, 95), t_c.max(), med_bind, binding.mean(),
                 med_ct, med_rep, over, med_py, med_py / med_c, diff, same, size, t_cc)
            )  # fmt: skip
            ok &= med_c * 1e6 < FLOORS_US.get(name, np.inf)
    head = (
        "| controller | C step median | p95 | max | median when rows bind (share) | "
        "ctypes step median: in the loop / replayed | bare ctypes call | Python step median | "
        "Python / C | "
        "max |ΔF|/(|F|+u_max) | controller.c | compile |"
    )
    print(head)
    print("|" + "---|" * 12)
    for r in rows:
        name, med_c, p95, mx, mb, share, ct, rep, over, mp, ratio, diff, same, size, t_cc = r
        print(
            f"| {name} | {med_c * 1e6:.2f} µs | {p95 * 1e6:.1f} µs | {mx * 1e6:.0f} µs | "
            f"{mb * 1e6:.1f} µs ({share:.0%}) | {ct * 1e6:.1f} / {rep * 1e6:.1f} µs | "
            f"{over * 1e6:.2f} µs | "
            f"{mp * 1e6:.0f} µs | {ratio:.0f}× | {diff:.1e} | {size / 1e6:.2f} MB | "
            f"{t_cc:.1f} s |" + ("" if same else " (replay forces differ!)")
        )
    for name, med_c, *_ in rows:
        if name in FLOORS_US:
            print(f"floor {name}: median C step {med_c * 1e6:.2f} µs < {FLOORS_US[name]:g} µs")
    print(f"load average at end: {os.getloadavg()[0]:.2f}")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
