"""Compile an exported controller with the system C compiler and call it through ctypes.

For tests and benchmarks (and for trying an export on the desk before it goes onto a board)::

    lib = compile_shared("out/mpc")                   # cc -std=c99 -O2 ... -shared -fPIC
    ctl = CController(lib)
    force, status = ctl.step(x, preview)

The wrapper adds nothing to the C: one ``ctrl_t`` buffer of ``ctrl_sizeof()`` bytes, and
``ctrl_init`` / ``ctrl_step`` called with pointers to float64 arrays.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from tracksusp.controller import Measurement
from tracksusp.errors import DesignError, NumericalError

__all__ = ["C_FLAGS", "find_cc", "compile_shared", "CController", "replay_measurement"]

#: Flags the exported C must compile cleanly with.
C_FLAGS = ("-std=c99", "-O2", "-Wall", "-Werror", "-pedantic", "-shared", "-fPIC")

_DOUBLE_P = ctypes.POINTER(ctypes.c_double)

_FIELDS = [
    ("steps", ctypes.c_long),
    ("saturated", ctypes.c_long),
    ("limit_hits", ctypes.c_long),
    ("status", ctypes.c_int),
    ("iterations", ctypes.c_int),
    ("n_active", ctypes.c_int),
    ("n_general", ctypes.c_int),
    ("max_iter", ctypes.c_int),
]


class _Head(ctypes.Structure):
    """The leading fields every ``ctrl_t`` has (controller.h)."""

    _fields_ = _FIELDS


def find_cc() -> str | None:
    """The system C compiler (``$CC``, else ``cc``, ``gcc``, ``clang``), or None."""
    for name in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def compile_shared(
    folder, sources=("controller.c",), output: str | None = None, cc=None, flags=C_FLAGS
) -> Path:
    """Compile ``sources`` in ``folder`` into a shared library there; return its path.

    The default library name carries a hash of the sources (``libcontroller-<hash>.so``): a
    process loads a given path only once (``dlopen``), so a re-export under the same name
    would otherwise keep running the old code.

    Raises
    ------
    DesignError
        No C compiler found.
    NumericalError
        The compiler failed (its message is included).
    """
    folder = Path(folder)
    cc = cc or find_cc()
    if cc is None:
        raise DesignError("cc", None, "a C compiler on PATH (cc, gcc or clang) or $CC")
    if output is None:
        digest = hashlib.sha1()
        for s in sources:
            digest.update((folder / s).read_bytes())
        digest.update((folder / "controller.h").read_bytes())
        output = f"libcontroller-{digest.hexdigest()[:12]}.so"
    out = folder / output
    cmd = [cc, *flags, "-o", str(out), *[str(folder / s) for s in sources]]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise NumericalError(f"{' '.join(cmd)} failed:\n{proc.stderr[-4000:]}")
    return out


def _ptr(a: np.ndarray):
    return a.ctypes.data_as(_DOUBLE_P)


class CController:
    """An exported controller loaded from its shared library.

    Parameters
    ----------
    library : path
        The compiled ``controller.c`` (:func:`compile_shared`).

    Attributes
    ----------
    n_x, n_u, n_xi : int
        Sizes (``CTRL_NX``, ``CTRL_NU``, ``CTRL_NXI``, from ``ctrl_dims``).
    preview_x, preview_track, stations : ndarray
        The exported ``ctrl_preview_x``, ``ctrl_preview_track``, ``ctrl_stations``.
    """

    def __init__(self, library):
        self.lib = ctypes.CDLL(str(Path(library).resolve()))
        dims = (ctypes.c_int * 3).in_dll(self.lib, "ctrl_dims")
        self.n_x, self.n_u, self.n_xi = int(dims[0]), int(dims[1]), int(dims[2])
        self.lib.ctrl_sizeof.restype = ctypes.c_int
        self.lib.ctrl_init.argtypes = [ctypes.c_void_p]
        self.lib.ctrl_init.restype = ctypes.c_int
        self.lib.ctrl_step.argtypes = [ctypes.c_void_p, _DOUBLE_P, _DOUBLE_P, _DOUBLE_P]
        self.lib.ctrl_step.restype = ctypes.c_int
        self._buf = ctypes.create_string_buffer(self.lib.ctrl_sizeof())
        self._head = _Head.from_buffer(self._buf)
        self._force = np.zeros(self.n_u)
        self.preview_x = np.ctypeslib.as_array(
            (ctypes.c_double * self.n_xi).in_dll(self.lib, "ctrl_preview_x")
        ).copy()
        self.preview_track = np.ctypeslib.as_array(
            (ctypes.c_int * self.n_xi).in_dll(self.lib, "ctrl_preview_track")
        ).copy()
        self.stations = np.ctypeslib.as_array(
            (ctypes.c_int * self.n_u).in_dll(self.lib, "ctrl_stations")
        ).copy()
        self.init()

    @property
    def address(self) -> int:
        """Address of the ``ctrl_t`` (for C harnesses that take a ``ctrl_t *``)."""
        return ctypes.addressof(self._buf)

    def init(self) -> int:
        """``ctrl_init``: forget the warm start and the counters."""
        return int(self.lib.ctrl_init(self._buf))

    def step(self, x, preview) -> tuple[np.ndarray, int]:
        """``ctrl_step``: the force command (N, shape (n_u,)) and the status code."""
        x = np.ascontiguousarray(x, dtype=float)
        preview = np.ascontiguousarray(preview, dtype=float)
        if x.shape != (self.n_x,) or preview.shape != (self.n_xi,):
            raise DesignError(
                "x/preview", (x.shape, preview.shape), f"shapes ({self.n_x},), ({self.n_xi},)"
            )
        status = self.lib.ctrl_step(self._buf, _ptr(x), _ptr(preview), _ptr(self._force))
        return self._force.copy(), int(status)

    @property
    def max_iter(self) -> int:
        return int(self._head.max_iter)

    @max_iter.setter
    def max_iter(self, value: int) -> None:
        self._head.max_iter = int(value)

    def stats(self) -> dict:
        """The counters of ``ctrl_t``."""
        return {name: int(getattr(self._head, name)) for name, _ in _FIELDS}


def replay_measurement(
    model, X: np.ndarray, k: int, xcg: float, height, speed: float
) -> Measurement:
    """What the Python controller sees at step ``k`` of a closed loop on its own sampled design
    model (the loop the export is checked and timed in): the hull states and delivered forces of
    ``X``, the road under the corners and a preview of the road ahead.

    Parameters
    ----------
    model : tracksusp.active.model.DesignModel
        The controller's design model (``corner_x``, ``n_hull``, ``n_w``, ``dt``).
    X : ndarray, shape (model.n_x,)
        Design state at step ``k``.
    k : int
        Step number (time ``k·dt``).
    xcg : float
        Distance travelled by the centre of gravity (m).
    height : callable
        Road height (m) at distances (m), vectorised.
    speed : float
        Speed (m/s).
    """
    zeros = np.zeros(model.n_w)

    def preview(tau):
        tau = np.asarray(tau, dtype=float)
        w = height(xcg + speed * tau[:, None] + model.corner_x[None, :])
        return w, np.zeros_like(w)

    w0 = height(xcg + model.corner_x)
    return Measurement(
        k * model.dt, X[: model.n_hull].copy(), w0, zeros, zeros, zeros, np.zeros(2),
        X[model.n_hull :].copy(), preview, speed,
    )  # fmt: skip
