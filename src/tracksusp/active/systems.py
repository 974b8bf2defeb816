"""The linear controllers as python-control systems with named signals.

The controllers of :mod:`tracksusp.active` are called back by the simulator; this module gives
the same control laws as ``control.StateSpace`` objects (``control.NonlinearIOSystem`` where a
saturation or the semi-active law matters) whose signal names match
:func:`tracksusp.lti.hull_model`'s, so that ``control.interconnect`` closes the loop by name::

    plant = plant_system(vehicle, lqr)             # hull + actuator lag, sampled at lqr.dt
    ctrl = controller_system(lqr)                  # u_cmd = −K X
    loop = control.interconnect([plant, ctrl], inplist=[...], outlist=["phi", "u_cmd[1]"], ...)

Signals (1-based stations, as in :mod:`tracksusp.linear.hull`):

================ =============================================================== =========
name             meaning                                                         unit
================ =============================================================== =========
``u_cmd[i]``     force command of the actuator at station i (controller output)  N
``u[i]``         delivered actuator force (hull input; actuator-lag output)      N
``z``, ``phi``,  hull states (and ``y[i]``, ``y_dot[i]`` for unsprung wheels):   SI
``z_dot``, ...   the feedback of LQR and skyhook
``w[i]``         road height under station i now                                 m
``xi[j]``        road height at preview point j (LQR with preview, see below)    m
``phi_dot``,     the LQG's sensors (gyro, accelerometer, potentiometers; with a  SI
``z_acc``,       lag, the load cells ``u[i]``)
``defl[i]``
================ =============================================================== =========

Which controller is which system:

* :func:`lqr_system` -- a static discrete gain (``dt = lqr.dt``) ``u_cmd = −K X − K_ξ ξ``;
  a ``NonlinearIOSystem`` with the command clipped to ``±force_limit`` when
  ``saturate=True`` (the simulator clips every command, so the clipped system is the one that
  matches a saturated run; the linear analyses use the unclipped ``StateSpace``).
* :func:`lqg_system` -- a discrete ``StateSpace`` with the Kalman filter's states (the current
  estimator of :class:`~tracksusp.active.lqg.LQG`, noise-free: add the sensor noise to its
  inputs), and the previous command as states when the sensors see it (ideal actuator).
* :func:`mpc_unconstrained_system` -- the law the MPC runs while no constraint binds: its
  terminal cost is the discrete Riccati solution, so its first move is the LQR feedback
  ``−K X`` (plus a road feed-forward that does not move the poles); the MPC itself, with its
  constraints, is a nonlinear law and has no system here.
* :func:`skyhook_system` -- the skyhook's linear (active, ideal) limit
  ``u_cmd = −c_sky·v_hull`` as a static gain; the semi-active law itself
  (:func:`~tracksusp.active.skyhook.skyhook_force`, dissipative, clipped) is nonlinear and is
  :func:`skyhook_semiactive_system` (a ``NonlinearIOSystem``). Margins and poles refer to the
  linear limit, which is what the semi-active damper delivers while it can.

Preview. The preview LQR's law at sample ``k`` is ``u_k = −K X_k − K_ξ ξ_k`` with ``ξ_k`` the
road heights at the preview points of :func:`~tracksusp.active.preview.road_preview` (points
fixed to the hull, ``V·dt`` apart, from the rear corner to the sensor's reach; points past the
reach read the height at the reach, :meth:`RoadPreview.from_profile`). The system takes these
heights as inputs ``xi[0..M]`` (0-based as the points ``p_j`` of
:mod:`~tracksusp.active.preview`), which is exactly what the controller reads from its
sensor every sample. (A shift register fed by the height at the reach is the controller's
*prediction* model ``S``; it reproduces the read heights only for the points more than one
``V·dt`` behind the reach, not for the last one or two, so it is not used as the input.) With
``preview="none"`` ``ξ`` is the road under the corners now and the inputs are ``w[i]``, the
plant's own road inputs, so one external road signal drives both. The preview gain depends on
the speed: without ``speed`` the system is the feedback part alone (what poles and margins
need).

The plant (:func:`plant_system`): :func:`~tracksusp.lti.hull_model` of the vehicle the
controller drives (dampers removed where the actuators replace them,
:func:`~tracksusp.active.model.design_vehicle`) and the actuator lag ``u_cmd → u``
(:func:`actuator_system`), sampled at the controller's ``dt`` with a zero-order hold. The hold
is exact for the command (the simulator holds it too) and for the loop, so poles, margins and
a flat-road response are exact; the road inputs ``w``, ``wdot`` are held as well, which is an
approximation of a moving road (use the continuous plant, ``dt=0``, for road responses).
"""

