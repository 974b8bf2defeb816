"""The controllers' design model: the LTI hull with actuators, actuator lag, and its sampled form.

Every model-based controller (LQR, LQG, MPC) is designed on :class:`DesignModel`: the LTI
``hull_model(vehicle, dofs, wheels, actuators=stations)`` (dampers at actuated stations removed
when the actuator replaces them), extended by one first-order lag state per actuator when the
actuator bandwidth is finite::

    ẋ = A x + B_f f + B_w w + B_ẇ ẇ          (hull, x = (z, φ, ż, φ̇) for the default model)
    ḟ = (u − f)/τ                             (actuator lag, τ = 1/(2π f_b); absent if f_b = ∞)

The design state is ``X = (x, f)``; the input ``u`` is the force command (per side, N).

Sampled form (sample time ``dt``): the command is held (zero-order hold, exact) and the road
height under each corner is taken as linear between samples (first-order hold), with the road
velocity the slope of that ramp, ``ẇ = (w_{k+1} − w_k)/dt``::

    X_{k+1} = Φ X_k + Γ u_k + E0 w_k + E1 w_{k+1}

exact for a piecewise-linear road. A road with a known profile thus enters only through its
heights at the sample times (see :mod:`tracksusp.active.preview`).

Output equations: every output of the hull model (accelerations, deflections, crew points...)
as ``y = C X + D u + D_w w + D_ẇ ẇ`` (:meth:`DesignModel.output`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import control
import numpy as np
import scipy.linalg

from tracksusp.controller import ActuatorSpec
from tracksusp.errors import DesignError, check_positive
from tracksusp.lti import hull_matrices, hull_model
from tracksusp.vehicle import Vehicle

__all__ = ["DesignModel", "design_model", "design_vehicle", "foh_discretise"]


def design_vehicle(vehicle: Vehicle, actuator: ActuatorSpec) -> Vehicle:
    """The vehicle the controller sees: without the dampers its actuators replace.

    Returns ``vehicle`` itself when ``actuator.replaces_damper`` is false.
    """
    if not actuator.replaces_damper:
        return vehicle
    stations = tuple(
        dataclasses.replace(s, damper=None) if i in actuator.stations else s
        for i, s in enumerate(vehicle.stations, start=1)
    )
    return dataclasses.replace(vehicle, stations=stations)


def foh_discretise(A: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The integrals that sample ``ẋ = A x + v(t)`` exactly for a piecewise-linear ``v``.

    Parameters
    ----------
    A : ndarray, shape (n, n)
    dt : float
        Sample time (s).

    Returns
    -------
    Phi, G1, G2 : ndarray, shape (n, n)
        ``Φ = e^{A·dt}``, ``G1 = ∫_0^dt e^{As} ds`` and ``G2 = ∫_0^dt e^{As}(dt − s) ds``, so that
        for ``v(t) = v_k + (t/dt)(v_{k+1} − v_k)`` on ``[0, dt]``:
        ``x(dt) = Φ x(0) + G1 v_k + (G2/dt)(v_{k+1} − v_k)``.
    """
    n = A.shape[0]
    big = np.zeros((3 * n, 3 * n))
    big[:n, :n] = A
    big[:n, n : 2 * n] = np.eye(n)
    big[n : 2 * n, 2 * n :] = np.eye(n)
    E = scipy.linalg.expm(big * dt)
    return E[:n, :n], E[:n, n : 2 * n], E[:n, 2 * n :]


