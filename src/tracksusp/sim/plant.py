"""The nonlinear simulation model (the seed paper's ADAMS model, in Python/CasADi).

Built from the SAME station geometry as the LTI models (:func:`tracksusp.geometry.hull_geometry`:
corners, multiplicities, signal suffixes), with what the paper's analytic model leaves out:

- spring force from the station's characteristic table (compression from the unloaded
  position → force; PCHIP, :mod:`tracksusp.sim.characteristics`), default linear ``C_i·s``; the
  static preload and the static equilibrium (z0, φ0[, ψ0][, wheel positions]) are **computed**
  by a Newton solve of the force and moment balance under gravity, not assumed;
- dampers with different compression (μ1) and rebound (μ2) coefficients, or a force–velocity
  table;
- jounce and rebound stops beyond ``jounce_travel``/``rebound_travel`` from static (stiff
  progressive elements);
- wheel lift-off. Rigid (massless) wheels, ``lift_off="hanging"`` (the default, the limit of a
  light wheel): in contact a station's force on the hull is ``max(0, F)`` with ``F`` the spring
  + damper + stop + actuator force at the road's compression ``s_road = w − Δ`` (static preload
  included: a road wheel cannot pull the hull down). Each corner has one extra state, the
  spring compression ``s`` of its possibly hanging wheel (``s_spring[i]``, m from unloaded;
  only at corners with a damper, see below):
  in contact ``ṡ = max(ṡ_road + (s_road − s)/τ, ṡ_free(s))`` (τ = :data:`HANG_TAU`, the
  drift correction), lifted (``s > s_road +`` :data:`HANG_GAP`) the station carries no force
  and ``ṡ = ṡ_free(s)``, the rate at which the damper balances the spring, stop and actuator
  forces (``F(s, ṡ_free) = 0``; the inverse of the piecewise-linear compression/rebound law,
  or of the damper table). Contact resumes when the road comes back up to the hanging wheel;
  the force of a massless wheel would then jump (an error of first order in the step for the
  fixed-step RK4), so it comes in over the last ``HANG_RAMP × closing speed`` of the gap
  (:data:`HANG_RAMP`, about one step; once in contact the law is exact).
  A station without damper relaxes instantly (its massless wheel hangs at the spring's
  zero-force position), so there the clipped force is already exact and no state is
  needed. ``lift_off="clip"`` is the former law (force ``max(0, F(s_road, ṡ_road))``
  with no hanging state: after lift-off the road keeps driving the damper). Unsprung wheels:
  one-sided Kelvin–Voigt contact, ``N = max(0, k_t·δ + c_t·δ̇)`` while ``δ = w − y > 0``,
  else 0;
- large angles: the hull point above corner c at body position ``(x_c, y_c, 0)`` (attachment at
  CG height) is displaced vertically by ``Δ_c = z + x_c·sin φ + y_c·cos φ·sin ψ`` (roll about
  the body x axis, then pitch; ``geometry="exact"``), and the station force (vertical, the
  paper's wheel force) acts on the generalised coordinates through the exact Jacobian
  ``∂Δ_c/∂q`` (virtual work). The kinetic energy is the paper's
  ``T = ½(m_s ż² + J_y φ̇² + J_x ψ̇²)`` (Euler-angle rates used as body rates; gyroscopic terms
  of order φ̇ψ̇ are neglected), so the model stays conservative: undamped, it conserves
  ``T + m_s g z + Σ ∫F ds`` exactly. The wheel stays at its station's road position (the arm's
  horizontal swing is not modelled). ``geometry="linear"`` uses ``Δ_c = z + x_c φ + y_c ψ``.
- optional unsprung road-wheel masses (``wheels="unsprung"``) and roll (``dofs`` with
  ``"roll"``);
- semi-active dampers (an actuator that is a
  :class:`~tracksusp.semi_active_damper.SemiActiveSpec`): at its corners the input ``u`` is
  the commanded damping coefficient, clipped to ``[c_min, c_max]``, through the valve's
  first-order lag as a state ``c_damper[i]`` (finite bandwidth; the state is clipped again
  where it is used), and the damper force ``c·ṡ = −c·ḋ`` is part of the station force at
  every evaluation of the right-hand side (the passive damper there is removed; a hanging
  wheel relaxes at ``ṡ_free = −g/c``). Outputs ``c_damper[i]`` (N·s/m) and
  ``damper_power[i] = F·ḋ = −c·ḋ² ≤ 0`` (W); ``u[i]`` and ``damper_force[i]`` are its force.

State order (absolute coordinates from the unloaded reference, where every spring is at zero
compression on a flat road at height 0): the LTI state order of
``hull_model(vehicle, dofs, wheels)`` — ``z, phi[, psi][, y...], z_dot, phi_dot[, ...]`` — then
one first-order actuator-lag state ``f_act`` (semi-active: ``c_damper``) per actuated corner
(when the actuator has a finite bandwidth). Inputs: road height ``w`` and velocity ``wdot``
under each corner (m, m/s) and the actuator input ``u`` per actuated corner (N per side; the
lag's command, or the force itself for an ideal actuator; semi-active: the coefficient
command, N·s/m).

Every number of the vehicle enters the CasADi functions as a **parameter vector**, so the
compiled simulation code depends only on the model's structure (see :mod:`tracksusp.sim.jit`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from tracksusp.controller import ActuatorSpec
from tracksusp.errors import DesignError, NumericalError, check_choice, check_positive
from tracksusp.geometry import HullGeometry, hull_geometry
from tracksusp.linear.model import linear_model
from tracksusp.lti import dot_name, hull_matrices
from tracksusp.semi_active_damper import is_semi_active
from tracksusp.sim.characteristics import (
    STOP_PROGRESSION,
    STOP_STIFFNESS,
    MonotoneTable,
    damper_table,
    monotone_table,
    spring_table,
    stop_tangent_stiffness,
)
from tracksusp.vehicle import GRAVITY, Damper, Vehicle

__all__ = [
    "GEOMETRIES",
    "LIFT_OFF_LAWS",
    "HANG_TAU",
    "HANG_RAMP",
    "StaticEquilibrium",
    "NonlinearPlant",
    "build_plant",
    "effective_vehicle",
]

#: Hull-point kinematics: ``"exact"`` (sin/cos of the angles) or ``"linear"`` (small angles).
GEOMETRIES = ("exact", "linear")

#: Stop positions used when a travel is infinite (m of compression): far away, finite in C.
_FAR = 1.0e6
#: Time constant pulling a wheel's spring-compression state back onto the road in contact (s):
#: four default RK4 steps, so that integration drift dies out within a few steps.
HANG_TAU = 4.0e-3
#: A rigid wheel counts as lifted when its spring compression exceeds the road's by this (m).
HANG_GAP = 1.0e-6
#: Touchdown ramp of a hanging wheel (s): the massless wheel's force would jump when the road
#: meets it (an O(h) error for fixed-step RK4); it comes in instead over the last
#: ``HANG_RAMP × closing speed`` of the gap, about one default RK4 step.
HANG_RAMP = 1.0e-3
#: Wheel-ground contact laws of the rigid-wheel plant (``lift_off`` of :func:`build_plant`).
LIFT_OFF_LAWS = ("hanging", "clip")


def effective_vehicle(vehicle: Vehicle, actuator: ActuatorSpec | None) -> Vehicle:
    """``vehicle`` with the passive dampers removed at actuated stations when the actuator
    ``replaces_damper``; otherwise ``vehicle`` itself."""
    if actuator is None or not actuator.replaces_damper:
        return vehicle
    act = set(actuator.stations)
    return dataclasses.replace(
        vehicle,
        stations=tuple(
            dataclasses.replace(s, damper=None) if i in act else s
            for i, s in enumerate(vehicle.stations, start=1)
        ),
    )


@dataclass(frozen=True)
class StaticEquilibrium:
    """Computed static equilibrium under gravity on a flat road at height 0.

    Attributes
    ----------
    q : ndarray, shape (n_p,)
        Generalised coordinates at rest, from the unloaded reference (m, rad): ``z0`` (< 0, the
        hull sinks), ``phi0``, [``psi0``], [wheel positions ``y0`` (unsprung)].
    compression : ndarray, shape (n_corners,)
        Static spring compression from the unloaded position per corner (m).
    force : ndarray, shape (n_corners,)
        Static station force on the hull per side (N), the preload.
    contact_force : ndarray, shape (n_corners,)
        Static ground contact force per side (N) (equal to ``force`` for rigid wheels).
    residual : float
        Largest generalised-force imbalance left by the solve (N or N·m).
    iterations : int
        Newton iterations used.
    """

    q: np.ndarray
    compression: np.ndarray
    force: np.ndarray
    contact_force: np.ndarray
    residual: float
    iterations: int


class _Params:
    """Collects named parameter symbols and their numeric values into one vector."""

    def __init__(self):
        self.names: list[tuple[str, int]] = []
        self.syms: list[ca.SX] = []
        self.values: list[np.ndarray] = []
        self.index: dict[str, slice] = {}
        self._n = 0

    def add(self, name: str, value) -> ca.SX:
        v = np.atleast_1d(np.asarray(value, dtype=float)).ravel()
        sym = ca.SX.sym(name, v.size)
        self.names.append((name, v.size))
        self.syms.append(sym)
        self.values.append(v)
        self.index[name] = slice(self._n, self._n + v.size)
        self._n += v.size
        return sym

    def vector_sym(self) -> ca.SX:
        return ca.vertcat(*self.syms)

    def vector(self) -> np.ndarray:
        return np.concatenate(self.values)


class NonlinearPlant:
    """The nonlinear hull model for one vehicle, degrees of freedom and wheel model.

    Build it with :func:`build_plant`. The CasADi functions take ``(x, w, wdot, u, p)``:

    - :attr:`rhs` → ``x_dot``;
    - :attr:`outputs` → the named signals :attr:`output_names` (deviations from static
      equilibrium where the LTI model has the same name).

    Attributes
    ----------
    vehicle : Vehicle
        The vehicle as simulated (dampers removed at actuated stations if the actuator
        replaces them).
    dofs, wheels, geometry : tuple of str, str, str
    actuator : ActuatorSpec or None
    geometry_ : HullGeometry
        Corners, multiplicities and signal suffixes (shared with :mod:`tracksusp.lti`).
    coords, states : tuple of str
        Generalised-coordinate and state names (LTI order, then ``f_act`` lag states).
    actuated : tuple of int
        Corner indices (0-based) carrying an actuator.
    has_lag : bool
        Whether the actuator force is a lag state (finite bandwidth).
    p : ndarray
        Parameter vector (all numbers of the model, static equilibrium included).
    static : StaticEquilibrium
    x_static : ndarray, shape (n_x,)
        State at static equilibrium (velocities 0, actuator forces 0).
    structure : tuple
        Hashable description of everything that shapes the CasADi expressions (not the
        numbers): equal structures share compiled code. Every branch of the expression
        builder must depend only on what is listed here (:mod:`tracksusp.sim.rk4` keys the
        compiled-library cache on it and on the source files).
    """

    def __init__(self, vehicle, dofs, wheels, actuator, geometry, bump_stops, lift_off, stop):
        self.vehicle = vehicle
        self.dofs = tuple(dofs)
        self.wheels = wheels
        self.actuator = actuator
        self.geometry = geometry
        self.bump_stops = bool(bump_stops)
        law = "hanging" if lift_off is True else lift_off
        self.lift_off = law is not False
        self.lift_off_law = law if self.lift_off else None
        self.stop_stiffness, self.stop_progression = stop
        geo = hull_geometry(vehicle, dofs)
        self.geometry_: HullGeometry = geo
        nc, nq = geo.G.shape
        self.n_corners, self.n_dofs = nc, nq
        rigid = wheels == "rigid"
        self.n_p = nq + (0 if rigid else nc)
        act_st = set(actuator.stations) if actuator is not None else set()
        for i in act_st:
            if not 1 <= i <= vehicle.n_stations:
                raise DesignError(
                    "actuator.stations", i, f"a station number from 1 to {vehicle.n_stations}"
                )
        self.actuated = tuple(c for c in range(nc) if geo.station[c] + 1 in act_st)
        self.n_u = len(self.actuated)
        # semi-active dampers: the input is the commanded coefficient, the lag state (finite
        # valve bandwidth) the coefficient c, and the force −c·ḋ is evaluated continuously
        self.semi_active = is_semi_active(actuator)
        self.semi_corners = self.actuated if self.semi_active else ()
        self.has_lag = actuator is not None and actuator.time_constant > 0.0
        self.n_lag = self.n_u if self.has_lag else 0
        self.hanging = rigid and self.lift_off_law == "hanging"
        # one hanging state per corner WITH a damper (without one the wheel relaxes instantly
        # and the clipped force is exact: no state needed)
        self.hang_corners = (
            tuple(
                c
                for c in range(nc)
                if vehicle.stations[geo.station[c]].damper is not None or c in self.semi_corners
            )
            if self.hanging
            else ()
        )
        self.n_hang = len(self.hang_corners)
        self.n_x = 2 * self.n_p + self.n_lag + self.n_hang
        coords = geo.coords + (() if rigid else tuple(f"y{s}" for s in geo.suffix))
        self.coords = coords
        self.states = (
            coords
            + tuple(dot_name(c) for c in coords)
            + tuple(
                f"{'c_damper' if self.semi_active else 'f_act'}{geo.suffix[c]}"
                for c in self.actuated[: self.n_lag]
            )
            + tuple(f"s_spring{geo.suffix[c]}" for c in self.hang_corners)
        )
        self.suffix = geo.suffix

        st = [vehicle.stations[k] for k in geo.station]
        self._springs = [spring_table(s) for s in st]
        self._dampers = [s.damper for s in st]
        self._damper_tables = [damper_table(s.damper) for s in st]
        self._damper_inverses = [
            None if t is None else _inverse_table(t, vehicle.stations[k].damper)
            for t, k in zip(self._damper_tables, geo.station, strict=True)
        ]
        self.structure = (
            "plant-v2",
            self.dofs,
            wheels,
            geometry,
            self.bump_stops,
            self.lift_off_law,
            tuple(None if t is None else t.n for t in self._springs),
            tuple(None if t is None else t.n for t in self._damper_tables),
            tuple(d is not None for d in self._dampers),
            self.actuated,
            self.has_lag,
            len(vehicle.crew),
            self.semi_active,
        )
        self._build()
        self.static = self._solve_static()
        self._set_static(self.static)
        # a semi-active valve's coefficient starts at c_min (open)
        lag0 = np.full(self.n_lag, actuator.c_min if self.semi_active else 0.0)
        self.x_static = np.concatenate(
            [
                self.static.q,
                np.zeros(self.n_p),
                lag0,
                self.static.compression[list(self.hang_corners)],
            ]
        )

    # ------------------------------------------------------------------------------------
    # symbolic model
    # ------------------------------------------------------------------------------------
    def _build(self) -> None:
        veh, geo = self.vehicle, self.geometry_
        nc, nq, n_p = self.n_corners, self.n_dofs, self.n_p
        rigid = self.wheels == "rigid"
        P = _Params()
        mass = P.add("mass", np.diag(geo.mass_matrix))
        g = P.add("g", GRAVITY)
        xc = P.add("x", veh.x[geo.station])
        yc = P.add("y", geo.G[:, 2] if nq == 3 else np.zeros(nc))
        mult = P.add("mult", geo.multiplicity)
        C = P.add("C", geo.per_corner(veh.stiffness))
        mu1 = P.add("mu1", [0.0 if d is None else d.compression for d in self._dampers])
        mu2 = P.add("mu2", [0.0 if d is None else d.rebound for d in self._dampers])
        spring_p = [
            None if t is None else P.add(f"spring{c}", t.parameters())
            for c, t in enumerate(self._springs)
        ]
        damper_p = [
            None if t is None else P.add(f"damper{c}", t.parameters())
            for c, t in enumerate(self._damper_tables)
        ]
        if self.hanging:
            inverse_p = [
                None if t is None else P.add(f"damper_inverse{c}", t.parameters())
                for c, t in enumerate(self._damper_inverses)
            ]
            inv_tau_h = P.add("hang_rate", 1.0 / HANG_TAU)
            # reciprocal damper rates of the hanging-wheel relaxation (0 without a damper)
            inv_mu1 = P.add(
                "inv_mu1",
                [
                    0.0 if d is None or d.compression <= 0 else 1 / d.compression
                    for d in self._dampers
                ],
            )
            inv_mu2 = P.add(
                "inv_mu2",
                [0.0 if d is None or d.rebound <= 0 else 1 / d.rebound for d in self._dampers],
            )
            gap_h = P.add("hang_gap", HANG_GAP)
            ramp_h = P.add("hang_ramp", HANG_RAMP)
        if self.bump_stops:
            s_j = P.add("s_jounce", np.full(nc, _FAR))
            s_r = P.add("s_rebound", np.full(nc, -_FAR))
            k_stop = P.add("k_stop", self.stop_stiffness)
            p_ref = P.add("p_ref", self.stop_progression)
        if not rigid:
            m_w = P.add("m_w", geo.per_corner([s.unsprung_mass for s in veh.stations]))
            k_t = P.add("k_t", geo.per_corner([s.contact_stiffness for s in veh.stations]))
            c_t = P.add("c_t", geo.per_corner([s.contact_damping for s in veh.stations]))
        if self.has_lag:
            tau = P.add("tau", np.full(self.n_lag, self.actuator.time_constant))
        if self.semi_active:
            c_lo = P.add("c_min", np.full(self.n_u, self.actuator.c_min))
            c_hi = P.add("c_max", np.full(self.n_u, self.actuator.c_max))
        crew = P.add("crew", [v for c in veh.crew for v in (c.x, c.y, c.z)] or [0.0])
        q0 = P.add("q0", np.zeros(n_p))
        s0 = P.add("s0", np.zeros(nc))
        F0 = P.add("F0", np.zeros(nc))
        N0 = P.add("N0", np.zeros(nc))
        self._P = P

        x = ca.SX.sym("x", self.n_x)
        w = ca.SX.sym("w", nc)
        wd = ca.SX.sym("wdot", nc)
        u = ca.SX.sym("u", self.n_u)
        q, qd = x[:n_p], x[n_p : 2 * n_p]
        qh, qhd = q[:nq], qd[:nq]
        z, phi = qh[0], qh[1]
        psi = qh[2] if nq == 3 else 0.0
        if self.geometry == "exact":
            delta = z + xc * ca.sin(phi) + yc * ca.cos(phi) * ca.sin(psi)
        else:
            delta = z + xc * phi + yc * psi
        Jc = ca.jacobian(delta, qh)  # (nc, nq)
        delta_dot = ca.mtimes(Jc, qhd)
        lag = x[2 * n_p : 2 * n_p + self.n_lag]
        if self.semi_active:
            # the commanded coefficient, clipped; through the valve's lag when it has one. The
            # delivered coefficient is clipped again so that it is within range exactly.
            u_clip = ca.fmin(ca.fmax(u, c_lo), c_hi)
            c_now = ca.fmin(ca.fmax(lag, c_lo), c_hi) if self.has_lag else u_clip
            c_semi = {c: c_now[j] for j, c in enumerate(self.actuated)}
        else:
            c_semi = {}
        if rigid:
            s = w - delta
            sd = wd - delta_dot
        else:
            yw, ywd = q[nq:], qd[nq:]
            s = yw - delta
            sd = ywd - delta_dot

        def elements(s, sd):
            """Spring, damper and stop forces per corner at compression s and its rate sd."""
            f_spring, f_damp, f_stop = [], [], []
            for c in range(nc):
                tab = self._springs[c]
                f_spring.append(
                    C[c] * s[c]
                    if tab is None
                    else MonotoneTable.expression(s[c], spring_p[c], tab.n)
                )
                dt_ = self._damper_tables[c]
                if c in c_semi:  # semi-active: F = c·(compression rate) = −c·ḋ
                    f_damp.append(c_semi[c] * sd[c])
                elif dt_ is not None:
                    f_damp.append(-MonotoneTable.expression(-sd[c], damper_p[c], dt_.n))
                elif self._dampers[c] is None:
                    f_damp.append(ca.SX(0.0))
                else:
                    f_damp.append(ca.if_else(sd[c] >= 0, mu1[c] * sd[c], mu2[c] * sd[c]))
                if self.bump_stops:
                    pj = ca.fmax(s[c] - s_j[c], 0.0)
                    pr = ca.fmax(s_r[c] - s[c], 0.0)
                    f_stop.append(k_stop * (pj * (1 + pj / p_ref) - pr * (1 + pr / p_ref)))
                else:
                    f_stop.append(ca.SX(0.0))
            return f_spring, f_damp, f_stop

        f_spring, f_damp, f_stop = elements(s, sd)
        f_act = []
        act_force = lag if self.has_lag else u
        for c in range(nc):
            if c in self.actuated and not self.semi_active:
                f_act.append(act_force[self.actuated.index(c)])
            else:
                f_act.append(ca.SX(0.0))
        Fs, Fd, Fst, Fa = (ca.vertcat(*v) for v in (f_spring, f_damp, f_stop, f_act))
        F_unit = Fs + Fd + Fst + Fa
        if self.hanging:
            # spring compression of the possibly hanging wheel (one state per damped corner)
            x_h = x[2 * n_p + self.n_lag :]
            sh = {c: x_h[j] for j, c in enumerate(self.hang_corners)}
            hang_parts, f_eff, lift_h, s_out, sd_out = [], [], [], [], []
            stops = (s_j, s_r, k_stop, p_ref) if self.bump_stops else None
            for c in range(nc):
                if c not in sh:  # no damper: relaxes instantly, the clipped force is exact
                    lift_h.append(ca.if_else(F_unit[c] > 0, 0.0, 1.0))
                    f_eff.append(F_unit[c])
                    s_out.append(s[c])
                    sd_out.append(sd[c])
                    continue
                g_c = self._free_force(c, sh[c], spring_p, C, stops, f_act[c])
                inv = self._damper_inverses[c]
                if c in c_semi:  # c·v = −g with c ≥ c_min > 0
                    v_free = -g_c / c_semi[c]
                elif inv is None:
                    v_free = -g_c * ca.if_else(g_c <= 0, inv_mu1[c], inv_mu2[c])
                else:  # Fd(v) = −T(−v) = −g  →  v = −T⁻¹(g)
                    v_free = -MonotoneTable.expression(g_c, inverse_p[c], inv.n)
                hanging = sh[c] > s[c] + gap_h
                v_contact = ca.fmax(sd[c] + (s[c] - sh[c]) * inv_tau_h, v_free)
                # touchdown: the force comes in over the last b of the closing gap,
                # b = (road's closing speed)·HANG_RAMP (a smoothstep in the gap; exactly 1 once
                # in contact, so the contact law itself is untouched)
                band = gap_h + ramp_h * ca.fmax(sd[c] - v_free, 0.0)
                u_c = ca.fmin(ca.fmax((s[c] + gap_h + band - sh[c]) / band, 0.0), 1.0)
                sigma = u_c * u_c * (3.0 - 2.0 * u_c)
                rate = sigma * v_contact + (1.0 - sigma) * v_free
                hang_parts.append(rate)
                # lifted: hanging clear of the road (no force); touching down counts as contact
                lift_h.append(ca.if_else(u_c <= 0.0, 1.0, ca.if_else(F_unit[c] > 0, 0.0, 1.0)))
                f_eff.append(sigma * F_unit[c])
                s_out.append(ca.if_else(hanging, sh[c], s[c]))
                sd_out.append(ca.if_else(hanging, rate, sd[c]))
            F_hull = ca.fmax(ca.vertcat(*f_eff), 0.0)
            s_defl, sd_defl = ca.vertcat(*s_out), ca.vertcat(*sd_out)
            # element forces reported at the wheel's own compression (equal in contact)
            Fs2, Fd2, Fst2 = elements(s_defl, sd_defl)
            Fs, Fd, Fst = (
                ca.vertcat(*[new[c] if c in sh else old[c] for c in range(nc)])
                for new, old in ((Fs2, f_spring), (Fd2, f_damp), (Fst2, f_stop))
            )
            contact = F_hull
            lifted = ca.vertcat(*lift_h)
            s_dot_hang = ca.vertcat(*hang_parts)
        elif rigid:
            F_hull = ca.fmax(F_unit, 0.0) if self.lift_off else F_unit
            contact = F_hull
            lifted = ca.if_else(F_unit > 0, 0.0, 1.0)
            s_defl, sd_defl = s, sd
        else:
            F_hull = F_unit
            gap = w - q[nq:]
            gap_dot = wd - qd[nq:]
            kv = k_t * gap + c_t * gap_dot
            contact = ca.if_else(gap > 0, ca.fmax(kv, 0.0), 0.0) if self.lift_off else kv
            lifted = ca.if_else(gap > 0, 0.0, 1.0)
            s_defl, sd_defl = s, sd
        # bilateral generalised forces (N, N·m) for the static solve: at rest every wheel is on
        # the ground, and clipped forces would make the Newton Jacobian singular on the way
        Q_bil = ca.mtimes(Jc.T, mult * F_unit)
        Q_bil[0] = Q_bil[0] - mass[0] * g
        if not rigid:
            Q_bil = ca.vertcat(Q_bil, (-F_unit + k_t * (w - q[nq:])) - m_w * g)
        Q = ca.mtimes(Jc.T, mult * F_hull)
        Q[0] = Q[0] - mass[0] * g
        qdd_h = Q / mass
        parts = [qd, qdd_h]
        if not rigid:
            qdd_w = (-F_unit + contact) / m_w - g
            parts = [qd, qdd_h, qdd_w]
        if self.has_lag:
            parts.append(((u_clip if self.semi_active else u) - lag) / tau)
        if self.hanging:
            parts.append(s_dot_hang)
        xdot = ca.vertcat(*parts)
        p = P.vector_sym()
        args = [x, w, wd, u, p]
        names = ["x", "w", "wdot", "u", "p"]
        self.rhs = ca.Function("rhs", args, [xdot], names, ["xdot"])

        # ---- named outputs -----------------------------------------------------------
        out, onames = [], []

        def put(name, expr):
            onames.append(name)
            out.append(expr)

        for k, cname in enumerate(self.coords):
            put(cname, q[k] - q0[k])
        for k, cname in enumerate(self.coords):
            put(dot_name(cname), qd[k])
        for k, sym in enumerate(geo.coords):
            put(f"{sym}_acc", qdd_h[k])
        sfx = geo.suffix
        for c in range(nc):
            put(f"defl{sfx[c]}", s0[c] - s_defl[c])
        for c in range(nc):
            put(f"defl_dot{sfx[c]}", -sd_defl[c])
        for c in range(nc):
            put(f"force{sfx[c]}", F_hull[c] - F0[c])
        for c in range(nc):
            put(f"force_total{sfx[c]}", F_hull[c])
        for c in range(nc):
            put(f"spring_force{sfx[c]}", Fs[c])
        for c in range(nc):
            put(f"damper_force{sfx[c]}", Fd[c])
        for c in range(nc):
            put(f"stop_force{sfx[c]}", Fst[c])
        for c in range(nc):
            put(f"contact{sfx[c]}", contact[c] - N0[c])
        for c in range(nc):
            put(f"contact_total{sfx[c]}", contact[c])
        for c in range(nc):
            put(f"lift_off{sfx[c]}", lifted[c])
        for c in range(nc):
            if self.bump_stops:
                put(
                    f"bump_stop{sfx[c]}",
                    ca.if_else(s_defl[c] > s_j[c], 1.0, ca.if_else(s_defl[c] < s_r[c], -1.0, 0.0)),
                )
            else:
                put(f"bump_stop{sfx[c]}", ca.SX(0.0))
        for j, c in enumerate(self.actuated):
            # delivered actuator force; for a semi-active damper its force −c·ḋ
            put(f"u{sfx[c]}", Fd[c] if self.semi_active else act_force[j])
        for c in self.semi_corners:
            put(f"c_damper{sfx[c]}", c_semi[c])
        for c in self.semi_corners:
            # the damper's mechanical power F·ḋ (W, per side): −c·ḋ², never positive
            put(f"damper_power{sfx[c]}", Fd[c] * (-sd_defl[c]))
        if self.hanging:
            for j, c in enumerate(self.hang_corners):
                put(f"s_spring{sfx[c]}", x[2 * n_p + self.n_lag + j])
        for k, cp in enumerate(veh.crew):
            cx, cy, cz = crew[3 * k], crew[3 * k + 1], crew[3 * k + 2]
            if self.geometry == "exact":
                pos = z + cx * ca.sin(phi) + (cy * ca.sin(psi) + cz * ca.cos(psi)) * ca.cos(phi)
            else:
                pos = z + cx * phi + cy * psi
            Jp = ca.jacobian(pos, qh)
            acc = ca.mtimes(Jp, qdd_h) + ca.mtimes(ca.jacobian(ca.mtimes(Jp, qhd), qh), qhd)
            put(f"acc_{cp.name}", acc)
        for c in range(nc):
            put(f"w{sfx[c]}", w[c])
        for c in range(nc):
            put(f"wdot{sfx[c]}", wd[c])
        self.output_names = tuple(onames)
        self.outputs = ca.Function("outputs", args, [ca.vertcat(*out)], names, ["y"])
        # pieces used by the static solve and the energy checks
        self._static_res = ca.Function("static_res", args, [Q_bil], names, ["Q"])
        self._static_fun = ca.Function(
            "static_parts", args, [Fs, F_hull, contact, s], names, ["Fs", "F", "N", "s"]
        )
        self.p = P.vector()
        self.parameter_layout = tuple(P.names)

    def _free_force(self, c, sc, spring_p, C, stops, f_act):
        """Spring + stop + actuator force of corner ``c`` at spring compression ``sc`` (SX)."""
        tab = self._springs[c]
        f = C[c] * sc if tab is None else MonotoneTable.expression(sc, spring_p[c], tab.n)
        if stops is not None:
            s_j, s_r, k_stop, p_ref = stops
            pj = ca.fmax(sc - s_j[c], 0.0)
            pr = ca.fmax(s_r[c] - sc, 0.0)
            f = f + k_stop * (pj * (1 + pj / p_ref) - pr * (1 + pr / p_ref))
        return f + f_act

    # ------------------------------------------------------------------------------------
    # static equilibrium
    # ------------------------------------------------------------------------------------
    def _zero_inputs(self):
        nc = self.n_corners
        return np.zeros(nc), np.zeros(nc), np.zeros(self.n_u)

    def _solve_static(self) -> StaticEquilibrium:
        n_p = self.n_p
        qs = ca.SX.sym("q", n_p)
        w0, wd0, u0 = self._zero_inputs()
        # hanging-wheel states far below the road: every wheel in contact during the solve
        hang0 = np.full(self.n_hang, -_FAR)
        xs = ca.vertcat(qs, ca.DM.zeros(n_p), self._lag0(), hang0)
        Mdiag = self._mass_diag()
        res = self._static_res(xs, w0, wd0, u0, self.p)  # generalised force imbalance (N, N·m)
        fres = ca.Function("res", [qs], [res, ca.jacobian(res, qs)])
        # first guess: the linear model's static equilibrium (K q = gravity forces, the one
        # linear static solve; exact for linear springs and small angles)
        q = linear_model(self.vehicle, self.dofs, self.wheels).static_equilibrium().q.copy()
        scale = Mdiag[0] * GRAVITY
        r = np.asarray(fres(q)[0]).ravel()
        it = 0
        for it in range(1, 101):  # noqa: B007
            r_dm, J_dm = fres(q)
            r = np.asarray(r_dm).ravel()
            if np.max(np.abs(r)) <= 1e-11 * scale:
                break
            J = np.asarray(J_dm)
            try:
                dq = np.linalg.solve(J, -r)
            except np.linalg.LinAlgError:
                raise NumericalError("static equilibrium: singular stiffness") from None
            lam, base = 1.0, np.max(np.abs(r))
            while lam > 1e-4:
                r_try = np.asarray(fres(q + lam * dq)[0]).ravel()
                if np.max(np.abs(r_try)) < base or lam <= 1.5e-4:
                    break
                lam *= 0.5
            q = q + lam * dq
        else:
            r = np.asarray(fres(q)[0]).ravel()
        resid = float(np.max(np.abs(r)))
        if not np.all(np.isfinite(q)) or resid > 1e-6 * scale:
            raise NumericalError(
                f"static equilibrium not found (imbalance {resid:.3g} after {it} iterations)"
            )
        x = np.concatenate([q, np.zeros(n_p), self._lag0(), hang0])
        Fs, F, N, s = (np.asarray(v).ravel() for v in self._static_fun(x, w0, wd0, u0, self.p))
        if np.any(F <= 0) or np.any(N <= 0):
            raise NumericalError("static equilibrium has a wheel off the ground")
        return StaticEquilibrium(q, s, F, N, resid, it)

    def _lag0(self) -> np.ndarray:
        """Lag states at rest: forces 0, or a semi-active valve's coefficient c_min."""
        return np.full(self.n_lag, self.actuator.c_min if self.semi_active else 0.0)

    def _mass_diag(self) -> np.ndarray:
        m = np.diag(self.geometry_.mass_matrix)
        if self.wheels == "unsprung":
            mw = self.geometry_.per_corner([s.unsprung_mass for s in self.vehicle.stations])
            m = np.concatenate([m, mw])
        return m

    def _set_static(self, st: StaticEquilibrium) -> None:
        idx = self._P.index
        p = self.p
        p[idx["q0"]] = st.q
        p[idx["s0"]] = st.compression
        p[idx["F0"]] = st.force
        p[idx["N0"]] = st.contact_force
        if self.bump_stops:
            st_k = self.geometry_.station
            jt = np.array([self.vehicle.stations[k].jounce_travel for k in st_k])
            rt = np.array([self.vehicle.stations[k].rebound_travel for k in st_k])
            p[idx["s_jounce"]] = np.where(np.isfinite(jt), st.compression + jt, _FAR)
            p[idx["s_rebound"]] = np.where(np.isfinite(rt), st.compression - rt, -_FAR)

    # ------------------------------------------------------------------------------------
    # public helpers
    # ------------------------------------------------------------------------------------
    def parameter(self, name: str) -> np.ndarray:
        """The numeric value of one named parameter (a copy)."""
        return self.p[self._P.index[name]].copy()

    def on_road(self, x, w) -> np.ndarray:
        """``x`` with every hanging-wheel state put on the road (``s = w − Δ``, m).

        The start of a run: each wheel's spring compression is the road's under the hull's
        initial position, plus what ``x`` holds beyond the static compression (a deviation the
        caller asked for). Plants without hanging states return ``x`` unchanged (a copy).

        Parameters
        ----------
        x : ndarray, shape (n_x,)
        w : ndarray, shape (n_corners,)
            Road height under each corner (m).
        """
        x = np.array(x, dtype=float)
        if not self.n_hang:
            return x
        w0, wd0, u0 = self._zero_inputs()
        s_road = np.asarray(self._static_fun(x, w, wd0, u0, self.p)[3]).ravel()
        hc = list(self.hang_corners)
        x[-self.n_hang :] = s_road[hc] + (x[-self.n_hang :] - self.static.compression[hc])
        return x

    def evaluate(self, x, w=None, wdot=None, u=None) -> dict[str, np.ndarray]:
        """Named outputs at one state (numpy), road and actuator input default 0."""
        w0, wd0, u0 = self._zero_inputs()
        y = self.outputs(
            x,
            w0 if w is None else w,
            wd0 if wdot is None else wdot,
            u0 if u is None else u,
            self.p,
        )
        y = np.asarray(y).ravel()
        return dict(zip(self.output_names, y, strict=True))

    def linearize(self) -> dict[str, np.ndarray]:
        """Jacobians at static equilibrium, road 0, actuator input 0.

        Returns
        -------
        dict
            ``A`` (n_x, n_x), ``Bw`` and ``Bwd`` (n_x, n_corners), ``Bu`` (n_x, n_u), in the
            state order :attr:`states` (the LTI order for the hull and wheels).
        """
        x = ca.SX.sym("x", self.n_x)
        w = ca.SX.sym("w", self.n_corners)
        wd = ca.SX.sym("wd", self.n_corners)
        u = ca.SX.sym("u", self.n_u)
        f = self.rhs(x, w, wd, u, self.p)
        jac = ca.Function(
            "linearization",
            [x, w, wd, u],
            [ca.jacobian(f, x), ca.jacobian(f, w), ca.jacobian(f, wd), ca.jacobian(f, u)],
        )
        w0, wd0, u0 = self._zero_inputs()
        A, Bw, Bwd, Bu = (np.asarray(m) for m in jac(self.x_static, w0, wd0, u0))
        return {"A": A, "Bw": Bw, "Bwd": Bwd, "Bu": Bu}

    def max_eigenvalue(self, with_stops: bool = True) -> float:
        """Estimate of the largest eigenvalue magnitude of the model (1/s).

        From the linearisation at static equilibrium, with every corner's jounce stop
        engaged at :data:`~tracksusp.sim.characteristics.STOP_REFERENCE_PENETRATION` when
        ``with_stops`` (the stiffest state a run is expected to visit), and the larger damper
        coefficient of each damper.
        """
        veh = self.vehicle
        stations = []
        k_extra = (
            stop_tangent_stiffness(stiffness=self.stop_stiffness, progression=self.stop_progression)
            if (with_stops and self.bump_stops)
            else 0.0
        )
        semi_st = set(self.actuator.stations) if self.semi_active else set()
        c_hi = self.actuator.c_max if self.semi_active else 0.0
        for i, s in enumerate(veh.stations):
            d = s.damper
            if i + 1 in semi_st:  # the semi-active damper at its firmest
                d = Damper(c_hi, c_hi)
            mu = 0.0 if d is None else max(d.compression, d.rebound)
            tab = damper_table(d)
            if tab is not None:
                mu = max(mu, float(np.max(np.abs(tab.slopes))))
            spring = spring_table(s)
            C = s.stiffness if spring is None else float(np.max(spring.derivative(spring.knots)))
            stations.append(
                dataclasses.replace(
                    s,
                    stiffness=C + k_extra,
                    damper=None if mu == 0.0 else type(d)(mu, mu),
                    spring_deflection=None,
                    spring_force=None,
                )
            )
            del i
        hm = hull_matrices(
            dataclasses.replace(veh, stations=tuple(stations)), self.dofs, self.wheels
        )
        A = hm.state_matrix()
        lam = float(np.max(np.abs(np.linalg.eigvals(A))))
        if self.hanging:
            # hanging-wheel states: dṡ/ds = −(C + k_stop)/μ (damper's softest slope), and the
            # drift correction 1/τ
            lam = max(lam, 1.0 / HANG_TAU)
            for i, st_ in enumerate(veh.stations):
                d = st_.damper
                if i + 1 in semi_st:  # the semi-active damper at its softest
                    c_lo = self.actuator.c_min
                    d = Damper(c_lo, c_lo)
                if d is None:
                    continue
                tab = damper_table(d)
                mu_min = (
                    min(d.compression, d.rebound)
                    if tab is None
                    else float(np.min(np.diff(tab.values) / np.diff(tab.knots)))
                )
                spring = spring_table(st_)
                C = (
                    st_.stiffness
                    if spring is None
                    else float(np.max(spring.derivative(spring.knots)))
                )
                if mu_min > 0:
                    lam = max(lam, (C + k_extra) / mu_min)
        if self.has_lag:
            lam = max(lam, 1.0 / self.actuator.time_constant)
        return lam


