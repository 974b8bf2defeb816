"""Stations of a vehicle derived from its torsion arms (``[vehicle.arm]`` in a design file).

:func:`arm_vehicle` takes a vehicle whose stations give only their positions and finds, for
the arm of :mod:`tracksusp.torsion_arm` at every station, the static arm angle under the hull's
weight (nonlinear statics of the arms: vertical force and pitch moment balance), then the wheel
rate, the damping at the wheel, the vertical spring characteristic, the stop travels and stop
rate, and (with the arm's masses) the equivalent unsprung mass, all at that angle. Nothing is
typed in: the numbers of the design file are the arm's.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from tracksusp.errors import DesignError, NumericalError
from tracksusp.torsion_arm import TorsionArm
from tracksusp.vehicle import GRAVITY, Damper, Vehicle

__all__ = ["ArmMasses", "DerivedStation", "arm_vehicle", "static_arm_angles"]


@dataclass(frozen=True)
class ArmMasses:
    """Masses of one road-wheel station's moving parts.

    Attributes
    ----------
    wheel : float
        Road-wheel mass (kg).
    arm : float
        Arm mass (kg).
    arm_inertia : float
        Arm moment of inertia about its centre of mass, lateral axis (kg·m²).
    arm_com : (float, float)
        Arm centre of mass (x, z) relative to the wheel centre at the design position (m).
    """

    wheel: float
    arm: float = 0.0
    arm_inertia: float = 0.0
    arm_com: tuple[float, float] = (0.0, 0.0)

    def equivalent_mass(self, arm: TorsionArm, angle: float) -> float:
        """Mass at the wheel with the same kinetic energy in vertical wheel motion (kg):
        ``(m_w·L² + J_pivot)/f'²`` (the wheel centre moves on a circle of radius L)."""
        lever = float(arm.lever(angle))
        d2 = (self.arm_com[0] - arm.pivot[0]) ** 2 + (self.arm_com[1] - arm.pivot[1]) ** 2
        j_pivot = self.arm_inertia + self.arm * d2
        return (self.wheel * arm.length**2 + j_pivot) / lever**2


@dataclass(frozen=True)
class DerivedStation:
    """What :func:`arm_vehicle` derived for one station (for tables and reports).

    Attributes
    ----------
    angle : float
        Static arm rotation from the design position (rad, + bump).
    load : float
        Static vertical wheel load per side (N).
    rate : float
        Wheel rate at the static angle (N/m).
    damping : float
        Linear damping at the wheel (N·s/m): torsion damping plus the shock's mean coefficient.
    lever : float
        Horizontal arm length at the static angle (m).
    unsprung_mass : float
        Equivalent unsprung mass (kg), NaN without arm masses.
    """

    angle: float
    load: float
    rate: float
    damping: float
    lever: float
    unsprung_mass: float


def _angle_for_travel(arm: TorsionArm, travel: float) -> float:
    lo, hi = math.radians(-80.0), math.radians(80.0)
    f = lambda a: float(arm.travel(a)) - travel  # noqa: E731
    if f(lo) * f(hi) > 0:
        raise NumericalError(f"no arm angle gives the wheel travel {travel:.4g} m")
    return brentq(f, lo, hi, xtol=1e-14)


def static_arm_angles(vehicle: Vehicle, arm: TorsionArm) -> np.ndarray:
    """Static arm angle of every station (rad): hull weight and pitch moment carried by the
    arms' nonlinear forces, rigid wheels on level ground.

    Unknowns are the hull's sag ``z`` and pitch ``φ`` from the design position; the wheel at
    station i then rises ``f_i = −(z + x_i·φ)`` relative to the hull, and the equations are
    ``Σ 2·F(θ_i) = m_s·g`` and ``Σ 2·F(θ_i)·x_i = 0`` (Newton with a finite-difference
    Jacobian, started from the equal-load solution).
    """
    x = vehicle.x
    n = len(x)
    weight = vehicle.sprung_mass * GRAVITY
    a_eq = arm.static_angle(weight / (2 * n))
    f_eq = float(arm.travel(a_eq))
    q = np.array([-f_eq, 0.0])

    def residual(q):
        f = -(q[0] + x * q[1])
        ang = np.array([_angle_for_travel(arm, fi) for fi in f])
        F = 2.0 * np.asarray(arm.wheel_force(ang))
        return np.array([F.sum() - weight, (F * x).sum() / max(np.abs(x).max(), 1e-9)]), ang

    for _ in range(50):
        r, ang = residual(q)
        if np.max(np.abs(r)) <= 1e-10 * weight:
            return ang
        J = np.empty((2, 2))
        for k, h in enumerate((1e-7, 1e-8)):
            dq = np.zeros(2)
            dq[k] = h
            J[:, k] = (residual(q + dq)[0] - r) / h
        q = q - np.linalg.solve(J, r)
    raise NumericalError("static arm angles: Newton did not converge")


