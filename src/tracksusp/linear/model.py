"""One linear model per vehicle and model options, built once and shared.

:func:`linear_model` returns the cached :class:`LinearModel` of a vehicle for a choice of
degrees of freedom, wheel model and actuated stations. It holds everything the linear
analyses need and computes each piece once, on first use: the second-order matrices
(:func:`tracksusp.linear.hull.hull_matrices`), the named ``control.StateSpace`` built from
them (:func:`tracksusp.linear.hull.hull_state_space`, the system of ``hull_model``), its input
split (road height, road velocity, actuator force), the eigen-decomposition of the state
matrix and the static equilibrium under gravity. Every frequency-domain function (modes,
phasors, transmissibility, speed bands, maps, the spectral ride route) takes or builds a
:class:`LinearModel`, so one chart makes one eigen-decomposition (:data:`EIGEN_DECOMPOSITIONS`
counts them; tests/test_linear_model.py checks it).

Vehicles are frozen dataclasses, hashable by value, so the cache key is
the vehicle itself: a changed vehicle is a new model.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import control
import numpy as np

from tracksusp.errors import DesignError
from tracksusp.geometry import DOF_SETS, HullGeometry
from tracksusp.linear.hull import (
    HullMatrices,
    actuated_stations,
    hull_matrices,
    hull_state_space,
)
from tracksusp.vehicle import GRAVITY, Vehicle

__all__ = [
    "LinearModel",
    "Eigen",
    "StaticEquilibrium",
    "linear_model",
    "EIGEN_DECOMPOSITIONS",
    "eigen_decompositions",
]

#: Number of eigen-decompositions of a state matrix made so far (for tests and profiling).
EIGEN_DECOMPOSITIONS = [0]


def eigen_decompositions() -> int:
    """How many state-matrix eigen-decompositions :class:`LinearModel` has made so far."""
    return EIGEN_DECOMPOSITIONS[0]


@dataclass(frozen=True)
class Eigen:
    """Eigen-decomposition ``A = V·diag(λ)·V⁻¹`` of a state matrix.

    Attributes
    ----------
    values : ndarray of complex, shape (n,)
        Eigenvalues λ (rad/s).
    vectors : ndarray of complex, shape (n, n)
        Right eigenvectors as columns (V).
    inverse : ndarray of complex, shape (n, n)
        V⁻¹ (NaN-filled when V is singular).
    condition : float
        2-norm condition number of V (∞ when singular); above ~1e8 the modal form is
        unreliable and callers fall back to linear solves.
    """

    values: np.ndarray
    vectors: np.ndarray
    inverse: np.ndarray
    condition: float


@dataclass(frozen=True)
class StaticEquilibrium:
    """Static equilibrium of the linear model under gravity (rigid or unsprung wheels).

    Attributes
    ----------
    q : ndarray, shape (n_p,)
        Generalised coordinates at rest, from the unloaded springs (m, rad).
    compression : ndarray, shape (n_corners,)
        Spring compression of each corner at rest (m, > 0 under load).
    force : ndarray, shape (n_corners,)
        Spring force per side at each corner (N).
    contact_force : ndarray, shape (n_corners,)
        Ground load per side at each corner (N): the spring force, plus the wheel weight for
        unsprung wheels.
    """

    q: np.ndarray
    compression: np.ndarray
    force: np.ndarray
    contact_force: np.ndarray


@dataclass(frozen=True, eq=False)
class LinearModel:
    """The linear hull model of one vehicle with one set of options; build with
    :func:`linear_model`.

    Attributes
    ----------
    vehicle : Vehicle
    dofs : tuple of str
    wheels : str
    actuators : tuple of int
        1-based actuated stations (empty: no force inputs).
    """

    vehicle: Vehicle
    dofs: tuple[str, ...]
    wheels: str
    actuators: tuple[int, ...]
    _cache: dict = field(default_factory=dict, repr=False)

    def _once(self, key, build):
        if key not in self._cache:
            self._cache[key] = build()
        return self._cache[key]

    def memo(self, key, build):
        """``build()`` once per ``key`` for this model, then the stored result.

        For results derived from the model alone (the modal form of a phasor, the modes), so
        that analyses sharing a model share them. ``key`` must be hashable and should start
        with the name of the module using it.
        """
        return self._once(("memo", key), build)

    # -- structure -----------------------------------------------------------------------
    @property
    def matrices(self) -> HullMatrices:
        """Second-order matrices ``M, D, K, Bw, Bwd, Bu, Sp, Sw`` and the station geometry."""
        return self._once(
            "matrices",
            lambda: hull_matrices(self.vehicle, self.dofs, self.wheels, self.actuators or False),
        )

    @property
    def geometry(self) -> HullGeometry:
        """The station geometry (:func:`tracksusp.geometry.hull_geometry`)."""
        return self.matrices.geometry

    @property
    def rigid(self) -> bool:
        """True for rigid wheels (the wheels follow the road)."""
        return self.wheels == "rigid"

    @property
    def system(self) -> control.StateSpace:
        """The named ``control.StateSpace`` of :func:`tracksusp.lti.hull_model`, built from
        :attr:`matrices`."""
        return self._once("system", lambda: hull_state_space(self.vehicle, self.matrices))

    @property
    def A(self) -> np.ndarray:
        """State matrix, shape (n_x, n_x)."""
        return self._once("A", lambda: np.asarray(self.system.A, dtype=float))

    @property
    def input_split(self) -> dict[str, np.ndarray]:
        """State-space input and feedthrough columns by kind.

        Returns
        -------
        dict
            ``Bw``, ``Bwd``, ``Bu`` (shapes (n_x, n_corners), (n_x, n_corners), (n_x, n_u)) and
            ``Dw``, ``Dwd``, ``Du`` (rows of every output), selected by input name. For
            unsprung wheels ``Bwd``/``Dwd`` carry the contact damping (zero without it).
        """

        def build():
            sys = self.system
            B = np.asarray(sys.B, dtype=float)
            D = np.asarray(sys.D, dtype=float)
            labels = list(sys.input_labels)
            geo = self.geometry
            cols = {
                "w": [labels.index(f"w{s}") for s in geo.suffix],
                "wd": [labels.index(f"wdot{s}") for s in geo.suffix],
                "u": [labels.index(f"u{geo.suffix[c]}") for c in self.matrices.actuated],
            }
            return {
                "Bw": B[:, cols["w"]],
                "Bwd": B[:, cols["wd"]],
                "Bu": B[:, cols["u"]],
                "Dw": D[:, cols["w"]],
                "Dwd": D[:, cols["wd"]],
                "Du": D[:, cols["u"]],
            }

        return self._once("split", build)

    @property
    def output_labels(self) -> tuple[str, ...]:
        """Output names of :attr:`system`."""
        return self._once("labels", lambda: tuple(self.system.output_labels))

    # -- analyses ------------------------------------------------------------------------
    @property
    def eigen(self) -> Eigen:
        """Eigen-decomposition of :attr:`A`, computed once per model."""

        def build():
            EIGEN_DECOMPOSITIONS[0] += 1
            lam, V = np.linalg.eig(self.A)
            cond = float(np.linalg.cond(V))
            try:
                Vinv = np.linalg.inv(V) if np.isfinite(cond) else None
            except np.linalg.LinAlgError:
                Vinv = None
            if Vinv is None:
                Vinv = np.full_like(V, np.nan)
                cond = float("inf")
            return Eigen(lam, V, Vinv, cond)

        return self._once("eigen", build)

    def static_equilibrium(self) -> StaticEquilibrium:
        """Rest state under gravity: ``K·q = −g·(m_s, 0[, 0], m_wheel...)`` (linear springs).

        The one linear static solution of the project: the linear time simulation's absolute
        forces, the nonlinear plant's first Newton guess and the static station loads of the
        ride metrics all come from here.
        """

        def build():
            hm = self.matrices
            geo = hm.geometry
            grav = np.zeros(hm.M.shape[0])
            grav[0] = -self.vehicle.sprung_mass * GRAVITY
            if not self.rigid:
                grav[geo.n_dofs :] = -np.diag(hm.M)[geo.n_dofs :] * GRAVITY
            q = np.linalg.solve(hm.K, grav)
            compression = -(hm.Sp @ q)
            force = geo.per_corner(self.vehicle.stiffness) * compression
            contact = force.copy()
            if not self.rigid:
                mw = geo.per_corner([s.unsprung_mass for s in self.vehicle.stations])
                contact = force + mw * GRAVITY
            return StaticEquilibrium(q, compression, force, contact)

        return self._once("static", build)


@functools.lru_cache(maxsize=128)
def _cached(vehicle: Vehicle, dofs: tuple, wheels: str, actuators: tuple) -> LinearModel:
    return LinearModel(vehicle, dofs, wheels, actuators)


def linear_model(
    vehicle: Vehicle, dofs=("bounce", "pitch"), wheels: str = "rigid", actuators=False
) -> LinearModel:
    """The cached :class:`LinearModel` of ``vehicle`` with these options.

    Parameters
    ----------
    vehicle : Vehicle
    dofs : tuple of str
        ``("bounce", "pitch")`` or ``("bounce", "pitch", "roll")``.
    wheels : {"rigid", "unsprung"}
    actuators : bool or iterable of int
        As in :func:`tracksusp.lti.hull_model`.

    Returns
    -------
    LinearModel
        The same object for equal arguments (while it stays in the cache).
    """
    if isinstance(vehicle, LinearModel):
        return vehicle
    if not isinstance(vehicle, Vehicle):
        raise DesignError("vehicle", type(vehicle).__name__, "a tracksusp Vehicle")
    dofs = tuple(dofs)
    if dofs not in DOF_SETS:
        raise DesignError("dofs", dofs, "('bounce', 'pitch') or ('bounce', 'pitch', 'roll')")
    if wheels not in ("rigid", "unsprung"):
        raise DesignError("wheels", wheels, "'rigid' or 'unsprung'")
    acts = actuated_stations(vehicle, actuators)
    try:
        return _cached(vehicle, dofs, wheels, acts)
    except TypeError:  # an unhashable vehicle (a list where a tuple belongs): no caching
        return LinearModel(vehicle, dofs, wheels, acts)
