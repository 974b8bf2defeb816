"""Trailing torsion-arm suspension: from arm geometry and torsion-bar law to the wheel.

Tracked vehicles carry each road wheel on an arm that turns about a pivot on the hull; a
torsion bar (or rotary spring) resists the rotation and a shock absorber joins the arm to the
hull. The hull models of tracksusp work with *vertical* wheel quantities (wheel rate C_i,
damping at the wheel μ_i, wheel travel to the stops), so this module derives them from the
arm, exactly, by virtual work:

* kinematics (in the vehicle's x–z plane, x forward, z up, all points relative to the wheel
  centre at the design position): the wheel centre turns about the pivot ``P``,
  ``W(θ) = P + R(−θ)·(W₀ − P)`` with θ the arm rotation, **positive in bump** (wheel up);
  the vertical wheel travel is ``f(θ) = W_z(θ) − W_z(0)`` and its lever ``f'(θ) = dW_z/dθ``
  (the arm's horizontal length);
* spring: the torsion torque ``T(θ) = T₀ + k·θ`` (preload ``T₀`` at the design angle) balances
  a vertical wheel force ``F(θ) = T(θ)/f'(θ)``; the wheel rate is
  ``C = dF/df = (k − T·f''/f')/f'²``;
* damping: a rotary damper ``c_t`` (N·m·s/rad) gives ``c_t/f'²`` at the wheel; a shock of
  coefficient ``c`` between an arm point and a hull point of length ``l(θ)`` gives
  ``c·(l'/f')²``;
* static state: the arm angle ``θ_s`` where ``F(θ_s)`` carries the station's static load
  (found by bracketing root search);
* stops: arm angles where stops act become wheel travels from ``θ_s``.

Units: m, rad, N, N·m, N·m/rad, N·m·s/rad. Numbers in the design files come from Project
Chrono's tracked-vehicle models (``../shared/vehicles``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from tracksusp.errors import DesignError, NumericalError, check_nonnegative, check_positive

__all__ = ["TorsionArm", "Shock", "ArmState"]


def _pair(name: str, value) -> tuple[float, float]:
    try:
        x, z = (float(v) for v in value)
    except (TypeError, ValueError):
        raise DesignError(name, value, "a point (x, z) in m") from None
    if not (math.isfinite(x) and math.isfinite(z)):
        raise DesignError(name, value, "finite coordinates (m)")
    return x, z


def _rot(v: np.ndarray, angle: float) -> np.ndarray:
    """Rotate the (x, z) vector ``v`` by −angle (bump-positive arm rotation)."""
    c, s = math.cos(angle), math.sin(angle)
    # R(−θ) in the x–z plane: wheel behind the pivot rises for θ > 0
    return np.array([c * v[0] + s * v[1], -s * v[0] + c * v[1]])


@dataclass(frozen=True)
class Shock:
    """A shock absorber between a point of the arm and a point of the hull.

    Parameters
    ----------
    arm_point, hull_point : (float, float)
        Attachment points (x, z) relative to the wheel centre at the design position (m).
        ``hull_point=None`` with ``arm_point=(0, 0)`` is a vertical damper at the wheel centre.
    extension, compression : float
        Damping coefficients along the shock (N·s/m) in extension and compression.
    clip_velocity : float
        Shock speed above which the force stays constant (m/s); ``inf``: linear.
    """

    arm_point: tuple[float, float]
    hull_point: tuple[float, float] | None
    extension: float
    compression: float
    clip_velocity: float = math.inf

    def __post_init__(self):
        object.__setattr__(self, "arm_point", _pair("shock.arm_point", self.arm_point))
        if self.hull_point is not None:
            object.__setattr__(self, "hull_point", _pair("shock.hull_point", self.hull_point))
        check_nonnegative("shock.extension", self.extension, "N·s/m")
        check_nonnegative("shock.compression", self.compression, "N·s/m")
        if not (self.clip_velocity > 0):  # inf allowed: a linear shock
            raise DesignError("shock.clip_velocity", self.clip_velocity, "a speed > 0 (m/s) or inf")

    def force(self, velocity) -> np.ndarray:
        """Force resisting the shock's extension velocity ``velocity`` (m/s), N (+ for v > 0)."""
        v = np.clip(np.asarray(velocity, dtype=float), -self.clip_velocity, self.clip_velocity)
        return np.where(v >= 0, self.extension * v, self.compression * v)


