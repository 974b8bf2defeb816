"""The controller/plant interface shared by the simulator, the studies and every controller.

The simulator (:mod:`tracksusp.sim`) calls a controller at its sample time ``dt`` (zero-order
hold in between) with a :class:`Measurement` and applies the returned per-side forces at the
actuated corners: ``force = controller.step(measurement)`` (:meth:`Controller.step`, the same
as :meth:`Controller.force`). The forces go through the plant's actuator model
(:class:`ActuatorSpec`: force limit, first-order lag) before they reach hull and wheel. A
user's own loop drives the plant one sample at a time in the manner of do-mpc's ``make_step``::

    loop = tracksusp.sim.closed_loop(vehicle, road, speed, duration, controller=c)
    y = loop.measurement
    while not loop.done:
        y = loop.make_step(c.step(y))
    traj = loop.trajectory()

This module sits below both the simulator and the controllers (:mod:`tracksusp.active`): it
depends on :mod:`tracksusp.errors` only.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tracksusp.errors import DesignError, check_nonnegative, check_positive

__all__ = ["ActuatorSpec", "Measurement", "Controller", "Passive"]


@dataclass(frozen=True)
class ActuatorSpec:
    """Force actuators in parallel with the passive spring (and, optionally, instead of the damper).

    Parameters
    ----------
    stations : tuple of int
        1-based stations with an actuator (on both sides).
    force_limit : float
        Largest force magnitude per actuator (N).
    bandwidth_hz : float
        First-order lag corner frequency of the force response (Hz); ``inf`` for an ideal actuator.
    replaces_damper : bool
        If true, the passive dampers at the actuated stations are removed.
    """

    stations: tuple[int, ...]
    force_limit: float
    bandwidth_hz: float = float("inf")
    replaces_damper: bool = False

    def __post_init__(self):
        if not self.stations:
            raise DesignError("active.stations", self.stations, "at least one station number")
        check_positive("active.force_limit", self.force_limit, "N")
        if self.bandwidth_hz != float("inf"):
            check_positive("active.bandwidth_hz", self.bandwidth_hz, "Hz")

    @property
    def time_constant(self) -> float:
        """Actuator lag time constant 1/(2π f_b) (s); 0 for an ideal actuator."""
        return 0.0 if self.bandwidth_hz == float("inf") else 1.0 / (2 * np.pi * self.bandwidth_hz)


@dataclass(frozen=True)
class Measurement:
    """What a controller sees at one sample.

    Attributes
    ----------
    t : float
        Time (s).
    x : ndarray, shape (n_x,)
        State of the controller's LTI model ``hull_model(vehicle, dofs, wheels, actuators)`` in its
        state order (``z, phi[, psi][, y...], z_dot, phi_dot[, ...]``), taken from the plant as
        deviations from static equilibrium. (Controllers that must not use the full state, such
        as LQG, read the sensor fields instead.)
    w, wdot : ndarray, shape (n_corners,)
        Road height and velocity under each corner now (m, m/s).
    defl, defl_dot : ndarray, shape (n_corners,)
        Suspension deflection from static (extension positive) and its rate (m, m/s).
    hull_acc : ndarray, shape (n_dofs,)
        Hull accelerations (z̈, φ̈[, ψ̈]) at the previous integration step (m/s², rad/s²).
    force : ndarray, shape (n_actuated_corners,)
        Actuator forces currently delivered (after lag and limit) (N).
    preview : callable
        ``preview(tau)`` with ``tau`` an array of look-ahead times (s, ≥ 0) returns ``(w, wdot)``,
        each of shape (len(tau), n_corners): the road under every corner at ``t + tau`` (a
        perfect look-ahead sensor; controllers restrict themselves to what their sensor sees).
    speed : float
        Vehicle speed (m/s).
    """

    t: float
    x: np.ndarray
    w: np.ndarray
    wdot: np.ndarray
    defl: np.ndarray
    defl_dot: np.ndarray
    hull_acc: np.ndarray
    force: np.ndarray
    preview: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
    speed: float


class Controller:
    """Base class of all controllers.

    Subclasses set :attr:`name`, :attr:`dt` and :attr:`actuator` and implement :meth:`force`
    (or :meth:`step`: each defaults to the other).

    Attributes
    ----------
    name : str
        Short name used in tables (``"passive"``, ``"skyhook"``, ``"lqr"``, ``"mpc"``).
    dt : float
        Sample time (s); the simulator holds the force between samples.
    actuator : ActuatorSpec or None
        The actuators this controller drives (None: passive vehicle).
    dofs, wheels : tuple of str, str
        The LTI model the controller was designed on (``Measurement.x`` uses its state order).
    """

    name: str = "controller"
    dt: float = 0.02
    actuator: ActuatorSpec | None = None
    dofs: tuple[str, ...] = ("bounce", "pitch")
    wheels: str = "rigid"

    def reset(self) -> None:
        """Forget internal state (estimator, warm start) before a new run."""

    def force(self, m: Measurement) -> np.ndarray:
        """Actuator force command per actuated corner (N), shape (n_actuated_corners,).

        Parameters
        ----------
        m : Measurement
            What the controller sees at this sample.

        Returns
        -------
        ndarray, shape (n_actuated_corners,)
            Per-side force command (N, + pushes the hull up), before the actuator's limit.
        """
        if type(self).step is not Controller.step:  # a subclass written against step()
            return self.step(m)
        raise NotImplementedError(f"{type(self).__name__} implements neither force() nor step()")

    def step(self, m: Measurement) -> np.ndarray:
        """One controller sample: the force command for the measurement ``m`` (N).

        The public one-step API, in the spirit of do-mpc's ``make_step``: the simulator's loop
        (:class:`tracksusp.sim.ClosedLoop`) calls ``step`` once per controller sample, and so
        can a user's own loop. The same as :meth:`force` (subclasses override either).

        Parameters
        ----------
        m : Measurement

        Returns
        -------
        ndarray, shape (n_actuated_corners,)
            Per-side force command (N).
        """
        return self.force(m)

    def stats(self) -> dict:
        """Run statistics for the trajectory (e.g. ``{"fallbacks": 3}``); empty by default."""
        return {}


class Passive(Controller):
    """The passive vehicle: no actuator, no force (the simulator treats it like ``None``)."""

    name = "passive"

    def __init__(self, dt: float = 0.02):
        self.dt = check_nonnegative("dt", dt, "s") or 0.02

    def force(self, m: Measurement) -> np.ndarray:
        return np.zeros(0)
