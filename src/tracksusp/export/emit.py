"""Writing C99 text: constants that round-trip, arrays, identifiers.

Every ``double`` is written with ``%.17g`` (17 significant digits), which is enough for the C
compiler to read back the very same IEEE-754 binary64 value (the tests check a gain bit for
bit). Non-finite values have no C99 literal and are refused.
"""

from __future__ import annotations

import math
import re

import numpy as np

from tracksusp.errors import NumericalError

__all__ = ["c_double", "c_array", "c_int_array", "c_comment", "c_identifier", "PER_LINE"]

#: Numbers per line in emitted arrays.
PER_LINE = 4

_IDENT = re.compile(r"[^A-Za-z0-9_]")


def c_double(value: float, what: str = "constant") -> str:
    """A C double literal of ``value`` that reads back exactly (``%.17g``).

    Raises
    ------
    NumericalError
        ``value`` is NaN or infinite (a controller whose data are not finite is not exported).
    """
    v = float(value)
    if not math.isfinite(v):
        raise NumericalError(f"{what} is {v}: a controller with non-finite data is not exported")
    text = f"{v:.17g}"
    if not any(ch in text for ch in ".eEn"):
        text += ".0"  # keep it a double literal (1 -> 1.0)
    return text


def c_array(
    name: str, values, what: str | None = None, static: bool = True, ctype: str = "double"
) -> str:
    """``static const double name[n] = {...};`` (a flat array; matrices row-major).

    Parameters
    ----------
    name : str
        C identifier (dimensions are appended from the array's shape: ``K[5][9]``).
    values : array_like
        Finite numbers; a 2-D array becomes a 2-D C array.
    what : str, optional
        Name in error messages (default ``name``).
    """
    arr = np.asarray(values, dtype=float)
    dims = "".join(f"[{max(d, 1)}]" for d in arr.shape) or "[1]"
    label = what or name
    prefix = "static const" if static else "const"
    if arr.ndim == 2 and arr.size:
        rows = ["{" + _items(row, label, "\n     ") + "}" for row in arr]
        body = ",\n    ".join(rows)
        return f"{prefix} {ctype} {name}{dims} = {{\n    {body}\n}};\n"
    if arr.ndim > 2:
        raise ValueError("c_array writes 1-D and 2-D arrays")
    body = _items(arr.ravel(), label, "\n    ") or "0.0"
    return f"{prefix} {ctype} {name}{dims} = {{\n    {body}\n}};\n"


def _items(flat, label: str, sep: str) -> str:
    items = [c_double(x, label) for x in flat]
    lines = [", ".join(items[i : i + PER_LINE]) for i in range(0, len(items), PER_LINE)]
    return ("," + sep).join(lines)


def c_int_array(name: str, values, ctype: str = "int", static: bool = True) -> str:
    """``static const int name[n] = {...};``."""
    flat = [int(v) for v in np.asarray(values).ravel()] or [0]
    items = [str(v) for v in flat]
    per = 16
    lines = [", ".join(items[i : i + per]) for i in range(0, len(items), per)]
    body = ",\n    ".join(lines)
    prefix = "static const" if static else "const"
    return f"{prefix} {ctype} {name}[{len(flat)}] = {{\n    {body}\n}};\n"


def c_comment(text: str) -> str:
    """A C block comment of ``text`` (``*/`` inside is defused)."""
    lines = text.replace("*/", "* /").splitlines() or [""]
    return "/*\n" + "".join(f" * {ln}".rstrip() + "\n" for ln in lines) + " */\n"


def c_identifier(text: str) -> str:
    """A C identifier made from ``text`` (for header guards and comments)."""
    out = _IDENT.sub("_", str(text)).upper()
    return ("_" + out) if out[:1].isdigit() else out
