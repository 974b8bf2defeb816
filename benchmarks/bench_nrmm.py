"""One design's full NRMM set: 3 KRC ride courses (6 W) and 6 half-rounds (2.5 g), searches
to 0.25 km/h over 2-100 km/h, against the obvious alternatives.

Run: ``python benchmarks/bench_nrmm.py [DESIGN ...] [--repeat N]``. Prints a markdown section
with medians (the machine is shared and noisy). Methods:

* ``plain serial scan``: one :func:`~tracksusp.study.limits.first_crossing` per course, one
  after the other (``schedule="courses", executor="serial"``);
* ``one task per course``: the same scans as 9 tasks on 2 workers, longest first
  (``schedule="courses", workers=2``);
* ``grid first``: every course's grid speeds as independent drives on 2 workers, longest
  first, then the root refinements as one task per course (``schedule="grid"``);
* ``drives as needed`` (the default): one search thread per course, each drive a task on a
  shared pool of 2 workers (``schedule="drives"``).

All answer the same (checked: identical statuses and speeds).
"""

from __future__ import annotations

import argparse
import resource
import statistics
import time

from tracksusp.design import load_design
from tracksusp.study.nrmm import nrmm

METHODS = {
    "plain serial scan": {"schedule": "courses", "executor": "serial"},
    "one task per course, 2 workers": {"schedule": "courses", "workers": 2},
    "grid first, then refinements, 2 workers": {"schedule": "grid", "workers": 2},
    "drives as needed, 2 workers (default)": {"schedule": "drives", "workers": 2},
}


def _cpu() -> float:
    """User + system CPU seconds of this process and its finished children (the workers)."""
    a, b = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return a.ru_utime + a.ru_stime + b.ru_utime + b.ru_stime


def _answers(r):
    return [(s, None if v != v else round(v, 9)) for df in (r.ride, r.shock)
            for s, v in zip(df["status"], df["speed_kmh"], strict=True)]  # fmt: skip


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("designs", nargs="*", default=["m113"])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only-default", action="store_true")
    args = ap.parse_args()
    print("## nrmm\n")
    print(f"`python benchmarks/bench_nrmm.py {' '.join(args.designs)} --repeat {args.repeat}`: "
          "3 ride + 6 shock searches to 0.25 km/h over 2-100 km/h, 8 log-spaced grid speeds, "
          f"median of {args.repeat} (s).\n")  # fmt: skip
    print("| design | method | median wall (s) | runs (s) | median CPU (s) | drives |")
    print("|---|---|---|---|---|---|")
    for name in args.designs:
        v = load_design(name)
        nrmm(v, workers=1, executor="serial", tol_kmh=50.0)  # compile / load the plant once
        ref = None
        for label, opts in METHODS.items():
            if args.only_default and opts["schedule"] != "drives":
                continue
            times, cpus, result = [], [], None
            for _ in range(args.repeat):
                c0 = _cpu()
                t0 = time.perf_counter()
                result = nrmm(v, **opts)
                times.append(time.perf_counter() - t0)
                cpus.append(_cpu() - c0)
            ans = _answers(result)
            if ref is None:
                ref = ans
            same = "" if ans == ref else " (answers differ!)"
            drives = int(result.ride["evaluations"].sum() + result.shock["evaluations"].sum())
            runs = ", ".join(f"{t:.1f}" for t in times)
            print(f"| {name} | {label}{same} | **{statistics.median(times):.1f}** | {runs} | "
                  f"{statistics.median(cpus):.1f} | {drives} |", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
