"""Time-simulation speed: tracksusp's compiled RK4 against scipy ``solve_ivp`` with a Python RHS.

The issue's case: 60 s of driving at 15 m/s over an ISO 8608 class C road (1000 m, seed 1), the
M113's ten road wheels (five stations per side; the bounce–pitch model lumps the two sides),
the nonlinear model with bump stops, lift-off and exact angles, output at 1 kHz.

Timed (medians; the 2-core machine is shared and noisy):

* ``tracksusp.simulate(..., model="nonlinear")`` rigid wheels (2-DOF and roll/10 corners on a
  correlated two-track road), unsprung wheels, and the linear model; the compile time of a new
  model structure is measured once in a fresh cache folder (afterwards a library is loaded
  from ``~/.cache/tracksusp`` in ~10 ms);
* the obvious alternative: ``scipy.integrate.solve_ivp`` (RK45) on a plain Python/numpy RHS of
  the SAME rigid 2-DOF model (same spring, asymmetric dampers, stops, lift-off, exact angles,
  road evaluated by the road object at every RHS call), output on the same 1 kHz grid
  (``t_eval``). It is timed on the first ``--ivp-seconds`` (default 6 s) of the drive and
  scaled to 60 s (the cost is proportional to the simulated time on a stationary road); its
  ``rtol`` is chosen so that its pitch error against a fine reference (our RK4 at 0.125 ms)
  is comparable to ours.

Run: ``python benchmarks/bench_simulate.py [--write]`` (``--write`` replaces the
``## simulate`` section of ``benchmarks/RESULTS.md``).
"""

from __future__ import annotations

import argparse
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import tracksusp
from tracksusp.fileio import atomic_write_text
from tracksusp.road import Iso8608Road, TwoTrackRoad
from tracksusp.sim.characteristics import STOP_PROGRESSION, STOP_STIFFNESS
from tracksusp.vehicle import GRAVITY

SPEED = 15.0
DURATION = 60.0
DT = 1e-3


def median_time(fn, repeat):
    times = []
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), max(times), out


def python_rhs_model(vehicle, road, speed, start, static):
    """The rigid-wheel 2-DOF nonlinear model as a plain Python/numpy RHS (solve_ivp style)."""
    xs = vehicle.x
    C = vehicle.stiffness
    mu1 = np.array([0.0 if s.damper is None else s.damper.compression for s in vehicle.stations])
    mu2 = np.array([0.0 if s.damper is None else s.damper.rebound for s in vehicle.stations])
    m, J = vehicle.sprung_mass, vehicle.pitch_inertia
    s0 = static["compression"]
    sj = s0 + np.array([s.jounce_travel for s in vehicle.stations])
    sr = s0 - np.array([s.rebound_travel for s in vehicle.stations])
    k, pref = STOP_STIFFNESS, STOP_PROGRESSION

    def rhs(t, x):
        z, phi, zd, phid = x
        pos = start + speed * t + xs
        w, slope = road.height_and_slope(pos)
        wd = speed * slope
        c, s_ = math.cos(phi), math.sin(phi)
        delta = z + xs * s_
        ddot = zd + xs * c * phid
        comp = w - delta
        rate = wd - ddot
        F = C * comp + np.where(rate >= 0, mu1 * rate, mu2 * rate)
        pj = np.maximum(comp - sj, 0.0)
        pr = np.maximum(sr - comp, 0.0)
        F = F + k * (pj * (1 + pj / pref) - pr * (1 + pr / pref))
        F = np.maximum(F, 0.0)
        return [zd, phid, (2 * F.sum()) / m - GRAVITY, (2 * (F * xs).sum() * c) / J]

    return rhs


