"""Closed-loop stability and stability margins of a linear controller on a linear vehicle.

A controller is designed on its nominal vehicle (the one it was built with); these functions
close its loop (:mod:`tracksusp.active.systems`) around the linear plant of *any* vehicle --
a load case, a changed design -- sampled at the controller's ``dt`` (exact for the held
command, so poles and margins are exact for the sampled loop):

:func:`closed_loop_stability`
    The closed loop's poles; stable when every pole is inside the unit circle (discrete) or
    in the open left half-plane (continuous). Instability is reported -- ``stable = False``
    and the offending poles -- never raised.
:func:`loop_margins`
    Loop-at-a-time margins at each actuator input: the loop is broken at the command
    ``u_cmd[i]`` entering actuator ``i`` while the other loops stay closed, giving the loop
    transfer ``L_i`` (negative-feedback convention: the closed loop is ``1/(1 + L_i)``).
    From it: the classical gain and phase margins (python-control's definitions, at crossings
    solved on the exact frequency response: :func:`crossings` says why not the default route
    of ``control.stability_margins``), the balanced disk margin α (``control.disk_margins``
    with skew 0: the largest α for which every simultaneous gain and phase variation
    ``(1 + α δ/2)/(1 − α δ/2)``, ``|δ| ≤ 1``, keeps the loop stable; for a SISO loop
    ``α = 1/‖S − 1/2‖∞ = 1/‖(S − T)/2‖∞``) with the gain and phase margins it guarantees, and
    the peaks of the sensitivity ``S = 1/(1 + L_i)`` and complementary sensitivity
    ``T = L_i/(1 + L_i)`` (``1/‖S‖∞`` is the distance of ``L_i`` from −1).

Frequencies are in rad/s; for a discrete loop the grid ends just below the Nyquist frequency
``π/dt`` (which, with ω = 0, is added for the peaks and the disk margin). The margins of a loop whose closed loop is unstable are still computed but carry
``closed_loop_stable = False``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import control
import numpy as np
import scipy.optimize

from tracksusp.active.lqg import LQG
from tracksusp.active.skyhook import Skyhook
from tracksusp.active.systems import controller_system, plant_system
from tracksusp.controller import Controller
from tracksusp.errors import DesignError, check_positive
from tracksusp.vehicle import Vehicle

__all__ = [
    "DEFAULT_SPEED",
    "ClosedLoopStability",
    "LoopMargin",
    "LoopMargins",
    "broken_loop",
    "closed_loop",
    "closed_loop_stability",
    "crossings",
    "stability_of",
    "loop_margins",
]

EPS = float(np.finfo(float).eps)

#: Speed (m/s) at which an LQG's filter is taken when none is given (36 km/h).
DEFAULT_SPEED = 10.0


def _needs_hold(controller) -> bool:
    if not isinstance(controller, LQG):
        return False
    return bool(np.any(controller.design(DEFAULT_SPEED)["D"]))


def _parts(controller: Controller, vehicle: Vehicle, speed, continuous: bool):
    if not isinstance(vehicle, Vehicle):
        raise DesignError("vehicle", vehicle, "a Vehicle to close the loop on")
    if continuous:
        if not isinstance(controller, Skyhook):
            raise DesignError("continuous", continuous, "False for a sampled controller (LQR, LQG)")
        plant = plant_system(vehicle, controller, dt=0.0)
        ctrl = controller_system(controller, dt=0.0, vehicle=vehicle)
        return plant, ctrl
    if isinstance(controller, LQG):
        speed = DEFAULT_SPEED if speed is None else check_positive("speed", speed, "m/s")
    plant = plant_system(vehicle, controller, hold=_needs_hold(controller))
    opts = {"vehicle": vehicle} if isinstance(controller, Skyhook) else {}
    ctrl = controller_system(controller, speed, **opts)
    missing = [s for s in ctrl.input_labels if s not in plant.output_labels + plant.input_labels]
    missing = [s for s in missing if not s.startswith("xi[")]
    if missing:
        raise DesignError(
            "vehicle",
            vehicle.name,
            "a vehicle whose linear model has the controller's signals (missing "
            + ", ".join(missing)
            + ")",
        )
    return plant, ctrl


def closed_loop(
    controller: Controller,
    vehicle: Vehicle,
    speed: float | None = None,
    continuous: bool = False,
) -> control.StateSpace:
    """The closed loop of ``controller`` on the linear plant of ``vehicle``.

    Parameters
    ----------
    controller : LQR, LQG, Skyhook or MPC (its unconstrained law)
    vehicle : Vehicle
        The vehicle driven (the controller's own, or a load case of it).
    speed : float, optional
        Speed (m/s) of the preview gain (LQR) and of the filter (LQG; default
        :data:`DEFAULT_SPEED`). Without it an LQR's loop has no preview inputs.
    continuous : bool
        Skyhook only: the continuous law on the continuous plant (``dt = 0``).

    Returns
    -------
    control.StateSpace
        Discrete (``dt = controller.dt``) unless ``continuous``. Inputs the road (``w[..]``,
        ``wdot[..]``, and ``xi[..]`` with preview); outputs the plant's outputs (hull outputs,
        delivered forces ``u[..]``) and the commands ``u_cmd[..]``; states the plant's, then
        the controller's.
    """
    plant, ctrl = _parts(controller, vehicle, speed, continuous)
    road = [s for s in plant.input_labels if not s.startswith("u_cmd")]
    road += [s for s in ctrl.input_labels if s.startswith("xi[")]
    outs = list(plant.output_labels) + list(ctrl.output_labels)
    sys = control.interconnect(
        [plant, ctrl],
        inplist=road,
        inputs=road,
        outlist=outs,
        outputs=outs,
        check_unused=False,
        name=f"{getattr(controller, 'name', 'controller')}_loop",
    )
    return control.ss(
        sys.A,
        sys.B,
        sys.C,
        sys.D,
        sys.dt,
        states=list(plant.state_labels) + list(ctrl.state_labels),
        inputs=road,
        outputs=outs,
        name=sys.name,
    )


# ---- stability -----------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class ClosedLoopStability:
    """Closed-loop poles of a controller on a vehicle.

    Attributes
    ----------
    controller, vehicle : str
        Names.
    dt : float
        Sample time (s); 0 for a continuous loop.
    poles : ndarray of complex
        Closed-loop poles (z-plane when ``dt > 0``, s-plane (1/s) otherwise).
    stable : bool
        Every pole strictly inside the unit circle (``|z| < 1``) or left half-plane.
    unstable_poles : ndarray of complex
        The poles with ``|z| ≥ 1`` (``Re s ≥ 0``).
    spectral_radius : float
        ``max |z|`` (discrete); ``nan`` for a continuous loop.
    growth_rate : float
        ``max Re s`` (1/s) with ``s = ln(z)/dt`` for a discrete loop: the slowest decay
        (negative) or fastest growth (positive) of a free response.
    min_damping : float
        Smallest damping ratio ``−Re s/|s|`` over the poles (``s`` as above; poles at z = 0
        are left out).
    """

    controller: str
    vehicle: str
    dt: float
    poles: np.ndarray
    stable: bool
    unstable_poles: np.ndarray
    spectral_radius: float
    growth_rate: float
    min_damping: float

    def s_poles(self) -> np.ndarray:
        """The poles in the s-plane (1/s): ``ln(z)/dt`` for a discrete loop (z = 0 left out)."""
        return _s_plane(self.poles, self.dt)

    def summary(self) -> dict:
        """One row: names, ``stable``, ``n_unstable``, ``spectral_radius``, ``growth_rate``,
        ``min_damping``."""
        return {
            "controller": self.controller,
            "vehicle": self.vehicle,
            "dt": self.dt,
            "stable": self.stable,
            "n_poles": int(self.poles.size),
            "n_unstable": int(self.unstable_poles.size),
            "spectral_radius": self.spectral_radius,
            "growth_rate": self.growth_rate,
            "min_damping": self.min_damping,
        }

    def to_frame(self):
        """One row per pole: ``controller, vehicle, pole_real, pole_imag, magnitude,
        frequency_hz, damping, stable`` (a ``pandas.DataFrame``; frequency and damping of the
        s-plane equivalent, NaN for a pole at z = 0)."""
        import pandas as pd

        rows = []
        for p in self.poles:
            s = _s_plane(np.array([p]), self.dt)
            s = s[0] if s.size else complex("nan")
            rows.append(
                {
                    "controller": self.controller,
                    "vehicle": self.vehicle,
                    "pole_real": float(p.real),
                    "pole_imag": float(p.imag),
                    "magnitude": float(abs(p)),
                    "frequency_hz": float(abs(s) / (2 * math.pi)),
                    "damping": float(-s.real / abs(s)) if abs(s) > 0 else float("nan"),
                    "stable": bool(_stable(np.array([p]), self.dt)),
                }
            )
        return pd.DataFrame(rows)


def _s_plane(poles: np.ndarray, dt: float) -> np.ndarray:
    poles = np.asarray(poles, dtype=complex)
    if not dt:
        return poles
    nz = poles[np.abs(poles) > 1e-12]
    return np.log(nz) / dt


def _unstable_mask(poles: np.ndarray, dt: float) -> np.ndarray:
    if dt:
        return np.abs(poles) >= 1.0
    return poles.real >= 0.0


def _stable(poles, dt) -> bool:
    return not bool(np.any(_unstable_mask(np.asarray(poles), dt)))


def stability_of(sys: control.StateSpace, controller: str = "", vehicle: str = ""):
    """:class:`ClosedLoopStability` of an already closed loop ``sys`` (its poles)."""
    dt = float(sys.dt or 0.0)
    poles = np.asarray(sys.poles(), dtype=complex)
    bad = _unstable_mask(poles, dt)
    s = _s_plane(poles, dt)
    with np.errstate(invalid="ignore", divide="ignore"):
        zeta = -s.real / np.abs(s)
    zeta = zeta[np.isfinite(zeta)]
    return ClosedLoopStability(
        controller=controller,
        vehicle=vehicle,
        dt=dt,
        poles=poles,
        stable=not bool(bad.any()),
        unstable_poles=poles[bad],
        spectral_radius=float(np.max(np.abs(poles))) if dt and poles.size else float("nan"),
        growth_rate=float(np.max(s.real)) if s.size else float("-inf"),
        min_damping=float(np.min(zeta)) if zeta.size else float("nan"),
    )


def closed_loop_stability(
    controller: Controller,
    vehicle: Vehicle,
    speed: float | None = None,
    continuous: bool = False,
) -> ClosedLoopStability:
    """Poles and stability of ``controller`` (designed on its nominal vehicle) on ``vehicle``.

    Parameters
    ----------
    controller : LQR, LQG, Skyhook or MPC
        An MPC is taken in its linear region (no limit binding):
        :func:`~tracksusp.active.systems.mpc_unconstrained_system`.
    vehicle : Vehicle
        The vehicle driven: the nominal one or a load case (a changed mass, CG, damper...).
    speed : float, optional
        Speed (m/s) of an LQG's filter (default :data:`DEFAULT_SPEED`); the LQR's preview
        is a feed-forward and does not change the poles.
    continuous : bool
        Skyhook only: the continuous law on the continuous plant.

    Returns
    -------
    ClosedLoopStability
        ``stable`` and the offending poles; an unstable loop is reported, not raised.
    """
    sys = closed_loop(
        controller, vehicle, speed if isinstance(controller, LQG) else None, continuous
    )
    return stability_of(sys, getattr(controller, "name", ""), vehicle.name)


# ---- margins -------------------------------------------------------------------------------
@dataclass(frozen=True)
class LoopMargin:
    """Margins of one broken loop (at the command ``input``); frequencies in rad/s.

    Attributes
    ----------
    input : str
        The broken actuator command, ``u_cmd[i]``.
    gain_margin : float
        Factor by which the loop gain may change before instability, ``−1/Re L`` at the phase
        crossover (``inf`` if the phase never crosses −180°; below 1 for a loop that a gain
        *reduction* destabilises); python-control's crossing, refined (:func:`crossings`).
    gain_margin_db : float
    gm_frequency : float
        Phase-crossover frequency (rad/s; NaN if none).
    phase_margin_deg : float
        Phase margin (deg; ``inf`` if ``|L|`` never crosses 1).
    pm_frequency : float
        Gain-crossover frequency (rad/s; NaN if none).
    disk_margin : float
        Balanced disk margin α (``control.disk_margins``, skew 0).
    disk_gain_margin_db, disk_phase_margin_deg : float
        The gain (dB, symmetric) and phase (deg) variations the disk guarantees together.
    peak_sensitivity, peak_complementary : float
        ``‖S‖∞``, ``‖T‖∞`` on the frequency grid.
    peak_sensitivity_frequency, peak_complementary_frequency : float
        Where they occur (rad/s).
    """

    input: str
    gain_margin: float
    gain_margin_db: float
    gm_frequency: float
    phase_margin_deg: float
    pm_frequency: float
    disk_margin: float
    disk_gain_margin_db: float
    disk_phase_margin_deg: float
    peak_sensitivity: float
    peak_sensitivity_frequency: float
    peak_complementary: float
    peak_complementary_frequency: float


@dataclass(frozen=True, eq=False)
class LoopMargins:
    """Loop-at-a-time margins of a controller on a vehicle.

    Attributes
    ----------
    controller, vehicle : str
    dt : float
        Sample time (s).
    closed_loop_stable : bool
        Whether the loop with every channel closed is stable (margins of an unstable loop are
        not guarantees).
    margins : tuple of LoopMargin
        One per actuator command, in the controller's order.
    omega : ndarray
        Frequency grid of the crossings (rad/s); the disk margins and peaks add ω = 0, the
        Nyquist frequency and the crossover frequencies to it.
    """

    controller: str
    vehicle: str
    dt: float
    closed_loop_stable: bool
    margins: tuple[LoopMargin, ...]
    omega: np.ndarray = field(repr=False)

    def worst(self) -> LoopMargin:
        """The input with the smallest disk margin."""
        return min(self.margins, key=lambda m: m.disk_margin)

    def to_frame(self):
        """One row per broken loop (``pandas.DataFrame``): the :class:`LoopMargin` fields
        with ``controller``, ``vehicle`` and ``closed_loop_stable``."""
        import pandas as pd

        rows = [
            {
                "controller": self.controller,
                "vehicle": self.vehicle,
                "closed_loop_stable": self.closed_loop_stable,
                **m.__dict__,
            }
            for m in self.margins
        ]
        return pd.DataFrame(rows)


def broken_loop(
    controller: Controller,
    command: str,
    vehicle: Vehicle,
    continuous: bool = False,
    speed: float | None = None,
) -> control.StateSpace:
    """The loop transfer ``L`` at ``command`` (``u_cmd[i]``), the other loops closed.

    Negative-feedback convention: with ``H`` the transfer from the plant's command input to
    the controller's command output (loop ``command`` open), ``L = −H`` and the closed loop
    is ``1/(1 + L)``. The road is zero. ``speed``: of an LQG's filter (default
    :data:`DEFAULT_SPEED`).

    Returns
    -------
    control.StateSpace
        SISO, input ``command``, output ``L``.
    """
    plant, ctrl = _parts(controller, vehicle, speed, continuous)
    cmds = list(ctrl.output_labels)
    if command not in cmds:
        raise DesignError("command", command, "one of " + ", ".join(cmds))
    ctrl = ctrl.copy(name=ctrl.name + "_open")
    ctrl.update_names(outputs=["L_out" if s == command else s for s in cmds])
    sys = control.interconnect(
        [plant, ctrl],
        inplist=[command],
        inputs=[command],
        outlist=["L_out"],
        outputs=["L"],
        check_unused=False,
    )
    return control.ss(
        sys.A, sys.B, -sys.C, -sys.D, sys.dt, inputs=[command], outputs=["L"], name="L_" + command
    )


def _grid(dt: float, omega) -> np.ndarray:
    if omega is not None:
        w = np.asarray(omega, dtype=float)
        if w.ndim != 1 or w.size < 2 or np.any(w <= 0) or not np.all(np.isfinite(w)):
            raise DesignError("omega", omega, "a 1-D array of positive frequencies (rad/s)")
        return np.sort(w)
    hi = 0.999 * math.pi / dt if dt else 2 * math.pi * 200.0
    return np.logspace(math.log10(2 * math.pi * 0.01), math.log10(hi), 3000)


def _response(L: control.StateSpace, w) -> np.ndarray:
    """``L`` on the imaginary axis (continuous) or the unit circle (``z = e^{jω dt}``) at the
    frequencies ``w`` (rad/s), from the state space."""
    w = np.atleast_1d(np.asarray(w, dtype=float))
    dt = float(L.dt or 0.0)
    s = np.exp(1j * w * dt) if dt else 1j * w
    return np.asarray(L(s), dtype=complex).ravel()


def _roots(f, w: np.ndarray, values: np.ndarray) -> list[float]:
    """Roots of ``f`` between the grid points where ``values`` changes sign (brentq)."""
    out = []
    idx = np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)
    for k in idx:
        out.append(float(scipy.optimize.brentq(f, w[k], w[k + 1], xtol=1e-13 * w[k], rtol=4 * EPS)))
    out += [float(w[k]) for k in np.flatnonzero(values == 0.0)]
    return out


def crossings(L: control.StateSpace, omega: np.ndarray):
    """Classical gain and phase margins of ``L`` from its exact (state-space) response.

    python-control's ``stability_margins`` works on the transfer-function polynomial by
    default; on these loops (9 to 30 states, sampled) that route loses the crossings: it
    reports gain crossovers where ``|L|`` stays below 0.7, and margins that change in the
    second digit between two realisations of one loop. Its frequency-response route
    (``stability_margins(control.frd(...))``) is sound but misses a phase crossover at the
    ends of the grid. So: the sign changes of ``|L| − 1`` and ``Im L`` on ``omega`` are solved
    by bisection on the state-space response, the ends ``ω = 0`` (``L(1)``, or ``L(0)``
    continuous) and the Nyquist frequency (``L(−1)``) count as phase crossovers when ``L`` is
    negative real there, and the margins are python-control's definitions at those points:
    ``gm = 1/|L|`` at a phase crossover with ``Re L < 0`` (the one closest to 1 in dB),
    ``pm = (∠L mod 360°) − 180°`` at a gain crossover (the smallest in magnitude; negative
    when a phase *lead* of ``|pm|`` reaches −1).

    Parameters
    ----------
    L : control.StateSpace
        SISO loop transfer (negative-feedback convention).
    omega : ndarray
        Increasing grid (rad/s) on which the crossings are bracketed.

    Returns
    -------
    gm, pm_deg, w_pc, w_gc : float
        Gain margin, phase margin (deg), phase- and gain-crossover frequencies (rad/s; ``nan``
        without that crossing; ``gm``/``pm`` ``inf`` then).
    """
    dt = float(L.dt or 0.0)

    def H(x):
        return _response(L, x)[0]

    Hw = _response(L, omega)
    wgc_all = _roots(lambda x: abs(H(x)) - 1.0, omega, np.abs(Hw) - 1.0)
    wpc_all = _roots(lambda x: H(x).imag, omega, Hw.imag)
    h_pc = [H(x) for x in wpc_all]
    ends = [(0.0, complex(np.real(H(0.0))))]
    if dt:
        ends.append((math.pi / dt, complex(np.real(H(math.pi / dt)))))
    pc = [(x, h) for x, h in zip(wpc_all, h_pc, strict=True) if h.real < 0]
    pc += [(x, h) for x, h in ends if h.real < 0 and np.isfinite(h.real)]
    if pc:
        gms = np.array([1.0 / abs(h) for _, h in pc])
        k = int(np.argmin(np.abs(np.log(gms))))
        gm, wpc = float(gms[k]), float(pc[k][0])
    else:
        gm, wpc = float("inf"), float("nan")
    if wgc_all:
        pms = np.array([np.remainder(math.degrees(np.angle(H(x))), 360.0) - 180.0 for x in wgc_all])
        k = int(np.argmin(np.abs(pms)))
        pm, wgc = float(pms[k]), float(wgc_all[k])
    else:
        pm, wgc = float("inf"), float("nan")
    return gm, pm, wpc, wgc


def _margin(L: control.StateSpace, command: str, omega: np.ndarray) -> LoopMargin:
    gm, pm, wpc, wgc = crossings(L, omega)
    dt = float(L.dt or 0.0)
    extra = [x for x in (wpc, wgc) if np.isfinite(x) and 0 < x < omega[-1]]
    ends = [0.0, math.pi / dt] if dt and omega[-1] < math.pi / dt else [0.0]
    w = np.unique(np.concatenate([ends, omega, extra]))
    dm, dgm, dpm = control.disk_margins(L, w, skew=0.0)
    Lj = _response(L, w)
    S = np.abs(1.0 / (1.0 + Lj))
    T = np.abs(Lj / (1.0 + Lj))
    iS, iT = int(np.argmax(S)), int(np.argmax(T))
    return LoopMargin(
        input=command,
        gain_margin=gm,
        gain_margin_db=float(20 * np.log10(gm)) if gm > 0 else float("-inf"),
        gm_frequency=wpc,
        phase_margin_deg=pm,
        pm_frequency=wgc,
        disk_margin=float(dm),
        disk_gain_margin_db=float(dgm),
        disk_phase_margin_deg=float(dpm),
        peak_sensitivity=float(S[iS]),
        peak_sensitivity_frequency=float(w[iS]),
        peak_complementary=float(T[iT]),
        peak_complementary_frequency=float(w[iT]),
    )


def loop_margins(
    controller: Controller,
    vehicle: Vehicle,
    omega=None,
    continuous: bool = False,
    speed: float | None = None,
) -> LoopMargins:
    """Loop-at-a-time gain, phase and disk margins at each actuator command.

    Parameters
    ----------
    controller : LQR, LQG, Skyhook or MPC (its unconstrained law)
    vehicle : Vehicle
        The vehicle driven: the nominal one or a load case.
    omega : array_like, optional
        Frequency grid (rad/s) for disk margins and peaks; default 3000 log-spaced points from
        0.01 Hz to just below the Nyquist frequency (200 Hz for a continuous loop), and
        ω = 0. The classical margins are solved between grid points (:func:`crossings`), not
        grid values.
    continuous : bool
        Skyhook only: the continuous law on the continuous plant.
    speed : float, optional
        Speed (m/s) of an LQG's filter (default :data:`DEFAULT_SPEED`); no effect otherwise.

    Returns
    -------
    LoopMargins
    """
    stab = closed_loop_stability(controller, vehicle, speed, continuous)
    plant, ctrl = _parts(controller, vehicle, speed, continuous)
    dt = float(ctrl.dt or 0.0)
    w = _grid(dt, omega)
    margins = []
    for cmd in ctrl.output_labels:
        L = broken_loop(controller, cmd, vehicle, continuous, speed)
        margins.append(_margin(L, cmd, w))
    return LoopMargins(
        controller=stab.controller,
        vehicle=stab.vehicle,
        dt=dt,
        closed_loop_stable=stab.stable,
        margins=tuple(margins),
        omega=w,
    )