@dataclass(frozen=True, eq=False)
class DesignModel:
    """The controllers' LTI model with actuators, continuous and sampled.

    Attributes
    ----------
    vehicle : Vehicle
        The vehicle the model is built from (dampers removed where actuators replace them).
    actuator : ActuatorSpec
    dofs : tuple of str
    wheels : str
    dt : float
        Sample time (s).
    hull : control.StateSpace
        ``hull_model(vehicle, dofs, wheels, actuators=actuator.stations)``.
    states : tuple of str
        Design-state names: the hull states, then ``f[i]`` (delivered actuator force) per
        actuated corner when the actuator has a lag.
    n_hull : int
        Number of hull states (the length of ``Measurement.x``).
    n_u, n_w : int
        Number of actuators (inputs) and of road corners.
    A, Bu, Bw, Bwd : ndarray
        Continuous design model ``Ẋ = A X + Bu u + Bw w + Bwd ẇ``; shapes (n, n), (n, n_u),
        (n, n_w), (n, n_w) (for unsprung wheels ``Bwd`` is the contact damping).
    Phi, Gamma, E0, E1 : ndarray
        Sampled model ``X_{k+1} = Φ X_k + Γ u_k + E0 w_k + E1 w_{k+1}``.
    corner_x : ndarray, shape (n_w,)
        Longitudinal position of each road corner from the CG (m).
    actuated : tuple of int
        Corner index (0-based) of each actuator.
    multiplicity : ndarray, shape (n_u,)
        Physical actuators per actuator input (2 in the bounce–pitch model: both sides).
    stroke : ndarray, shape (n_w,)
        Allowed deflection magnitude per corner, ``min(jounce, rebound travel)`` (m).
    """

    vehicle: Vehicle
    actuator: ActuatorSpec
    dofs: tuple[str, ...]
    wheels: str
    dt: float
    hull: control.StateSpace
    states: tuple[str, ...]
    n_hull: int
    n_u: int
    n_w: int
    A: np.ndarray
    Bu: np.ndarray
    Bw: np.ndarray
    Bwd: np.ndarray
    Phi: np.ndarray
    Gamma: np.ndarray
    E0: np.ndarray
    E1: np.ndarray
    corner_x: np.ndarray
    actuated: tuple[int, ...]
    multiplicity: np.ndarray
    stroke: np.ndarray

    @property
    def n_x(self) -> int:
        """Number of design states."""
        return self.A.shape[0]

    @property
    def lag(self) -> bool:
        """True when the actuator lag states are part of the model."""
        return self.n_x > self.n_hull

    def output(self, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Output equation of the hull output ``name``: ``y = C X + D u + Dw w + Dwd ẇ``.

        Parameters
        ----------
        name : str
            A hull-model output name (``"z_acc"``, ``"phi_acc"``, ``"acc_driver"``,
            ``"defl[3]"``, ...) or ``"u[i]"`` for an actuator command.

        Returns
        -------
        C : ndarray, shape (n_x,)
        D : ndarray, shape (n_u,)
        Dw, Dwd : ndarray, shape (n_w,)
        """
        n_u, n_w = self.n_u, self.n_w
        if name.startswith("u["):
            labels = [s for s in self.hull.input_labels if s.startswith("u")]
            if name not in labels:
                raise DesignError("output", name, "one of " + ", ".join(labels))
            D = np.zeros(n_u)
            D[labels.index(name)] = 1.0
            return np.zeros(self.n_x), D, np.zeros(n_w), np.zeros(n_w)
        try:
            i = self.hull.output_labels.index(name)
        except ValueError:
            raise DesignError(
                "output", name, "a hull-model output (" + ", ".join(self.hull.output_labels) + ")"
            ) from None
        C0 = np.asarray(self.hull.C)[i]
        D0 = np.asarray(self.hull.D)[i]
        Dw = D0[:n_w].copy()
        Dwd = D0[n_w : 2 * n_w].copy()
        Du = D0[-n_u:].copy()
        if self.lag:
            return np.concatenate([C0, Du]), np.zeros(n_u), Dw, Dwd
        return C0.copy(), Du, Dw, Dwd

    def outputs(self, names) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Stacked :meth:`output` rows for several names: shapes (m, n_x), (m, n_u), (m, n_w)×2."""
        rows = [self.output(n) for n in names]
        return tuple(np.vstack([r[k] for r in rows]) for k in range(4))

    def state_from(self, x_hull: np.ndarray, force: np.ndarray | None = None) -> np.ndarray:
        """Design state from the hull state (``Measurement.x``) and delivered forces (N)."""
        x_hull = np.asarray(x_hull, dtype=float)
        if not self.lag:
            return x_hull
        f = np.zeros(self.n_u) if force is None or len(force) == 0 else np.asarray(force, float)
        return np.concatenate([x_hull, f])


def design_model(
    vehicle: Vehicle,
    actuator: ActuatorSpec,
    dt: float = 0.02,
    dofs=("bounce", "pitch"),
    wheels: str = "rigid",
) -> DesignModel:
    """Build the design model of ``vehicle`` with ``actuator`` sampled at ``dt``.

    Parameters
    ----------
    vehicle : Vehicle
    actuator : ActuatorSpec
        Actuated stations, force limit, bandwidth (lag) and whether they replace the dampers.
    dt : float
        Controller sample time (s).
    dofs : tuple of str
        Hull degrees of freedom of the LTI model.
    wheels : {"rigid", "unsprung"}

    Returns
    -------
    DesignModel
    """
    dt = check_positive("dt", dt, "s")
    if not isinstance(actuator, ActuatorSpec):
        raise DesignError("actuator", actuator, "an ActuatorSpec")
    for i in actuator.stations:
        if not 1 <= int(i) <= vehicle.n_stations:
            raise DesignError(
                "active.stations", i, f"a station number from 1 to {vehicle.n_stations}"
            )
    dv = design_vehicle(vehicle, actuator)
    hull = hull_model(dv, dofs, wheels, actuators=actuator.stations)
    A0 = np.asarray(hull.A)
    B0 = np.asarray(hull.B)
    n_h = A0.shape[0]
    labels = list(hull.input_labels)
    # inputs by name: w[..] (or wL/wR), wdot[..], u[..] (hull_model's order for both wheel models)
    iw = [j for j, s in enumerate(labels) if s.startswith("w") and not s.startswith("wdot")]
    iwd = [j for j, s in enumerate(labels) if s.startswith("wdot")]
    iu = [j for j, s in enumerate(labels) if s.startswith("u")]
    n_w, n_u = len(iw), len(iu)
    Bw0 = B0[:, iw]
    Bwd0 = B0[:, iwd]
    Bu0 = B0[:, iu]
    tau = actuator.time_constant
    if tau > 0.0:
        n = n_h + n_u
        A = np.zeros((n, n))
        A[:n_h, :n_h] = A0
        A[:n_h, n_h:] = Bu0
        A[n_h:, n_h:] = -np.eye(n_u) / tau
        Bu = np.vstack([np.zeros((n_h, n_u)), np.eye(n_u) / tau])
        Bw = np.vstack([Bw0, np.zeros((n_u, n_w))])
        Bwd = np.vstack([Bwd0, np.zeros((n_u, n_w))])
        states = tuple(hull.state_labels) + tuple(
            "f" + s[1:] for s in labels[-n_u:]
        )  # "u[i]" -> "f[i]"
    else:
        A, Bu, Bw, Bwd = A0, Bu0, Bw0, Bwd0
        states = tuple(hull.state_labels)
    Phi, G1, G2 = foh_discretise(A, dt)
    Gamma = G1 @ Bu
    # w ramps from w_k to w_{k+1}; wdot is the ramp's slope (constant over the interval)
    E0 = G1 @ Bw - (G2 @ Bw) / dt - (G1 @ Bwd) / dt
    E1 = (G2 @ Bw) / dt + (G1 @ Bwd) / dt
    hm = hull_matrices(dv, dofs, wheels, actuators=actuator.stations)
    geo = hm.geometry
    corner_x = np.asarray(dv.x)[geo.station]
    travel = np.array([min(s.jounce_travel, s.rebound_travel) for s in dv.stations])
    return DesignModel(
        vehicle=dv,
        actuator=actuator,
        dofs=tuple(dofs),
        wheels=wheels,
        dt=dt,
        hull=hull,
        states=states,
        n_hull=n_h,
        n_u=n_u,
        n_w=n_w,
        A=A,
        Bu=Bu,
        Bw=Bw,
        Bwd=Bwd,
        Phi=Phi,
        Gamma=Gamma,
        E0=E0,
        E1=E1,
        corner_x=corner_x,
        actuated=tuple(hm.actuated),
        multiplicity=np.asarray(geo.multiplicity)[list(hm.actuated)],
        stroke=travel[geo.station],
    )
