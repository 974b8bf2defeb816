"""The controllable (semi-active) damper: what the plant simulates and the controllers command.

A semi-active damper (a continuously variable valve, CVD, or a magnetorheological damper) can
only dissipate. Its controller commands a damping coefficient ``c_cmd`` (N·s/m, per side); the
plant (:mod:`tracksusp.sim.plant`) clips it to ``[c_min, c_max]``, passes it through a
first-order lag of the valve's bandwidth (a plant state; none for an ideal valve) and applies
at every instant of the integration

    F = −c(t)·ḋ(t)

on the hull (N, up positive), with ``ḋ`` the suspension's stroke velocity (extension
positive). The damper's mechanical power ``F·ḋ = −c·ḋ² ≤ 0`` at every sample: it never
injects energy. The semi-active damper **replaces** the passive damper at its stations (a
vehicle is fitted with one or the other); a passive damper of coefficient μ is the limit
``c_min = c_max = μ``.

:class:`SemiActiveSpec` is an :class:`~tracksusp.controller.ActuatorSpec` (so the simulator,
the corner maps and the design models take it where they take actuators), with the coefficient
range added. Its ``force_limit`` is only a scale for the planned forces of a semi-active MPC
(``c_max`` × :data:`V_REF`), not a limit the plant applies. This module sits beside
:mod:`tracksusp.controller`, below the simulator and the controllers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tracksusp.controller import ActuatorSpec
from tracksusp.errors import DesignError

__all__ = ["SemiActiveSpec", "semi_active_spec", "V_REF", "is_semi_active"]

#: Stroke velocity (m/s) that turns ``c_max`` into the force scale ``force_limit`` of a spec.
V_REF = 1.0


@dataclass(frozen=True)
class SemiActiveSpec(ActuatorSpec):
    """Controllable dampers at ``stations`` (both sides), replacing the passive dampers there.

    Build it with :func:`semi_active_spec`. The fields of
    :class:`~tracksusp.controller.ActuatorSpec` keep their meaning, except ``force_limit``
    (= ``c_max·V_REF``, a scale only) and ``bandwidth_hz`` (the valve's: the lag acts on the
    coefficient, not on a force); ``replaces_damper`` is always true.

    Attributes
    ----------
    c_min, c_max : float
        Coefficient range per damper (per side) (N·s/m), ``0 < c_min ≤ c_max < ∞``.
    """

    c_min: float = 1.0
    c_max: float = 1.0

    def __post_init__(self):
        super().__post_init__()
        for key in ("c_min", "c_max"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating)):
                raise DesignError(f"semi_active.{key}", v, "a number > 0 (N·s/m)")
            if not (math.isfinite(v) and v > 0):
                raise DesignError(f"semi_active.{key}", v, "a finite number > 0 (N·s/m)")
        if self.c_min > self.c_max:
            raise DesignError(
                "semi_active.c_min", self.c_min, f"at most c_max = {self.c_max:g} N·s/m"
            )
        if not self.replaces_damper:
            raise DesignError(
                "semi_active.replaces_damper", self.replaces_damper, "true (it is the damper)"
            )

    def clip(self, c) -> np.ndarray:
        """``c`` clipped to ``[c_min, c_max]`` (N·s/m)."""
        return np.clip(np.asarray(c, dtype=float), self.c_min, self.c_max)


def semi_active_spec(stations, c_min: float, c_max: float, bandwidth_hz=math.inf) -> SemiActiveSpec:
    """A :class:`SemiActiveSpec`.

    Parameters
    ----------
    stations : iterable of int
        1-based stations with a controllable damper (both sides).
    c_min, c_max : float
        Coefficient range per side (N·s/m); ``c_min > 0`` (a real valve never opens to zero,
        and a hanging wheel relaxes at the rate the open damper allows).
    bandwidth_hz : float
        Valve bandwidth, the corner of the first-order lag of the coefficient (Hz); ``inf``
        for an ideal valve.

    Raises
    ------
    DesignError
        Naming ``semi_active.<field>``.
    """
    try:
        st = tuple(sorted(int(s) for s in stations))
    except (TypeError, ValueError):
        raise DesignError("semi_active.stations", stations, "station numbers (1-based)") from None
    if len(set(st)) != len(st):
        raise DesignError("semi_active.stations", stations, "each station listed once")
    bw = float(bandwidth_hz)
    if not bw > 0 or math.isnan(bw):
        raise DesignError("semi_active.bandwidth_hz", bandwidth_hz, "a bandwidth > 0 (Hz) or inf")
    if not (isinstance(c_max, (int, float)) and math.isfinite(c_max) and c_max > 0):
        raise DesignError("semi_active.c_max", c_max, "a finite number > 0 (N·s/m)")
    return SemiActiveSpec(st, float(c_max) * V_REF, bw, True, c_min, c_max)


def is_semi_active(actuator) -> bool:
    """Whether ``actuator`` is a :class:`SemiActiveSpec`."""
    return isinstance(actuator, SemiActiveSpec)