def compile_time_fresh() -> float:
    """Seconds to generate + compile a new structure (fresh cache, separate process)."""
    code = (
        "import time, tracksusp\n"
        "from tracksusp.road import SineRoad\n"
        "t=time.perf_counter(); tr=tracksusp.simulate(tracksusp.m113(), SineRoad(0.05, 8), 10, 0.1,"
        " 'nonlinear')\n"
        "print(tr.meta['compile_time'], tr.meta['compiled'])\n"
    )
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, TRACKSUSP_CACHE=tmp, TRACKSUSP_JIT="1")
        out = subprocess.run(
            [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
        )
    value, compiled = out.stdout.split()
    return float(value) if compiled == "True" else float("nan")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="update benchmarks/RESULTS.md")
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--ivp-seconds", type=float, default=6.0)
    args = ap.parse_args(argv)

    v = tracksusp.m113()
    road = Iso8608Road("C", 1000.0, seed=1)
    two = TwoTrackRoad.correlated("C", 1000.0, 0.8, seed=1)
    rows = {}

    def run(**kw):
        return tracksusp.simulate(v, kw.pop("road", road), SPEED, DURATION, **kw)

    cases = {
        "nonlinear, rigid wheels, bounce–pitch (5 stations × 2 sides)": dict(model="nonlinear"),
        "nonlinear, rigid wheels, bounce–pitch–roll (10 corners, correlated tracks ρ=0.8)": dict(
            model="nonlinear", dofs=("bounce", "pitch", "roll"), road=two
        ),
        "nonlinear, unsprung wheels, bounce–pitch (RK4 0.5 ms)": dict(
            model="nonlinear", wheels="unsprung"
        ),
        "nonlinear, unsprung wheels, bounce–pitch–roll (RK4 0.5 ms)": dict(
            model="nonlinear", wheels="unsprung", dofs=("bounce", "pitch", "roll"), road=two
        ),
        "linear (exact discretisation), rigid wheels, bounce–pitch": dict(model="linear"),
    }
    for label, kw in cases.items():
        run(**dict(kw))  # warm-up: compile or load the library
        med, lo, hi, tr = median_time(lambda kw=kw: run(**dict(kw)), args.repeat)
        rows[label] = (med, lo, hi, tr.meta.get("step"), tr.meta.get("compiled", "-"))
        print(f"{label}: median {med:.3f} s ({lo:.3f}–{hi:.3f}), RTF {DURATION / med:.0f}")

    os.environ["TRACKSUSP_JIT"] = "0"
    med_vm, lo_vm, hi_vm, _ = median_time(lambda: run(model="nonlinear"), 3)
    os.environ["TRACKSUSP_JIT"] = "1"
    print(f"CasADi VM (no compiler), rigid 2-DOF: {med_vm:.3f} s")
    t_compile = compile_time_fresh()
    print(f"compile time of a new structure: {t_compile:.2f} s")

    # -- accuracy and the scipy alternative on the first T seconds -------------------------
    T = args.ivp_seconds
    # the Python RHS implements the clipped lift-off law (a lifted wheel's force max(0, F));
    # compare like with like: our plant with lift_off="clip" (the default hanging wheels add a
    # state per corner that a plain RHS does not have)
    ref = tracksusp.simulate(v, road, SPEED, T, "nonlinear", step=1.25e-4, lift_off="clip")
    ours = tracksusp.simulate(v, road, SPEED, T, "nonlinear", lift_off="clip")
    scale = np.max(np.abs(ref["pitch"]))
    err_ours = float(np.max(np.abs(ours["pitch"] - ref["pitch"])) / scale)
    start = ref.meta["road_start"]
    static = {
        "compression": np.array(list(ref.meta["static"]["compression"].values())),
    }
    q0 = np.array([ref.meta["static"]["z0"], ref.meta["static"]["phi0"], 0.0, 0.0])
    rhs = python_rhs_model(v, road, SPEED, start, static)
    t_eval = ref.t
    ivp = {}
    for rtol in (1e-4, 1e-6, 1e-8):

        def go(rtol=rtol):
            return solve_ivp(
                rhs, (0.0, T), q0, method="RK45", t_eval=t_eval, rtol=rtol, atol=rtol * 1e-3
            )

        med, lo, hi, sol = median_time(go, 3 if rtol < 1e-7 else 3)
        err = float(np.max(np.abs((sol.y[1] - q0[1]) - ref["pitch"])) / scale)
        ivp[rtol] = (med, sol.nfev, err)
        print(
            f"solve_ivp RK45 rtol={rtol:g}: {med:.3f} s for {T:g} s, nfev {sol.nfev}, err {err:.2e}"
        )
    print(f"ours: pitch error vs RK4 0.125 ms reference: {err_ours:.2e}")
    fine = tracksusp.simulate(v, road, SPEED, T, "nonlinear", step=6.25e-5)
    steps = {}
    for st in (1e-3, 5e-4, 2.5e-4, 1.25e-4):
        tr = tracksusp.simulate(v, road, SPEED, T, "nonlinear", step=st)
        steps[st] = tuple(
            float(np.max(np.abs(tr[n] - fine[n])) / np.max(np.abs(fine[n])))
            for n in ("pitch", "acc_driver")
        )
        print(
            f"RK4 step {1e3 * st:g} ms: pitch error {steps[st][0]:.1e}, driver {steps[st][1]:.1e}"
        )

    rigid = rows["nonlinear, rigid wheels, bounce–pitch (5 stations × 2 sides)"][0]
    # the scipy run with accuracy comparable to ours: the loosest rtol whose error is at most
    # twice ours
    pick = max((r for r in ivp if ivp[r][2] <= 2 * err_ours), default=min(ivp))
    ivp_60 = ivp[pick][0] * DURATION / T
    ratio = ivp_60 / rigid
    print(f"solve_ivp (rtol {pick:g}) scaled to 60 s: {ivp_60:.1f} s; ratio {ratio:.0f}×")

    if args.write:
        write_results(
            rows, med_vm, lo_vm, hi_vm, t_compile, ivp, pick, ivp_60, ratio, err_ours, T, steps
        )