from __future__ import annotations

import control
import numpy as np

from tracksusp.active.lqg import LQG
from tracksusp.active.lqr import LQR
from tracksusp.active.model import design_vehicle
from tracksusp.active.mpc import MPC
from tracksusp.active.skyhook import Skyhook, skyhook_force
from tracksusp.controller import ActuatorSpec, Controller
from tracksusp.errors import DesignError, check_nonnegative
from tracksusp.geometry import hull_geometry
from tracksusp.lti import dot_name, hull_model
from tracksusp.vehicle import Vehicle

__all__ = [
    "actuator_system",
    "plant_system",
    "controller_system",
    "lqr_system",
    "lqg_system",
    "skyhook_system",
    "skyhook_semiactive_system",
    "mpc_unconstrained_system",
    "has_system",
    "command_names",
    "force_names",
]


def force_names(hull: control.StateSpace) -> list[str]:
    """The delivered-force inputs ``u[..]`` of a hull model, in its order."""
    return [s for s in hull.input_labels if s.startswith("u")]


def command_names(forces) -> list[str]:
    """``u[i]`` → ``u_cmd[i]`` (``uL[1]`` → ``u_cmdL[1]``), the simulator's trajectory names."""
    return ["u_cmd" + s[1:] for s in forces]


def actuator_system(actuator: ActuatorSpec, forces, dt: float = 0.0) -> control.StateSpace:
    """The actuators: command ``u_cmd[i]`` → delivered force ``u[i]`` (a first-order lag).

    Parameters
    ----------
    actuator : ActuatorSpec
        Its ``time_constant`` τ = 1/(2π f_b); an ideal actuator (τ = 0) is the identity.
    forces : list of str
        Names of the delivered forces (``hull.input_labels`` starting with ``u``).
    dt : float
        0 for continuous time; a sample time (s) samples the lag with a zero-order hold.

    Returns
    -------
    control.StateSpace
        States ``f[i]`` (delivered forces, N) when τ > 0, ``ḟ = (u_cmd − f)/τ``.
    """
    forces = list(forces)
    n = len(forces)
    tau = actuator.time_constant
    cmds = command_names(forces)
    if tau > 0.0:
        sys = control.ss(
            -np.eye(n) / tau,
            np.eye(n) / tau,
            np.eye(n),
            np.zeros((n, n)),
            states=["f" + s[1:] for s in forces],
            inputs=cmds,
            outputs=forces,
            name="actuators",
        )
        if dt:
            sys = _sampled(sys, dt, "actuators")
        return sys
    return control.ss(
        [], [], [], np.eye(n), inputs=cmds, outputs=forces, name="actuators", dt=dt or 0
    )


def _sampled(sys: control.StateSpace, dt: float, name: str) -> control.StateSpace:
    sd = control.sample_system(sys, dt, method="zoh")
    return control.ss(
        sd.A,
        sd.B,
        sd.C,
        sd.D,
        dt,
        states=list(sys.state_labels),
        inputs=list(sys.input_labels),
        outputs=list(sys.output_labels),
        name=name,
    )


