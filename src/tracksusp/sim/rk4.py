"""Fixed-step RK4 for the nonlinear plant over sampled road input, compiled in blocks.

One RK4 step of length ``h`` takes the road height and velocity at both ends of the step,
``(w_a, ẇ_a, w_b, ẇ_b)``, and evaluates the midpoint stages on their cubic Hermite interpolant
(:func:`tracksusp.road.hermite.hermite` at ``s = h/2``), so the integrator sees exactly the C¹
piecewise-cubic road through the samples (the same road the linear model's exact
discretisation sees, :mod:`tracksusp.sim.runners`).

A *block* is ``Function.mapaccum`` of the step over ``n`` steps, with the road samples as an
input matrix and the actuator input and parameters held: it runs ``n`` steps in one call of
compiled code (:mod:`tracksusp.sim.jit`). The output map evaluates the plant's named outputs at
many samples in one call. Both are cached per plant structure and block length.
"""

from __future__ import annotations

import hashlib
import threading
from pathlib import Path

import casadi as ca
import numpy as np

from tracksusp.road.hermite import hermite
from tracksusp.sim.jit import CompiledSet, compile_functions, jit_enabled
from tracksusp.sim.plant import NonlinearPlant

__all__ = ["BlockIntegrator", "block_integrator", "DEFAULT_BLOCK"]

#: Default number of RK4 steps per compiled block call.
DEFAULT_BLOCK = 2000

_LOCK = threading.Lock()
_CACHE: dict[tuple, CompiledSet] = {}


#: The source files whose code shapes the generated C, relative to the ``tracksusp`` package.
SOURCES = (
    "sim/plant.py",
    "sim/characteristics.py",
    "sim/rk4.py",
    "sim/jit.py",
    "geometry.py",
    "road/hermite.py",
)


def _sources_hash() -> str:
    """Hash of the modules whose code shapes the generated C (part of the cache key)."""
    package = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for f in SOURCES:
        h.update((package / f).read_bytes())
    return h.hexdigest()


_SOURCE_HASH = _sources_hash()


def _step_function(plant: NonlinearPlant) -> ca.Function:
    nx, nc, nu = plant.n_x, plant.n_corners, plant.n_u
    x = ca.SX.sym("x", nx)
    r = ca.SX.sym("r", 4 * nc)
    u = ca.SX.sym("u", nu)
    p = ca.SX.sym("p", plant.p.size)
    h = ca.SX.sym("h")
    wa, wda, wb, wdb = r[:nc], r[nc : 2 * nc], r[2 * nc : 3 * nc], r[3 * nc :]
    wm, wdm = hermite(wa, wda, wb, wdb, h, 0.5 * h)  # the road at the step's midpoint
    f = plant.rhs
    k1 = f(x, wa, wda, u, p)
    k2 = f(x + 0.5 * h * k1, wm, wdm, u, p)
    k3 = f(x + 0.5 * h * k2, wm, wdm, u, p)
    k4 = f(x + h * k3, wb, wdb, u, p)
    xn = x + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("rk4_step", [x, r, u, p, h], [xn])


def _compiled(plant: NonlinearPlant, n_step: int, n_out: int) -> CompiledSet:
    key = (plant.structure, int(plant.p.size), n_step, n_out, jit_enabled())
    with _LOCK:
        hit = _CACHE.get(key)
    if hit is not None:
        return hit
    names = [f"rk4_block_{n_step}", f"outputs_map_{n_out}", "outputs_one"]
    code_key = hashlib.sha256((repr(key) + _SOURCE_HASH).encode()).hexdigest()
    cs = compile_functions(
        lambda: _functions(plant, n_step, n_out), name="tracksusp_plant", key=code_key, names=names
    )
    with _LOCK:
        _CACHE[key] = cs
    return cs


def _functions(plant: NonlinearPlant, n_step: int, n_out: int) -> list[ca.Function]:
    step = _step_function(plant)
    nx, nc, nu, npar = plant.n_x, plant.n_corners, plant.n_u, plant.p.size
    acc = step.mapaccum("rk4_acc", n_step)
    x0 = ca.MX.sym("x0", nx)
    R = ca.MX.sym("R", 4 * nc, n_step)
    u = ca.MX.sym("u", nu)
    p = ca.MX.sym("p", npar)
    h = ca.MX.sym("h")
    X = acc(x0, R, ca.repmat(u, 1, n_step), ca.repmat(p, 1, n_step), ca.repmat(h, 1, n_step))
    block = ca.Function(f"rk4_block_{n_step}", [x0, R, u, p, h], [X])
    outs = plant.outputs.map(n_out)
    Xo = ca.MX.sym("X", nx, n_out)
    W = ca.MX.sym("W", nc, n_out)
    WD = ca.MX.sym("WD", nc, n_out)
    U = ca.MX.sym("U", nu, n_out)
    po = ca.MX.sym("p", npar)
    Y = outs(Xo, W, WD, U, ca.repmat(po, 1, n_out))
    omap = ca.Function(f"outputs_map_{n_out}", [Xo, W, WD, U, po], [Y])
    ins = plant.outputs.mx_in()
    one = ca.Function("outputs_one", ins, plant.outputs.call(ins))
    return [block, omap, one]


