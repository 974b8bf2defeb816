"""Linear MPC with road preview: one QP built once, solved every sample (CasADi QP solvers).

The QP (:mod:`tracksusp.active.mpc_qp`) has the design model's dynamics over a horizon of
``N`` samples, the Bryson-weighted ride cost, the discrete-Riccati terminal cost (with its
road-preview term), hard force bounds ``|u| ≤ u_max`` and soft stroke limits (slack, so it is
always feasible). Its Hessian and constraint matrix are constant; per sample only the linear
term and the bounds change with the measured state and the road known ahead
(:mod:`tracksusp.active.preview`). The solver (:mod:`tracksusp.active.qp_solvers`) is
warm-started from the previous solution shifted by one sample.

One path for trouble, two levels. The default ``dual`` solver hands a sample that exceeds
its iteration cap or time budget, or stalls, to DAQP (:class:`~tracksusp.active.qp_solvers.
DualActiveSetQP`); :meth:`MPC.stats` counts those handovers per reason (``"qp_handovers"``,
``"qp_handovers_iterations"``, ``"qp_handovers_time"``, ``"qp_handovers_stall"``). A solve that
still fails (solver failure, non-finite result or a force bound violated beyond tolerance)
never stops the run: the controller applies the preview LQR move for that sample (clipped to
the force limit), and counts it (``"fallbacks"``; the times are in ``"fallback_times"``).
"""

from __future__ import annotations

import numpy as np

from tracksusp.active.cost import CostWeights, cost_matrices
from tracksusp.active.lqr import _corner_track, dlqr_gain
from tracksusp.active.model import design_model
from tracksusp.active.mpc_qp import build_layout, road_terms
from tracksusp.active.preview import preview_kind, road_preview
from tracksusp.active.qp_solvers import HANDOVER_REASONS, SOLVERS, make_solver
from tracksusp.controller import ActuatorSpec, Controller, Measurement
from tracksusp.errors import DesignError, check_positive
from tracksusp.geometry import hull_geometry
from tracksusp.vehicle import Vehicle

__all__ = ["MPC", "DEFAULT_SOLVER"]

#: Default QP solver (see benchmarks/RESULTS.md, section "mpc").
DEFAULT_SOLVER = "dual"