@dataclass(frozen=True)
class ArmState:
    """Vertical wheel quantities of an arm at one angle.

    Attributes
    ----------
    angle : float
        Arm rotation from the design position θ (rad, + bump).
    travel : float
        Vertical wheel travel from the design position f(θ) (m, + up).
    lever : float
        f'(θ) = dW_z/dθ (m/rad): the arm's horizontal length.
    force : float
        Vertical wheel force the torsion bar balances, T(θ)/f'(θ) (N, + pushes the wheel down
        and the hull up).
    rate : float
        Wheel rate dF/df (N/m).
    damping : float
        Damping at the wheel (N·s/m): torsion damping plus the shock's mean of extension and
        compression coefficients, both through their lever ratios.
    shock_ratio : float
        l'(θ)/f'(θ): shock extension per unit wheel *droop* (m/m); 0 without a shock.
    """

    angle: float
    travel: float
    lever: float
    force: float
    rate: float
    damping: float
    shock_ratio: float


@dataclass(frozen=True)
class TorsionArm:
    """A trailing torsion arm with its torsion bar and (optionally) a shock.

    Parameters
    ----------
    pivot : (float, float)
        Arm pivot (x, z) relative to the wheel centre at the design position (m).
    torsion_rate : float
        k (N·m/rad), > 0.
    preload : float
        T₀, the torsion torque at the design angle (N·m), ≥ 0 for a bar that pushes the wheel
        down.
    torsion_damping : float
        c_t (N·m·s/rad).
    shock : Shock, optional
    stop_angles : (float, float), optional
        Arm angles (rad, from design, bump +) of the rebound and bump stops.
    stop_rate : float
        Rotational stiffness of the stops (N·m/rad).
    """

    pivot: tuple[float, float]
    torsion_rate: float
    preload: float = 0.0
    torsion_damping: float = 0.0
    shock: Shock | None = None
    stop_angles: tuple[float, float] | None = None
    stop_rate: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "pivot", _pair("arm.pivot", self.pivot))
        if math.hypot(*self.pivot) <= 0:
            raise DesignError("arm.pivot", self.pivot, "a pivot away from the wheel centre")
        check_positive("arm.torsion_rate", self.torsion_rate, "N·m/rad")
        if not math.isfinite(self.preload):
            raise DesignError("arm.preload", self.preload, "a finite torque (N·m)")
        check_nonnegative("arm.torsion_damping", self.torsion_damping, "N·m·s/rad")
        check_nonnegative("arm.stop_rate", self.stop_rate, "N·m/rad")
        if self.stop_angles is not None:
            lo, hi = (float(a) for a in self.stop_angles)
            if not lo < hi:
                raise DesignError(
                    "arm.stop_angles", self.stop_angles, "(rebound, bump), rebound < bump"
                )
            object.__setattr__(self, "stop_angles", (lo, hi))

    # -- geometry ------------------------------------------------------------------------
    @property
    def length(self) -> float:
        """Pivot to wheel centre (m)."""
        return math.hypot(*self.pivot)

    @property
    def design_angle_below_horizontal(self) -> float:
        """Arm angle below the horizontal at the design position (rad)."""
        px, pz = self.pivot
        return math.atan2(pz, abs(px))

    def wheel_centre(self, angle: float) -> np.ndarray:
        """Wheel centre (x, z) at arm rotation ``angle`` (relative to its design position)."""
        p = np.array(self.pivot)
        return p + _rot(-p, angle)

    def travel(self, angle) -> np.ndarray:
        """Vertical wheel travel f(θ) from the design position (m, + up)."""
        p = np.array(self.pivot)
        a = np.atleast_1d(np.asarray(angle, dtype=float))
        # W_z = p_z + (−sin θ·(−p_x) + cos θ·(−p_z))
        out = p[1] + np.sin(a) * p[0] - np.cos(a) * p[1]
        return out[0] if np.ndim(angle) == 0 else out

    def lever(self, angle) -> np.ndarray:
        """f'(θ) (m/rad)."""
        px, pz = self.pivot
        a = np.asarray(angle, dtype=float)
        return np.cos(a) * px + np.sin(a) * pz

    def _lever2(self, angle) -> np.ndarray:
        px, pz = self.pivot
        a = np.asarray(angle, dtype=float)
        return -np.sin(a) * px + np.cos(a) * pz

    def shock_length(self, angle: float) -> float:
        """Length of the shock (m) at arm rotation ``angle``; nan without a hull point."""
        if self.shock is None or self.shock.hull_point is None:
            return math.nan
        p = np.array(self.pivot)
        s = p + _rot(np.array(self.shock.arm_point) - p, angle)
        return float(np.hypot(*(np.array(self.shock.hull_point) - s)))

    def shock_ratio(self, angle: float) -> float:
        """Shock extension per unit wheel droop, −l'(θ)/f'(θ) (m/m); 1 for a vertical damper
        at the wheel centre (no hull point); 0 without a shock."""
        if self.shock is None:
            return 0.0
        if self.shock.hull_point is None:
            return 1.0
        h = 1e-6
        dl = (self.shock_length(angle + h) - self.shock_length(angle - h)) / (2 * h)
        return float(-dl / self.lever(angle))

    # -- forces --------------------------------------------------------------------------
    def torque(self, angle) -> np.ndarray:
        """Torsion torque T(θ) = T₀ + k·θ (N·m), plus the stops beyond their angles."""
        a = np.asarray(angle, dtype=float)
        t = self.preload + self.torsion_rate * a
        if self.stop_angles is not None and self.stop_rate > 0:
            lo, hi = self.stop_angles
            t = t + self.stop_rate * (np.maximum(a - hi, 0.0) + np.minimum(a - lo, 0.0))
        return t

    def wheel_force(self, angle) -> np.ndarray:
        """Vertical wheel force T(θ)/f'(θ) (N)."""
        return self.torque(angle) / self.lever(angle)

    def state(self, angle: float) -> ArmState:
        """Every vertical wheel quantity at arm rotation ``angle`` (rad)."""
        a = float(angle)
        lev = float(self.lever(a))
        if lev <= 0:
            raise DesignError(
                "arm angle", a, "an angle where the wheel rises with the arm (f' > 0)"
            )
        T = float(self.torque(a))
        k = self.torsion_rate
        if self.stop_angles is not None and self.stop_rate > 0:
            lo, hi = self.stop_angles
            k = k + (self.stop_rate if (a > hi or a < lo) else 0.0)
        rate = (k - T * float(self._lever2(a)) / lev) / lev**2
        ratio = self.shock_ratio(a)
        c_shock = 0.0
        if self.shock is not None:
            c_shock = 0.5 * (self.shock.extension + self.shock.compression) * ratio**2
        damping = self.torsion_damping / lev**2 + c_shock
        return ArmState(a, float(self.travel(a)), lev, T / lev, rate, damping, ratio)

    def static_angle(self, load: float) -> float:
        """Arm rotation θ_s (rad) at which the torsion bar carries the vertical ``load`` (N).

        Raises
        ------
        NumericalError
            No angle within ±80° of the design carries the load.
        """
        load = check_positive("static load", load, "N")
        lo, hi = math.radians(-80.0), math.radians(80.0)
        grid = np.linspace(lo, hi, 641)
        lev = self.lever(grid)
        ok = lev > 1e-3 * self.length
        f = np.where(ok, self.torque(grid) / np.where(ok, lev, 1.0) - load, np.nan)
        for j in range(len(grid) - 1):
            if ok[j] and ok[j + 1] and np.sign(f[j]) != np.sign(f[j + 1]):
                return float(
                    brentq(
                        lambda a: float(self.wheel_force(a)) - load,
                        grid[j],
                        grid[j + 1],
                        xtol=1e-13,
                    )
                )
        raise NumericalError(f"no arm angle carries the static wheel load {load:.6g} N")

    def spring_table(self, angles) -> tuple[np.ndarray, np.ndarray]:
        """The vertical characteristic over ``angles``: compression from the design position
        (m, = travel f) and wheel force (N), both increasing."""
        a = np.sort(np.asarray(angles, dtype=float))
        return np.asarray(self.travel(a)), np.asarray(self.wheel_force(a))
