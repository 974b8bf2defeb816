"""The track of a tracked vehicle, as far as it acts on the hull's ride.

A track is a closed belt of shoes around the sprocket, the road wheels and the idler, kept in
tension by the idler tensioner. Two of its effects on ride are modelled here, each switchable
and measurable on its own (the report's fidelity table shows both):

1. **Static tension at the end stations.** Where the belt leaves the first road wheel up
   towards the sprocket/idler (and the last one towards the other), its tension ``T`` pushes
   that wheel up with ``F = T·sin β`` (β the run's angle above the horizontal) and pulls the
   hull down where the run ends. With the hull reaction taken at the station (the run's
   other end lies within about one wheel spacing of it), the end station's spring carries
   ``F`` more at rest: it sits ``F/C`` lower, nearer its bump stop, and its ground load at
   the lift-off threshold is reached ``F`` earlier in spring force. The run also stiffens the
   station like a string: turning the run by a wheel rise ``δ`` changes ``F`` by
   ``T·cos²β/ℓ·δ`` (ℓ the run's length), a *geometric stiffness* in parallel with the spring.
2. **Bridging by the shoes.** A rigid shoe of pitch ``p`` rests on the highest road points
   under it, so the belt does not follow dips shorter than a shoe: the road the wheels roll on
   is the running maximum of the profile over ``p`` (then the wheel envelope,
   :mod:`tracksusp.road.envelope`, for the wheel on the belt).

Not modelled: the belt's mass and its tension dynamics (tensioner compliance, tension changing
with the wheel travels of the middle stations), the catenary sag of the lower run between
wheels, support rollers, longitudinal and sprocket forces, slip and terrain deformation.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from tracksusp.errors import DesignError, check_nonnegative, check_positive
from tracksusp.road.envelope import bridged_heights
from tracksusp.vehicle import Vehicle

__all__ = ["Track", "track_run", "shoe_bridging", "with_track_tension"]


def track_run(wheel: tuple[float, float], wheel_radius: float, pulley: tuple[float, float],
              pulley_radius: float) -> tuple[float, float]:  # fmt: skip
    """Angle above the horizontal (rad) and length (m) of the belt run from the bottom of a
    road wheel up around to a sprocket or idler (the external tangent below both circles,
    leaving the road wheel upwards).

    Parameters
    ----------
    wheel, pulley : (float, float)
        Centres (x, z) in m; the pulley is ahead of (front) or behind (rear) the wheel.
    wheel_radius, pulley_radius : float
        Radii (m).
    """
    (xw, zw), (xp, zp) = wheel, pulley
    dx, dz = xp - xw, zp - zw
    d = math.hypot(dx, dz)
    if d <= abs(wheel_radius - pulley_radius):
        raise DesignError("track", (wheel, pulley), "a pulley outside the road wheel")
    # direction of the centre line, then the tangent turned by asin((r_w − r_p)/d) on the
    # belt's side (the belt wraps the bottom of the wheel and the outside of the pulley)
    gamma = math.atan2(dz, abs(dx))
    beta = gamma + math.asin((wheel_radius - pulley_radius) / d)
    length = math.sqrt(d * d - (wheel_radius - pulley_radius) ** 2)
    return beta, length


@dataclass(frozen=True)
class Track:
    """What the hull models need of a track.

    Parameters
    ----------
    tension : float
        Static belt tension T (N), from the idler tensioner.
    front_angle, rear_angle : float
        Angles above the horizontal of the runs leaving the first and the last road wheel
        (rad).
    front_span, rear_span : float
        Lengths of those runs (m).
    shoe_pitch : float
        Shoe length p (m); 0: no bridging.
    """

    tension: float
    front_angle: float
    rear_angle: float
    front_span: float
    rear_span: float
    shoe_pitch: float = 0.0

    def __post_init__(self):
        check_nonnegative("track.tension", self.tension, "N")
        for name in ("front_span", "rear_span"):
            check_positive(f"track.{name}", getattr(self, name), "m")
        for name in ("front_angle", "rear_angle"):
            a = getattr(self, name)
            if not (0.0 <= a < math.pi / 2):
                raise DesignError(f"track.{name}", a, "an angle in [0, π/2) rad")
        check_nonnegative("track.shoe_pitch", self.shoe_pitch, "m")

    @property
    def end_forces(self) -> tuple[float, float]:
        """``(F_front, F_rear)``: upward belt force on the first and last road wheel (N)."""
        T = self.tension
        return T * math.sin(self.front_angle), T * math.sin(self.rear_angle)

    @property
    def end_stiffness(self) -> tuple[float, float]:
        """Geometric stiffness of the two end runs, ``T·cos²β/ℓ`` (N/m)."""
        T = self.tension
        return (
            T * math.cos(self.front_angle) ** 2 / self.front_span,
            T * math.cos(self.rear_angle) ** 2 / self.rear_span,
        )


#: Road under the belt: the running maximum of a profile over a shoe (the one
#: implementation is :func:`tracksusp.road.envelope.bridged_heights`).
shoe_bridging = bridged_heights


def with_track_tension(vehicle: Vehicle, track: Track) -> Vehicle:
    """``vehicle`` with the track's static tension and geometric stiffness at its end stations.

    The first and last stations get the run's geometric stiffness added to their wheel rate
    (``stiffness`` and, for a spring table, its slope), and their spring carries the belt
    force at rest: a spring table's forces are lowered by ``F`` (so the table balances the
    same hull load ``F`` deeper), a linear spring is given the table ``F(s) = C·s − F``.
    Everything else is unchanged.
    """
    stations = list(vehicle.stations)
    forces = track.end_forces
    stiff = track.end_stiffness
    for idx, F, k in ((0, forces[0], stiff[0]), (len(stations) - 1, forces[1], stiff[1])):
        st = stations[idx]
        C = st.stiffness + k
        if st.spring_deflection is not None:
            s = np.asarray(st.spring_deflection)
            f = np.asarray(st.spring_force) + k * (s - s[0]) - F
        else:
            static = vehicle.sprung_mass * 9.80665 / (2 * len(stations)) / st.stiffness
            s = np.linspace(-static, 4 * static + 0.5, 7)
            f = C * s - F
        stations[idx] = dataclasses.replace(
            st,
            stiffness=C,
            spring_deflection=tuple(float(v) for v in s),
            spring_force=tuple(float(v) for v in f),
        )
    return dataclasses.replace(vehicle, stations=tuple(stations))