class BlockIntegrator:
    """Compiled RK4 blocks and output maps for one plant.

    Parameters
    ----------
    plant : NonlinearPlant
    n_step : int
        RK4 steps per block call.
    n_out : int
        Samples per output-map call.
    """

    def __init__(self, plant: NonlinearPlant, n_step: int = DEFAULT_BLOCK, n_out: int = 2000):
        self.plant = plant
        self.n_step = int(n_step)
        self.n_out = int(n_out)
        self._cs = _compiled(plant, self.n_step, self.n_out)
        self._block = self._cs[f"rk4_block_{self.n_step}"]
        self._omap = self._cs[f"outputs_map_{self.n_out}"]
        self._one = self._cs["outputs_one"]
        self._one_buf = None

    @property
    def compiled(self) -> bool:
        """True when running compiled C code (False: CasADi VM fallback)."""
        return self._cs.compiled

    @property
    def compile_time(self) -> float:
        """Seconds spent compiling in this process for this structure (0 if cached)."""
        return self._cs.compile_time

    @property
    def fallback_reason(self) -> str:
        return self._cs.reason

    def run(self, x0: np.ndarray, R: np.ndarray, u: np.ndarray, h: float) -> np.ndarray:
        """Integrate ``R.shape[1]`` steps from ``x0`` with the actuator input ``u`` held.

        Parameters
        ----------
        x0 : ndarray, shape (n_x,)
        R : ndarray, shape (4·n_corners, n)
            Road samples per step ``[w_a; ẇ_a; w_b; ẇ_b]`` (m, m/s); Fortran order avoids a
            copy.
        u : ndarray, shape (n_u,)
        h : float
            Step (s).

        Returns
        -------
        ndarray, shape (n_x, n), Fortran order
            State after each step.
        """
        R = np.asfortranarray(R, dtype=float)
        n = R.shape[1]
        B = self.n_step
        out = np.empty((self.plant.n_x, n), order="F")
        x = np.array(x0, dtype=float)
        uu = np.ascontiguousarray(u, dtype=float)
        hh = np.array([float(h)])
        buf, ev = self._block.buffer()
        buf.set_arg(2, _mv(uu))
        buf.set_arg(3, _mv(self.plant.p))
        buf.set_arg(4, _mv(hh))
        for a in range(0, n, B):
            b = min(a + B, n)
            if b - a == B:
                chunk, res = R[:, a:b], out[:, a:b]
            else:
                chunk = np.asfortranarray(
                    np.concatenate([R[:, a:b], np.repeat(R[:, b - 1 : b], B - (b - a), 1)], 1)
                )
                res = np.empty((self.plant.n_x, B), order="F")
            buf.set_arg(0, _mv(x))
            buf.set_arg(1, _mv(chunk))
            buf.set_res(0, _mv(res))
            ev()
            if b - a != B:
                out[:, a:b] = res[:, : b - a]
            x = np.array(out[:, b - 1])
        return out

    def outputs(self, X: np.ndarray, W: np.ndarray, WD: np.ndarray, U: np.ndarray) -> np.ndarray:
        """Named outputs at many samples.

        Parameters
        ----------
        X : ndarray, shape (n_x, n)
        W, WD : ndarray, shape (n_corners, n)
        U : ndarray, shape (n_u, n)

        Returns
        -------
        ndarray, shape (n_outputs, n), Fortran order
        """
        mats = [np.asfortranarray(M, dtype=float) for M in (X, W, WD, U)]
        n = mats[0].shape[1]
        Bo = self.n_out
        Y = np.empty((len(self.plant.output_names), n), order="F")
        buf, ev = self._omap.buffer()
        buf.set_arg(4, _mv(self.plant.p))
        for a in range(0, n, Bo):
            b = min(a + Bo, n)
            full = b - a == Bo
            args = [
                M[:, a:b]
                if full
                else np.asfortranarray(
                    np.concatenate([M[:, a:b], np.repeat(M[:, b - 1 : b], Bo - (b - a), 1)], 1)
                )
                for M in mats
            ]
            res = Y[:, a:b] if full else np.empty((Y.shape[0], Bo), order="F")
            for i, M in enumerate(args):
                if M.size:
                    buf.set_arg(i, _mv(M))
            buf.set_res(0, _mv(res))
            ev()
            if not full:
                Y[:, a:b] = res[:, : b - a]
        return Y

    def output_one(self, x, w, wd, u) -> np.ndarray:
        """Named outputs at one sample, shape (n_outputs,)."""
        if self._one_buf is None:
            self._one_buf = self._one.buffer()
        buf, ev = self._one_buf
        args = [np.ascontiguousarray(a, dtype=float) for a in (x, w, wd, u)]
        out = np.empty(len(self.plant.output_names))
        for i, a in enumerate(args):
            if a.size:
                buf.set_arg(i, _mv(a))
        buf.set_arg(4, _mv(self.plant.p))
        buf.set_res(0, _mv(out))
        ev()
        return out


def _mv(a: np.ndarray) -> memoryview:
    """A 1-D memoryview of a contiguous (Fortran or C for vectors) float array, no copy."""
    flat = a.ravel(order="K")
    if not np.shares_memory(flat, a) and a.size:
        raise ValueError("array is not contiguous")
    return memoryview(flat)


def block_integrator(plant: NonlinearPlant, n_step: int = DEFAULT_BLOCK) -> BlockIntegrator:
    """A :class:`BlockIntegrator` for ``plant`` (compiled code shared by equal structures)."""
    return BlockIntegrator(plant, n_step)
