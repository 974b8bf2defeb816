"""Measured road profiles from arrays or CSV files (validated, with units).

Part of :mod:`tracksusp.road` (see its docstring for the conventions).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from scipy.interpolate import CubicSpline

from tracksusp.errors import (
    DesignError,
    check_array,
    check_choice,
)
from tracksusp.road.profile import Profile, _check_outside, _LengthFromExtent

# ---------------------------------------------------------------------------------------------
# measured profiles
# ---------------------------------------------------------------------------------------------
_UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}


@dataclass(frozen=True, eq=False, init=False, repr=False)
class MeasuredProfile(_LengthFromExtent, Profile):
    """A measured road profile: heights at positions ``x``, interpolated.

    Parameters
    ----------
    x : array_like, shape (n,)
        Road positions (m), strictly increasing, finite, n >= 2 (need not be uniform).
    height : array_like, shape (n,)
        Heights (m), finite.
    kind : {"linear", "cubic"}, default "linear"
        ``"linear"``: piecewise linear between the points (no overshoot; the slope is
        piecewise constant and jumps at the points; at a point it is the slope of the
        segment to its right). ``"cubic"``: a not-a-knot cubic spline through the points
        (continuous slope and road velocity; may overshoot noisy data).
    outside : {"error", "flat"}, default "error"
        Outside ``[x[0], x[-1]]``: raise :class:`DesignError`, or hold the end heights
        (slope 0).
    source : str, optional
        Where the data came from (shown in ``repr``).

    Attributes
    ----------
    x, h : numpy.ndarray, shape (n,)
        The points (m), read-only. (The ``height`` argument is stored as ``h``: ``height``
        is the evaluation method.)
    """

    road_kind: ClassVar[str] = "measured"

    x: np.ndarray = field(repr=False)
    h: np.ndarray = field(repr=False)
    kind: str
    outside: str
    source: str | None
    _seg_slope: np.ndarray = field(repr=False)
    _spline: Any = field(repr=False)

    def __init__(
        self,
        x: Any,
        height: Any,
        *,
        kind: str = "linear",
        outside: str = "error",
        source: str | None = None,
    ) -> None:
        xa = check_array("x", x, "m", ndim=1).copy()
        h = check_array("height", height, "m", ndim=1).copy()
        if xa.size < 2:
            raise DesignError("x", x, "at least 2 points")
        if h.size != xa.size:
            raise DesignError("height", height, f"{xa.size} heights (one per x)")
        bad = np.flatnonzero(np.diff(xa) <= 0.0)
        if bad.size:
            j = int(bad[0]) + 1
            raise DesignError(
                f"x[{j}]", float(xa[j]), f"> x[{j - 1}] = {xa[j - 1]!r} (strictly increasing x)"
            )
        check_choice("kind", kind, ("linear", "cubic"))
        _check_outside(outside)
        if source is not None and not isinstance(source, str):
            raise DesignError("source", source, "a string or None")
        xa.setflags(write=False)
        h.setflags(write=False)
        s = object.__setattr__
        s(self, "x", xa)
        s(self, "h", h)
        s(self, "kind", kind)
        s(self, "outside", outside)
        s(self, "source", source)
        s(self, "_seg_slope", np.diff(h) / np.diff(xa))
        s(self, "_spline", CubicSpline(xa, h) if kind == "cubic" else None)

    def __repr__(self) -> str:
        return (
            f"MeasuredProfile({self.x.size} points, x = [{self.x[0]:.6g}, {self.x[-1]:.6g}] m, "
            f"kind={self.kind!r}, outside={self.outside!r}, source={self.source!r})"
        )

    @property
    def extent(self) -> tuple[float, float]:
        return (float(self.x[0]), float(self.x[-1]))

    def _hs(self, x, want_h, want_s):
        if self._spline is not None:
            h = self._spline(x) if want_h else None
            s = self._spline(x, 1) if want_s else None
            return h, s
        h = np.interp(x, self.x, self.h) if want_h else None
        s = None
        if want_s:
            i = np.searchsorted(self.x, x, side="right") - 1
            np.clip(i, 0, self._seg_slope.size - 1, out=i)
            s = self._seg_slope.take(i)
        return h, s

    @classmethod
    def from_csv(
        cls,
        path: str | Path,
        units: str | tuple[str, str] | None = None,
        *,
        kind: str = "linear",
        outside: str = "error",
    ) -> MeasuredProfile:
        """Read a two-column (x, height) profile from a text/CSV file.

        Format: one point per line, two columns separated by a comma, semicolon, tab or
        spaces; blank lines and lines starting with ``#`` are skipped. An optional header
        line names the columns and may give their units: ``x_m,height_mm``,
        ``x [m], height [mm]`` or ``x (m), height (mm)`` (units ``m``, ``cm``, ``mm``).

        Parameters
        ----------
        path : str or pathlib.Path
            The file.
        units : str or (str, str), optional
            Units of both columns (``"m"`` or ``"mm"``; also ``"cm"``), or ``(x_unit,
            height_unit)``. Needed when the header does not give them; if both give them they
            must agree.
        kind, outside
            As for :class:`MeasuredProfile`.

        Raises
        ------
        DesignError
            Missing/unreadable file, unknown or missing units, a line without two numbers, a
            non-finite value, x not strictly increasing, fewer than 2 points; the message
            names the file, the line (1-based) and the column.
        """
        src = str(path)
        try:
            text = Path(path).read_text(encoding="utf-8-sig")
        except OSError as exc:
            raise DesignError("path", src, f"a readable CSV file ({exc.strerror})") from None
        except UnicodeDecodeError:
            raise DesignError("path", src, "a UTF-8 text file") from None

        arg_units = _parse_units_arg(units)
        header_units: list[str | None] = [None, None]
        names = ["x", "height"]
        xs: list[float] = []
        hs: list[float] = []
        lines: list[int] = []
        seen_content = False
        for lineno, raw in enumerate(text.splitlines(), start=1):
            line = raw.strip()
            if not line or line.startswith("#"):
                continue
            cells = _split_cells(line)
            if not seen_content:
                seen_content = True
                if not all(_looks_numeric(c) for c in cells):
                    if len(cells) != 2:
                        raise DesignError(
                            f"line {lineno}", line, "a header of 2 columns (x, height)", source=src
                        )
                    for col, cell in enumerate(cells):
                        names[col], header_units[col] = _header_cell(cell, lineno, col + 1, src)
                    continue
            if len(cells) != 2:
                raise DesignError(
                    f"line {lineno}", line, f"2 columns (x, height), found {len(cells)}", source=src
                )
            vals = []
            for col, cell in enumerate(cells):
                where = f"line {lineno}, column {col + 1} ({names[col]})"
                try:
                    v = float(cell)
                except ValueError:
                    raise DesignError(where, cell, "a number", source=src) from None
                if not math.isfinite(v):
                    raise DesignError(where, cell, "a finite number", source=src)
                vals.append(v)
            if xs and vals[0] <= xs[-1]:
                raise DesignError(
                    f"line {lineno}, column 1 ({names[0]})",
                    cells[0],
                    f"x strictly increasing (line {lines[-1]} has x = {xs[-1]!r})",
                    source=src,
                )
            xs.append(vals[0])
            hs.append(vals[1])
            lines.append(lineno)
        if len(xs) < 2:
            raise DesignError("data rows", len(xs), "at least 2 (x, height) rows", source=src)

        scale = []
        for col in range(2):
            hu, au = header_units[col], arg_units[col]
            if hu is not None and au is not None and hu != au:
                raise DesignError(
                    "units",
                    units,
                    f"None or units agreeing with the header of {src} ({names[col]} in {hu})",
                )
            unit = hu or au
            if unit is None:
                raise DesignError(
                    "units",
                    units,
                    f"'m' or 'mm': {src} gives no units for column {col + 1} ({names[col]}); "
                    "write them in the header (x_m,height_mm) or pass units=",
                )
            scale.append(_UNITS[unit])
        return cls(
            np.asarray(xs) * scale[0],
            np.asarray(hs) * scale[1],
            kind=kind,
            outside=outside,
            source=src,
        )


def _parse_units_arg(units: Any) -> tuple[str | None, str | None]:
    if units is None:
        return (None, None)
    if isinstance(units, str):
        u = check_choice("units", units, tuple(_UNITS))
        return (u, u)
    if isinstance(units, tuple | list) and len(units) == 2:
        return (
            check_choice("units[0]", units[0], tuple(_UNITS)),
            check_choice("units[1]", units[1], tuple(_UNITS)),
        )
    raise DesignError("units", units, "'m', 'cm', 'mm', a pair of them, or None")


def _split_cells(line: str) -> list[str]:
    if any(d in line for d in ",;\t"):
        cells = [c.strip() for c in re.split(r"[,;\t]", line)]
        while cells and cells[-1] == "":  # trailing delimiter
            cells.pop()
        return cells
    return line.split()


def _looks_numeric(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


_UNIT_RE = re.compile(r"^(?P<name>.*?)\s*(?:\[(?P<b>[^\]]*)\]|\((?P<p>[^)]*)\))\s*$")


def _header_cell(cell: str, lineno: int, col: int, src: str) -> tuple[str, str | None]:
    m = _UNIT_RE.match(cell)
    if m:
        name, unit = m.group("name").strip(), (m.group("b") or m.group("p") or "").strip()
    elif "_" in cell:
        name, _, unit = cell.rpartition("_")
    else:
        return cell.strip(), None
    unit = unit.lower()
    if unit not in _UNITS:
        raise DesignError(
            f"line {lineno}, column {col} (header)", cell, "a unit of m, cm or mm", source=src
        )
    return name.strip() or cell, unit
