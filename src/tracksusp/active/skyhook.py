"""Skyhook: a semi-active damper law (Karnopp, Crosby and Harwood 1974), the usual baseline.

A controllable damper can only dissipate: its force on the hull is ``F = −c·ḋ`` with ``ḋ`` the
suspension deflection rate (extension positive) and the coefficient ``c`` limited to
``[c_min, c_max]``. The skyhook law asks for the force of a damper tied to the sky,
``F_sky = −c_sky·v_h`` (``v_h`` the absolute vertical velocity of the hull point above the
station); when that force opposes the deflection rate (``F_sky·ḋ < 0``, so a damper can
produce it) the coefficient is ``c = c_sky·v_h/ḋ`` clipped to ``[c_min, c_max]``; otherwise
the damper is set to ``c_min``. The force is therefore always within
``[c_min, c_max]·|ḋ|`` in magnitude and always dissipative.

The skyhook dampers replace the passive dampers at their stations (``replaces_damper``).
"""

from __future__ import annotations

import numpy as np

from tracksusp.controller import ActuatorSpec, Controller, Measurement
from tracksusp.errors import DesignError, check_nonnegative, check_positive
from tracksusp.geometry import hull_geometry
from tracksusp.vehicle import Vehicle

__all__ = ["Skyhook", "skyhook_force"]


def skyhook_force(v_hull, defl_dot, c_sky: float, c_min: float, c_max: float) -> np.ndarray:
    """The semi-active skyhook force on the hull (N) per damper.

    Parameters
    ----------
    v_hull : array_like
        Absolute vertical velocity of the hull point above each damper (m/s, up positive).
    defl_dot : array_like
        Suspension deflection rate (m/s, extension positive).
    c_sky, c_min, c_max : float
        Skyhook gain and the damper's coefficient range (N·s/m).

    Returns
    -------
    ndarray
        ``−c·ḋ`` with ``c ∈ [c_min, c_max]`` (see the module docstring).
    """
    v = np.asarray(v_hull, dtype=float)
    dd = np.asarray(defl_dot, dtype=float)
    want = -c_sky * v
    possible = want * dd < 0.0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        c = np.where(possible, np.abs(want) / np.where(dd == 0.0, 1.0, np.abs(dd)), c_min)
    c = np.clip(c, c_min, c_max)
    return -c * dd


class Skyhook(Controller):
    """Semi-active skyhook dampers at the given stations (replacing the passive dampers).

    Parameters
    ----------
    vehicle : Vehicle
    c_sky : float
        Skyhook gain (N·s/m), per damper (per side).
    c_min, c_max : float
        Damper coefficient range (N·s/m).
    stations : iterable of int, optional
        1-based stations with a controllable damper; default the vehicle's damper stations
        (all stations if it has none).
    force_limit : float, optional
        Largest damper force (N); default ``c_max`` × 1 m/s.
    bandwidth_hz : float
        Valve bandwidth (first-order lag, Hz); ``inf`` for an ideal valve.
    dt : float
        Sample time (s).
    dofs, wheels
        Model whose state ``Measurement.x`` carries (for the hull velocities).
    """

    name = "skyhook"

    def __init__(
        self,
        vehicle: Vehicle,
        c_sky: float = 30e3,
        c_min: float = 1e3,
        c_max: float = 40e3,
        stations=None,
        force_limit: float | None = None,
        bandwidth_hz: float = float("inf"),
        dt: float = 0.02,
        dofs=("bounce", "pitch"),
        wheels: str = "rigid",
        name: str = "skyhook",
    ):
        self.c_sky = check_nonnegative("c_sky", c_sky, "N·s/m")
        self.c_min = check_nonnegative("c_min", c_min, "N·s/m")
        self.c_max = check_positive("c_max", c_max, "N·s/m")
        if self.c_min > self.c_max:
            raise DesignError("c_min", c_min, f"at most c_max = {c_max:g} N·s/m")
        if stations is None:
            stations = vehicle.damper_stations or tuple(range(1, vehicle.n_stations + 1))
        stations = tuple(sorted(int(s) for s in stations))
        for s in stations:
            if not 1 <= s <= vehicle.n_stations:
                raise DesignError("stations", s, f"a station from 1 to {vehicle.n_stations}")
        limit = self.c_max * 1.0 if force_limit is None else force_limit
        self.actuator = ActuatorSpec(stations, limit, bandwidth_hz, replaces_damper=True)
        self.dt = check_positive("dt", dt, "s")
        self.dofs = tuple(dofs)
        self.wheels = wheels
        self.name = name
        geo = hull_geometry(vehicle, dofs)
        self._corners = np.array(
            [c for c in range(geo.n_corners) if geo.station[c] + 1 in stations]
        )
        self._G = geo.G[self._corners]
        nq = geo.n_dofs
        n_p = nq + (geo.n_corners if wheels == "unsprung" else 0)
        self._vel = slice(n_p, n_p + nq)
        self._steps = 0

    def reset(self) -> None:
        self._steps = 0

    def force(self, m: Measurement) -> np.ndarray:
        x = np.asarray(m.x, dtype=float)
        v_hull = self._G @ x[self._vel]
        dd = np.asarray(m.defl_dot, dtype=float)[self._corners]
        f = skyhook_force(v_hull, dd, self.c_sky, self.c_min, self.c_max)
        self._steps += 1
        lim = self.actuator.force_limit
        return np.clip(f, -lim, lim)

    def stats(self) -> dict:
        return {"steps": self._steps}
