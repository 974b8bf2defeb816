"""Pitch-amplitude map speed: tracksusp's modal evaluation against a python-control loop.

A 300 speeds × 300 wavelengths map of the M113's pitch amplitude on sine roads, for the 2-DOF
rigid-wheel model (4 states) and for the roll + unsprung-wheel model (26 states, 10 road
inputs), computed

* by ``tracksusp.frequency.road_response`` on the speed × wavelength grid (modal, vectorised;
  the time includes building the model and its eigen-decomposition), and by its batched
  ``np.linalg.solve`` fallback (``method="solve"``);
* by the obvious alternative: a Python loop over speeds, each calling
  ``control.frequency_response`` of the pitch row of ``hull_model`` at the 300 excitation
  frequencies and combining the per-station responses with the wheelbase phases. The loop is
  timed on a subset of the speeds and scaled to 300 (it is linear in the number of speeds);
  its result on that subset is checked against tracksusp's.

Run: ``python benchmarks/bench_frequency.py [--write]`` (``--write`` replaces the ``## frequency``
section of ``benchmarks/RESULTS.md``). Medians of repeated runs: the machine is noisy.
"""

from __future__ import annotations

import argparse
import re
import statistics
import sys
import time
from pathlib import Path

import control
import numpy as np

from tracksusp.design import m113
from tracksusp.fileio import atomic_write_text
from tracksusp.frequency import road_response
from tracksusp.geometry import hull_geometry
from tracksusp.lti import hull_model

N_SPEEDS = N_WAVE = 300
SUBSET = 30  # speeds timed for the python-control loop
MODELS = {
    "2-DOF bounce-pitch, rigid wheels": dict(dofs=("bounce", "pitch"), wheels="rigid"),
    "roll + unsprung wheels": dict(dofs=("bounce", "pitch", "roll"), wheels="unsprung"),
}


def median_time(fn, repeat):
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def ours(vehicle, V, lam, model, method="auto"):
    H = road_response(
        vehicle, V[:, None], lam[None, :], "pitch", dict(model, tracks="same"), method=method
    )
    return np.abs(H)


def python_control_loop(vehicle, V, lam, model):
    """The obvious alternative: per speed, control.frequency_response of the pitch row."""
    sys_ = hull_model(vehicle, model["dofs"], model["wheels"])
    row = sys_[["phi"], list(sys_.input_labels)]
    xc = hull_geometry(vehicle, model["dofs"]).per_corner(vehicle.x)
    nc = len(xc)
    k = 2 * np.pi / lam
    out = np.empty((len(V), len(lam)))
    for i, v in enumerate(V):
        omega = k * v
        resp = control.frequency_response(row, omega)  # sorted by frequency
        order = np.argsort(omega)
        G = np.empty((row.ninputs, len(lam)), complex)
        G[:, order] = resp.frdata[0]
        e = np.exp(1j * k[None, :] * xc[:, None])  # (nc, n_lam)
        H = np.sum(G[:nc] * e, axis=0)
        if G.shape[0] > nc:  # rigid wheels: road velocity inputs, jω·w
            H = H + np.sum(G[nc:] * (1j * omega)[None, :] * e, axis=0)
        out[i] = np.abs(H)
    return out


def run(repeat_ours=15, repeat_loop=3):
    vehicle = m113()
    V = np.linspace(1.0, 70.0, N_SPEEDS) / 3.6
    lam = np.linspace(1.0, 40.0, N_WAVE)
    sub = V[:: N_SPEEDS // SUBSET][:SUBSET]
    rows = []
    for name, model in MODELS.items():
        t_ours = median_time(lambda m=model: ours(vehicle, V, lam, m), repeat_ours)
        t_solve = median_time(lambda m=model: ours(vehicle, V, lam, m, "solve"), 3)
        t_loop_sub = median_time(
            lambda m=model: python_control_loop(vehicle, sub, lam, m), repeat_loop
        )
        t_loop = t_loop_sub * N_SPEEDS / len(sub)
        ref = python_control_loop(vehicle, sub, lam, model)
        got = ours(vehicle, sub, lam, model)
        err = float(np.max(np.abs(got - ref)) / np.max(np.abs(ref)))
        rows.append((name, t_ours, t_solve, t_loop, err))
    return rows


def markdown(rows) -> str:
    lines = [
        "## frequency",
        "",
        f"M113 pitch-amplitude map, {N_SPEEDS} speeds (1–70 km/h) × {N_WAVE} wavelengths "
        "(1–40 m), `python benchmarks/bench_frequency.py`; medians (tracksusp: 15 runs, "
        f"batched solve: 3; python-control loop: 3 runs of {SUBSET} speeds, scaled ×"
        f"{N_SPEEDS // SUBSET} to {N_SPEEDS}).",
        "",
        "| model | tracksusp `road_response` (modal) | batched `np.linalg.solve` | "
        "python-control loop (`control.frequency_response` per speed) | ratio loop/modal | "
        "max rel. diff |",
        "|---|---|---|---|---|---|",
    ]
    for name, t_ours, t_solve, t_loop, err in rows:
        lines.append(
            f"| {name} | {1e3 * t_ours:.1f} ms | {1e3 * t_solve:.0f} ms | {t_loop:.2f} s | "
            f"{t_loop / t_ours:.0f}× | {err:.1e} |"
        )
    lines += [
        "",
        "Floors (issue 3): ≥ 50× faster than the loop, < 0.2 s for the 2-DOF map.",
        "",
    ]
    return "\n".join(lines)


def write_section(text: str, path: Path) -> None:
    """Replace (or append) the ``## frequency`` section of RESULTS.md, leaving the rest."""
    old = path.read_text(encoding="utf-8") if path.exists() else "# Benchmark results\n\n"
    pattern = re.compile(r"^## frequency\n.*?(?=^## |\Z)", re.S | re.M)
    if pattern.search(old):
        new = pattern.sub(lambda _: text + "\n", old)
    else:
        new = old.rstrip("\n") + "\n\n" + text + "\n"
    atomic_write_text(path, new)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="update benchmarks/RESULTS.md")
    args = ap.parse_args(argv)
    text = markdown(run())
    print(text)
    if args.write:
        write_section(text, Path(__file__).with_name("RESULTS.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
