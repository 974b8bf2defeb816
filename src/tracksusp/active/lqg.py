"""LQG: the wheelbase-preview LQR on a Kalman-filter estimate from realistic sensors.

Sensors (each with white noise of the given standard deviation, drawn by the controller):

=============== =========================================== ===========================
sensor          signal                                      default noise (assumption)
=============== =========================================== ===========================
gyro            hull pitch rate ``phi_dot``                 0.002 rad/s
accelerometer   vertical acceleration at the CG ``z_acc``   0.05 m/s²
potentiometers  suspension deflection ``defl[i]``, all      0.5 mm
load cells      delivered actuator force ``f[i]`` (lag)     0.2 % of the force limit
                                                            (20.6 N for the M113's
                                                            10.3 kN, 56 N for the Marder)
=============== =========================================== ===========================

Neither the hull's absolute position nor the road is measured. The estimator's model is the
design model (:mod:`tracksusp.active.model`) plus the road under the stations as the
wheelbase chain of :mod:`tracksusp.active.preview` (the road the front station runs over
reaches the rear ones later): the road height at the front station is a slightly leaky
random walk, ``ξ_front ← ρ·ξ_front + e`` with ``ρ = exp(−2π·n_c·V·dt)`` (``n_c`` = 0.011
cycle/m, the ISO 8608 band's lower edge) and ``Var e = 2π²·G_d(n0)·n0²·V·dt`` (the height
increment of an ISO 8608 road, waviness 2, of the design class). The steady-state Kalman
gain comes from ``control.dlqe``; the filter is used in its *current* form (the measurement
of sample k corrects the estimate before the move of sample k).

The control law is the preview LQR's for the same road model, ``u = −K X̂ − K_ξ ξ̂`` (the
separation principle: LQR and Kalman filter designed apart).
"""

from __future__ import annotations

import dataclasses
import math

import control
import numpy as np

from tracksusp.active.cost import CostWeights
from tracksusp.active.lqr import LQR, _corner_track, preview_gain, road_cost_terms
from tracksusp.active.preview import road_preview
from tracksusp.controller import ActuatorSpec, Controller, Measurement
from tracksusp.errors import DesignError, NumericalError, check_nonnegative, check_positive
from tracksusp.road import iso8608_gd
from tracksusp.vehicle import Vehicle

__all__ = ["LQG", "DEFAULT_NOISE", "FORCE_NOISE_SHARE", "kalman_gains"]

#: Default sensor noise standard deviations (SI), assumptions. ``force`` is the value for a
#: 10 kN actuator: a load cell's noise is a share of its full scale, so the default scales with
#: the force limit (:data:`FORCE_NOISE_SHARE`).
DEFAULT_NOISE = {"pitch_rate": 0.002, "acc": 0.05, "defl": 0.5e-3, "force": 20.0}

#: Default load-cell noise as a share of the actuator force limit.
FORCE_NOISE_SHARE = 0.002

_ISO_N0 = 0.1
_ISO_NMIN = 0.011