def _inverse_table(table: MonotoneTable, damper=None) -> MonotoneTable:
    """The inverse (resisting force N → extension velocity m/s) of a damper table."""
    f = np.asarray(table.values, dtype=float)
    if np.any(np.diff(f) <= 0):
        raise DesignError(
            "vehicle.dampers.force_table",
            f,
            "strictly increasing forces (the hanging-wheel law inverts the damper table)",
        )
    return monotone_table(f, table.knots, "vehicle.dampers (inverse)")


def build_plant(
    vehicle: Vehicle,
    dofs=("bounce", "pitch"),
    wheels: str = "rigid",
    actuator: ActuatorSpec | None = None,
    *,
    geometry: str = "exact",
    bump_stops: bool = True,
    lift_off: bool = True,
    stop_stiffness: float = STOP_STIFFNESS,
    stop_progression: float = STOP_PROGRESSION,
) -> NonlinearPlant:
    """Build the nonlinear plant and solve its static equilibrium.

    Parameters
    ----------
    vehicle : Vehicle
    dofs : tuple of str
        ``("bounce", "pitch")`` (sides lumped) or ``("bounce", "pitch", "roll")``.
    wheels : {"rigid", "unsprung"}
    actuator : ActuatorSpec, optional
        Force actuators (limit applied by the caller, lag as plant states).
    geometry : {"exact", "linear"}
        Hull-point kinematics (see the module docstring).
    bump_stops : bool
        Model the jounce/rebound stops beyond each station's travel.
    lift_off : bool or {"hanging", "clip"}
        One-sided wheel–ground contact. Rigid wheels: ``True``/``"hanging"`` (a lifted wheel
        hangs, its spring and damper relaxing, until the road meets it again; one extra state
        per corner) or ``"clip"`` (the former law, station force ``max(0, F)`` at the road's
        deflection). Unsprung wheels: any true value is the one-sided Kelvin–Voigt contact.
        ``False``: bilateral contact.
    stop_stiffness : float
        Initial stop rate per side (N/m), default :data:`~tracksusp.sim.characteristics.STOP_STIFFNESS`.
    stop_progression : float
        Stop progression length (m), default
        :data:`~tracksusp.sim.characteristics.STOP_PROGRESSION`.

    Returns
    -------
    NonlinearPlant

    Raises
    ------
    DesignError
        Bad arguments, or unsprung wheels without positive masses / contact stiffnesses.
    NumericalError
        No static equilibrium with every wheel on the ground.
    """
    if not isinstance(vehicle, Vehicle):
        raise DesignError("vehicle", vehicle, "a tracksusp Vehicle")
    check_choice("wheels", wheels, ("rigid", "unsprung"))
    check_choice("geometry", geometry, GEOMETRIES)
    if actuator is not None and not isinstance(actuator, ActuatorSpec):
        raise DesignError("actuator", actuator, "an ActuatorSpec or None")
    if lift_off is not True and lift_off is not False and lift_off not in LIFT_OFF_LAWS:
        raise DesignError("lift_off", lift_off, "True, False, 'hanging' or 'clip'")
    check_positive("stop_stiffness", stop_stiffness, "N/m")
    check_positive("stop_progression", stop_progression, "m")
    veh = effective_vehicle(vehicle, actuator)
    if wheels == "unsprung":
        _ = linear_model(veh, dofs, wheels).matrices  # validates masses and contact stiffnesses
    if not math.isfinite(stop_stiffness):
        raise DesignError("stop_stiffness", stop_stiffness, "a finite rate (N/m)")
    return NonlinearPlant(
        veh,
        dofs,
        wheels,
        actuator,
        geometry,
        bump_stops,
        lift_off,
        (float(stop_stiffness), float(stop_progression)),
    )
