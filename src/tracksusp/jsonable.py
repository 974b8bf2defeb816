"""Plain JSON from the library's results: numpy scalars and arrays, nested containers.

Used by the report's ``metrics.json`` and by the CLI's ``--json`` output.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["to_jsonable"]


def to_jsonable(obj: Any) -> Any:
    """Convert numpy scalars/arrays and nested containers to JSON-serialisable Python.

    Dictionary keys become strings, tuples become lists, arrays nested lists; a non-finite float
    (NaN, ±inf) becomes ``None`` (JSON ``null``). Anything else is returned unchanged.
    """
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    return obj
