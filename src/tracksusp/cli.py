"""The ``tracksusp`` command line: a thin layer over the Python API.

Each subcommand lives in :mod:`tracksusp.commands` as a module with ``register(subparsers)``;
add new ones to :data:`COMMANDS`. Errors in input (:class:`~tracksusp.errors.DesignError`) print
one line and exit with code 2; numerical trouble (:class:`~tracksusp.errors.NumericalError`)
prints one line and exits with code 3. No traceback reaches the user.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from tracksusp import __version__
from tracksusp.errors import DesignError, NumericalError

#: Subcommand modules under ``tracksusp.commands``, in help order.
COMMANDS = [
    "info",
    "response",
    "chart",
    "simulate",
    "sweep",
    "ride_speed",
    "nrmm",
    "compare",
    "robustness",
    "report",
    "export_controller",
]

EPILOG = """examples:
  tracksusp info                          natural frequencies of the bundled M113
  tracksusp info designs/m113_soft.toml --json
  tracksusp report                        the full design report in reports/m113/

one grammar in every command:
  roads     --road iso:C[,seed=N] | sine:h=H,a=A[,phase=DEG] | bump:h=H | crg:PATH | csv:PATH
            | flat | a road of the design (see 'tracksusp simulate --help')
  values    --speed-kmh, --wavelength, --param: 'a', 'a,b,c' or 'start:stop[:count]'
  --json    one object: {"command", "design", ..., "rows": [...]}, units in key names
  options are never abbreviated (--speed is not --speed-kmh)
"""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line and exit code 2, and which takes no
    abbreviations (``--speed 20`` is an error, not ``--speed-kmh 20``)."""

    def __init__(self, *args, **kwargs):
        kwargs["allow_abbrev"] = False
        super().__init__(*args, **kwargs)

    def error(self, message):  # noqa: D102 (argparse API)
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser (every available subcommand registered)."""
    parser = _Parser(
        prog="tracksusp",
        description="Suspension dynamics and control design for tracked vehicles (M113 reference).",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"tracksusp {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"tracksusp.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"tracksusp.commands.{name}":
                continue  # not built yet
            raise
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``tracksusp`` console script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "command", None):
        parser.print_help()
        return 0
    try:
        return int(args.func(args) or 0)
    except DesignError as exc:
        sys.stderr.write(f"tracksusp {args.command}: error: {exc}\n")
        return 2
    except NumericalError as exc:
        sys.stderr.write(f"tracksusp {args.command}: numerical failure: {exc}\n")
        return 3
    except KeyboardInterrupt:
        sys.stderr.write(f"tracksusp {args.command}: interrupted\n")
        return 130
    except BrokenPipeError:
        # the reader went away (``tracksusp info --json | head -1``): stop quietly, as cat does
        try:
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - stdout must stay open to exit
        except OSError:
            pass
        return 0
    except OSError as exc:
        sys.stderr.write(f"tracksusp {args.command}: error: {exc}\n")
        return 2


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