def _table_angles(arm: TorsionArm, angle: float, half: float = 0.35, n: int = 11) -> np.ndarray:
    """Arm angles of the spring table: ``n`` nodes over ``angle ± half`` (the static angle is
    the middle node), graded towards the static angle (offsets ``half·(k/m)^1.8``, ``m = n//2``),
    cut to where the wheel rises with the arm and the stop-free force grows with the travel.

    The PCHIP slope at a node is set by the secants to its neighbours, so the slope at rest
    (the wheel rate the linear models use) is fixed by the nearest nodes: 11 graded nodes over
    ±0.35 rad put it within 0.03 % of the exact wheel rate for the bundled arms (21 uniform
    nodes: 0.08 %). Every node costs the compiled plant a cubic per evaluation (the table is a
    chain of ``if_else``): 11 graded nodes drive the Marder 1.6 times faster than 21 uniform
    ones, the absorbed power on the 1 in KRC course at 10 km/h 0.02 % apart."""
    m = n // 2
    off = half * (np.arange(1, m + 1) / m) ** 1.8
    a = angle + np.concatenate([-off[::-1], [0.0], off])
    n = a.size
    free = dataclasses.replace(arm, stop_angles=None, stop_rate=0.0)
    ok = np.array([free.lever(t) > 0.05 * arm.length and free.state(t).rate > 0 for t in a])
    i0 = n // 2
    if not ok[i0]:
        raise DesignError("vehicle.arm", arm.pivot, "an arm whose wheel rate is > 0 at rest")
    i, j = i0, i0
    while i > 0 and ok[i - 1]:
        i -= 1
    while j < n - 1 and ok[j + 1]:
        j += 1
    return a[i : j + 1]


def arm_vehicle(
    vehicle: Vehicle,
    arm: TorsionArm,
    shock_stations=(),
    masses: ArmMasses | None = None,
) -> tuple[Vehicle, tuple[DerivedStation, ...]]:
    """``vehicle`` with every station's suspension derived from ``arm`` at its static angle.

    Parameters
    ----------
    vehicle : Vehicle
        Positions, crew, contact properties; station stiffness/damping are replaced.
    arm : TorsionArm
        The arm at every station (identical arms), its torsion bar and stops.
    shock_stations : iterable of int
        1-based stations whose arm carries ``arm.shock``; the others have torsion damping only.
    masses : ArmMasses, optional
        Wheel and arm masses: the unsprung mass of each station is derived from them.

    Returns
    -------
    vehicle : Vehicle
        Station ``stiffness`` = wheel rate, ``damper`` = torsion damping (+ shock, compression
        and extension coefficients; a force table when the shock force is clipped), the spring
        table of the arm (stops excluded), stop travels and stop rate from the stop angles,
        ``unsprung_mass`` from ``masses``.
    derived : tuple of DerivedStation
    """
    shock_stations = {int(i) for i in shock_stations}
    angles = static_arm_angles(vehicle, arm)
    free = dataclasses.replace(arm, stop_angles=None, stop_rate=0.0)
    stations, derived = [], []
    for i, (st, a) in enumerate(zip(vehicle.stations, angles, strict=True), start=1):
        s = free.state(a)
        c_t = arm.torsion_damping / s.lever**2
        damper = None
        if i in shock_stations and arm.shock is not None:
            r = arm.shock_ratio(a)
            sh = arm.shock
            comp, reb = c_t + r * r * sh.compression, c_t + r * r * sh.extension
            vel = force = None
            if math.isfinite(sh.clip_velocity):
                v_clip = sh.clip_velocity / abs(r)
                vel = np.unique(
                    np.concatenate([np.linspace(-3.0, 3.0, 25), np.linspace(-v_clip, v_clip, 9)])
                )
                force = c_t * vel + abs(r) * sh.force(abs(r) * vel)
                vel, force = tuple(float(v) for v in vel), tuple(float(f) for f in force)
            damper = Damper(comp, reb, vel, force)
        elif c_t > 0:
            damper = Damper(c_t, c_t)
        table_a = _table_angles(arm, a)
        defl, force = free.spring_table(table_a)
        jounce = rebound = math.inf
        stop_k = None
        if arm.stop_angles is not None:
            lo, hi = arm.stop_angles
            jounce = float(arm.travel(hi) - arm.travel(a))
            rebound = float(arm.travel(a) - arm.travel(lo))
            if jounce <= 0 or rebound <= 0:
                raise DesignError("vehicle.arm.stop_angles", arm.stop_angles,
                                  "stops on either side of the static arm angle")  # fmt: skip
            stop_k = (
                0.5
                * arm.stop_rate
                * (1 / float(arm.lever(hi)) ** 2 + 1 / float(arm.lever(lo)) ** 2)
            )
        m_u = masses.equivalent_mass(arm, a) if masses is not None else st.unsprung_mass
        stations.append(
            dataclasses.replace(
                st,
                stiffness=s.rate,
                damper=damper,
                spring_deflection=tuple(float(d) for d in defl),
                spring_force=tuple(float(f) for f in force),
                jounce_travel=jounce,
                rebound_travel=rebound,
                stop_stiffness=stop_k,
                unsprung_mass=m_u,
            )
        )
        derived.append(
            DerivedStation(
                angle=float(a),
                load=s.force,
                rate=s.rate,
                damping=0.0 if damper is None else damper.average,
                lever=s.lever,
                unsprung_mass=masses.equivalent_mass(arm, a) if masses is not None else math.nan,
            )
        )
    return dataclasses.replace(vehicle, stations=tuple(stations)), tuple(derived)
