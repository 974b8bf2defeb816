"""The sweep engine: a grid of cases, a seed per case, any executor, a tidy table.

:func:`make_cases` crosses named axes into :class:`Case` objects (the last axis varies fastest)
and gives each a seed derived from a base seed with :class:`numpy.random.SeedSequence`, keyed by
the case's position in the grid of the *seed axes* only -- so the seeds do not depend on the
executor, the order of completion, or (with the default seed axes) on the design being
compared: every design meets the same road realisation ("common random numbers").

:func:`run_cases` maps a case function over the cases (:mod:`tracksusp.study.executors`),
writes the finished rows to a CSV as it goes (atomically, every ``checkpoint`` seconds), can
resume from that file, shows a tqdm bar on a terminal, and returns a pandas DataFrame with one
row per case in case order. A case that fails with a :class:`~tracksusp.errors.DesignError` or
:class:`~tracksusp.errors.NumericalError` gets its message in the ``error`` column instead of
metrics; the sweep goes on.
"""

from __future__ import annotations

import csv
import hashlib
import io
import itertools
import json
import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from tracksusp.errors import DesignError, NumericalError
from tracksusp.fileio import atomic_path
from tracksusp.study.executors import run_map

__all__ = [
    "Case",
    "make_cases",
    "case_seed",
    "run_cases",
    "SweepInterrupted",
    "sweep_id",
    "write_csv",
]


@dataclass(frozen=True)
class Case:
    """One case of a sweep.

    Attributes
    ----------
    index : int
        Position in the sweep (0-based, the grid order).
    values : dict
        Axis name -> value (parameters, ``road``, ``controller``, ``speed``...).
    seed : int
        Seed for anything random in the case (a random road's phases).
    key : str
        Stable identifier of the case's values, seed and sweep settings (for resuming).
    """

    index: int
    values: dict
    seed: int
    key: str


def case_seed(base_seed: int, position: int) -> int:
    """``SeedSequence(base_seed, spawn_key=(position,))`` as one 63-bit integer."""
    ss = np.random.SeedSequence(int(base_seed), spawn_key=(int(position),))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))