def write_results(
    rows, med_vm, lo_vm, hi_vm, t_compile, ivp, pick, ivp_60, ratio, err_ours, T, steps
):
    path = Path(__file__).with_name("RESULTS.md")
    text = path.read_text() if path.exists() else "# Benchmark results\n"
    lines = [
        "## simulate",
        "",
        "`python benchmarks/bench_simulate.py --write`: 60 s at 15 m/s (54 km/h) over ISO 8608 "
        "class C (1000 m, seed 1), M113, nonlinear model with bump stops, lift-off and exact "
        "angles, every signal output at 1 kHz (72–140 signals). Medians of 7 runs (range), "
        "2-core shared machine.",
        "",
        "| case | wall time | real-time factor | RK4 step | compiled |",
        "|---|---|---|---|---|",
    ]
    for label, (med, lo, hi, step, comp) in rows.items():
        lines.append(
            f"| {label} | **{med:.3f} s** ({lo:.3f}–{hi:.3f}) | {DURATION / med:.0f} | "
            f"{'–' if step is None else f'{1e3 * step:g} ms'} | {comp} |"
        )
    lines.append(
        f"| nonlinear, rigid, bounce–pitch, CasADi VM (no C compiler) | {med_vm:.3f} s "
        f"({lo_vm:.3f}–{hi_vm:.3f}) | {DURATION / med_vm:.0f} | 1 ms | False |"
    )
    lines += [
        "",
        f"Compiling a new model structure (C code generation + `cc -O2`, once per machine, cached "
        f"in `~/.cache/tracksusp`): {t_compile:.2f} s; loading a cached library: ~10 ms.",
        "",
        f"**Against scipy `solve_ivp`** (RK45, plain Python/numpy RHS of the same rigid 2-DOF "
        f"model, road object evaluated per call, `t_eval` on the 1 kHz grid), timed on the first "
        f"{T:g} s and scaled to 60 s; pitch error = max |φ − φ_ref| / max |φ_ref| against our "
        f"RK4 at 0.125 ms (tracksusp at its default 1 ms: {err_ours:.1e}):",
        "",
        "| rtol (atol = 1e-3·rtol) | time for "
        f"{T:g} s | scaled to 60 s | RHS calls | pitch error |",
        "|---|---|---|---|---|",
    ]
    for rtol, (med, nfev, err) in ivp.items():
        lines.append(
            f"| {rtol:g} | {med:.2f} s | {med * DURATION / T:.1f} s | {nfev} | {err:.1e} |"
        )
    rigid = rows["nonlinear, rigid wheels, bounce–pitch (5 stations × 2 sides)"][0]
    lines += [
        "",
        f"Ratio at comparable accuracy (rtol {pick:g}): {ivp_60:.1f} s / {rigid:.3f} s = "
        f"**{ratio:.0f}×**. Floor (issue 4): rigid-wheel run < 1 s (RTF ≥ 60).",
        "",
        f"RK4 step accuracy (rigid 2-DOF, first {T:g} s, max error relative to the signal's peak, "
        "against RK4 at 0.0625 ms on the same sampled road). The dampers' stroke kink, "
        "lift-off and the stops make the right-hand side non-smooth, so the error falls between "
        "first and fourth order:",
        "",
        "| RK4 step | pitch | driver acceleration |",
        "|---|---|---|",
    ]
    for st, (ep, ea) in steps.items():
        lines.append(f"| {1e3 * st:g} ms | {ep:.1e} | {ea:.1e} |")
    lines += [
        "",
        "Unsprung wheels: no pointwise accuracy figure — with one-sided contact and no damping "
        "at the undamped stations 3 and 4 the wheel hop (16 Hz) bounces chaotically on this road "
        "(a 1e-7 rad change of the initial pitch changes the 10 s r.m.s. pitch by ~5 %), so only "
        "statistics converge; 0.5 ms keeps the wheel-hop and stop-contact modes (|λ| ≤ 260 1/s) "
        "at λh ≤ 0.13. Batched runs (many speeds in one compiled call) are not implemented: one "
        "run costs ~0.1 s, dominated by the output evaluation and the road sampling, not by the "
        "integration (~25 ms).",
        "",
    ]
    section = "\n".join(lines)
    if re.search(r"^## simulate\n", text, flags=re.M):
        text = re.sub(r"^## simulate\n.*?(?=^## |\Z)", section + "\n", text, flags=re.M | re.S)
    else:
        text = text.rstrip("\n") + "\n\n" + section + "\n"
    atomic_write_text(path, text)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
