"""The seed paper's Figs. 7, 10 and 12 as data: analytic solution against simulation.

- Fig. 7 (:func:`free_decay_data`): damped free pitch from φ0 (3° by default) on a flat road,
  the paper's ``φ = φ_o/cos α_o·e^(−nt)·cos(ω_d t + α_o)`` against the coupled linear model
  and the nonlinear model.
- Fig. 10 (:func:`forced_response_data`): forced pitch on the sine road, starting from rest, so
  the free transient (ω_d) dies away and the forced oscillation at q = 2πV/a remains. Defaults:
  the design's sine road h = 0.1 m, a = 8 m at **20 km/h** (q = 4.36 rad/s, below the 6.2 rad/s
  damped pitch frequency, so the two frequencies are visibly different; the transient decays
  with n = 2.3 1/s, i.e. within ~2 s).
- Fig. 12 (:func:`real_characteristics_data`, :func:`real_characteristics_effect`): the
  simulation with the "real" characteristics (``designs/m113_real.toml``: the assumed
  quasi-linear spring table and the paper's asymmetric Table 1 dampers) against the analytic
  solution, with the effect of each ingredient separated:

  ====================================  =====================================================
  label                                 model
  ====================================  =====================================================
  ``linear``                            coupled bounce–pitch LTI model (average damper)
  ``nonlinear, linear characteristics`` nonlinear plant, linear springs, symmetric average μ
  ``spline spring``                     + the spring table (damper still symmetric)
  ``asymmetric damper``                 linear springs + compression/rebound μ1/μ2
  ``real characteristics``              spring table + asymmetric damper (the paper's ADAMS
                                        model)
  ====================================  =====================================================

  For each: the steady-state pitch amplitude over the analytic amplitude, the phase shift,
  the mean pitch offset, and the r.m.s. difference from the analytic solution (whole run and
  steady state, relative to the analytic amplitude).

- :func:`real_characteristics_vehicle`: the design with "real" characteristics for Fig. 12 (its
  own spring table, or the ``m113_real`` table scaled to its rates).
- :func:`paper_against_exact`: where the paper's approximations differ from the exact models
  (forced pitch amplitude of the paper, of the 1-DOF pitch model with all forcing terms, and of
  the coupled bounce–pitch model).

Everything is returned as data (small frozen dataclasses of arrays and numbers); the plots are
in :mod:`tracksusp.plots.time`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from tracksusp.design import load_design, m113
from tracksusp.errors import DesignError, check_positive
from tracksusp.frequency import road_response
from tracksusp.lti import pitch_model
from tracksusp.paper import analytic
from tracksusp.road import SineRoad
from tracksusp.sim import simulate
from tracksusp.vehicle import Damper, Vehicle

__all__ = [
    "PitchComparison",
    "SteadyState",
    "steady_state",
    "free_decay_data",
    "forced_response_data",
    "real_characteristics_data",
    "real_characteristics_effect",
    "CharacteristicsEffect",
    "linear_characteristics",
    "symmetric_dampers",
    "real_characteristics_vehicle",
    "PaperAgainstExact",
    "paper_against_exact",
    "FIG10_SPEED_KMH",
    "FIG_WAVELENGTH",
    "FIG_HEIGHT",
]

#: Fig. 10/12 defaults: the design file's sine road and a speed below the pitch resonance.
FIG10_SPEED_KMH = 20.0
FIG_WAVELENGTH = 8.0
FIG_HEIGHT = 0.1


@dataclass(frozen=True)
class PitchComparison:
    """Pitch histories of one paper figure.

    Attributes
    ----------
    figure : str
        ``"7"``, ``"10"`` or ``"12"``.
    t : ndarray, shape (n,)
        Time (s).
    analytic : ndarray, shape (n,)
        The paper's closed-form pitch (rad).
    simulated : dict of str to ndarray
        Simulated pitch (rad) by label.
    params : dict
        The case: design, speed (m/s), wavelength and height (m), φ0 (rad), models.
    """

    figure: str
    t: np.ndarray
    analytic: np.ndarray
    simulated: dict
    params: dict


@dataclass(frozen=True)
class SteadyState:
    """Least-squares fit ``y ≈ mean + amplitude·cos(q t + phase)`` over a window.

    Attributes
    ----------
    amplitude : float
    phase : float
        rad.
    mean : float
    q : float
        Frequency of the fit (rad/s).
    """

    amplitude: float
    phase: float
    mean: float
    q: float


def steady_state(t, y, q: float, periods: float = 3.0) -> SteadyState:
    """Fit the last ``periods`` periods of ``y(t)`` with a mean and a sinusoid at ``q``.

    Parameters
    ----------
    t, y : array_like, shape (n,)
        Time (s) and signal.
    q : float
        Frequency (rad/s), > 0.
    periods : float
        Number of periods 2π/q at the end of the record to fit.
    """
    q = check_positive("q", q, "rad/s")
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    keep = t >= t[-1] - periods * 2 * math.pi / q
    if np.count_nonzero(keep) < 8:
        raise DesignError("periods", periods, "a window holding at least 8 samples")
    tk = t[keep]
    A = np.column_stack([np.ones(tk.size), np.cos(q * tk), np.sin(q * tk)])
    c, *_ = np.linalg.lstsq(A, y[keep], rcond=None)
    return SteadyState(
        float(math.hypot(c[1], c[2])), float(math.atan2(-c[2], c[1])), float(c[0]), q
    )


# ---------------------------------------------------------------------------------------------
# vehicle variants
# ---------------------------------------------------------------------------------------------
def linear_characteristics(vehicle: Vehicle) -> Vehicle:
    """``vehicle`` with the spring tables removed (linear springs at each station's C_i)."""
    return dataclasses.replace(
        vehicle,
        stations=tuple(
            dataclasses.replace(s, spring_deflection=None, spring_force=None)
            for s in vehicle.stations
        ),
    )


def symmetric_dampers(vehicle: Vehicle) -> Vehicle:
    """``vehicle`` with each damper replaced by a symmetric one at its average coefficient."""
    return dataclasses.replace(
        vehicle,
        stations=tuple(
            s
            if s.damper is None
            else dataclasses.replace(s, damper=Damper(s.damper.average, s.damper.average))
            for s in vehicle.stations
        ),
    )


def real_characteristics_vehicle(vehicle: Vehicle) -> tuple[Vehicle, bool]:
    """The vehicle with "real" characteristics for the paper's Fig. 12.

    A design with its own spring table is used as it is. Otherwise the quasi-linear spring
    table of the bundled ``m113_real`` design (an assumption: the paper's Fig. 1 data are not
    public) is applied, its forces scaled by C_i / 133 kN/m so the average rate is the design's.
    The design's own (asymmetric) dampers are kept.

    Returns
    -------
    vehicle : Vehicle
        The vehicle with spring tables at every station.
    borrowed : bool
        True when the ``m113_real`` table was applied.
    """
    if all(st.spring_force is not None for st in vehicle.stations):
        return vehicle, False
    ref = load_design("m113_real").vehicle
    table = ref.stations[0]
    stations = tuple(
        dataclasses.replace(
            st,
            spring_deflection=table.spring_deflection,
            spring_force=tuple(f * st.stiffness / table.stiffness for f in table.spring_force),
        )
        for st in vehicle.stations
    )
    return dataclasses.replace(vehicle, stations=stations), True


def _vehicle(vehicle, default: str) -> Vehicle:
    if vehicle is None:
        return m113() if default == "m113" else load_design(default).vehicle
    if not isinstance(vehicle, Vehicle):
        raise DesignError("vehicle", vehicle, "a tracksusp Vehicle or None")
    return vehicle


def _grid(duration: float, dt: float) -> tuple[float, float]:
    duration = check_positive("duration", duration, "s")
    dt = check_positive("dt", dt, "s")
    n = max(1, int(round(duration / dt)))
    return n * dt, dt


# ---------------------------------------------------------------------------------------------
# Fig. 7, 10, 12 data
# ---------------------------------------------------------------------------------------------
def free_decay_data(
    vehicle: Vehicle | None = None,
    phi0_deg: float = 3.0,
    duration: float = 4.0,
    dt: float = 1.0e-3,
) -> PitchComparison:
    """Fig. 7: damped free pitch from ``phi0_deg`` on a flat road.

    Simulations (both starting from rest at pitch φ0, bounce at static equilibrium):
    ``linear`` (coupled bounce–pitch LTI model) and ``nonlinear`` (the vehicle's own
    characteristics, exact angles). ``vehicle`` defaults to the bundled M113.
    """
    v = _vehicle(vehicle, "m113")
    duration, dt = _grid(duration, dt)
    phi0 = math.radians(float(phi0_deg))
    lin = simulate(v, None, 1.0, duration, "linear", dt=dt, phi0=phi0)
    nl = simulate(v, None, 1.0, duration, "nonlinear", dt=dt, phi0=phi0)
    return PitchComparison(
        "7",
        lin.t,
        analytic.free_pitch_response(v, lin.t, phi0),
        {"linear": lin["pitch"].copy(), "nonlinear": nl["pitch"].copy()},
        {"design": v.name, "phi0": phi0, "road": "flat", "dt": dt},
    )


def forced_response_data(
    vehicle: Vehicle | None = None,
    speed_kmh: float = FIG10_SPEED_KMH,
    wavelength: float = FIG_WAVELENGTH,
    height: float = FIG_HEIGHT,
    duration: float = 8.0,
    dt: float = 1.0e-3,
) -> PitchComparison:
    """Fig. 10: forced pitch on the sine road ``SineRoad(height, wavelength)`` from rest.

    The analytic solution is the paper's (φ_o = φ̇_o = 0); the simulations are the coupled
    linear model and the nonlinear model of ``vehicle`` (default the bundled M113).
    """
    v = _vehicle(vehicle, "m113")
    duration, dt = _grid(duration, dt)
    V = check_positive("speed_kmh", speed_kmh, "km/h") / 3.6
    road = SineRoad(height, wavelength)
    lin = simulate(v, road, V, duration, "linear", dt=dt)
    nl = simulate(v, road, V, duration, "nonlinear", dt=dt)
    return PitchComparison(
        "10",
        lin.t,
        analytic.forced_pitch_response(v, lin.t, V, wavelength, height),
        {"linear": lin["pitch"].copy(), "nonlinear": nl["pitch"].copy()},
        {
            "design": v.name,
            "speed": V,
            "speed_kmh": V * 3.6,
            "wavelength": wavelength,
            "height": height,
            "q": 2 * math.pi * V / wavelength,
            "dt": dt,
        },
    )


def _fig12_variants(real: Vehicle) -> dict[str, tuple[str, Vehicle]]:
    lin_chars = symmetric_dampers(linear_characteristics(real))
    return {
        "linear": ("linear", lin_chars),
        "nonlinear, linear characteristics": ("nonlinear", lin_chars),
        "spline spring": ("nonlinear", symmetric_dampers(real)),
        "asymmetric damper": ("nonlinear", linear_characteristics(real)),
        "real characteristics": ("nonlinear", real),
    }


def real_characteristics_data(
    real: Vehicle | None = None,
    speed_kmh: float = FIG10_SPEED_KMH,
    wavelength: float = FIG_WAVELENGTH,
    height: float = FIG_HEIGHT,
    duration: float = 12.0,
    dt: float = 1.0e-3,
) -> PitchComparison:
    """Fig. 12: pitch with the real characteristics against the analytic solution.

    ``real`` defaults to ``designs/m113_real.toml``. ``simulated`` holds the five variants of
    the module docstring (``"real characteristics"`` is the paper's Fig. 12 curve). The analytic
    solution uses the stations' C_i and the dampers' average μ (the paper's).
    """
    v = _vehicle(real, "m113_real")
    duration, dt = _grid(duration, dt)
    V = check_positive("speed_kmh", speed_kmh, "km/h") / 3.6
    road = SineRoad(height, wavelength)
    sims, lift, stop = {}, {}, {}
    t = None
    for label, (model, veh) in _fig12_variants(v).items():
        tr = simulate(veh, road, V, duration, model, dt=dt)
        sims[label] = tr["pitch"].copy()
        lift[label] = float(np.mean(tr.stack("lift_off") > 0.5))
        stop[label] = (
            float(np.mean(np.abs(tr.stack("bump_stop")) > 0.5)) if model == "nonlinear" else 0.0
        )
        t = tr.t
    return PitchComparison(
        "12",
        t,
        analytic.forced_pitch_response(v, t, V, wavelength, height),
        sims,
        {
            "design": v.name,
            "speed": V,
            "speed_kmh": V * 3.6,
            "wavelength": wavelength,
            "height": height,
            "q": 2 * math.pi * V / wavelength,
            "dt": dt,
            "liftoff_fraction": lift,
            "bumpstop_fraction": stop,
        },
    )


@dataclass(frozen=True)
class CharacteristicsEffect:
    """How far each model moves the pitch response from the paper's analytic solution.

    Attributes
    ----------
    speed_kmh, q : float
        Speed (km/h) and excitation frequency (rad/s).
    analytic_amplitude : float
        The paper's steady-state amplitude √(M² + N²) (rad).
    rows : dict of str to dict
        Per variant label: ``amplitude`` (rad), ``amplitude_ratio`` (simulated/analytic),
        ``phase_shift_deg`` (simulated − analytic, degrees, + = leads), ``mean_offset_deg``
        (steady-state mean pitch, degrees), ``rms_difference_rel`` (r.m.s. of simulated −
        analytic over the whole run / analytic amplitude) and ``steady_rms_difference_rel``
        (the same over the steady-state window), ``liftoff_fraction`` and
        ``bumpstop_fraction`` (share of station-time with a wheel off the ground / on a stop;
        the linear model only flags a negative total load).
    """

    speed_kmh: float
    q: float
    analytic_amplitude: float
    rows: dict


def real_characteristics_effect(
    real: Vehicle | None = None,
    speeds_kmh=(15.0, 20.0, 30.0, 45.0),
    wavelength: float = FIG_WAVELENGTH,
    height: float = FIG_HEIGHT,
    duration: float = 12.0,
    dt: float = 1.0e-3,
    periods: float = 3.0,
) -> list[CharacteristicsEffect]:
    """The paper's Fig. 12 question in numbers, one :class:`CharacteristicsEffect` per speed.

    Parameters
    ----------
    real : Vehicle, optional
        Default ``designs/m113_real.toml``.
    speeds_kmh : sequence of float
        Speeds (km/h); the defaults span the pitch resonance (≈ 30 km/h on the 8 m road).
    wavelength, height : float
        Sine road a and h (m).
    duration, dt : float
        Simulated time and output step (s).
    periods : float
        Steady-state window: the last ``periods`` excitation periods.
    """
    out = []
    for kmh in speeds_kmh:
        data = real_characteristics_data(real, kmh, wavelength, height, duration, dt)
        q = data.params["q"]
        t = data.t
        ref = steady_state(t, data.analytic, q, periods)
        keep = t >= t[-1] - periods * 2 * math.pi / q
        rows = {}
        for label, y in data.simulated.items():
            ss = steady_state(t, y, q, periods)
            diff = y - data.analytic
            rows[label] = {
                "amplitude": ss.amplitude,
                "amplitude_ratio": ss.amplitude / ref.amplitude,
                "phase_shift_deg": math.degrees(
                    (ss.phase - ref.phase + math.pi) % (2 * math.pi) - math.pi
                ),
                "mean_offset_deg": math.degrees(ss.mean),
                "rms_difference_rel": float(np.sqrt(np.mean(diff**2))) / ref.amplitude,
                "steady_rms_difference_rel": float(np.sqrt(np.mean(diff[keep] ** 2)))
                / ref.amplitude,
                "liftoff_fraction": data.params["liftoff_fraction"][label],
                "bumpstop_fraction": data.params["bumpstop_fraction"][label],
            }
        out.append(CharacteristicsEffect(float(kmh), q, ref.amplitude, rows))
    return out


# ---------------------------------------------------------------------------------------------
# the paper's approximations against the exact models
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PaperAgainstExact:
    """Forced pitch amplitude on the sine road: the paper against the exact models.

    Attributes
    ----------
    speed_kmh : float
        Speed (km/h).
    paper : float
        The paper's √(M² + N²) (rad): its E and D drop the terms that vanish only for a layout
        symmetric about the CG, and its pitch equation ignores the bounce coupling b.
    one_dof : float
        The 1-DOF pitch model (:func:`tracksusp.lti.pitch_model`) with all forcing terms (rad).
    coupled : float
        The coupled bounce–pitch model (:func:`tracksusp.frequency.road_response`) (rad).
    """

    speed_kmh: float
    paper: float
    one_dof: float
    coupled: float

    @property
    def paper_error(self) -> float:
        """Relative error of the paper's amplitude against the coupled model (1)."""
        return self.paper / self.coupled - 1


def paper_against_exact(
    vehicle: Vehicle,
    speeds_kmh=(15.0, 20.0, 30.0, 45.0),
    wavelength: float = FIG_WAVELENGTH,
    height: float = FIG_HEIGHT,
) -> list[PaperAgainstExact]:
    """Steady forced pitch amplitude of the paper and of the exact models, one row per speed.

    Parameters
    ----------
    vehicle : Vehicle
    speeds_kmh : sequence of float
        Speeds (km/h).
    wavelength, height : float
        Sine road a and full height h (m).

    Returns
    -------
    list of PaperAgainstExact
    """
    lam, h = wavelength, height
    pm = pitch_model(vehicle)
    n = vehicle.n_stations
    out = []
    for kmh in speeds_kmh:
        V = kmh / 3.6
        q = 2 * np.pi * V / lam
        paper_amp = analytic.forced_pitch_amplitude(vehicle, V, lam, h)
        H = pm(1j * q)[0]
        W = 0.5 * h * np.exp(1j * 2 * np.pi * vehicle.x / lam)
        one_dof = abs(np.sum(H[:n] * W) + np.sum(H[n:] * 1j * q * W))
        coupled = abs(road_response(vehicle, V, lam, "pitch")) * h / 2
        out.append(PaperAgainstExact(float(kmh), float(paper_amp), float(one_dof), float(coupled)))
    return out
