"""The quadratic ride cost of the LQR, LQG and MPC designs, with Bryson's-rule weights.

The stage cost at each sample is ``ℓ = yᵀ W y + uᵀ R u`` over the outputs

=============== ================================ =====================================
term            output(s)                        Bryson scale (default "allowed")
=============== ================================ =====================================
``bounce_acc``  ``z_acc`` (m/s²)                 1.0 m/s² (about 0.1 g)
``pitch_acc``   ``phi_acc`` (rad/s²)             bounce_acc / |x_driver| (the pitch
                                                 acceleration that gives the allowed
                                                 acceleration at the driver)
``driver_acc``  ``acc_<driver>`` (m/s²)          1.0 m/s²; relative weight 0 by default
``stroke``      ``defl[i]``, every corner (m)    the smaller of jounce and rebound travel
``force``       ``u[i]``, every actuator (N)     the actuator force limit
``contact``     ``contact[i]``, dynamic ground   the mean static station load per side
                load per corner (N; unsprung     (a dynamic load that large lifts the
                wheels only)                     wheel off); relative weight 0 by default
                                                 (1 for the LQG)
=============== ================================ =====================================

Bryson's rule: the weight of a term is ``relative / allowed²`` (``W_ii = ρ_i / y_max,i²``,
``R_jj = ρ_u / u_max²``), so a term at its allowed value costs its relative weight. The
acceleration outputs have a direct feedthrough from the actuator forces (and from the road),
so the cost has a cross term: with ``y = C X + D u + D_ξ ξ``, ``Q = CᵀWC``, ``N = CᵀWD``,
``R̃ = DᵀWD + R`` (see :func:`cost_matrices`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from tracksusp.errors import DesignError, check_nonnegative, check_positive
from tracksusp.vehicle import GRAVITY

__all__ = ["CostWeights", "TERMS", "default_allowed", "cost_outputs", "cost_matrices"]

#: The cost terms and their units.
TERMS = {
    "bounce_acc": "m/s²",
    "pitch_acc": "rad/s²",
    "driver_acc": "m/s²",
    "stroke": "m",
    "force": "N",
    "contact": "N",
}

#: Default relative weights (Bryson multipliers ρ).
DEFAULT_RELATIVE = {
    "bounce_acc": 1.0,
    "pitch_acc": 1.0,
    "driver_acc": 0.0,
    "stroke": 1.0,
    "force": 1.0,
    "contact": 0.0,
}


@dataclass(frozen=True)
class CostWeights:
    """Bryson's-rule cost weights.

    Parameters
    ----------
    relative : mapping of str to float
        Relative weight ρ of each term (dimensionless, ≥ 0); missing terms take
        :data:`DEFAULT_RELATIVE`.
    allowed : mapping of str to float
        Allowed magnitude of each term in SI units (see :data:`TERMS`); missing terms take
        :func:`default_allowed` of the vehicle and actuator.
    """

    relative: Mapping[str, float] = field(default_factory=dict)
    allowed: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self):
        for name, table in (("weights", self.relative), ("allowed", self.allowed)):
            for k, v in table.items():
                if k not in TERMS:
                    raise DesignError(f"{name}.{k}", v, "one of " + ", ".join(TERMS))
                if name == "weights":
                    check_nonnegative(f"weights.{k}", v)
                else:
                    check_positive(f"allowed.{k}", v, TERMS[k])
        object.__setattr__(self, "relative", dict(self.relative))
        object.__setattr__(self, "allowed", dict(self.allowed))

    def resolved(self, vehicle, actuator) -> tuple[dict, dict]:
        """``(relative, allowed)`` with every term filled in (defaults where not given)."""
        rel = {**DEFAULT_RELATIVE, **self.relative}
        allowed = {**default_allowed(vehicle, actuator), **self.allowed}
        return rel, allowed

    def scaled(self, **relative) -> CostWeights:
        """A copy with some relative weights replaced."""
        return CostWeights({**self.relative, **relative}, self.allowed)


def default_allowed(vehicle, actuator) -> dict:
    """Bryson scales from the vehicle and actuator (SI; see the module table)."""
    acc = 1.0
    lever = abs(vehicle.driver.x) if abs(vehicle.driver.x) > 0.1 else 1.0
    travel = min(min(s.jounce_travel, s.rebound_travel) for s in vehicle.stations)
    if not np.isfinite(travel):
        travel = 0.1
    return {
        "bounce_acc": acc,
        "pitch_acc": acc / lever,
        "driver_acc": acc,
        "stroke": float(travel),
        "force": float(actuator.force_limit),
        "contact": float(vehicle.sprung_mass * GRAVITY / (2 * vehicle.n_stations)),
    }


def cost_outputs(model, weights: CostWeights) -> tuple[list[str], np.ndarray, np.ndarray]:
    """Output names, their diagonal weights and the input weight matrix.

    Returns
    -------
    names : list of str
        Hull-model outputs in the cost (terms with a zero relative weight are left out).
    w : ndarray, shape (len(names),)
        Diagonal of ``W``.
    R : ndarray, shape (n_u, n_u)
        Input weight (diagonal).
    """
    rel, allowed = weights.resolved(model.vehicle, model.actuator)
    names: list[str] = []
    w: list[float] = []

    def add(term, outs):
        if rel[term] > 0.0:
            for o in outs:
                names.append(o)
                w.append(rel[term] / allowed[term] ** 2)

    add("bounce_acc", ["z_acc"])
    add("pitch_acc", ["phi_acc"])
    driver = model.vehicle.driver.name
    if f"acc_{driver}" in model.hull.output_labels:
        add("driver_acc", [f"acc_{driver}"])
    labels = model.hull.output_labels
    add("stroke", [o for o in labels if o.split("[")[0] in ("defl", "deflL", "deflR")])
    add("contact", [o for o in labels if o.split("[")[0] in ("contact", "contactL", "contactR")])
    r = rel["force"] / allowed["force"] ** 2
    if r <= 0.0:
        raise DesignError("weights.force", rel["force"], "a positive weight (R must be > 0)")
    return names, np.array(w), r * np.eye(model.n_u)


@dataclass(frozen=True, eq=False)
class CostMatrices:
    """Stage-cost matrices of ``ℓ = yᵀWy + uᵀRu`` with ``y = C X + D u + Dw w + Dwd ẇ``.

    ``Q = CᵀWC``, ``N = CᵀWD``, ``Rt = DᵀWD + R``.
    """

    names: tuple[str, ...]
    C: np.ndarray
    D: np.ndarray
    Dw: np.ndarray
    Dwd: np.ndarray
    W: np.ndarray
    R: np.ndarray

    @property
    def Q(self) -> np.ndarray:
        Q = self.C.T @ self.W @ self.C
        return 0.5 * (Q + Q.T)

    @property
    def N(self) -> np.ndarray:
        return self.C.T @ self.W @ self.D

    @property
    def Rt(self) -> np.ndarray:
        R = self.D.T @ self.W @ self.D + self.R
        return 0.5 * (R + R.T)


def cost_matrices(model, weights: CostWeights | None = None) -> CostMatrices:
    """The stage-cost matrices of ``weights`` (default Bryson weights) on ``model``."""
    weights = weights or CostWeights()
    names, w, R = cost_outputs(model, weights)
    C, D, Dw, Dwd = model.outputs(names)
    return CostMatrices(tuple(names), C, D, Dw, Dwd, np.diag(w), R)
