"""Exception types and argument checks shared by the whole package.

One exception type, :class:`DesignError`, is raised for every bad design file and every bad
argument, so a script (and the CLI) can catch one thing. Its message names the field (a key
path such as ``vehicle.stations[3].stiffness`` or an argument name such as ``speed``), the
value received and what was expected.

Numerical trouble that is a *result* rather than a mistake (an unstable closed loop, an
integrator that gave up) is reported with :class:`NumericalError`, which carries where it
happened.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = [
    "AttitudeError",
    "LiftOffError",
    "DesignError",
    "NumericalError",
    "check_finite",
    "check_positive",
    "check_nonnegative",
    "check_array",
    "check_choice",
    "check_memory",
    "MEMORY_CAP_BYTES",
]

#: Largest memory (bytes) a request may need by its own estimate (2 GiB): beyond it the request
#: is refused with a :class:`DesignError` before anything is allocated (:func:`check_memory`).
MEMORY_CAP_BYTES = 2 * 1024**3


class DesignError(ValueError):
    """A design file or an argument is wrong.

    Parameters
    ----------
    field : str
        Key path in the design file (``vehicle.stations[2].x``) or the argument name.
    value : Any
        The offending value (shown with ``repr``, shortened).
    expected : str
        What was expected, in words (``"a positive number (N/m)"``).
    source : str, optional
        File the field came from, prefixed to the message.
    """

    def __init__(self, field: str, value: Any, expected: str, source: str | None = None):
        self.field = field
        self.value = value
        self.expected = expected
        self.source = source
        shown = _short_repr(value)
        where = f"{source}: " if source else ""
        super().__init__(f"{where}{field} = {shown}: expected {expected}")


class NumericalError(RuntimeError):
    """A computation failed numerically (integrator failure, unstable design, failed solve).

    Parameters
    ----------
    message : str
        What failed.
    time : float, optional
        Simulation time (s) at which it failed, when that applies.
    """

    def __init__(self, message: str, time: float | None = None):
        self.time = time
        if time is not None:
            message = f"{message} (at t = {time:.6g} s)"
        super().__init__(message)


class AttitudeError(NumericalError):
    """A simulated hull pitched or rolled beyond ±45°: its numbers would mislead.

    ``trajectory`` holds the run, for callers whose metric is defined even then (a shock
    peak over an obstacle is certainly above its limit).
    """

    def __init__(self, message: str, time: float | None = None, trajectory=None):
        super().__init__(message, time)
        self.trajectory = trajectory


class LiftOffError(NumericalError):
    """Every road wheel of a simulated vehicle left the ground for longer than allowed: the run
    is a jump, not a ride, and its ride numbers would mislead.

    ``airborne`` is the longest time (s) all wheels were off the ground together; ``trajectory``
    holds the run.
    """

    def __init__(
        self, message: str, time: float | None = None, airborne: float = 0.0, trajectory=None
    ):
        super().__init__(message, time)
        self.airborne = airborne
        self.trajectory = trajectory


def _short_repr(value: Any, limit: int = 60) -> str:
    try:
        text = repr(value)
    except ValueError:  # an integer beyond Python's digit limit for str()
        text = f"<an integer of about {int(value.bit_length() * 0.30103) + 1} digits>"
    if isinstance(value, np.ndarray) and value.size > 6:
        try:
            finite = value[np.isfinite(value)]
            rng = f", min={finite.min():.4g}, max={finite.max():.4g}" if finite.size else ""
            bad = value.size - finite.size
            text = f"array(shape={value.shape}{rng}" + (f", {bad} not finite)" if bad else ")")
        except TypeError:
            text = f"array(shape={value.shape}, dtype={value.dtype})"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _as_float(field: str, value: Any, expected: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise DesignError(field, value, expected)
    try:
        out = float(value)
    except OverflowError:  # an integer of hundreds of digits
        raise DesignError(field, value, expected) from None
    if not math.isfinite(out):
        raise DesignError(field, value, expected)
    return out


def check_finite(field: str, value: Any, unit: str = "") -> float:
    """Return ``value`` as a float, or raise :class:`DesignError` if it is not a finite number."""
    return _as_float(field, value, f"a finite number{_unit(unit)}")


def check_positive(field: str, value: Any, unit: str = "") -> float:
    """Return ``value`` as a float, or raise unless it is a finite number > 0."""
    out = _as_float(field, value, f"a finite number > 0{_unit(unit)}")
    if out <= 0.0:
        raise DesignError(field, value, f"a finite number > 0{_unit(unit)}")
    return out


def check_nonnegative(field: str, value: Any, unit: str = "") -> float:
    """Return ``value`` as a float, or raise unless it is a finite number >= 0."""
    out = _as_float(field, value, f"a finite number >= 0{_unit(unit)}")
    if out < 0.0:
        raise DesignError(field, value, f"a finite number >= 0{_unit(unit)}")
    return out


def check_array(
    field: str, value: Any, unit: str = "", positive: bool = False, ndim: int | None = None
) -> np.ndarray:
    """Return ``value`` as a float array; raise on NaN/inf, non-numbers, or (optionally) <= 0.

    Parameters
    ----------
    field : str
        Argument name for the message.
    value : array_like
        Scalar or array.
    unit : str
        Unit shown in the message.
    positive : bool
        Require every element > 0.
    ndim : int, optional
        Require this many dimensions.
    """
    what = "finite numbers" + (" > 0" if positive else "") + _unit(unit)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise DesignError(field, value, what) from None
    if ndim is not None and arr.ndim != ndim:
        raise DesignError(field, value, f"a {ndim}-D array of {what}")
    if arr.size and not np.all(np.isfinite(arr)):
        raise DesignError(field, value, what)
    if positive and arr.size and np.any(arr <= 0.0):
        raise DesignError(field, value, what)
    return arr


def check_choice(field: str, value: Any, choices) -> Any:
    """Return ``value`` if it is one of ``choices``, else raise :class:`DesignError`."""
    choices = tuple(choices)
    if value not in choices:
        raise DesignError(field, value, "one of " + ", ".join(repr(c) for c in choices))
    return value


def _unit(unit: str) -> str:
    return f" ({unit})" if unit else ""


def check_memory(field: str, value: Any, n_bytes: float, what: str) -> None:
    """Refuse a request whose estimated memory ``n_bytes`` exceeds :data:`MEMORY_CAP_BYTES`.

    Parameters
    ----------
    field : str
        The flag or design field the request comes from (named in the message).
    value : Any
        Its value.
    n_bytes : float
        The estimate (bytes).
    what : str
        How it was estimated (``"1e12 samples x 40 signals x 8 bytes"``), shown in the message.

    Raises
    ------
    DesignError
        When ``n_bytes > MEMORY_CAP_BYTES``.
    """
    if n_bytes > MEMORY_CAP_BYTES:
        raise DesignError(
            field,
            value,
            f"a request that fits in {MEMORY_CAP_BYTES / 1024**3:g} GiB of memory "
            f"({what} = {n_bytes / 1024**3:.3g} GiB)",
        )
