"""OpenCRG road files: a reader and :class:`CrgRoad`, a measured road like any other.

OpenCRG (the ASAM open curved-regular-grid format) stores road heights on a grid of
reference-line positions ``u`` (m, along the road) and lateral positions ``v`` (m, left
positive). A file is a set of ASCII header blocks, each opened by a line ``$NAME`` and closed
by a line ``$``:

* ``$CT`` -- comment text;
* ``$ROAD_CRG`` -- ``key = value`` lines: ``reference_line_start_u``, ``reference_line_end_u``,
  ``reference_line_increment`` (m), ``long_section_v_right``, ``long_section_v_left``,
  ``long_section_v_increment`` (m) and the reference-line geometry;
* ``$KD_DEFINITION`` -- the data layout: ``#:KRBI`` (binary, big-endian IEEE float32) or
  ``#:LRFI``/``#:LDFI`` (ASCII numbers), a ``U:`` line for the reference line (given by start
  and increment, not stored) and one ``D:`` line per stored long section (in m);

closed by a line of ``$`` characters. The data follow: one record per ``u`` step holding one
value per long section (row-major), then padding (NaN in binary files). Only straight,
flat reference lines (``reference_line_*_phi``/``_z`` zero, which is what the terrain here
uses) are supported: the road heights are then the long sections themselves.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tracksusp.errors import DesignError
from tracksusp.road.measured import MeasuredProfile

__all__ = ["CrgData", "read_crg", "CrgRoad"]

_MAX_BYTES = 512 * 1024 * 1024
_TERMINATOR = re.compile(rb"^\$\$\$\$+\s*$", re.MULTILINE)


@dataclass(frozen=True)
class CrgData:
    """The contents of an OpenCRG file.

    Attributes
    ----------
    u : numpy.ndarray, shape (n_u,)
        Reference-line positions (m).
    v : numpy.ndarray, shape (n_v,)
        Lateral positions of the long sections (m, left positive), right to left.
    z : numpy.ndarray, shape (n_u, n_v)
        Heights (m).
    header : dict of str to float
        The ``$ROAD_CRG`` block.
    comments : tuple of str
        The ``$CT`` lines.
    source : str
        The file path.
    """

    u: np.ndarray = field(repr=False)
    v: np.ndarray
    z: np.ndarray = field(repr=False)
    header: dict = field(repr=False)
    comments: tuple[str, ...]
    source: str

    def section(self, v: float | str = "centre") -> np.ndarray:
        """Heights of the long section nearest to lateral position ``v`` (m), or "centre",
        "left", "right"; shape (n_u,)."""
        if isinstance(v, str):
            names = {"centre": 0.0, "center": 0.0, "left": self.v.max(), "right": self.v.min()}
            if v not in names:
                raise DesignError("section", v, "'centre', 'left', 'right' or a lateral v (m)")
            v = names[v]
        j = int(np.argmin(np.abs(self.v - float(v))))
        return self.z[:, j]


def _fail(path, why: str):
    raise DesignError("crg", str(path), f"an OpenCRG file ({why})")


def _blocks(text: str, path) -> tuple[dict[str, list[str]], list[str]]:
    blocks: dict[str, list[str]] = {}
    order: list[str] = []
    current = None
    for raw in text.splitlines():
        line = raw.strip()
        if current is None:
            if line.startswith("$") and len(line) > 1 and not line.startswith("$$"):
                current = line[1:].split()[0].upper()
                blocks.setdefault(current, [])
                order.append(current)
            continue
        if line == "$":
            current = None
            continue
        if line.startswith("$") and not line.startswith("$$"):  # a block opened without '$'
            current = line[1:].split()[0].upper()
            blocks.setdefault(current, [])
            order.append(current)
            continue
        blocks[current].append(raw.rstrip("\r"))
    if "ROAD_CRG" not in blocks:
        _fail(path, "no $ROAD_CRG block")
    return blocks, order


def _header(lines: list[str], path) -> dict[str, float]:
    out: dict[str, float] = {}
    for line in lines:
        s = line.split("!")[0].strip()
        if not s or s.startswith("*"):
            continue
        if "=" not in s:
            _fail(path, f"bad $ROAD_CRG line {line!r}")
        key, value = (p.strip() for p in s.split("=", 1))
        try:
            out[key.lower()] = float(value)
        except ValueError:
            _fail(path, f"$ROAD_CRG {key} = {value!r} is not a number")
    return out


def read_crg(path: str | os.PathLike) -> CrgData:
    """Read an OpenCRG file (binary ``KRBI`` or ASCII ``LRFI``/``LDFI`` data).

    Parameters
    ----------
    path : path
        The ``.crg`` file.

    Returns
    -------
    CrgData

    Raises
    ------
    DesignError
        Missing file, a header that is not OpenCRG, a curved or sloped reference line, data
        shorter than the header promises, or non-finite heights.
    """
    path = Path(path)
    try:
        size = path.stat().st_size
    except OSError:
        raise DesignError("crg", str(path), "an existing OpenCRG file") from None
    if not path.is_file():
        _fail(path, "not a regular file")
    if size > _MAX_BYTES:
        _fail(path, f"{size} bytes; at most {_MAX_BYTES}")
    raw = path.read_bytes()
    m = _TERMINATOR.search(raw)
    if m is None:
        _fail(path, "no line of '$' closing the header")
    head = raw[: m.start()].decode("latin-1")
    end = m.end()
    if raw[end : end + 2] == b"\r\n":
        end += 2
    elif raw[end : end + 1] == b"\n":
        end += 1
    blocks, _ = _blocks(head, path)
    hdr = _header(blocks["ROAD_CRG"], path)
    for key in ("reference_line_start_u", "reference_line_end_u", "reference_line_increment"):
        if key not in hdr:
            _fail(path, f"$ROAD_CRG has no {key}")
    for key in ("reference_line_start_phi", "reference_line_end_phi", "reference_line_start_z"):
        if abs(hdr.get(key, 0.0)) > 1e-12:
            _fail(path, f"{key} = {hdr[key]}: only straight, level reference lines are supported")
    u0, u1, du = (hdr[k] for k in ("reference_line_start_u", "reference_line_end_u",
                                   "reference_line_increment"))  # fmt: skip
    if not (du > 0 and u1 > u0 and all(math.isfinite(q) for q in (u0, u1, du))):
        _fail(path, f"reference line {u0}..{u1} step {du}")
    n_u = int(round((u1 - u0) / du)) + 1
    kd = blocks.get("KD_DEFINITION", [])
    fmt = next((ln.strip()[2:].strip().upper() for ln in kd if ln.strip().startswith("#:")), "")
    n_d = sum(1 for ln in kd if ln.strip().upper().startswith("D:"))
    if n_d == 0:
        _fail(path, "$KD_DEFINITION names no D: long section")
    if n_u * n_d > 100_000_000:
        _fail(path, f"{n_u} x {n_d} values; at most 1e8")
    body = raw[end:]
    if fmt == "KRBI":
        count = len(body) // 4
        values = np.frombuffer(body[: 4 * count], dtype=">f4")
    elif fmt in ("LRFI", "LDFI", ""):
        try:
            values = np.array(body.decode("latin-1").split(), dtype=float)
        except ValueError:
            _fail(path, "ASCII data that are not numbers")
    else:
        _fail(path, f"data format #:{fmt}; supported: KRBI, LRFI, LDFI")
    if values.size < n_u * n_d:
        _fail(path, f"{values.size} values, the header promises {n_u} x {n_d}")
    z = np.array(values[: n_u * n_d], dtype=float).reshape(n_u, n_d)
    if not np.all(np.isfinite(z)):
        _fail(path, "non-finite heights inside the reference line")
    v_right = hdr.get("long_section_v_right", 0.0)
    v_left = hdr.get("long_section_v_left", 0.0)
    v = np.linspace(v_right, v_left, n_d) if n_d > 1 else np.array([0.0])
    u = u0 + du * np.arange(n_u)
    return CrgData(u, v, z, hdr, tuple(blocks.get("CT", [])), str(path))


class CrgRoad(MeasuredProfile):
    """An OpenCRG road's long section as a road profile (linear between the grid points).

    Parameters
    ----------
    path : path
        The ``.crg`` file.
    section : "centre", "left", "right" or float
        Which long section to drive on (nearest to that lateral position, m).
    outside : {"flat", "error"}, default "flat"
        Beyond the file's ends: hold the end heights, or refuse.

    Attributes
    ----------
    data : CrgData
        The whole file (every long section, the header, the comments).
    """

    def __init__(self, path, section: float | str = "centre", outside: str = "flat"):
        data = read_crg(path)
        super().__init__(
            data.u, data.section(section), kind="linear", outside=outside, source=str(path)
        )
        object.__setattr__(self, "data", data)
        object.__setattr__(self, "section", section)

    def __repr__(self) -> str:
        return f"CrgRoad({self.source!r}, section={self.section!r})"

    @property
    def grid_spacing(self) -> float:
        """The file's ``reference_line_increment`` (m)."""
        return float(self.data.header["reference_line_increment"])
