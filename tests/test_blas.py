"""Importing tracksusp runs BLAS on one thread (small matrices, a process per core), unless the
user set a thread count (tracksusp.blas)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import tracksusp
from tracksusp.blas import USER_SETTINGS

SRC = str(Path(tracksusp.__file__).resolve().parents[1])
PROBE = (
    "import json, numpy, threadpoolctl, tracksusp;"
    "print(json.dumps([i['num_threads'] for i in threadpoolctl.threadpool_info()"
    " if i['user_api'] == 'blas']))"
)


def _threads(**env) -> list[int]:
    base = {k: v for k, v in os.environ.items() if k not in USER_SETTINGS}
    base["PYTHONPATH"] = SRC + os.pathsep + base.get("PYTHONPATH", "")
    out = subprocess.run(
        [sys.executable, "-c", PROBE],
        env={**base, **env},
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout)


def test_one_blas_thread_after_import():
    threads = _threads()
    assert threads and all(n == 1 for n in threads)


def test_a_users_thread_count_is_kept():
    threads = _threads(OPENBLAS_NUM_THREADS="2", OMP_NUM_THREADS="2")
    assert threads and all(n == 2 for n in threads)
