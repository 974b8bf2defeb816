"""Suspension element characteristics for the nonlinear plant: springs, dampers, stops.

Every characteristic is a force law per station per side with two faces: a numpy evaluation
(for tests, tables and plots) and a CasADi expression builder (for the compiled plant). Tables are
interpolated by a monotone piecewise-cubic Hermite spline (PCHIP, Fritsch–Carlson, as
:class:`scipy.interpolate.PchipInterpolator`) and extended **linearly with the end slopes**
outside the table, so a force law is defined (and C¹) for every deflection.

Sign conventions (station force on the hull, + pushes the hull up):

- spring: ``F_s(s)`` with ``s`` the spring *compression from the unloaded position* (m); the
  wheel rate is ``dF_s/ds``. Default: linear, ``F_s = C_i·s``.
- damper: ``F_d(ṡ)`` with ``ṡ`` the compression rate (m/s): ``ṡ > 0`` is the compression
  (jounce) stroke, coefficient μ1; ``ṡ < 0`` is rebound (extension), coefficient μ2; so
  ``F_d = μ1·ṡ`` for ``ṡ ≥ 0`` and ``μ2·ṡ`` otherwise. In the extension-positive deflection
  convention of :mod:`tracksusp.lti` (``ḋ = −ṡ``) that is ``F = −μ(ḋ)·ḋ``. A force–velocity table
  (``Damper.velocity_table``/``force_table``: extension velocity → force resisting it) gives
  ``F_d = −table(−ṡ)``.
- stops: a jounce (bump) stop acting when the compression exceeds the static compression by
  more than ``jounce_travel`` and a rebound stop when it falls below it by more than
  ``rebound_travel``: ``F = ±k_stop·p·(1 + p/p_ref)`` with ``p`` the penetration beyond the stop
  (a stiff progressive element; tangent rate ``k_stop`` at first contact, ``3·k_stop`` after
  ``p_ref``).

The stop constants are assumptions (M113 bump stops are not in public sources):
:data:`STOP_STIFFNESS` = 1.0e6 N/m per side (≈ 7.5 × the 133 kN/m wheel rate) and
:data:`STOP_PROGRESSION` = 0.02 m.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.interpolate import PchipInterpolator

from tracksusp.errors import DesignError, check_array
from tracksusp.vehicle import Damper, Station

__all__ = [
    "STOP_STIFFNESS",
    "STOP_PROGRESSION",
    "STOP_REFERENCE_PENETRATION",
    "MonotoneTable",
    "monotone_table",
    "spring_table",
    "damper_table",
    "damper_force",
    "stop_force",
    "stop_tangent_stiffness",
]

#: Initial rate of the jounce and rebound stops, per station per side (N/m). Assumption.
STOP_STIFFNESS = 1.0e6
#: Penetration over which the stop rate grows from k to 3k (m). Assumption.
STOP_PROGRESSION = 0.02
#: Penetration at which the stop's tangent rate is taken for the step-size check (m).
STOP_REFERENCE_PENETRATION = 0.05


@dataclass(frozen=True, eq=False)
class MonotoneTable:
    """A PCHIP spline through a table, extended linearly with its end slopes.

    Attributes
    ----------
    knots : ndarray, shape (n,)
        Strictly increasing abscissae.
    values : ndarray, shape (n,)
        Table values at the knots.
    coef : ndarray, shape (4, n - 1)
        Polynomial coefficients per interval in the local variable ``u = x − knots[k]``:
        ``coef[0]·u³ + coef[1]·u² + coef[2]·u + coef[3]`` (scipy ``PPoly`` order).
    slopes : ndarray, shape (n,)
        PCHIP derivatives at the knots; ``slopes[0]``/``slopes[-1]`` are the extrapolation
        slopes.
    """

    knots: np.ndarray
    values: np.ndarray
    coef: np.ndarray
    slopes: np.ndarray

    @property
    def n(self) -> int:
        """Number of knots."""
        return self.knots.size

    def __call__(self, x) -> np.ndarray:
        """Evaluate at ``x`` (any shape) with linear extrapolation."""
        x = np.asarray(x, dtype=float)
        k = np.clip(np.searchsorted(self.knots, x, side="right") - 1, 0, self.n - 2)
        u = x - self.knots[k]
        c = self.coef[:, k]
        inner = ((c[0] * u + c[1]) * u + c[2]) * u + c[3]
        lo = self.values[0] + self.slopes[0] * (x - self.knots[0])
        hi = self.values[-1] + self.slopes[-1] * (x - self.knots[-1])
        return np.where(x < self.knots[0], lo, np.where(x > self.knots[-1], hi, inner))

    def derivative(self, x) -> np.ndarray:
        """First derivative at ``x`` (any shape)."""
        x = np.asarray(x, dtype=float)
        k = np.clip(np.searchsorted(self.knots, x, side="right") - 1, 0, self.n - 2)
        u = x - self.knots[k]
        c = self.coef[:, k]
        inner = (3 * c[0] * u + 2 * c[1]) * u + c[2]
        return np.where(
            x < self.knots[0], self.slopes[0], np.where(x > self.knots[-1], self.slopes[-1], inner)
        )

    def parameters(self) -> np.ndarray:
        """The numbers the CasADi expression reads, flattened: knots, coef (row-major), slopes,
        values at the ends. Length ``n + 4(n−1) + 4``."""
        return np.concatenate(
            [
                self.knots,
                self.coef.ravel(),
                [self.slopes[0], self.slopes[-1], self.values[0], self.values[-1]],
            ]
        )

    @staticmethod
    def expression(x, params, n: int):
        """CasADi expression of an ``n``-knot table at ``x`` with symbolic ``params``.

        ``params`` is laid out as :meth:`parameters`; the expression is a chain of ``if_else``
        over the intervals (O(n) operations, branch-free in the generated code).
        """
        knots = [params[i] for i in range(n)]
        off = n
        coef = [[params[off + r * (n - 1) + k] for k in range(n - 1)] for r in range(4)]
        off += 4 * (n - 1)
        s_lo, s_hi, v_lo, v_hi = (params[off + i] for i in range(4))
        out = v_lo + s_lo * (x - knots[0])
        for k in range(n - 1):
            u = x - knots[k]
            seg = ((coef[0][k] * u + coef[1][k]) * u + coef[2][k]) * u + coef[3][k]
            out = ca.if_else(x >= knots[k], seg, out)
        return ca.if_else(x > knots[-1], v_hi + s_hi * (x - knots[-1]), out)


def monotone_table(x, y, field: str = "table") -> MonotoneTable:
    """Build a :class:`MonotoneTable` (PCHIP) from table columns ``x`` (increasing) and ``y``.

    Raises
    ------
    DesignError
        Fewer than two points, non-finite values, or ``x`` not strictly increasing.
    """
    x = check_array(f"{field}.x", x, ndim=1)
    y = check_array(f"{field}.y", y, ndim=1)
    if x.size < 2 or x.size != y.size:
        raise DesignError(field, (x.size, y.size), "two columns of equal length >= 2")
    if np.any(np.diff(x) <= 0):
        raise DesignError(f"{field}.x", x, "strictly increasing values")
    p = PchipInterpolator(x, y, extrapolate=True)
    slopes = p.derivative()(x)
    return MonotoneTable(x.copy(), y.copy(), np.asarray(p.c, dtype=float).copy(), slopes)


def spring_table(station: Station) -> MonotoneTable | None:
    """The station's measured spring characteristic (compression m → force N), or ``None``
    for the default linear spring ``C_i·s``."""
    if station.spring_deflection is None or station.spring_force is None:
        return None
    return monotone_table(station.spring_deflection, station.spring_force, "vehicle.spring")


def damper_table(damper: Damper | None) -> MonotoneTable | None:
    """The damper's force–velocity table (extension velocity m/s → resisting force N), or
    ``None`` when the damper is given by its two coefficients (or absent)."""
    if damper is None or damper.velocity_table is None or damper.force_table is None:
        return None
    return monotone_table(damper.velocity_table, damper.force_table, "vehicle.dampers")


def damper_force(damper: Damper | None, sdot) -> np.ndarray:
    """Damper force on the hull (N, + up) for compression rate ``sdot`` (m/s), numpy.

    ``μ1·ṡ`` in compression (ṡ ≥ 0), ``μ2·ṡ`` in rebound; ``−table(−ṡ)`` for a table damper;
    0 without a damper.
    """
    sdot = np.asarray(sdot, dtype=float)
    if damper is None:
        return np.zeros_like(sdot)
    table = damper_table(damper)
    if table is not None:
        return -table(-sdot)
    return np.where(sdot >= 0.0, damper.compression * sdot, damper.rebound * sdot)


def stop_force(
    s,
    s_jounce: float,
    s_rebound: float,
    stiffness: float = STOP_STIFFNESS,
    progression: float = STOP_PROGRESSION,
) -> np.ndarray:
    """Stop force on the hull (N, + up) at spring compression ``s`` (m), numpy.

    ``+k·p·(1 + p/p_ref)`` with ``p = s − s_jounce > 0`` (bump stop), ``−k·p·(1 + p/p_ref)``
    with ``p = s_rebound − s > 0`` (rebound stop), 0 between.
    """
    s = np.asarray(s, dtype=float)
    pj = np.maximum(s - s_jounce, 0.0)
    pr = np.maximum(s_rebound - s, 0.0)
    return stiffness * (pj * (1 + pj / progression) - pr * (1 + pr / progression))


def stop_tangent_stiffness(
    penetration: float = STOP_REFERENCE_PENETRATION,
    stiffness: float = STOP_STIFFNESS,
    progression: float = STOP_PROGRESSION,
) -> float:
    """Tangent rate of a stop at ``penetration`` (N/m): ``k·(1 + 2p/p_ref)``."""
    return stiffness * (1.0 + 2.0 * penetration / progression)