def plant_system(
    vehicle: Vehicle,
    controller: Controller,
    dt: float | None = None,
    hold: bool = False,
    name: str = "plant",
) -> control.StateSpace:
    """The linear plant a controller drives: hull and actuators, with named signals.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle driven (the controller may have been designed on another one).
    controller : Controller
        Supplies the actuators (``controller.actuator``), ``dofs``, ``wheels`` and ``dt``.
    dt : float, optional
        Sample time (s); default ``controller.dt``; 0 for the continuous plant.
    hold : bool
        Sampled plant only: take the outputs as the simulator's measurement does, with the
        delivered force held from the previous sample (states ``u_held[i]``, one sample of
        delay of the command). It matters only for outputs with force feedthrough
        (accelerations, ``force[i]``) and an ideal actuator; :func:`lqg_system` needs it then
        (without it its accelerometer input and its command close an algebraic loop, which
        ``control.interconnect`` refuses, and the simulator does not have: it measures before
        the new command is applied).

    Returns
    -------
    control.StateSpace
        Inputs ``w[..]``, ``wdot[..]`` and ``u_cmd[..]``; outputs the hull model's outputs and
        the delivered forces ``u[..]``; states the hull's and ``f[..]`` (actuator lag).
    """
    act = _actuator(controller)
    dt = controller.dt if dt is None else check_nonnegative("dt", dt, "s")
    dv = design_vehicle(vehicle, act)
    hull = hull_model(dv, controller.dofs, controller.wheels, actuators=act.stations)
    forces = force_names(hull)
    acts = actuator_system(act, forces)
    road = [s for s in hull.input_labels if not s.startswith("u")]
    outputs = list(hull.output_labels) + forces
    cont = control.interconnect(
        [hull, acts],
        inplist=road + command_names(forces),
        inputs=road + command_names(forces),
        outlist=outputs,
        outputs=outputs,
        check_unused=False,
        name=name,
    )
    cont = control.ss(
        cont.A,
        cont.B,
        cont.C,
        cont.D,
        states=list(hull.state_labels) + list(acts.state_labels),
        inputs=list(cont.input_labels),
        outputs=outputs,
        name=name,
    )
    if not dt:
        return cont
    sd = _sampled(cont, dt, name)
    n_u = len(forces)
    D = np.asarray(sd.D)
    if not hold or not np.any(D[:, -n_u:]):
        return sd
    # the outputs see the force applied over the previous sample: x⁺ = Φx + Γu, h⁺ = u,
    # y = Cx + D_road r + D_u h
    A, B, C = np.asarray(sd.A), np.asarray(sd.B), np.asarray(sd.C)
    n_x, n_r = A.shape[0], B.shape[1] - n_u
    A2 = np.block([[A, np.zeros((n_x, n_u))], [np.zeros((n_u, n_x + n_u))]])
    B2 = np.vstack([B, np.hstack([np.zeros((n_u, n_r)), np.eye(n_u)])])
    C2 = np.hstack([C, D[:, -n_u:]])
    D2 = np.hstack([D[:, :n_r], np.zeros((D.shape[0], n_u))])
    return control.ss(
        A2,
        B2,
        C2,
        D2,
        dt,
        states=list(sd.state_labels) + ["u_held" + s[1:] for s in forces],
        inputs=list(sd.input_labels),
        outputs=outputs,
        name=name,
    )


def _actuator(controller) -> ActuatorSpec:
    act = getattr(controller, "actuator", None)
    if not isinstance(act, ActuatorSpec):
        raise DesignError(
            "controller", getattr(controller, "name", controller), "an active controller"
        )
    return act


def _feedback_inputs(model) -> list[str]:
    """LQR inputs: the design states, the lag states ``f[i]`` read as delivered forces ``u[i]``."""
    return [("u" + s[1:]) if i >= model.n_hull else s for i, s in enumerate(model.states)]


def lqr_system(
    lqr: LQR, speed: float | None = None, saturate: bool = False, name: str | None = None
):
    """The LQR law ``u_cmd = −K X − K_ξ ξ`` as a discrete system (sample time ``lqr.dt``).

    Parameters
    ----------
    lqr : LQR
    speed : float, optional
        Vehicle speed (m/s) of the preview gain. ``None``: the feedback part only (inputs the
        design states), as for poles and margins.
    saturate : bool
        Clip the command to ``±force_limit`` (a ``control.NonlinearIOSystem``).
    name : str, optional

    Returns
    -------
    control.StateSpace or control.NonlinearIOSystem
        No states. Inputs the design states (``z, phi, z_dot, phi_dot``, ... and, with an
        actuator lag, the delivered forces ``u[i]``), then the road it knows: ``w[i]``
        (``preview="none"``) or ``xi[j]`` (the heights at the preview points, see the module
        docstring). Outputs ``u_cmd[i]``.
    """
    m = lqr.model
    inputs = _feedback_inputs(m)
    D = -np.asarray(lqr.K)
    if speed is not None:
        rp, K_xi = lqr.road_model(speed)
        if rp.kind == "none":
            inputs += [s for s in m.hull.input_labels if s.startswith("w") and "dot" not in s]
        else:
            inputs += [f"xi[{j}]" for j in range(rp.n_xi)]
        D = np.hstack([D, -K_xi])
    outputs = command_names(force_names(m.hull))
    name = name or lqr.name
    if saturate:
        return _saturated(D, lqr.dt, lqr.actuator.force_limit, inputs, outputs, name)
    return control.ss([], [], [], D, lqr.dt, inputs=inputs, outputs=outputs, name=name)


