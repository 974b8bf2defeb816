"""Semi-active damper controllers: each sample they command a damping coefficient.

The damper (:mod:`tracksusp.semi_active_damper`) gives the hull the force ``F = −c·ḋ``,
``c ∈ [c_min, c_max]``, with ``ḋ`` the stroke velocity (extension positive); the plant
evaluates it continuously, so whatever a controller commands the damper only dissipates. The
controllers below differ in the coefficient they ask for (per damper, ``v_h`` the absolute
vertical velocity of the hull point above it, ``v_w = v_h − ḋ`` the wheel's):

==========================  ====================================================================
:class:`OnOffSkyhook`       ``c_max`` when ``v_h·ḋ > 0`` (a sky damper's force ``−c v_h`` is one
                            the damper can give), else ``c_min`` (Karnopp et al. 1974)
:class:`SkyhookDamper`      continuous skyhook: ``c = c_sky·v_h/ḋ`` clipped, when ``v_h·ḋ > 0``
:class:`Groundhook`         the wheel tied to the ground: ``c = −c_gnd·v_w/ḋ`` clipped, when
                            ``v_w·ḋ < 0`` (road holding, Valášek et al. 1997)
:class:`ClippedLQR`         clipped-optimal (Dyke et al. 1996): the active LQR's force ``F``
                            projected onto what the damper can give, ``c = clip(−F/ḋ)``
:class:`SemiActiveMPC`      the MPC with force bounds ``F ∈ [−c_max ḋ, −c_min ḋ]`` (sorted) from
                            the stroke velocity measured at each sample (still a QP)
==========================  ====================================================================

Outside those conditions each law sets ``c_min`` (the damper as soft as it goes). With
``ḋ = 0`` no coefficient gives a force, and ``c_min`` is commanded.

The clipped LQR and the semi-active MPC are designed on the LTI model with a force actuator
in place of the passive damper at the semi-active stations (``replaces_damper``): the force
they ask for is the damper's whole force.
"""

from __future__ import annotations

import numpy as np

from tracksusp.active.lqr import LQR
from tracksusp.active.mpc import MPC
from tracksusp.controller import ActuatorSpec, Controller, Measurement
from tracksusp.errors import DesignError, check_nonnegative, check_positive
from tracksusp.geometry import hull_geometry
from tracksusp.semi_active_damper import SemiActiveSpec
from tracksusp.vehicle import Vehicle

__all__ = [
    "SemiActiveController",
    "OnOffSkyhook",
    "SkyhookDamper",
    "Groundhook",
    "ClippedLQR",
    "SemiActiveMPC",
    "project_force",
    "force_bounds",
    "design_actuator",
]

#: Default sample time of the semi-active controllers (s): valves and their electronics run at
#: 0.5-1 kHz; 2 ms is also the comparison's output step.
SEMI_DT = 2.0e-3


