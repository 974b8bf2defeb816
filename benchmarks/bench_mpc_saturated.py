"""MPC step time on a saturated 6-wheel vehicle (issue 12): the dual active-set QP with an
updated Cholesky factor against DAQP and against the previous dual solver, on the same QPs.

Problem: the bundled Marder (25 t, six road wheels per side, unsprung wheels on the nonlinear
plant), its MPC at every station with an explicit **10 kN** actuator (the old fixed default,
sized for the 11 t M113; the Marder's static station load is 21.5 kN, so the actuators
saturate), 10 Hz lag, preview 3 m, N = 50 at dt = 0.02 s (306 QP variables, 1 812 dual rows),
Bryson's-rule default weights. Closed loop on the nonlinear plant (:func:`tracksusp.simulate`)
over ISO 8608 class F at 30 km/h (a force at its bound on about 87 % of the steps). Timed: the
whole controller step ``MPC.plan`` (QP data, solve, move). Every QP of the run is recorded and
solved again, in the same process, by CasADi's DAQP (condensed layout, the dual solver's
handover target) and by the dual solver as it was before issue 12 (Lawson–Hanson on the active
block re-solved by ``np.linalg.solve`` at every inner iteration; kept below, verbatim, as
:class:`OldDualQP`), each warm-started along the same sequence as it would be in the loop.

Then the M113 problem of ``bench_mpc.py`` (1.5 kN, rigid wheels, class D at 30 km/h, 500 steps,
median of 3 runs) with the new default solver, its QPs recorded and solved again by the old
dual solver in the same run, for the "no slower than before" check.

    python benchmarks/bench_mpc_saturated.py           # about 2–4 min (the old solver is slow)
    python benchmarks/bench_mpc_saturated.py --quick   # 4 s drive, old solver on 40 QPs

Reports median / p99 / max per solver, ratios, objective differences against DAQP, iteration
counts (distribution) and handovers (``MPC.stats()``).
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "src"))
sys.path.insert(0, os.path.dirname(__file__))

from tracksusp.active.mpc import MPC  # noqa: E402
from tracksusp.active.qp_solvers import CasadiQP, QPResult  # noqa: E402
from tracksusp.controller import ActuatorSpec  # noqa: E402
from tracksusp.design import load_design  # noqa: E402
from tracksusp.road import Iso8608Road  # noqa: E402
from tracksusp.sim import simulate  # noqa: E402

FORCE_LIMIT = 10e3
SPEED = 30 / 3.6
ROAD_CLASS = "F"


class OldDualQP:
    """The dual active-set solver before issue 12 (tracksusp 35184aa), for comparison only:
    Lawson–Hanson on the dual, the active block ``M[P, P]`` solved from scratch at every inner
    iteration; no iteration cap beyond 4 × n, no time budget."""

    def __init__(self, layout, tol=1e-9):
        import scipy.linalg

        H = layout.H.toarray()
        n = H.shape[0]
        Hinv = scipy.linalg.cho_solve(scipy.linalg.cho_factor(H), np.eye(n))
        self._Hinv = 0.5 * (Hinv + Hinv.T)
        A = layout.A.toarray()
        self._A = A
        C = np.vstack([np.eye(n), -np.eye(n), A, -A])
        self._C = C
        self._HinvCt = self._Hinv @ C.T
        self._M = C @ self._HinvCt
        self._scale = np.sqrt(np.maximum(np.diag(self._M), 1e-300))
        self._tolv = tol * np.maximum(self._scale, 1e-300)
        self.max_iter = 4 * n
        self._n, self._na = n, A.shape[0]
        self._active = np.zeros(0, dtype=int)

    def _residual(self, z, d, out):
        n, na = self._n, self._na
        Az = self._A @ z
        np.subtract(z, d[:n], out=out[:n])
        np.subtract(-z, d[n : 2 * n], out=out[n : 2 * n])
        np.subtract(Az, d[2 * n : 2 * n + na], out=out[2 * n : 2 * n + na])
        np.subtract(-Az, d[2 * n + na :], out=out[2 * n + na :])
        return out

    def _opposite(self, j):
        n, na = self._n, self._na
        if j < 2 * n:
            return j + n if j < n else j - n
        k = j - 2 * n
        return 2 * n + (k + na if k < na else k - na)

    def solve(self, g, lba, uba, lbx, ubx):
        res = self._solve(g, lba, uba, lbx, ubx, True)
        if not res.ok:
            res2 = self._solve(g, lba, uba, lbx, ubx, False)
            res2.iterations += res.iterations
            res = res2
        return res

    def _solve(self, g, lba, uba, lbx, ubx, warm):
        d = np.concatenate([ubx, -lbx, uba, -lba])
        infinite = ~np.isfinite(d)
        d[infinite] = 0.0
        z_u = -self._Hinv @ g
        M, HinvCt, C, tol = self._M, self._HinvCt, self._C, self._tolv
        r = np.empty(d.size)
        P = [int(i) for i in self._active if not infinite[i]] if warm else []
        lam = np.zeros(0)
        for _ in range(2):
            if not P:
                break
            a = np.array(P)
            lam = _solve_small(M[np.ix_(a, a)], C[a] @ z_u - d[a])
            if np.all(lam > 0.0):
                break
            P = [p for p, li in zip(P, lam, strict=True) if li > 0.0]
            lam = np.zeros(0)
        else:
            P, lam = [], np.zeros(0)
        if P and lam.size != len(P):
            P, lam = [], np.zeros(0)
        it = 0
        seen: set = set()
        while True:
            key = frozenset(P)
            if key in seen:
                break
            seen.add(key)
            if P:
                a = np.array(P)
                z = z_u - HinvCt[:, a] @ lam
            else:
                z = z_u
            self._residual(z, d, r)
            r[infinite] = -np.inf
            if P:
                r[a] = -np.inf
            ratio = r / tol
            j = int(np.argmax(ratio))
            if ratio[j] <= 1.0:
                self._active = np.array(P, dtype=int)
                return QPResult(z, None, None, True, it, "optimal")
            if it >= self.max_iter:
                break
            opp = self._opposite(j)
            if opp in P:
                k = P.index(opp)
                P.pop(k)
                lam = np.delete(lam, k)
            P.append(j)
            lam = np.append(lam, 0.0)
            while it < self.max_iter:
                it += 1
                a = np.array(P)
                s_ = _solve_small(M[np.ix_(a, a)], C[a] @ z_u - d[a])
                if np.all(s_ > 0.0):
                    lam = s_
                    break
                neg = s_ <= 0.0
                alpha = float(np.min(lam[neg] / (lam[neg] - s_[neg])))
                lam = lam + alpha * (s_ - lam)
                keep = lam > 1e-14 * max(1.0, float(np.abs(lam).max()))
                keep &= ~(neg & (lam <= 1e-300))
                P = [p for p, kk in zip(P, keep, strict=True) if kk]
                lam = lam[keep]
                if not P:
                    break
        self._active = np.zeros(0, dtype=int)
        return QPResult(z, None, None, False, it, "stalled")


def _solve_small(Maa, rhs):
    try:
        return np.linalg.solve(Maa, rhs)
    except np.linalg.LinAlgError:
        return np.linalg.lstsq(Maa, rhs, rcond=None)[0]


def saturated_run(duration: float):
    """Closed loop of the Marder MPC (10 kN) on the nonlinear plant; every step timed and its
    QP data recorded. Returns (mpc, step times s, list of QP data, list of results, traj)."""
    design = load_design("marder")
    v = design.vehicle
    act = ActuatorSpec(tuple(range(1, v.n_stations + 1)), FORCE_LIMIT, 10.0, True)
    mpc = MPC(v, act, preview=3.0, wheels="unsprung")
    times, data, results = [], [], []
    plan = mpc.plan

    def timed_plan(X, xi, speed):
        data.append(mpc.qp_data(X, xi, speed))
        t0 = time.perf_counter()
        U, res = plan(X, xi, speed)
        times.append(time.perf_counter() - t0)
        results.append(res)
        return U, res

    mpc.plan = timed_plan
    road = Iso8608Road(ROAD_CLASS, 600.0, seed=3)
    traj = simulate(v, road, SPEED, duration, "nonlinear", mpc, wheels="unsprung", dt=2e-3)
    return mpc, np.array(times), data, results, traj


def replay(solver, data, n=None):
    """Solve the recorded QPs in order with ``solver``; (times s, results)."""
    times, out = [], []
    for dat in data[:n]:
        t0 = time.perf_counter()
        r = solver.solve(dat["g"], dat["lba"], dat["uba"], dat["lbx"], dat["ubx"])
        times.append(time.perf_counter() - t0)
        out.append(r)
    return np.array(times), out


def objective(layout, dat, z):
    H = layout.H
    return 0.5 * float(z @ (H @ z)) + float(dat["g"] @ z)


def stats_ms(t):
    t = np.asarray(t) * 1e3
    return float(np.median(t)), float(np.percentile(t, 99)), float(np.max(t))


def m113_median(n_reps: int, n_steps: int) -> dict:
    """The bench_mpc.py problem: new dual step times (median of ``n_reps`` runs) and the old
    dual solver on the same recorded QPs."""
    import bench_mpc

    road = Iso8608Road("D", 400.0, seed=2)
    _, mpc = bench_mpc.problem("dual")
    data = []
    plan = mpc.plan

    def recording(X, xi, speed):
        data.append(mpc.qp_data(X, xi, speed))
        return plan(X, xi, speed)

    runs = []
    for rep in range(n_reps):
        mpc.reset()
        mpc.plan = recording if rep == 0 else plan
        times, *_ = bench_mpc.closed_loop(bench_mpc.tracksusp_step(mpc), mpc, road, n_steps)
        runs.append(times)
    mpc.plan = plan
    runs.sort(key=np.median)
    t_new = runs[len(runs) // 2]
    t_old, _ = replay(OldDualQP(mpc.layout), data)
    t_solve, _ = replay(type(mpc.qp)(mpc.layout), data)
    return {"new": t_new, "old_solve": t_old, "new_solve": t_solve}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    duration = 4.0 if args.quick else 10.0
    n_old = 40 if args.quick else None

    print(
        f"load average {os.getloadavg()[0]:.1f} (2-core machine shared), OPENBLAS_NUM_THREADS="
        f"{os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}",
        flush=True,
    )
    mpc, t_new, data, res_new, traj = saturated_run(duration)
    st = mpc.stats()
    layout = mpc.layout
    bound = st["force_bound_active_steps"] / max(st["steps"], 1)
    print(
        f"Marder MPC, 10 kN: {len(data)} steps, force at its bound on {100 * bound:.0f} % of "
        f"them; iterations median {st['qp_iterations_median']:g}, max {st['qp_iterations_max']}; "
        f"handovers {st['qp_handovers']} (iterations {st['qp_handovers_iterations']}, time "
        f"{st['qp_handovers_time']}, stall {st['qp_handovers_stall']}); LQR fallbacks "
        f"{st['fallbacks']}",
        flush=True,
    )
    t_daqp, res_daqp = replay(CasadiQP(layout, "daqp"), data)
    old = OldDualQP(layout)
    t_old, res_old = replay(old, data, n_old)
    f_d = np.array([objective(layout, d, r.z) for d, r in zip(data, res_daqp, strict=True)])
    f_n = np.array([objective(layout, d, r.z) for d, r in zip(data, res_new, strict=True)])
    f_o = np.array([objective(layout, d, r.z) for d, r in zip(data, res_old, strict=False)])
    scale = np.maximum(np.abs(f_d), 1.0)
    d_new = float(np.max(np.abs(f_n - f_d) / scale))
    d_old = float(np.max(np.abs(f_o - f_d[: f_o.size]) / scale[: f_o.size]))
    it_old = np.array([r.iterations for r in res_old])
    n_old_fail = sum(not r.ok for r in res_old)

    it_new = np.array([r.iterations for r in res_new])
    pct = np.percentile(it_new, [50, 90, 99])
    print(
        f"  new dual iterations (a block round counts one): median {pct[0]:g}, p90 {pct[1]:g}, "
        f"p99 {pct[2]:g}, max {it_new.max()}",
        flush=True,
    )
    med_n, p99_n, max_n = stats_ms(t_new)
    med_d, p99_d, max_d = stats_ms(t_daqp)
    med_o, p99_o, max_o = stats_ms(t_old)
    print(f"  new dual (MPC.plan):  median {med_n:.3f} ms, p99 {p99_n:.3f} ms, max {max_n:.2f} ms")
    print(f"  DAQP (QP solve only): median {med_d:.3f} ms, p99 {p99_d:.3f} ms, max {max_d:.2f} ms")
    print(
        f"  old dual (QP solve, {t_old.size} QPs): median {med_o:.3f} ms, p99 {p99_o:.3f} ms, "
        f"max {max_o:.2f} ms, iterations median {np.median(it_old):g} max {it_old.max()}, "
        f"{n_old_fail} not solved"
    )
    print(f"  largest relative objective difference to DAQP: new {d_new:.1e}, old {d_old:.1e}")
    print(f"  ratios (median): DAQP / new {med_d / med_n:.1f}x, old / new {med_o / med_n:.1f}x")
    print(
        f"  floors: median < 3 ms: {'PASS' if med_n < 3 else 'FAIL'}; p99 < 10 ms: "
        f"{'PASS' if p99_n < 10 else 'FAIL'}",
        flush=True,
    )
    m = m113_median(1 if args.quick else 3, 100 if args.quick else 500)
    print(f"load average at the end {os.getloadavg()[0]:.1f}")
    a, b, c = stats_ms(m["new"]), stats_ms(m["new_solve"]), stats_ms(m["old_solve"])
    print(f"M113 (bench_mpc problem), new dual, MPC.plan: median {a[0]:.3f} ms, p99 {a[1]:.3f} ms")
    print(
        f"  QP solve only on the recorded QPs: new median {b[0]:.3f} ms (p99 {b[1]:.3f}), old "
        f"median {c[0]:.3f} ms (p99 {c[1]:.3f}); old / new {c[0] / b[0]:.2f}x"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