def mpc_unconstrained_system(mpc: MPC, name: str | None = None) -> control.StateSpace:
    """The MPC's feedback law with no constraint binding, ``u_cmd = −K X`` (``dt = mpc.dt``).

    The MPC's QP has the discrete-Riccati terminal cost of the same ride cost, so while no
    force or stroke limit binds its first move is the LQR's (``mpc.K``); the road
    feed-forward is left out (it does not change the loop). This is the loop whose poles and
    margins describe the MPC in its linear region; where a limit binds the MPC is nonlinear.

    Returns
    -------
    control.StateSpace
        No states; inputs the design states (and delivered forces ``u[i]`` with a lag);
        outputs ``u_cmd[i]``.
    """
    m = mpc.model
    return control.ss(
        [],
        [],
        [],
        -np.asarray(mpc.K),
        mpc.dt,
        inputs=_feedback_inputs(m),
        outputs=command_names(force_names(m.hull)),
        name=name or mpc.name,
    )


def _saturated(D, dt, limit, inputs, outputs, name):
    D = np.array(D)

    def out(t, x, u, params):
        return np.clip(D @ u, -limit, limit)

    return control.nlsys(None, out, inputs=inputs, outputs=outputs, dt=dt, name=name)


def lqg_system(lqg: LQG, speed: float, plant_delay: bool | None = None, name: str | None = None):
    """The LQG (Kalman filter + preview LQR) as a discrete ``StateSpace`` at ``speed``.

    The filter is :class:`~tracksusp.active.lqg.LQG`'s current form, noise-free (add the
    sensor noise to the inputs)::

        Ẑ_f = Ẑ + M (y − C Ẑ − D u_prev)      u = −K Ẑ_f      Ẑ⁺ = A Ẑ_f + B u

    Parameters
    ----------
    lqg : LQG
    speed : float
        Vehicle speed (m/s); the filter's road model depends on it.
    plant_delay : bool, optional
        Keep the previous command ``u_prev`` as states (needed when the sensors see the force
        directly, i.e. an ideal actuator: connect to ``plant_system(..., hold=True)``).
        Default: when the filter's ``D`` is non-zero.
    name : str, optional

    Returns
    -------
    control.StateSpace
        States ``xhat[...]`` (predicted estimate of the design state and the road chain) and
        ``u_prev[i]``; inputs the sensors ``phi_dot``, ``z_acc``, ``defl[i]`` (and with a lag
        the delivered forces ``u[i]``); outputs ``u_cmd[i]``.
    """
    d = lqg.design(speed)
    A, B, C, D, M, K = (np.asarray(d[k]) for k in ("A", "B", "C", "D", "M", "K"))
    nz = A.shape[0]
    if plant_delay is None:
        plant_delay = bool(np.any(D))
    I_MC = np.eye(nz) - M @ C
    Acl = A - B @ K
    if plant_delay:
        Ac = np.block([[Acl @ I_MC, -Acl @ M @ D], [-K @ I_MC, K @ M @ D]])
        Bc = np.vstack([Acl @ M, -K @ M])
        Cc = np.hstack([-K @ I_MC, K @ M @ D])
    else:
        Ac, Bc, Cc = Acl @ I_MC, Acl @ M, -K @ I_MC
    Dc = -K @ M
    m = lqg.model
    forces = force_names(m.hull)
    states = [f"xhat[{s}]" for s in m.states] + [f"xhat[xi{j}]" for j in range(nz - m.n_x)]
    if plant_delay:
        states += ["u_prev" + s[1:] for s in forces]
    inputs = [("u" + s[1:]) if s.startswith("f[") else s for s in lqg.sensors()]
    return control.ss(
        Ac,
        Bc,
        Cc,
        Dc,
        lqg.dt,
        states=states,
        inputs=inputs,
        outputs=command_names(forces),
        name=name or lqg.name,
    )


