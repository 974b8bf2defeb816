"""Controllers exported as dependency-free C99 (``controller.h`` / ``controller.c``).

Above :mod:`tracksusp.active` (it reads the controllers' gains and QP data) and below the CLI
(``tracksusp export-controller``).

=========================================  ===================================================
module                                     contents
=========================================  ===================================================
:mod:`~tracksusp.export.emit`              C literals that round-trip (``%.17g``), arrays
:mod:`~tracksusp.export.api`               the fixed-size C interface, status codes, header
:mod:`~tracksusp.export.c_lqr`             LQR with preview: gains
:mod:`~tracksusp.export.c_mpc`             MPC: precomputed QP data, dual active-set solver
:mod:`~tracksusp.export.ctypes_wrapper`    compile with the system ``cc``, call through ctypes
=========================================  ===================================================
"""

from __future__ import annotations

from pathlib import Path

from tracksusp.active.lqr import LQR
from tracksusp.active.mpc import MPC
from tracksusp.errors import DesignError
from tracksusp.export.api import STATUS, Interface
from tracksusp.export.c_lqr import lqr_sources
from tracksusp.export.c_mpc import mpc_sources
from tracksusp.fileio import atomic_directory

__all__ = ["STATUS", "Interface", "controller_sources", "write_controller"]

#: Files an export writes.
FILES = ("controller.h", "controller.c")


def controller_sources(controller, speed: float) -> tuple[str, str, Interface]:
    """``(controller.h, controller.c, interface)`` of an LQR or MPC at ``speed`` (m/s)."""
    if isinstance(controller, MPC):
        return mpc_sources(controller, speed)
    if isinstance(controller, LQR):
        return lqr_sources(controller, speed)
    raise DesignError("controller", type(controller).__name__, "an LQR or an MPC to export")


def write_controller(controller, speed: float, folder, *, force: bool = False) -> Interface:
    """Write ``controller.h`` and ``controller.c`` into ``folder`` (atomically, see
    :func:`tracksusp.fileio.atomic_directory`: an existing folder is replaced only if it is a
    previous tracksusp output, or with ``force``).

    Returns
    -------
    Interface
    """
    header, source, itf = controller_sources(controller, speed)
    with atomic_directory(Path(folder), force=force) as tmp:
        (tmp / "controller.h").write_text(header, encoding="utf-8")
        (tmp / "controller.c").write_text(source, encoding="utf-8")
    return itf
