"""Helpers shared by the CLI subcommands: the DESIGN argument, the one list/range syntax
(:func:`parse_values`), memory estimates (:func:`check_memory`), the one ``--json`` shape
(:func:`json_document`) and removed flags (:func:`add_removed_flag`)."""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from typing import Any

import numpy as np

from tracksusp.design import Design, as_design
from tracksusp.errors import MEMORY_CAP_BYTES, DesignError, check_memory
from tracksusp.jsonable import to_jsonable
from tracksusp.ride.units import METRIC_UNITS
from tracksusp.vehicle import Vehicle

__all__ = [
    "figure_file",
    "FIGURE_SUFFIXES",
    "add_design_argument",
    "load_vehicle",
    "load_design_arg",
    "parse_range",
    "parse_values",
    "parse_one",
    "VALUES_HELP",
    "MAX_VALUES",
    "MEMORY_CAP_BYTES",
    "check_memory",
    "check_run_memory",
    "print_json",
    "json_document",
    "unit_key",
    "add_removed_flag",
    "add_command",
]


#: Figure formats the CLI writes (matplotlib's, by file suffix).
FIGURE_SUFFIXES = (".png", ".svg", ".pdf", ".jpg", ".jpeg", ".eps", ".ps", ".tif", ".tiff",
                   ".webp", ".svgz", ".pgf", ".gif", ".avif")  # fmt: skip


def figure_file(text: str) -> str:
    """argparse ``type=`` of a figure path: refused at parse time (before any computation)
    unless its suffix names a format matplotlib writes."""
    suffix = ("." + text.rsplit(".", 1)[-1].lower()) if "." in text.rsplit("/", 1)[-1] else ""
    if suffix not in FIGURE_SUFFIXES:
        raise argparse.ArgumentTypeError(
            f"{text!r}: a figure file name ending in " + ", ".join(FIGURE_SUFFIXES[:4]) + " ..."
        )
    return text