def skyhook_system(
    sk: Skyhook, dt: float | None = None, vehicle: Vehicle | None = None, name: str | None = None
):
    """The skyhook's linear limit ``u_cmd[i] = −c_sky·v_hull[i]`` as a static gain.

    Parameters
    ----------
    sk : Skyhook
    dt : float, optional
        Sample time (s); default ``sk.dt`` (as the simulator calls it); 0 for the continuous
        law.
    vehicle : Vehicle, optional
        Needed for the roll model only (the corner names depend on the number of stations).
    name : str, optional

    Returns
    -------
    control.StateSpace
        Inputs the hull velocities (``z_dot``, ``phi_dot``[, ``psi_dot``]); outputs
        ``u_cmd[i]`` at the skyhook stations. ``v_hull`` is the absolute vertical velocity of
        the hull point above the damper.
    """
    dt = sk.dt if dt is None else check_nonnegative("dt", dt, "s")
    coords, forces = _skyhook_names(sk, vehicle)
    return control.ss(
        [],
        [],
        [],
        -sk.c_sky * np.asarray(sk._G),
        dt,
        inputs=coords,
        outputs=command_names(forces),
        name=name or sk.name,
    )


def skyhook_semiactive_system(
    sk: Skyhook, dt: float | None = None, vehicle: Vehicle | None = None, name: str | None = None
):
    """The semi-active skyhook law (:func:`~tracksusp.active.skyhook.skyhook_force`, clipped to
    the force limit) as a ``control.NonlinearIOSystem``.

    Inputs the hull velocities and the deflection rates ``defl_dot[i]`` of the skyhook
    corners; outputs ``u_cmd[i]``. No states; sample time ``sk.dt`` by default.
    """
    dt = sk.dt if dt is None else check_nonnegative("dt", dt, "s")
    G = np.array(sk._G)
    coords, forces = _skyhook_names(sk, vehicle)
    rates = ["defl_dot" + s[1:] for s in forces]
    nq = len(coords)
    lim = sk.actuator.force_limit

    def out(t, x, u, params):
        v = G @ u[:nq]
        f = skyhook_force(v, u[nq:], sk.c_sky, sk.c_min, sk.c_max)
        return np.clip(f, -lim, lim)

    return control.nlsys(
        None,
        out,
        inputs=coords + rates,
        outputs=command_names(forces),
        dt=dt,
        name=name or sk.name,
    )


def _skyhook_names(sk: Skyhook, vehicle: Vehicle | None) -> tuple[list[str], list[str]]:
    """The hull velocities a skyhook reads and the forces it commands (signal names)."""
    if vehicle is not None:
        geo = hull_geometry(vehicle, sk.dofs)
        coords, suffix = geo.coords, geo.suffix
    elif len(sk.dofs) == 2:
        coords = ("z", "phi")
        suffix = tuple(f"[{c + 1}]" for c in range(int(np.max(sk._corners)) + 1))
    else:
        raise DesignError("vehicle", None, "the vehicle of a roll-model skyhook")
    return [dot_name(c) for c in coords], ["u" + suffix[c] for c in sk._corners]


def has_system(controller) -> bool:
    """True for the controllers :func:`controller_system` turns into a system (LQR, LQG,
    Skyhook and subclasses, MPC in its linear region)."""
    return isinstance(controller, (LQR, LQG, Skyhook, MPC))


def controller_system(controller: Controller, speed: float | None = None, **options):
    """The system of a linear controller: :func:`lqr_system`, :func:`lqg_system`,
    :func:`skyhook_system` or, for an MPC, :func:`mpc_unconstrained_system` (``speed``
    ignored); ``options`` go to it.

    Raises
    ------
    DesignError
        A controller without a linear system (passive, a controller of your own).
    """
    if isinstance(controller, LQG):
        if speed is None:
            raise DesignError("speed", speed, "a speed (m/s): the LQG's filter depends on it")
        return lqg_system(controller, speed, **options)
    if isinstance(controller, LQR):
        return lqr_system(controller, speed, **options)
    if isinstance(controller, Skyhook):
        return skyhook_system(controller, **options)
    if isinstance(controller, MPC):
        return mpc_unconstrained_system(controller, **options)
    raise DesignError(
        "controller",
        getattr(controller, "name", type(controller).__name__),
        "a linear controller (LQR, LQG, Skyhook or MPC)",
    )