def kalman_gains(A, C, Qn, Rn) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Steady-state Kalman filter of ``x⁺ = A x + w``, ``y = C x + v`` (``control.dlqe``).

    Returns
    -------
    L : ndarray
        Predictor gain (``x̂⁺ = A x̂ + B u + L (y − C x̂)``), from ``control.dlqe``.
    M : ndarray
        Current-estimator (filter) gain ``M = P Cᵀ (C P Cᵀ + Rn)⁻¹``; ``L = A M``.
    P : ndarray
        A-priori error covariance (discrete Riccati solution).
    """
    n = A.shape[0]
    try:
        L, P, _ = control.dlqe(A, np.eye(n), C, Qn, Rn)
    except (ValueError, np.linalg.LinAlgError, control.ControlArgument) as exc:
        raise NumericalError(f"Kalman filter Riccati equation failed: {exc}") from None
    P = np.asarray(P)
    S = C @ P @ C.T + Rn
    M = np.linalg.solve(S, C @ P).T
    return np.asarray(L), M, P


class LQG(Controller):
    """Wheelbase-preview LQR on a Kalman-filter estimate (see the module docstring).

    Parameters
    ----------
    vehicle : Vehicle
    actuator : ActuatorSpec
    weights : CostWeights, optional
        LQR weights; default Bryson's rule with the road-holding term ``contact`` at relative
        weight 1 for unsprung wheels (without it, wheel lift-off -- which the estimator's
        linear model does not know -- corrupts the estimate and the loop can run away).
    dt : float
        Sample time (s).
    noise : dict, optional
        Sensor noise standard deviations: ``pitch_rate`` (rad/s), ``acc`` (m/s²), ``defl`` (m),
        ``force`` (N); missing keys take :data:`DEFAULT_NOISE`, ``force`` its share
        :data:`FORCE_NOISE_SHARE` of the actuator's force limit.
    road_class : str
        ISO 8608 class of the road model (``"A"``..``"H"``).
    process_noise : float
        Standard deviation of the unmodelled hull acceleration per sample (m/s² at the hull
        points), for model mismatch.
    wheel_process_noise : float, optional
        The same for the road wheels (unsprung model); default the static station load over
        the wheel mass (a wheel lifting off loses a force that large).
    seed : int
        Seed of the sensor-noise generator (reset by :meth:`reset`).
    dofs, wheels, name
        As for :class:`~tracksusp.active.lqr.LQR`.
    """

    def __init__(
        self,
        vehicle: Vehicle,
        actuator: ActuatorSpec,
        weights: CostWeights | None = None,
        dt: float = 0.02,
        noise: dict | None = None,
        road_class: str = "D",
        process_noise: float = 0.2,
        wheel_process_noise: float | None = None,
        seed: int = 0,
        dofs=("bounce", "pitch"),
        wheels: str = "rigid",
        name: str = "lqg",
    ):
        if tuple(dofs) != ("bounce", "pitch"):
            raise DesignError("dofs", dofs, "('bounce', 'pitch') for LQG")
        scaled = {"force": FORCE_NOISE_SHARE * float(actuator.force_limit)}
        noise = {**DEFAULT_NOISE, **scaled, **(noise or {})}
        for k, v in noise.items():
            if k not in DEFAULT_NOISE:
                raise DesignError(f"noise.{k}", v, "one of " + ", ".join(DEFAULT_NOISE))
            check_positive(f"noise.{k}", v)
        self.noise = noise
        self.road_gd = iso8608_gd(road_class)
        self.road_class = road_class
        self.process_noise = check_nonnegative("process_noise", process_noise, "m/s²")
        if wheel_process_noise is None:
            # the unmodelled wheel force can be as large as the static load (lift-off)
            mw = max((s.unsprung_mass for s in vehicle.stations), default=0.0)
            load = vehicle.sprung_mass * 9.80665 / (2 * vehicle.n_stations)
            wheel_process_noise = load / mw if mw > 0 else 0.0
        self.wheel_process_noise = check_nonnegative(
            "wheel_process_noise", wheel_process_noise, "m/s²"
        )
        self.seed = int(seed)
        if weights is None:
            weights = CostWeights({"contact": 1.0} if wheels == "unsprung" else {})
        self.lqr = LQR(vehicle, actuator, weights, dt, "wheelbase", dofs, wheels, name=name)
        self.model = self.lqr.model
        self.cost = self.lqr.cost
        self.actuator = actuator
        self.dt = self.lqr.dt
        self.dofs = tuple(dofs)
        self.wheels = wheels
        self.name = name
        self._designs: dict = {}
        self._iphid = self.model.states.index("phi_dot")
        self.reset()

    # ---- design per speed ------------------------------------------------------------------
    def sensors(self) -> list[str]:
        """Names of the measured signals, in the measurement vector's order."""
        m = self.model
        names = ["phi_dot", "z_acc"] + [f"defl[{i + 1}]" for i in range(m.n_w)]
        if m.lag:
            names += [m.states[m.n_hull + j] for j in range(m.n_u)]
        return names

    def design(self, speed: float) -> dict:
        """Estimator and control matrices at ``speed`` (m/s), cached."""
        key = round(float(speed), 9)
        if key in self._designs:
            return self._designs[key]
        m, cm = self.model, self.cost
        rp = road_preview(m.corner_x, speed, self.dt, "wheelbase", _corner_track(m))
        rho = math.exp(-2 * math.pi * _ISO_NMIN * speed * self.dt)
        S = rp.S.copy()
        S[-1, -1] = rho
        rp = dataclasses.replace(rp, S=S, L1=rp.L0 @ S)
        K_xi, _ = preview_gain(m, cm, rp, self.lqr.K, self.lqr.P)
        E_xi, _ = road_cost_terms(m, cm, rp)
        n_x, n_xi = m.n_x, rp.n_xi
        A = np.block([[m.Phi, E_xi], [np.zeros((n_xi, n_x)), S]])
        B = np.vstack([m.Gamma, np.zeros((n_xi, m.n_u))])
        # measurements: y = Cy Z + Dy u_prev
        rows_C, rows_D, sig = [], [], []
        for name in self.sensors():
            if name.startswith("f["):
                c = np.zeros(n_x + n_xi)
                c[m.states.index(name)] = 1.0
                rows_C.append(c)
                rows_D.append(np.zeros(m.n_u))
                sig.append(self.noise["force"])
                continue
            C, D, Dw, Dwd = m.output(name)
            Cz = np.concatenate([C, Dw @ rp.L0 + Dwd @ (rp.L1 - rp.L0) / self.dt])
            rows_C.append(Cz)
            rows_D.append(D)
            sig.append(self._noise_of(name))
        Cy = np.vstack(rows_C)
        Dy = np.vstack(rows_D)
        Rn = np.diag(np.square(sig))
        # process noise: unmodelled hull accelerations (velocity states), actuator force
        # noise, and the road entering at the front of the chain
        q = np.zeros(n_x + n_xi)
        lever = max(abs(x) for x in m.corner_x)
        q[m.states.index("z_dot")] = (self.process_noise * self.dt) ** 2
        q[m.states.index("phi_dot")] = (self.process_noise * self.dt / lever) ** 2
        for i, name in enumerate(m.states):
            if name.startswith("y_dot"):
                q[i] = (self.wheel_process_noise * self.dt) ** 2
        if m.lag:
            q[m.n_hull : n_x] = (0.01 * m.actuator.force_limit) ** 2
        q[n_x + n_xi - 1] = 2 * math.pi**2 * self.road_gd * _ISO_N0**2 * speed * self.dt
        q[:n_x] += 1e-14
        L, M, P = kalman_gains(A, Cy, np.diag(q), Rn)
        d = {
            "preview": rp,
            "A": A,
            "B": B,
            "C": Cy,
            "D": Dy,
            "L": L,
            "M": M,
            "P": P,
            "K": np.hstack([self.lqr.K, K_xi]),
            "sigma": np.asarray(sig),
        }
        self._designs[key] = d
        return d

    def _noise_of(self, name: str) -> float:
        if name == "phi_dot":
            return self.noise["pitch_rate"]
        if name == "z_acc":
            return self.noise["acc"]
        if name == "phi_acc":  # two accelerometers, front and rear, a wheelbase apart
            span = float(np.max(self.model.corner_x) - np.min(self.model.corner_x))
            return self.noise["acc"] * math.sqrt(2.0) / span
        return self.noise["defl"]

    # ---- Controller interface ---------------------------------------------------------------
    def reset(self) -> None:
        self._rng = np.random.default_rng(self.seed)
        self._Z = None
        self._u_prev = np.zeros(self.model.n_u)
        self._steps = 0
        self._speed = None

    def measure(self, m: Measurement) -> np.ndarray:
        """The noisy sensor vector for a measurement (without the noise: see :meth:`sensors`)."""
        mod = self.model
        y = [m.x[self._iphid], m.hull_acc[0]] + list(np.asarray(m.defl, dtype=float))
        if mod.lag:
            f = np.asarray(m.force, dtype=float)
            y += list(f if f.size else np.zeros(mod.n_u))
        return np.asarray(y, dtype=float)

    def force(self, m: Measurement) -> np.ndarray:
        d = self.design(m.speed)
        if self._Z is None or self._speed != m.speed:
            self._Z = np.zeros(d["A"].shape[0])
            self._speed = m.speed
        y = self.measure(m) + self._rng.standard_normal(d["sigma"].size) * d["sigma"]
        innov = y - d["C"] @ self._Z - d["D"] @ self._u_prev
        Zf = self._Z + d["M"] @ innov
        u = -d["K"] @ Zf
        lim = self.actuator.force_limit
        u = np.clip(u, -lim, lim)
        self._Z = d["A"] @ Zf + d["B"] @ u
        self._u_prev = u
        self._steps += 1
        self.last_estimate = Zf
        return u

    def stats(self) -> dict:
        return {"steps": self._steps}
