"""The Lagrangian hull equations as python-control state-space systems with named signals.

(``tracksusp.lti`` re-exports this module's public names.)

The equations of motion are ``M·p̈ + D·ṗ + K·p = Bw·w + Bwd·ẇ + Bu·u`` with ``p`` the generalised
coordinates (hull ``z, φ[, ψ]`` and, for unsprung wheels, one wheel displacement per corner),
``w``/``ẇ`` the road height/velocity under each corner and ``u`` the actuator forces. They follow
from the paper's Lagrangian (T = ½(m_s ż² + J_y φ̇² + J_x ψ̇²), U = ½ Σ C_i f_i² per side, the
Rayleigh function of the dampers) with the station geometry of :mod:`tracksusp.geometry`.

Signal names (1-based stations; the roll model uses ``L``/``R`` after the base name, e.g.
``wL[1]``, ``deflR[5]``):

============== ========================================================== =========
name           meaning                                                    unit
============== ========================================================== =========
``z``          bounce of the CG, up                                       m
``phi``        pitch, nose up                                             rad
``psi``        roll, right side down                                      rad
``y[i]``       road-wheel vertical displacement (unsprung wheels)         m
``*_dot``      velocities (``z_dot``, ``phi_dot``, ``y_dot[i]``)          m/s, rad/s
``z_acc``      bounce acceleration (also ``phi_acc``, ``psi_acc``)        m/s², rad/s²
``w[i]``       road height under station i (input)                        m
``wdot[i]``    road velocity under station i (input)                      m/s
``u[i]``       actuator force at station i, per side, + pushes hull up     N
``defl[i]``    suspension deflection, extension positive                  m
``defl_dot[i]`` its rate                                                   m/s
``force[i]``   suspension force on the hull per side (dynamic part)        N
``contact[i]`` dynamic track–ground contact force per side (unsprung)     N
``acc_NAME``   vertical acceleration at crew point NAME                   m/s²
============== ========================================================== =========
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from tracksusp.errors import DesignError, check_choice
from tracksusp.geometry import HullGeometry, hull_geometry, point_row
from tracksusp.vehicle import Vehicle

__all__ = [
    "HullMatrices",
    "hull_matrices",
    "hull_state_space",
    "hull_model",
    "pitch_model",
    "actuated_stations",
    "dot_name",
]


@dataclass(frozen=True)
class HullMatrices:
    """Second-order matrices of the hull model ``M p̈ + D ṗ + K p = Bw w + Bwd ẇ + Bu u``.

    Attributes
    ----------
    geometry : HullGeometry
    wheels : str
        ``"rigid"`` or ``"unsprung"``.
    coords : tuple of str
        Names of the generalised coordinates ``p`` (length n_p).
    M, D, K : ndarray, shape (n_p, n_p)
        Mass (kg, kg·m²), damping and stiffness matrices (SI).
    Bw, Bwd : ndarray, shape (n_p, n_corners)
        Road height and road velocity input matrices (for unsprung wheels the contact
        stiffness and contact damping ``k_t``, ``c_t`` acting on the wheel rows).
    Bu : ndarray, shape (n_p, n_act)
        Actuator force input matrix (per-side forces).
    actuated : tuple of int
        Corner indices (0-based) that carry an actuator.
    Sp : ndarray, shape (n_corners, n_p)
        Suspension deflection map: ``defl = Sp·p − Sw·w``.
    Sw : ndarray, shape (n_corners, n_corners)
        Identity for rigid wheels (the wheel follows the road), zero for unsprung ones.
    """

    geometry: HullGeometry
    wheels: str
    coords: tuple[str, ...]
    M: np.ndarray
    D: np.ndarray
    K: np.ndarray
    Bw: np.ndarray
    Bwd: np.ndarray
    Bu: np.ndarray
    actuated: tuple[int, ...]
    Sp: np.ndarray
    Sw: np.ndarray

    def state_matrix(self) -> np.ndarray:
        """First-order state matrix ``[[0, I], [−M⁻¹K, −M⁻¹D]]`` for the state ``(p, ṗ)``."""
        n = self.M.shape[0]
        Minv = np.linalg.inv(self.M)
        return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ self.K, -Minv @ self.D]])


def actuated_stations(vehicle: Vehicle, actuators) -> tuple[int, ...]:
    """Normalise an ``actuators`` argument to a tuple of 1-based station numbers.

    ``False``/``None`` → no actuators; ``True`` → every station; an iterable of station
    numbers → those (validated).
    """
    if actuators is None or actuators is False:
        return ()
    if actuators is True:
        return tuple(range(1, vehicle.n_stations + 1))
    try:
        stations = tuple(int(i) for i in actuators)
    except TypeError:
        raise DesignError("actuators", actuators, "True, False or station numbers") from None
    for i in stations:
        if not 1 <= i <= vehicle.n_stations:
            raise DesignError("actuators", i, f"a station number from 1 to {vehicle.n_stations}")
    return tuple(sorted(set(stations)))


def hull_matrices(
    vehicle: Vehicle, dofs=("bounce", "pitch"), wheels: str = "rigid", actuators=False
) -> HullMatrices:
    """Lagrangian mass, damping, stiffness and input matrices from the station geometry.

    Parameters
    ----------
    vehicle : Vehicle
    dofs : tuple of str
        ``("bounce", "pitch")`` or ``("bounce", "pitch", "roll")``.
    wheels : {"rigid", "unsprung"}
        Rigid wheels follow the road (the paper's infinitely rigid tyres); unsprung wheels
        carry each station's road-wheel mass on its contact stiffness and contact damping
        (``Station.contact_damping``, a Kelvin–Voigt pad between wheel and ground).
    actuators : bool or iterable of int
        Actuator force inputs at every station (True) or at the given 1-based stations.

    Returns
    -------
    HullMatrices
        Linear damping uses each damper's average μ = (μ1 + μ2)/2.
    """
    check_choice("wheels", wheels, ("rigid", "unsprung"))
    geo = hull_geometry(vehicle, dofs)
    G = geo.G
    nc, nq = G.shape
    mult = geo.multiplicity
    Wc = np.diag(mult * geo.per_corner(vehicle.stiffness))
    Wd = np.diag(mult * geo.per_corner(vehicle.damping))
    act_st = actuated_stations(vehicle, actuators)
    act = tuple(c for c in range(nc) if geo.station[c] + 1 in act_st)
    Wm = np.diag(mult)[:, list(act)]

    if wheels == "rigid":
        coords = geo.coords
        M = geo.mass_matrix.copy()
        K = G.T @ Wc @ G
        D = G.T @ Wd @ G
        Bw = G.T @ Wc
        Bwd = G.T @ Wd
        Bu = G.T @ Wm
        Sp = G.copy()
        Sw = np.eye(nc)
    else:
        mw = geo.per_corner([s.unsprung_mass for s in vehicle.stations])
        kt = geo.per_corner([s.contact_stiffness for s in vehicle.stations])
        for c in range(nc):
            i = geo.station[c] + 1
            if mw[c] <= 0.0:
                raise DesignError(
                    f"vehicle.stations[{i}].unsprung_mass",
                    mw[c],
                    "a positive mass (kg) for wheels='unsprung'",
                )
            if kt[c] <= 0.0:
                raise DesignError(
                    f"vehicle.stations[{i}].contact_stiffness",
                    kt[c],
                    "a positive stiffness (N/m) for wheels='unsprung'",
                )
        ct = geo.per_corner([s.contact_damping for s in vehicle.stations])
        Wk = np.diag(mult * kt)
        Wct = np.diag(mult * ct)
        coords = geo.coords + tuple(f"y{s}" for s in geo.suffix)
        M = np.block(
            [[geo.mass_matrix, np.zeros((nq, nc))], [np.zeros((nc, nq)), np.diag(mult * mw)]]
        )
        K = np.block([[G.T @ Wc @ G, -G.T @ Wc], [-Wc @ G, Wc + Wk]])
        D = np.block([[G.T @ Wd @ G, -G.T @ Wd], [-Wd @ G, Wd + Wct]])
        Bw = np.vstack([np.zeros((nq, nc)), Wk])
        Bwd = np.vstack([np.zeros((nq, nc)), Wct])
        Bu = np.vstack([G.T @ Wm, -Wm])
        Sp = np.hstack([G, -np.eye(nc)])
        Sw = np.zeros((nc, nc))
    return HullMatrices(geo, wheels, coords, M, D, K, Bw, Bwd, Bu, act, Sp, Sw)


def dot_name(coord: str) -> str:
    """Signal name of a coordinate's rate: ``z`` → ``z_dot``, ``yL[2]`` → ``yL_dot[2]``."""
    if "[" in coord:
        base, rest = coord.split("[", 1)
        return f"{base}_dot[{rest}"
    return f"{coord}_dot"


def hull_model(
    vehicle: Vehicle,
    dofs=("bounce", "pitch"),
    wheels: str = "rigid",
    actuators=False,
    name: str | None = None,
) -> control.StateSpace:
    """The hull equations as a ``control.StateSpace`` with named states, inputs and outputs.

    Parameters
    ----------
    vehicle : Vehicle
    dofs : tuple of str
        ``("bounce", "pitch")`` (default: the paper's coupled 2-DOF system, b ≠ 0 for an
        asymmetric layout) or ``("bounce", "pitch", "roll")`` (left and right road inputs).
    wheels : {"rigid", "unsprung"}
        ``"rigid"``: inputs are road height ``w[i]`` and road velocity ``wdot[i]`` under each
        station (the dampers see the road velocity). ``"unsprung"``: the same inputs; the
        road velocity drives the contact damping (zero columns when it is 0).
    actuators : bool or iterable of int
        Add per-side force inputs ``u[i]`` between hull and wheel.
    name : str, optional
        System name (default ``"<vehicle>_hull"``).

    Returns
    -------
    control.StateSpace
        States ``(z, phi[, psi], [y...], z_dot, phi_dot[, psi_dot], [y_dot...])``; for the
        default model exactly ``(z, phi, z_dot, phi_dot)``. Inputs ``w[..]``, ``wdot[..]``,
        ``u[..]`` (always in this order). Outputs: the states, accelerations ``z_acc``, ``phi_acc``
        (``psi_acc``), ``defl[i]``, ``defl_dot[i]``, ``force[i]``, ``contact[i]`` (unsprung) and
        ``acc_NAME`` per crew point (see the module docstring for units).
    """
    return hull_state_space(vehicle, hull_matrices(vehicle, dofs, wheels, actuators), name)


def hull_state_space(
    vehicle: Vehicle, hm: HullMatrices, name: str | None = None
) -> control.StateSpace:
    """The named ``control.StateSpace`` of :func:`hull_model` from already built matrices.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle ``hm`` was built from (spring and damper rates, crew points).
    hm : HullMatrices
        From :func:`hull_matrices`.
    name : str, optional
        System name (default ``"<vehicle>_hull"``).

    Returns
    -------
    control.StateSpace
        As :func:`hull_model` (which is ``hull_state_space(vehicle, hull_matrices(...))``);
        :class:`tracksusp.linear.LinearModel` uses it to build the system from its one set of
        matrices.
    """
    geo = hm.geometry
    dofs = geo.dofs
    n_p = len(hm.coords)
    nq = geo.n_dofs
    nc = geo.n_corners
    Minv = np.linalg.inv(hm.M)
    A = hm.state_matrix()
    # input columns: w, wdot, u (both wheel models)
    rigid = hm.wheels == "rigid"
    Bsec = [hm.Bw, hm.Bwd, hm.Bu]
    Bp = np.hstack(Bsec)
    n_in = Bp.shape[1]
    B = np.vstack([np.zeros((n_p, n_in)), Minv @ Bp])
    inputs = [f"w{s}" for s in geo.suffix]
    inputs += [f"wdot{s}" for s in geo.suffix]
    inputs += [f"u{geo.suffix[c]}" for c in hm.actuated]
    states = list(hm.coords) + [dot_name(c) for c in hm.coords]

    rows_C, rows_D, outputs = [], [], []

    def add(name_, c_row, d_row):
        outputs.append(name_)
        rows_C.append(c_row)
        rows_D.append(d_row)

    n_x = 2 * n_p
    zero_in = np.zeros(n_in)
    for k, s in enumerate(states):
        e = np.zeros(n_x)
        e[k] = 1.0
        add(s, e, zero_in)
    acc_C = A[n_p:, :]
    acc_D = B[n_p:, :]
    for k, sym in enumerate(geo.coords):
        add(f"{sym}_acc", acc_C[k], acc_D[k])
    # deflection d = Sp p - Sw w ; rate = Sp pdot - Sw wdot
    w_cols = np.zeros((nc, n_in))
    w_cols[:, :nc] = hm.Sw
    wd_cols = np.zeros((nc, n_in))
    wd_cols[:, nc : 2 * nc] = hm.Sw
    defl_C = np.hstack([hm.Sp, np.zeros((nc, n_p))])
    rate_C = np.hstack([np.zeros((nc, n_p)), hm.Sp])
    for c in range(nc):
        add(f"defl{geo.suffix[c]}", defl_C[c], -w_cols[c])
    for c in range(nc):
        add(f"defl_dot{geo.suffix[c]}", rate_C[c], -wd_cols[c])
    # force on the hull per side: -(C d + mu d_dot) + u
    C_c = geo.per_corner(vehicle.stiffness)
    mu_c = geo.per_corner(vehicle.damping)
    u_cols = np.zeros((nc, n_in))
    for j, c in enumerate(hm.actuated):
        u_cols[c, n_in - len(hm.actuated) + j] = 1.0
    for c in range(nc):
        add(
            f"force{geo.suffix[c]}",
            -(C_c[c] * defl_C[c] + mu_c[c] * rate_C[c]),
            C_c[c] * w_cols[c] + mu_c[c] * wd_cols[c] + u_cols[c],
        )
    if not rigid:
        # dynamic contact force per side: k_t (w − y) + c_t (ẇ − ẏ)
        kt = geo.per_corner([s.contact_stiffness for s in vehicle.stations])
        ct = geo.per_corner([s.contact_damping for s in vehicle.stations])
        for c in range(nc):
            crow = np.zeros(n_x)
            crow[nq + c] = -kt[c]
            crow[n_p + nq + c] = -ct[c]
            drow = np.zeros(n_in)
            drow[c] = kt[c]
            drow[nc + c] = ct[c]
            add(f"contact{geo.suffix[c]}", crow, drow)
    for crew in vehicle.crew:
        r = point_row(crew.x, crew.y, dofs)
        add(f"acc_{crew.name}", r @ acc_C[:nq], r @ acc_D[:nq])
    C = np.vstack(rows_C)
    Dm = np.vstack(rows_D)
    return control.ss(
        A,
        B,
        C,
        Dm,
        states=states,
        inputs=inputs,
        outputs=outputs,
        name=name or f"{vehicle.name}_hull",
    )


def pitch_model(vehicle: Vehicle, name: str | None = None) -> control.StateSpace:
    """The paper's one-degree-of-freedom pitch equation as a ``control.StateSpace``.

    ``φ̈ + 2n·φ̇ + ω_φ²·φ = (Σ 2C_i l_i w_i + Σ_kd 2μ_i l_i ẇ_i) / J_y`` with
    ``ω_φ² = Σ 2C_i l_i² / J_y`` and ``2n = Σ_kd 2μ_i l_i² / J_y`` (the paper's §3), bounce
    ignored (the paper's "due to small vertical oscillation").

    Returns
    -------
    control.StateSpace
        States ``(phi, phi_dot)``; inputs ``w[i]``, ``wdot[i]`` (m, m/s, per station);
        outputs ``phi``, ``phi_dot``, ``phi_acc``.
    """
    x = vehicle.x
    C = vehicle.stiffness
    mu = vehicle.damping
    J = vehicle.pitch_inertia
    A = np.array([[0.0, 1.0], [-np.sum(2 * C * x**2) / J, -np.sum(2 * mu * x**2) / J]])
    B = np.vstack([np.zeros(2 * len(x)), np.concatenate([2 * C * x, 2 * mu * x]) / J])
    Cm = np.vstack([np.eye(2), A[1]])
    Dm = np.vstack([np.zeros((2, B.shape[1])), B[1]])
    n = len(x)
    return control.ss(
        A,
        B,
        Cm,
        Dm,
        states=["phi", "phi_dot"],
        inputs=[f"w[{i}]" for i in range(1, n + 1)] + [f"wdot[{i}]" for i in range(1, n + 1)],
        outputs=["phi", "phi_dot", "phi_acc"],
        name=name or f"{vehicle.name}_pitch",
    )
