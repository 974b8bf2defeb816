"""The station geometry, defined once for every model.

The hull point above station i moves ``z + x_i·φ + (B/2)·ψ`` on the left track and
``z + x_i·φ − (B/2)·ψ`` on the right (pitch φ nose up, roll ψ right side down). The Lagrangian
matrices (:mod:`tracksusp.lti`), the nonlinear plant and the MPC prediction model are all built
from the :class:`HullGeometry` returned here.

A *corner* is one suspension unit seen by the model. In the bounce–pitch models both sides of a
station move together, so a corner is a station with multiplicity 2 (the paper's factor 2 in
``Σ 2C_i``); in the roll model each side is its own corner with multiplicity 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tracksusp.errors import DesignError
from tracksusp.vehicle import Vehicle

__all__ = ["DOF_SETS", "HullGeometry", "hull_geometry", "point_row"]

#: The degree-of-freedom sets the models support.
DOF_SETS = {("bounce", "pitch"), ("bounce", "pitch", "roll")}

_DOF_SYMBOL = {"bounce": "z", "pitch": "phi", "roll": "psi"}


@dataclass(frozen=True)
class HullGeometry:
    """Station geometry for one set of degrees of freedom.

    Attributes
    ----------
    dofs : tuple of str
        ``("bounce", "pitch")`` or ``("bounce", "pitch", "roll")``.
    coords : tuple of str
        Generalised-coordinate symbols, ``("z", "phi"[, "psi"])``.
    G : ndarray, shape (n_corners, n_dofs)
        Hull-point vertical displacement above each corner per unit generalised coordinate.
    station : ndarray of int, shape (n_corners,)
        0-based station index of each corner.
    side : tuple of str
        ``"both"``, ``"left"`` or ``"right"`` per corner.
    multiplicity : ndarray, shape (n_corners,)
        Number of physical suspension units the corner stands for (2 or 1).
    suffix : tuple of str
        Signal-name suffix per corner: ``"[1]"`` or ``"L[1]"`` / ``"R[1]"`` (1-based station).
    mass_matrix : ndarray, shape (n_dofs, n_dofs)
        Hull mass matrix ``diag(m_s, J_y[, J_x])``.
    """

    dofs: tuple[str, ...]
    coords: tuple[str, ...]
    G: np.ndarray
    station: np.ndarray
    side: tuple[str, ...]
    multiplicity: np.ndarray
    suffix: tuple[str, ...]
    mass_matrix: np.ndarray

    @property
    def n_corners(self) -> int:
        """Number of corners."""
        return self.G.shape[0]

    @property
    def n_dofs(self) -> int:
        """Number of hull degrees of freedom."""
        return self.G.shape[1]

    def per_corner(self, station_values) -> np.ndarray:
        """Expand a per-station array (shape (n_stations,)) to corners (shape (n_corners,))."""
        return np.asarray(station_values, dtype=float)[self.station]


def _check_dofs(dofs) -> tuple[str, ...]:
    dofs = tuple(dofs)
    if dofs not in DOF_SETS:
        raise DesignError("dofs", dofs, "('bounce', 'pitch') or ('bounce', 'pitch', 'roll')")
    return dofs


def hull_geometry(vehicle: Vehicle, dofs=("bounce", "pitch")) -> HullGeometry:
    """Build the station geometry of ``vehicle`` for the degrees of freedom ``dofs``.

    Parameters
    ----------
    vehicle : Vehicle
    dofs : tuple of str
        ``("bounce", "pitch")`` (sides lumped, multiplicity 2) or ``("bounce", "pitch", "roll")``
        (left corners first, then right).

    Returns
    -------
    HullGeometry
    """
    dofs = _check_dofs(dofs)
    x = vehicle.x
    n = len(x)
    if len(dofs) == 2:
        G = np.column_stack([np.ones(n), x])
        station = np.arange(n)
        side = ("both",) * n
        mult = np.full(n, 2.0)
        suffix = tuple(f"[{i + 1}]" for i in range(n))
        mass = np.diag([vehicle.sprung_mass, vehicle.pitch_inertia])
    else:
        half = 0.5 * vehicle.track_width
        G = np.vstack(
            [
                np.column_stack([np.ones(n), x, np.full(n, half)]),
                np.column_stack([np.ones(n), x, np.full(n, -half)]),
            ]
        )
        station = np.concatenate([np.arange(n), np.arange(n)])
        side = ("left",) * n + ("right",) * n
        mult = np.ones(2 * n)
        suffix = tuple(f"L[{i + 1}]" for i in range(n)) + tuple(f"R[{i + 1}]" for i in range(n))
        mass = np.diag([vehicle.sprung_mass, vehicle.pitch_inertia, vehicle.roll_inertia])
    coords = tuple(_DOF_SYMBOL[d] for d in dofs)
    return HullGeometry(dofs, coords, G, station, side, mult, suffix, mass)


def point_row(x: float, y: float, dofs) -> np.ndarray:
    """Vertical displacement of the hull point (x, y) per generalised coordinate.

    Parameters
    ----------
    x, y : float
        Point position from the CG (m), x forward, y left.
    dofs : tuple of str

    Returns
    -------
    ndarray, shape (n_dofs,)
        ``[1, x]`` or ``[1, x, y]`` (small angles).
    """
    dofs = _check_dofs(dofs)
    return np.array([1.0, x]) if len(dofs) == 2 else np.array([1.0, x, y])