def _key(values: dict, seed: int, spec: str) -> str:
    text = json.dumps([list(values.items()), seed, spec], default=repr, sort_keys=False)
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def make_cases(
    axes: dict[str, Sequence],
    *,
    seed: int = 0,
    seed_axes: Sequence[str] | None = None,
    spec: str = "",
) -> list[Case]:
    """Cross the axes into cases (cartesian product, last axis fastest).

    Parameters
    ----------
    axes : dict of str to sequence
        Axis name -> values, in order; every axis needs at least one value.
    seed : int, default 0
        Base seed.
    seed_axes : sequence of str, optional
        Axes the case seed depends on. ``None``: every axis (each case its own seed). An axis
        not among them shares seeds: cases differing only there get the same seed.
    spec : str
        Sweep settings folded into each case's ``key`` (so a resumed sweep with other settings
        recomputes its cases).

    Returns
    -------
    list of Case
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise DesignError("seed", seed, "an integer >= 0")
    names = list(axes)
    values = []
    for name in names:
        vals = list(axes[name])
        if not vals:
            raise DesignError(name, axes[name], "at least one value")
        values.append(vals)
    seed_axes = names if seed_axes is None else [a for a in seed_axes if a in axes]
    for a in seed_axes:
        if a not in names:  # pragma: no cover - filtered above
            raise DesignError("seed_axes", a, "an axis of the sweep")
    sizes = [len(v) for v in values]
    seed_pos = [names.index(a) for a in seed_axes]
    cases = []
    for index, idx in enumerate(itertools.product(*(range(n) for n in sizes))):
        pos = 0
        for j in seed_pos:
            pos = pos * sizes[j] + idx[j]
        s = case_seed(seed, pos)
        vals = {name: values[k][i] for k, (name, i) in enumerate(zip(names, idx, strict=True))}
        cases.append(Case(index, vals, s, _key(vals, s, spec)))
    return cases


class SweepInterrupted(KeyboardInterrupt):
    """A sweep stopped by the user; ``results`` holds the finished rows (a DataFrame)."""

    def __init__(self, results: pd.DataFrame, total: int, path: str | None = None):
        self.results = results
        self.total = total
        self.path = path
        super().__init__(f"sweep interrupted: {len(results)} of {total} cases finished")


#: Exceptions a case may raise that become an ``error`` entry rather than stopping the sweep.
CASE_ERRORS = (
    DesignError,
    NumericalError,
    np.linalg.LinAlgError,
    FloatingPointError,
    ZeroDivisionError,
)


class _Guarded:
    """Picklable wrapper: ``func(case)`` with the case errors caught into ``{"error": ...}``."""

    def __init__(self, func: Callable):
        self.func = func

    def __call__(self, case: Case) -> dict:
        try:
            out = self.func(case)
        except CASE_ERRORS as exc:
            return {"error": f"{type(exc).__name__}: {exc}"}
        if not isinstance(out, dict):
            raise TypeError(f"a case function must return a dict, got {type(out).__name__}")
        return out


def _row(case: Case, result: dict, sweep: str) -> dict:
    row: dict[str, Any] = {"case": case.index}
    for k, v in case.values.items():
        row[k] = _cell(v)
        if k == "speed":
            row["speed_kmh"] = 3.6 * float(v)
    row["seed"] = case.seed
    row["key"] = case.key
    row.update(result)
    row["sweep"] = sweep
    return row


def _cell(v):
    if isinstance(v, tuple):
        return "+".join(str(x) for x in v) if v else "none"
    if isinstance(v, (str, int, float, bool, np.integer, np.floating)) or v is None:
        return v
    return getattr(v, "name", None) or str(v)


def _frame(rows: dict[int, dict], columns_hint: list[str] | None = None) -> pd.DataFrame:
    if not rows:
        return pd.DataFrame(columns=columns_hint or ["case"])
    df = pd.DataFrame([rows[i] for i in sorted(rows)])
    tail = [c for c in ("error", "sweep") if c in df.columns]
    if tail:
        df = df[[c for c in df.columns if c not in tail] + tail]
    return df.reset_index(drop=True)


def write_csv(df: pd.DataFrame, path: str | os.PathLike) -> Path:
    """Write ``df`` to ``path`` as CSV atomically (temporary name, then rename)."""
    with atomic_path(path) as tmp:
        df.to_csv(tmp, index=False)
    return Path(path)


def sweep_id(cases: Sequence[Case]) -> str:
    """The sweep's identity: a hash of every case key (values, seeds and settings).

    Written in the ``sweep`` column of every row, so ``resume`` can tell a CSV of this sweep
    from another sweep's.
    """
    text = "\n".join(sorted(c.key for c in cases))
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def _read_complete_rows(path: Path) -> tuple[list[str], list[dict]]:
    """Header and the complete rows of a sweep CSV; a row cut by a kill is left out.

    A row is complete when it has as many fields as the header and its line ended with a
    newline (:func:`write_csv` always ends the file with one).
    """
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise DesignError("resume", str(path), "a CSV written by a tracksusp sweep") from None
    if not text.strip():
        return [], []
    lines = text.splitlines(keepends=True)
    if not lines[-1].endswith("\n"):
        lines = lines[:-1]  # the last line was cut mid-write
    reader = csv.reader(io.StringIO("".join(lines)))
    try:
        header = next(reader)
        records = [r for r in reader]
    except (StopIteration, csv.Error):
        raise DesignError("resume", str(path), "a CSV written by a tracksusp sweep") from None
    rows = [dict(zip(header, r, strict=True)) for r in records if len(r) == len(header)]
    return header, rows


def _resume_rows(path: Path, cases: list[Case]) -> dict[int, dict]:
    """Finished rows of ``path`` that belong to this sweep, by case index.

    Refuses (before anything is computed or written) a CSV of another sweep or of another
    program, so ``--resume`` never overwrites results it cannot reuse.
    """
    if not path.exists():
        return {}
    header, records = _read_complete_rows(path)
    if not header:
        return {}
    if "key" not in header or "sweep" not in header:
        raise DesignError(
            "resume",
            str(path),
            "a CSV written by this tracksusp sweep (it has no 'key'/'sweep' columns; "
            "nothing was changed)",
        )
    ours = sweep_id(cases)
    theirs = {r["sweep"] for r in records if r["sweep"] != ours}
    if theirs:
        raise DesignError(
            "resume",
            str(path),
            f"a CSV of this sweep (sweep {ours}); it holds sweep {sorted(theirs)[0]} "
            "(other parameters, speeds, roads or seed); nothing was changed",
        )
    if not records:
        return {}
    typed = pd.read_csv(_io_text(header, records), keep_default_na=True)
    by_key = {c.key: c for c in cases}
    rows: dict[int, dict] = {}
    for rec in typed.to_dict("records"):
        case = by_key.get(str(rec.get("key")))
        if case is None:
            continue
        err = rec.get("error")
        if isinstance(err, str) and err:  # retry failed cases
            continue
        rec["case"] = case.index
        rec = {
            k: v
            for k, v in rec.items()
            if not (k == "error" and (v is None or (isinstance(v, float) and math.isnan(v))))
        }
        rows[case.index] = rec
    return rows


def _io_text(header: list[str], records: list[dict]):
    """The complete rows back as an in-memory CSV (for pandas' type inference)."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=header)
    w.writeheader()
    w.writerows(records)
    buf.seek(0)
    return buf


def _progress_bar(progress, total: int, desc: str):
    from tqdm.auto import tqdm

    if progress == "auto":
        enabled = sys.stderr.isatty() and total > 1
    else:
        enabled = bool(progress)
    return tqdm(total=total, desc=desc, disable=not enabled, leave=False, unit="case")


def run_cases(
    func: Callable[[Case], dict],
    cases: Sequence[Case],
    *,
    executor: str | None = None,
    workers: int | None = None,
    client: Any = None,
    chunksize: int | None = None,
    progress: bool | str = "auto",
    out: str | os.PathLike | None = None,
    resume: bool = False,
    checkpoint: float = 2.0,
    desc: str = "sweep",
) -> pd.DataFrame:
    """Evaluate ``func`` on every case and return the results table.

    Parameters
    ----------
    func : callable
        ``func(case) -> dict`` of metric name -> value. Picklable for process pools
        (a module-level function or a :func:`functools.partial` of one).
    cases : sequence of Case
        From :func:`make_cases`.
    executor, workers, client, chunksize
        See :func:`tracksusp.study.executors.run_map`.
    progress : bool or "auto"
        tqdm progress bar; "auto" shows it only when stderr is a terminal.
    out : path, optional
        CSV file the finished rows are written to as the sweep runs (atomically, at most every
        ``checkpoint`` seconds, and at the end or on an interrupt).
    resume : bool
        Reuse the finished rows of ``out`` (failed cases and rows cut by a kill are
        recomputed). ``out`` must be a CSV of this very sweep (its ``sweep`` column equals
        :func:`sweep_id`), else a :class:`DesignError` is raised before anything runs.
    checkpoint : float
        Seconds between CSV checkpoints.

    Returns
    -------
    pandas.DataFrame
        One row per case in case order: ``case``, the axis columns, ``seed``, ``key``, the
        metrics, ``error`` (only when some case failed) and ``sweep`` (:func:`sweep_id`).

    Raises
    ------
    SweepInterrupted
        On KeyboardInterrupt, after saving the finished rows; ``.results`` has them.
    """
    cases = list(cases)
    path = Path(out) if out is not None else None
    rows: dict[int, dict] = {}
    sid = sweep_id(cases)
    if path is not None and path.is_dir():
        raise DesignError("out", str(path), "a CSV file name (this path is a folder)")
    if resume:
        if path is None:
            raise DesignError("resume", resume, "an output file (out=) to resume from")
        rows = _resume_rows(path, cases)
    todo = [c for c in cases if c.index not in rows]
    guarded = _Guarded(func)
    last = time.monotonic()
    bar = _progress_bar(progress, len(cases), desc)
    bar.update(len(rows))
    try:
        for pos, result in run_map(
            guarded, todo, executor=executor, workers=workers, client=client, chunksize=chunksize
        ):
            case = todo[pos]
            rows[case.index] = _row(case, result, sid)
            bar.update(1)
            if path is not None and time.monotonic() - last > checkpoint:
                write_csv(_frame(rows), path)
                last = time.monotonic()
    except KeyboardInterrupt:
        bar.close()
        df = _frame(rows)
        if path is not None:
            write_csv(df, path)
        raise SweepInterrupted(df, len(cases), None if path is None else str(path)) from None
    bar.close()
    df = _frame(rows)
    if path is not None:
        write_csv(df, path)
    return df