def project_force(force, defl_dot, c_min: float, c_max: float) -> np.ndarray:
    """The coefficient whose damper force is closest to ``force`` (N·s/m).

    ``c = clip(−F/ḋ, c_min, c_max)``: the force ``−c·ḋ`` of the damper is then the point of
    the interval it can give (``[−c_max ḋ, −c_min ḋ]`` sorted) nearest to ``F``. With
    ``ḋ = 0`` every coefficient gives no force: ``c_min``.

    Parameters
    ----------
    force : array_like
        Wanted force on the hull per damper (N, up positive).
    defl_dot : array_like
        Stroke velocity per damper (m/s, extension positive).
    c_min, c_max : float
        Coefficient range (N·s/m).
    """
    f = np.asarray(force, dtype=float)
    v = np.asarray(defl_dot, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        c = np.where(v != 0.0, -f / np.where(v != 0.0, v, 1.0), c_min)
    return np.clip(c, c_min, c_max)


def force_bounds(defl_dot, c_min: float, c_max: float) -> tuple[np.ndarray, np.ndarray]:
    """The forces a damper can give at stroke velocity ``ḋ``: ``(lo, hi)`` (N), the interval
    ``[−c_max ḋ, −c_min ḋ]`` sorted."""
    v = np.asarray(defl_dot, dtype=float)
    a, b = -c_max * v, -c_min * v
    return np.minimum(a, b), np.maximum(a, b)


def design_actuator(spec: SemiActiveSpec, force_limit: float | None = None) -> ActuatorSpec:
    """The force actuator the clipped LQR and the semi-active MPC are designed with.

    At the semi-active stations, replacing the passive dampers, with the valve's bandwidth as
    the force lag; ``force_limit`` (N) sets Bryson's force scale and the MPC's force bound
    (default ``spec.force_limit`` = ``c_max`` × 1 m/s).
    """
    lim = spec.force_limit if force_limit is None else force_limit
    return ActuatorSpec(spec.stations, lim, spec.bandwidth_hz, True)


class SemiActiveController(Controller):
    """Base of the semi-active controllers: :meth:`step` returns coefficients (N·s/m).

    Subclasses implement :meth:`coefficient`. The helpers :meth:`hull_velocity` and
    :meth:`stroke_velocity` read the damper corners of the controller's model from a
    :class:`~tracksusp.controller.Measurement`.

    Parameters
    ----------
    vehicle : Vehicle
    spec : SemiActiveSpec
    dt : float
        Sample time (s).
    dofs, wheels
        The model whose state ``Measurement.x`` carries.
    name : str
    """

    def __init__(
        self,
        vehicle: Vehicle,
        spec: SemiActiveSpec,
        dt: float = SEMI_DT,
        dofs=("bounce", "pitch"),
        wheels: str = "rigid",
        name: str = "semi_active",
    ):
        if not isinstance(spec, SemiActiveSpec):
            raise DesignError("spec", spec, "a SemiActiveSpec (tracksusp.semi_active_damper)")
        for s in spec.stations:
            if not 1 <= s <= vehicle.n_stations:
                raise DesignError(
                    "semi_active.stations", s, f"a station from 1 to {vehicle.n_stations}"
                )
        self.actuator = spec
        self.spec = spec
        self.dt = check_positive("dt", dt, "s")
        self.dofs = tuple(dofs)
        self.wheels = wheels
        self.name = name
        geo = hull_geometry(vehicle, self.dofs)
        self._corners = np.array(
            [c for c in range(geo.n_corners) if geo.station[c] + 1 in spec.stations]
        )
        self._G = geo.G[self._corners]
        nq = geo.n_dofs
        n_p = nq + (geo.n_corners if wheels == "unsprung" else 0)
        self._vel = slice(n_p, n_p + nq)
        self._steps = 0
        self._at_max = 0

    def hull_velocity(self, m: Measurement) -> np.ndarray:
        """Absolute vertical velocity of the hull above each damper (m/s, linear geometry)."""
        return self._G @ np.asarray(m.x, dtype=float)[self._vel]

    def stroke_velocity(self, m: Measurement) -> np.ndarray:
        """Stroke velocity ḋ of each damper (m/s, extension positive)."""
        return np.asarray(m.defl_dot, dtype=float)[self._corners]

    def coefficient(self, m: Measurement) -> np.ndarray:
        """The commanded coefficient per damper (N·s/m)."""
        raise NotImplementedError

    def reset(self) -> None:
        self._steps = 0
        self._at_max = 0

    def force(self, m: Measurement) -> np.ndarray:
        """The damper command (N·s/m, named ``force`` for the Controller interface)."""
        c = self.spec.clip(self.coefficient(m))
        self._steps += 1
        if np.any(c >= self.spec.c_max):
            self._at_max += 1
        return c

    def stats(self) -> dict:
        return {"steps": self._steps, "c_max_steps": self._at_max}


class OnOffSkyhook(SemiActiveController):
    """On-off skyhook: ``c_max`` when ``v_h·ḋ > 0``, else ``c_min``."""

    def __init__(
        self,
        vehicle,
        spec,
        dt=SEMI_DT,
        dofs=("bounce", "pitch"),
        wheels="rigid",
        *,
        name="onoff_skyhook",
    ):
        super().__init__(vehicle, spec, dt, dofs, wheels, name)

    def coefficient(self, m: Measurement) -> np.ndarray:
        on = self.hull_velocity(m) * self.stroke_velocity(m) > 0.0
        return np.where(on, self.spec.c_max, self.spec.c_min)


class SkyhookDamper(SemiActiveController):
    """Continuous skyhook: ``c = clip(c_sky·v_h/ḋ)`` when ``v_h·ḋ > 0``, else ``c_min``.

    Parameters
    ----------
    c_sky : float
        Sky damper coefficient (N·s/m); default ``c_max``.
    """

    def __init__(
        self,
        vehicle,
        spec,
        c_sky=None,
        dt=SEMI_DT,
        dofs=("bounce", "pitch"),
        wheels="rigid",
        *,
        name="skyhook_sa",
    ):
        super().__init__(vehicle, spec, dt, dofs, wheels, name)
        self.c_sky = spec.c_max if c_sky is None else check_nonnegative("c_sky", c_sky, "N·s/m")

    def coefficient(self, m: Measurement) -> np.ndarray:
        vh, dd = self.hull_velocity(m), self.stroke_velocity(m)
        return np.where(vh * dd > 0.0, project_force(-self.c_sky * vh, dd, 0.0, np.inf), 0.0)


class Groundhook(SemiActiveController):
    """Groundhook: ``c = clip(−c_gnd·v_w/ḋ)`` when ``v_w·ḋ < 0``, else ``c_min``.

    The wheel velocity is ``v_w = v_h − ḋ`` (the wheel follows the road when rigid).

    Parameters
    ----------
    c_gnd : float
        Ground damper coefficient (N·s/m); default ``c_max``.
    """

    def __init__(
        self,
        vehicle,
        spec,
        c_gnd=None,
        dt=SEMI_DT,
        dofs=("bounce", "pitch"),
        wheels="rigid",
        *,
        name="groundhook",
    ):
        super().__init__(vehicle, spec, dt, dofs, wheels, name)
        self.c_gnd = spec.c_max if c_gnd is None else check_nonnegative("c_gnd", c_gnd, "N·s/m")

    def coefficient(self, m: Measurement) -> np.ndarray:
        vh, dd = self.hull_velocity(m), self.stroke_velocity(m)
        vw = vh - dd
        # the hull feels the reaction of the ground damper's force −c_gnd·v_w on the wheel
        return np.where(vw * dd < 0.0, project_force(self.c_gnd * vw, dd, 0.0, np.inf), 0.0)


class ClippedLQR(SemiActiveController):
    """Clipped-optimal control: the active LQR's force projected onto the damper's range.

    ``c = clip(−F/ḋ, c_min, c_max)`` with ``F = lqr.step(m)`` (:func:`project_force`): where
    ``−F/ḋ`` is within range the damper gives the LQR's force exactly at the sample.

    Parameters
    ----------
    lqr : LQR
        The active LQR, designed with a force actuator at the semi-active stations replacing
        their dampers (:func:`design_actuator`); its ``dt``, ``dofs`` and ``wheels`` are used.
    spec : SemiActiveSpec
    vehicle : Vehicle
    name : str
    """

    def __init__(self, lqr: LQR, spec: SemiActiveSpec, vehicle: Vehicle, *, name="clipped_lqr"):
        if not isinstance(lqr, LQR):
            raise DesignError("lqr", lqr, "a tracksusp.active.LQR")
        if tuple(lqr.actuator.stations) != tuple(spec.stations):
            raise DesignError(
                "lqr.actuator.stations", lqr.actuator.stations, f"the dampers' {spec.stations}"
            )
        super().__init__(vehicle, spec, lqr.dt, lqr.dofs, lqr.wheels, name)
        self.lqr = lqr
        self.last_force = None

    def reset(self) -> None:
        super().reset()
        self.lqr.reset()

    def coefficient(self, m: Measurement) -> np.ndarray:
        f = self.lqr.step(m)
        self.last_force = f
        return project_force(f, self.stroke_velocity(m), self.spec.c_min, self.spec.c_max)


class SemiActiveMPC(MPC):
    """The MPC with the damper's force bounds at the measured stroke velocities.

    At each sample the force bounds of the first ``hold`` stages of the horizon are
    ``[−c_max ḋ, −c_min ḋ]`` (sorted, within ``±force_limit`` of the design actuator) at the
    stroke velocity ``ḋ`` measured now (the QP's Hessian and constraint matrix stay the
    precomputed ones; only its bounds change, so it stays a QP). The measured velocity is a
    fair prediction for a short time only (a quarter period of the 1-2 Hz hull modes is
    0.12-0.25 s); later stages keep the design actuator's ``±force_limit`` (the plan is
    re-made every sample, and only its first move is applied). The first planned
    force is applied as the coefficient ``clip(−F₀/ḋ)`` (:func:`project_force`; exact when the
    plan is feasible, the nearest force when the MPC fell back to the LQR).

    Parameters
    ----------
    vehicle : Vehicle
    spec : SemiActiveSpec
    actuator : ActuatorSpec, optional
        The design actuator (default :func:`design_actuator` of ``spec``).
    hold : float
        Time over which the measured stroke velocity bounds the plan (s); default 0.1 s
        (at least one stage).
    **options
        Those of :class:`~tracksusp.active.mpc.MPC` (``weights``, ``dt``, ``horizon``,
        ``preview``, ``solver``, ``dofs``, ``wheels``...).

    Attributes
    ----------
    last_bounds : tuple of ndarray or None
        ``(lo, hi)`` (N) of the last solve, per damper.
    """

    def __init__(
        self,
        vehicle: Vehicle,
        spec: SemiActiveSpec,
        actuator=None,
        *,
        hold: float = 0.1,
        name="mpc_sa",
        **options,
    ):
        if not isinstance(spec, SemiActiveSpec):
            raise DesignError("spec", spec, "a SemiActiveSpec (tracksusp.semi_active_damper)")
        act = design_actuator(spec) if actuator is None else actuator
        super().__init__(vehicle, act, name=name, **options)
        self.design_actuator = act
        self.spec = spec
        self._semi = SemiActiveController(vehicle, spec, self.dt, self.dofs, self.wheels, name)
        self._v = None
        self.last_bounds = None
        self.last_force = None
        hold = check_positive("hold", hold, "s")
        self.hold = int(min(self.horizon, max(1, round(hold / self.dt))))
        self.actuator = spec

    # the loop takes the command range from ``actuator``: the semi-active spec
    @property
    def actuator(self):
        return getattr(self, "_actuator_now", None)

    @actuator.setter
    def actuator(self, value):
        self._actuator_now = value

    def qp_data(self, X, xi, speed) -> dict:
        data = super().qp_data(X, xi, speed)
        if self._v is None:
            return data
        L = self.layout
        lim = self.design_actuator.force_limit
        lo, hi = force_bounds(self._v, self.spec.c_min, self.spec.c_max)
        lo, hi = np.clip(lo, -lim, lim), np.clip(hi, -lim, lim)
        self.last_bounds = (lo, hi)
        idx = L.u_index[: self.hold]  # (hold, n_u)
        zs = L.zscale[idx]
        lbx, ubx = data["lbx"].copy(), data["ubx"].copy()
        lbx[idx] = lo[None, :] / zs
        ubx[idx] = hi[None, :] / zs
        data["lbx"], data["ubx"] = lbx, ubx
        return data

    def force(self, m: Measurement) -> np.ndarray:
        """The damper command (N·s/m): the first planned force as a coefficient."""
        self._v = self._semi.stroke_velocity(m)
        self.actuator = self.design_actuator  # MPC.force clips to its force limit
        try:
            f = super().force(m)
        finally:
            self.actuator = self.spec
        self.last_force = f
        return project_force(f, self._v, self.spec.c_min, self.spec.c_max)