def add_command(sub, name: str, help_: str, examples: str, func) -> argparse.ArgumentParser:
    """Register a subcommand with a help text whose epilog shows ``examples``."""
    p = sub.add_parser(
        name,
        help=help_,
        description=help_,
        epilog="examples:\n" + examples,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.set_defaults(func=func)
    return p


def add_design_argument(parser: argparse.ArgumentParser) -> None:
    """Add the optional positional DESIGN (a TOML path or bundled name; default the M113)."""
    parser.add_argument(
        "design",
        nargs="?",
        default=None,
        metavar="DESIGN",
        help="design file (TOML) or bundled design name; default: bundled M113",
    )


def load_design_arg(args) -> Design:
    """The design named by ``args.design`` (the bundled M113 when omitted)."""
    return as_design(args.design)


def load_vehicle(args) -> Vehicle:
    """The vehicle of the design named by ``args.design`` (the bundled M113 when omitted)."""
    return load_design_arg(args).vehicle


#: Most values one list or range (``--speed-kmh``, ``--wavelength``, ``--param``) may hold.
MAX_VALUES = 100_000

VALUES_FORMS = "a number, a list 'a,b,c' or a range 'start:stop[:count]' (stop > start)"

#: The one list/range grammar, for help texts.
VALUES_HELP = (
    "values: 'a', 'a,b,c', 'start:stop' (integers start..stop if both are integers, else 20 "
    f"points) or 'start:stop:count' (count points, ends included); stop > start; at most "
    f"{MAX_VALUES:,} values"
)


def parse_values(
    text: str, flag: str, positive: bool = True, max_count: int = MAX_VALUES
) -> np.ndarray:
    """Parse the one list/range syntax of the CLI into a float array.

    ``"a"``, ``"a,b,c"``, ``"start:stop"`` (integers start..stop step 1 when both are
    integers, else 20 points) or ``"start:stop:count"`` (``count`` >= 2 points, linspace).

    Raises
    ------
    DesignError
        Naming ``flag``: malformed text, a range whose stop is not above its start, a
        non-integer or too small count, non-finite values, values <= 0 (``positive``), or more
        than ``max_count`` values (checked from the count, before anything is allocated).
    """
    if not isinstance(text, str) or not text.strip():
        raise DesignError(flag, text, VALUES_FORMS)
    text = text.strip()
    try:
        if ":" in text:
            parts = [float(p) for p in text.split(":")]
            if len(parts) not in (2, 3):
                raise ValueError
            a, b = parts[0], parts[1]
            if not (math.isfinite(a) and math.isfinite(b)):
                raise DesignError(flag, text, "finite values (" + VALUES_FORMS + ")")
            if not b > a:
                raise DesignError(
                    flag, text, f"a range start:stop with stop > start (got {a:g} -> {b:g})"
                )
            if len(parts) == 2:
                n = math.floor(b - a) + 1 if a.is_integer() and b.is_integer() else 20
            else:
                c = parts[2]
                if not (math.isfinite(c) and c.is_integer() and c >= 2):
                    raise DesignError(flag, text, "a whole count >= 2 in start:stop:count")
                n = int(c)
            _check_count(flag, text, n, max_count)
            values = np.linspace(a, b, n)
        else:
            items = text.split(",")
            _check_count(flag, text, len(items), max_count)
            values = np.array([float(p) for p in items])
    except DesignError:
        raise
    except ValueError:
        raise DesignError(flag, text, VALUES_FORMS) from None
    if not np.all(np.isfinite(values)) or (positive and np.any(values <= 0)):
        raise DesignError(flag, text, "finite" + (" positive" if positive else "") + " values")
    return values


def parse_range(text: str, name: str, positive: bool = True) -> np.ndarray:
    """Former name of :func:`parse_values` (same grammar)."""
    return parse_values(text, name, positive)


def parse_one(text: str, flag: str, positive: bool = True) -> float:
    """One value of the list/range syntax (a command that takes a single value)."""
    values = parse_values(text, flag, positive)
    if values.size != 1:
        raise DesignError(flag, text, "one value (this command runs at one speed)")
    return float(values[0])


def _check_count(flag: str, text: str, n: int, max_count: int) -> None:
    if n > max_count:
        raise DesignError(
            flag, text, f"at most {max_count:,} values (this asks for {n:,}; {VALUES_FORMS})"
        )


def run_signals(vehicle) -> int:
    """Upper estimate of the signals (states and outputs) one run of ``vehicle`` records:
    hull and crew signals plus, per station and side, a state pair and ~12 outputs."""
    return 24 + 4 * len(vehicle.crew) + 2 * 14 * vehicle.n_stations


def check_run_memory(flag: str, duration: float, dt: float, vehicle) -> None:
    """Refuse a simulation of ``duration`` s at output step ``dt`` s whose recorded signals
    (samples x :func:`run_signals` x 8 bytes) would not fit in :data:`MEMORY_CAP_BYTES`."""
    samples = duration / dt + 1
    n = run_signals(vehicle)
    check_memory(
        flag, duration, samples * n * 8.0, f"{samples:.3g} samples x {n} signals x 8 bytes"
    )


def print_json(obj: Any) -> None:
    """Print ``obj`` as indented JSON on stdout (:func:`tracksusp.jsonable.to_jsonable` first)."""
    json.dump(to_jsonable(obj), sys.stdout, indent=2)
    sys.stdout.write("\n")


# ---------------------------------------------------------------------------------------------
# the one --json shape: {"command", "design", ..., "rows": [...]}, units in key names
# ---------------------------------------------------------------------------------------------
#: Key endings that already name a unit (or say the value has none).
_HAS_UNIT = re.compile(
    r"_(kmh|hz|m|mm|in|deg|s|w|g|n|kg|rad|m_s|m_s2|rad_s|rad_s2|m3|per_s|ns_per_m|pct|"
    r"fraction|reduction|count|ratio|gain|factor|factor_rms|use|label|name|status|unit)$"
)

#: Units of the stems not in :data:`tracksusp.ride.METRIC_UNITS` (the comparison's columns,
#: the ride-speed rows).
_EXTRA_UNITS = {
    "speed": "m/s",
    "force": "N",
    "power": "W",
    "driver_acc": "m/s²",
    "roughness": "m",
    "gd_n0": "m³",
}

_UNIT_TOKENS = {
    "rad": "rad", "rad/s": "rad_s", "rad/s²": "rad_s2", "m": "m", "m/s": "m_s", "m/s²": "m_s2",
    "m/s^1.75": "m_s1_75", "W": "w", "N": "n", "s": "s", "m³": "m3",
}  # fmt: skip


def unit_key(name: str) -> str:
    """``name`` with its SI unit appended (``pitch_rms`` -> ``pitch_rms_rad``,
    ``defl_rms[3]`` -> ``defl_rms_m[3]``, ``speed`` -> ``speed_m_s``); unchanged when it
    already ends in a unit, is dimensionless, or has no known unit."""
    base, bracket, rest = name.partition("[")
    if _HAS_UNIT.search(base):
        return name
    units = {**METRIC_UNITS, **_EXTRA_UNITS}
    stem = max((s for s in units if base == s or base.startswith(s + "_")), key=len, default=None)
    token = _UNIT_TOKENS.get(units[stem]) if stem else None
    if token is None:
        return name
    return f"{base}_{token}{bracket}{rest}"


def unit_keys(record: dict) -> dict:
    """A row with :func:`unit_key` applied to the keys of its numbers (values unchanged; a
    nested table such as a chart row's ``"pitch"`` bands keeps its key)."""
    return {
        (unit_key(str(k)) if v is None or isinstance(v, int | float | np.number) else k): v
        for k, v in record.items()
    }


def json_document(command: str, design: str | None, rows, **extra) -> dict:
    """The one ``--json`` shape of every command.

    ``{"command": ..., "design": ..., <extra keys>, "rows": [...]}``: ``rows`` is the table the
    command prints, one object per row, units in key names (:func:`unit_key`); ``extra`` keys
    are the command's other results, already named with units.
    """
    records = rows.to_dict("records") if hasattr(rows, "to_dict") else list(rows)
    return {
        "command": command,
        "design": design,
        **extra,
        "rows": [unit_keys(r) for r in records],
    }


def add_removed_flag(parser: argparse.ArgumentParser, old: str, new: str) -> None:
    """Make a flag that is gone fail with one line pointing to its replacement ``new``."""

    class _Removed(argparse.Action):
        def __call__(self, parser, namespace, values, option_string=None):
            parser.error(f"{option_string} is gone: use {new}")

    parser.add_argument(old, nargs="?", action=_Removed, help=argparse.SUPPRESS)
