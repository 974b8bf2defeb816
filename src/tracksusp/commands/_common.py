"""Helpers shared by the CLI subcommands: the DESIGN argument, ranges, JSON output."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

import numpy as np

from tracksusp.design import Design, as_design
from tracksusp.errors import DesignError
from tracksusp.jsonable import to_jsonable
from tracksusp.vehicle import Vehicle

__all__ = [
    "figure_file",
    "FIGURE_SUFFIXES",
    "add_design_argument",
    "load_vehicle",
    "load_design_arg",
    "parse_range",
    "print_json",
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


def parse_range(text: str, name: str, positive: bool = True) -> np.ndarray:
    """Parse ``"a"``, ``"a,b,c"``, ``"a:b"`` (integers a..b step 1 if both integral, else 20
    points) or ``"a:b:n"`` (n points, linspace) into a float array."""
    try:
        if ":" in text:
            parts = [float(p) for p in text.split(":")]
            if len(parts) == 2:
                a, b = parts
                n = int(b - a) + 1 if float(a).is_integer() and float(b).is_integer() else 20
            elif len(parts) == 3:
                a, b, n = parts[0], parts[1], int(parts[2])
                if n != parts[2] or n < 1:
                    raise ValueError
            else:
                raise ValueError
            values = np.linspace(a, b, max(int(n), 1))
        else:
            values = np.array([float(p) for p in text.split(",")])
    except ValueError:
        raise DesignError(
            name, text, "a number, a list 'a,b,c' or a range 'start:stop[:count]'"
        ) from None
    if not np.all(np.isfinite(values)) or (positive and np.any(values <= 0)):
        raise DesignError(name, text, "finite" + (" positive" if positive else "") + " values")
    return values


def print_json(obj: Any) -> None:
    """Print ``obj`` as indented JSON on stdout (:func:`tracksusp.jsonable.to_jsonable` first)."""
    json.dump(to_jsonable(obj), sys.stdout, indent=2)
    sys.stdout.write("\n")