class MPC(Controller):
    """Linear MPC on the design model with road preview.

    Parameters
    ----------
    vehicle : Vehicle
    actuator : ActuatorSpec
    weights : CostWeights, optional
        Bryson's-rule weights (the LQR's defaults).
    dt : float
        Sample time (s).
    horizon : int
        Prediction horizon N in samples (default 50: 1 s at 50 Hz).
    preview : None, "none", "wheelbase" or float
        Road known ahead (:func:`~tracksusp.active.preview.road_preview`); beyond the sensor's
        reach the road is predicted to stay at the last height seen.
    solver : str
        QP solver (:data:`~tracksusp.active.qp_solvers.SOLVERS`); default
        :data:`DEFAULT_SOLVER`.
    solver_options : dict, optional
        Options passed to the solver; for ``"dual"``: ``max_iter`` (active-set changes per
        sample), ``time_budget`` (s per sample), ``fallback`` (the solver a sample is handed
        to, default ``"daqp"``), ``tol``, ``shift``, ``block_rounds``, ``block_min``.
    stroke : float or array_like, optional
        Soft stroke limit per station (m), the same in compression and extension; default
        each station's jounce travel in compression and rebound travel in extension.
    dofs, wheels
        The design model.
    name : str
        Name in tables.
    """

    def __init__(
        self,
        vehicle: Vehicle,
        actuator: ActuatorSpec,
        weights: CostWeights | None = None,
        dt: float = 0.02,
        horizon: int = 50,
        preview="wheelbase",
        solver: str = DEFAULT_SOLVER,
        solver_options: dict | None = None,
        stroke=None,
        dofs=("bounce", "pitch"),
        wheels: str = "rigid",
        name: str = "mpc",
    ):
        self.dt = check_positive("dt", dt, "s")
        if isinstance(horizon, bool) or not isinstance(horizon, (int, np.integer)) or horizon < 1:
            raise DesignError("horizon", horizon, "an integer >= 1 (samples)")
        if solver not in SOLVERS:
            raise DesignError("solver", solver, "one of " + ", ".join(SOLVERS))
        preview_kind(preview)
        self.actuator = actuator
        self.dofs = tuple(dofs)
        self.wheels = wheels
        self.name = name
        self.preview = preview
        self.horizon = int(horizon)
        self.solver_name = solver
        self.weights = weights or CostWeights()
        self.model = design_model(vehicle, actuator, dt, dofs, wheels)
        self.cost = cost_matrices(self.model, self.weights)
        m = self.model
        self.K, self.P = dlqr_gain(m.Phi, m.Gamma, self.cost.Q, self.cost.Rt, self.cost.N)
        corner_station = _corner_station(m)
        if stroke is None:
            jounce = np.array([st.jounce_travel for st in m.vehicle.stations])
            rebound = np.array([st.rebound_travel for st in m.vehicle.stations])
            st = np.vstack([jounce[corner_station], rebound[corner_station]])
        else:
            one = np.broadcast_to(np.asarray(stroke, dtype=float), (m.vehicle.n_stations,))
            if np.any(~(one > 0)):
                raise DesignError("stroke", stroke, "positive stroke limits (m)")
            st = np.vstack([one[corner_station], one[corner_station]])
        self.stroke = st
        self.layout = build_layout(m, self.cost, self.P, self.horizon, SOLVERS[solver], self.stroke)
        self.qp = make_solver(self.layout, solver, solver_options)
        self._terms: dict = {}
        self.reset()

    # ---- per speed --------------------------------------------------------------------------
    def road_terms(self, speed: float):
        """Road model and its QP maps at ``speed`` (m/s), cached."""
        key = round(float(speed), 9)
        if key not in self._terms:
            rp = road_preview(
                self.model.corner_x, speed, self.dt, self.preview, _corner_track(self.model)
            )
            self._terms[key] = road_terms(self.layout, self.model, self.cost, rp, self.K, self.P)
        return self._terms[key]

    # ---- Controller interface ---------------------------------------------------------------
    def reset(self) -> None:
        self._z = None
        self._lam_x = None
        self._lam_a = None
        self._fallbacks = 0
        self._fallback_times: list[float] = []
        self._steps = 0
        self._iters: list[int] = []
        self._bound_active = 0
        self._handovers = dict.fromkeys(HANDOVER_REASONS, 0)
        self.last_plan = None
        if hasattr(self, "qp") and hasattr(self.qp, "reset"):
            self.qp.reset()

    def qp_data(self, X: np.ndarray, xi: np.ndarray, speed: float) -> dict:
        """The (scaled) QP's per-sample data ``g, lba, uba, lbx, ubx`` for state X and road ξ."""
        L = self.layout
        rt = self.road_terms(speed)
        g = L.g0 + rt.Gxi @ xi
        shift = rt.Axi @ xi
        lbx, ubx = L.lbx, L.ubx
        if L.kind == "condensed":
            g = g + L.Gx @ X
            shift = shift + L.Ax @ X
        else:
            lbx = lbx.copy()
            ubx = ubx.copy()
            x0 = X / L.zscale[L.x0_index]
            lbx[L.x0_index] = x0
            ubx[L.x0_index] = x0
        return {"g": g, "lba": L.lba - shift, "uba": L.uba - shift, "lbx": lbx, "ubx": ubx}

    def plan(self, X: np.ndarray, xi: np.ndarray, speed: float):
        """Solve the QP for design state X and known road ξ.

        Returns
        -------
        U : ndarray, shape (N, n_u)
            Planned force commands (N), NaN if the solve failed.
        result : QPResult
        """
        data = self.qp_data(X, xi, speed)
        z0 = self._warm(X) if self._z is not None else None
        res = self.qp.solve(
            data["g"],
            data["lba"],
            data["uba"],
            data["lbx"],
            data["ubx"],
            z0,
            self._lam_x,
            self._lam_a,
        )
        U = res.z[self.layout.u_index] * self.layout.zscale[self.layout.u_index]
        lim = self.actuator.force_limit
        if res.ok and np.any(np.abs(U[0]) > lim * (1 + 1e-6) + 1e-6):
            res.ok = False
            res.status = "force bound violated"
        return U, res

    def _warm(self, X):
        """Previous solution shifted by one sample (last stage repeated)."""
        L = self.layout
        z = self._z
        if L.kind == "condensed":
            n_u = self.model.n_u
            N = L.N
            zz = z.copy()
            zz[: (N - 1) * n_u] = z[n_u : N * n_u]
            return zz
        n_x, n_u = self.model.n_x, self.model.n_u
        blk = n_x + n_u + (L.structure["nu"][0] - n_u)
        zz = np.empty_like(z)
        zz[:-blk] = z[blk:]
        zz[-blk:] = z[-blk:]
        zz[L.x0_index] = X / L.zscale[L.x0_index]
        return zz

    def force(self, m: Measurement) -> np.ndarray:
        self._steps += 1
        X = self.model.state_from(m.x, m.force)
        rt = self.road_terms(m.speed)
        xi = rt.preview.from_measurement(m)
        lim = self.actuator.force_limit
        try:
            U, res = self.plan(X, xi, m.speed)
            ok = res.ok
        except (RuntimeError, ValueError, np.linalg.LinAlgError):
            ok, res = False, None
        if res is not None and res.handover:
            self._handovers[res.handover] += 1
        if not ok:
            self._fallbacks += 1
            self._fallback_times.append(float(m.t))
            self._z = self._lam_x = self._lam_a = None
            if hasattr(self.qp, "reset"):
                self.qp.reset()
            u = -self.K @ X - rt.K_xi @ xi
            return np.clip(u, -lim, lim)
        self._z = res.z
        self._lam_x, self._lam_a = res.lam_x, res.lam_a
        self._iters.append(res.iterations)
        self.last_plan = U
        u = np.clip(U[0], -lim, lim)
        if np.any(np.abs(u) >= lim * (1 - 1e-6)):
            self._bound_active += 1
        return u

    def stats(self) -> dict:
        """Run statistics since :meth:`reset`: ``steps``; ``fallbacks`` (samples given the
        LQR move) and their ``fallback_times`` (s); ``force_bound_active_steps``; the QP's
        ``qp_iterations_median`` and ``qp_iterations_max`` (active-set changes; the
        ``dual`` solver counts a block round as one); ``qp_handovers``
        (samples the ``dual`` solver handed to DAQP) and per reason ``qp_handovers_iterations``,
        ``qp_handovers_time``, ``qp_handovers_stall``; ``solver``."""
        it = np.asarray(self._iters) if self._iters else np.zeros(1)
        return {
            "steps": self._steps,
            "fallbacks": self._fallbacks,
            "fallback_times": list(self._fallback_times),
            "force_bound_active_steps": self._bound_active,
            "qp_iterations_median": float(np.median(it)),
            "qp_iterations_max": int(it.max()),
            "qp_handovers": int(sum(self._handovers.values())),
            **{f"qp_handovers_{k}": int(v) for k, v in self._handovers.items()},
            "solver": self.solver_name,
        }


def _corner_station(model) -> np.ndarray:
    return hull_geometry(model.vehicle, model.dofs).station
