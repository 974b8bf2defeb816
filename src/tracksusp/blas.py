"""One BLAS thread per process, unless the user chose otherwise.

tracksusp's linear algebra is small (a few hundred unknowns: the MPC's QP, eigen-decompositions
of hull models) and called thousands of times a second; its parallelism is a process per core
(:mod:`tracksusp.study.executors`). A multi-threaded BLAS (OpenBLAS' default: one thread per
core) spends more time waking threads than computing on such sizes: on this project's 2-core
machine a 307 × 307 triangular solve or factorisation took 36–320 ms with two threads against
0.3–0.9 ms with one, and the saturated 6-wheel MPC's step p99 was 21 ms instead of 4.5 ms
(``benchmarks/bench_mpc_saturated.py``). So importing tracksusp limits BLAS to one thread, at
run time (:mod:`threadpoolctl`, so it also works when numpy was imported first), unless one of
:data:`USER_SETTINGS` is set in the environment: then the user's choice stands.
"""

from __future__ import annotations

import os

import threadpoolctl

__all__ = ["USER_SETTINGS", "limit_blas_threads"]

#: Environment variables by which a user sets the BLAS/OpenMP thread count.
USER_SETTINGS = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "BLIS_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
)

_LIMITER = None


def limit_blas_threads() -> bool:
    """Limit the BLAS libraries loaded in this process to one thread (once).

    Returns
    -------
    bool
        True if the limit was applied, False when the user set a thread count.
    """
    global _LIMITER
    if any(os.environ.get(k) for k in USER_SETTINGS):
        return False
    if _LIMITER is None:
        _LIMITER = threadpoolctl.threadpool_limits(limits=1, user_api="blas")
    return True
