"""The seed paper's parametric study (its Figs. 13–16) as data.

Each figure varies one thing on the paper's sine road ``w = (h/2)·sin(2πx/a)`` and shows the
pitch response from rest (the damped free oscillation dies away, the forced one stays):

============  ==========================  ===========================================
figure        parameter                   default time-history values
============  ==========================  ===========================================
13            ``stiffness_scale`` (C/C0)  0.5, 1, 1.5
14            ``damping`` μ (N·s/m)       0.5, 1, 2 × the M113's average μ
15            ``speed`` V (m/s)           15, 25, 36, 50 km/h (excitation f = V/a)
16            ``road_height`` h (m)       0.025, 0.05, 0.075, 0.10
============  ==========================  ===========================================

The paper does not print its road or speed, so the study uses a *paper-like case*
(:data:`PAPER_CASE`): a = 5 m, h = 0.05 m, V = 36 km/h, which puts the excitation
f = V/a = 2 Hz about 1.9 times the M113's pitch frequency (1.05 Hz) -- the isolation range, where
the paper's finding "softer springs give smaller amplitudes" holds. At h = 0.05 m the M113's
linear deflection amplitude (about 40 mm) stays below its static deflection (58 mm), so the
wheels keep contact; at h = 0.10 m they would lift off (Fig. 16 shows the nonlinear model
leaving the linear line there). Below the pitch resonance
it does not (softer springs then bring the resonance closer and amplify), and more damping
lowers the *resonant* amplitude but raises the amplitude well above resonance (√2 times the
natural frequency and up); the summary curves show both (steady-state amplitude from the exact
frequency response against the parameter, dense, plus the time-domain amplitudes of the
histories).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import pandas as pd

from tracksusp.errors import DesignError, check_choice, check_positive
from tracksusp.frequency import road_amplitude
from tracksusp.ride import sine_steady_state
from tracksusp.road import SineRoad
from tracksusp.sim import simulate
from tracksusp.study.cases import steady_amplitudes
from tracksusp.study.executors import run_map
from tracksusp.study.parameters import apply_design
from tracksusp.vehicle import Vehicle

__all__ = ["PaperCase", "PAPER_CASE", "FigureData", "paper_figure", "paper_study", "FIGURES"]


@dataclass(frozen=True)
class PaperCase:
    """The paper-like sine-road case the parametric study varies.

    Attributes
    ----------
    speed : float
        V (m/s).
    wavelength : float
        a (m).
    height : float
        h, full (peak-to-peak) road height (m).
    duration : float
        Length of each time history (s).
    settle : float
        Time after which the response counts as steady (s).
    """

    speed: float = 10.0
    wavelength: float = 5.0
    height: float = 0.05
    duration: float = 10.0
    settle: float = 6.0

    @property
    def frequency_hz(self) -> float:
        """Excitation frequency V/a (Hz)."""
        return self.speed / self.wavelength


#: a = 5 m, h = 0.05 m, V = 36 km/h (excitation 2 Hz).
PAPER_CASE = PaperCase()

#: figure -> (parameter, label, unit of the values)
FIGURES: dict[int, tuple[str, str, str]] = {
    13: ("stiffness_scale", "wheel rate C / C_M113", "1"),
    14: ("damping", "damper coefficient μ", "N·s/m"),
    15: ("speed", "speed V", "m/s"),
    16: ("road_height", "road height h", "m"),
}


@dataclass(frozen=True)
class FigureData:
    """One of the paper's Figs. 13–16 as data.

    Attributes
    ----------
    figure : int
        13, 14, 15 or 16.
    parameter, label, unit : str
        The varied parameter, its axis label and SI unit.
    values : tuple of float
        Parameter values of the time histories.
    histories : pandas.DataFrame
        Long table: ``value`` (the parameter), ``t`` (s), ``pitch`` (rad), ``bounce`` (m).
    summary : pandas.DataFrame
        Dense curve from the exact linear frequency response: ``value``, ``pitch_amp`` (rad),
        ``bounce_amp`` (m), ``acc_driver_amp`` (m/s²), ``stroke_use`` and ``frequency_hz``; for
        Fig. 14 also ``resonant_pitch_amp`` (largest amplitude over ``speeds``) and
        ``resonant_speed`` (m/s).
    steady : pandas.DataFrame
        Time-domain steady-state amplitudes of the histories: ``value``, ``pitch_amp``,
        ``bounce_amp``, ``frequency_hz`` (measured from the zero crossings).
    case : PaperCase
    model : str
        Time-domain model of the histories.
    """

    figure: int
    parameter: str
    label: str
    unit: str
    values: tuple[float, ...]
    histories: pd.DataFrame
    summary: pd.DataFrame
    steady: pd.DataFrame
    case: PaperCase
    model: str
    meta: dict = field(default_factory=dict)


def _default_values(vehicle: Vehicle, figure: int, case: PaperCase) -> tuple[float, ...]:
    if figure == 13:
        return (0.5, 1.0, 1.5)
    if figure == 14:
        mu = _mean_damping(vehicle)
        return (0.5 * mu, mu, 2.0 * mu)
    if figure == 15:
        return tuple(v / 3.6 for v in (15.0, 25.0, 36.0, 50.0))
    return (0.025, 0.05, 0.075, 0.10)


def _default_summary(vehicle: Vehicle, figure: int, case: PaperCase) -> np.ndarray:
    if figure == 13:
        return np.linspace(0.3, 2.0, 69)
    if figure == 14:
        mu = _mean_damping(vehicle)
        return np.linspace(0.1, 3.0, 59) * mu
    if figure == 15:
        return np.linspace(0.5, 20.0, 196)
    return np.linspace(0.0, 0.12, 25)


def _mean_damping(vehicle: Vehicle) -> float:
    mus = [s.damping for s in vehicle.stations if s.damper is not None]
    if not mus:
        raise DesignError("vehicle.dampers", None, "a vehicle with dampers (Fig. 14 varies μ)")
    return float(np.mean(mus))


def _case_args(vehicle: Vehicle, parameter: str, value: float, case: PaperCase):
    """(vehicle variant, speed, height) for one parameter value."""
    if parameter == "speed":
        return vehicle, check_positive("speed", value, "m/s"), case.height
    if parameter == "road_height":
        return vehicle, case.speed, check_positive("road_height", value, "m")
    return apply_design(vehicle, {parameter: value}), case.speed, case.height


def _history(job) -> dict:
    """Time history of one parameter value (module level: runs on any executor)."""
    vehicle, speed, height, case, model, dt = job
    traj = simulate(
        vehicle, SineRoad(height, case.wavelength), speed, case.duration, model=model, dt=dt
    )
    return {
        "t": np.asarray(traj.t),
        "pitch": np.asarray(traj["pitch"]),
        "bounce": np.asarray(traj["bounce"]),
    }


def _zero_crossing_frequency(t: np.ndarray, x: np.ndarray) -> float:
    """Frequency (Hz) from the upward zero crossings of ``x − mean(x)``."""
    y = x - x.mean()
    i = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    if i.size < 2:
        return math.nan
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return (i.size - 1) / (tc[-1] - tc[0])


def paper_figure(
    vehicle: Vehicle,
    figure: int,
    *,
    case: PaperCase = PAPER_CASE,
    model: str = "nonlinear",
    values=None,
    summary_values=None,
    speeds=None,
    dt: float = 2e-3,
    executor: str | None = "serial",
    workers: int | None = None,
    client: Any = None,
) -> FigureData:
    """Compute one of the paper's Figs. 13–16.

    Parameters
    ----------
    vehicle : Vehicle
        Base design (the M113).
    figure : {13, 14, 15, 16}
    case : PaperCase
        Road, speed and history length (:data:`PAPER_CASE`).
    model : {"linear", "nonlinear"}
        Model of the time histories (the paper's Figs. 13–16 come from its ADAMS model, so the
        nonlinear one by default); the summary curve is the exact linear response.
    values : sequence of float, optional
        Parameter values of the time histories (module table for the defaults).
    summary_values : sequence of float, optional
        Parameter values of the summary curve.
    speeds : sequence of float, optional
        Fig. 14 only: speeds (m/s) over which the resonant amplitude is sought
        (default 0.5–20 m/s, 0.05 m/s apart).
    dt : float
        Output step of the histories (s).
    executor, workers, client
        Where the histories run (:func:`tracksusp.study.executors.run_map`).
    """
    if figure not in FIGURES:
        raise DesignError("figure", figure, "13, 14, 15 or 16 (the paper's parametric study)")
    check_choice("model", model, ("linear", "nonlinear"))
    parameter, label, unit = FIGURES[figure]
    values = tuple(
        float(v) for v in (values if values is not None else _default_values(vehicle, figure, case))
    )
    svals = np.asarray(
        summary_values if summary_values is not None else _default_summary(vehicle, figure, case),
        float,
    )
    # -- time histories ---------------------------------------------------------------------
    jobs = []
    for v in values:
        veh, speed, height = _case_args(vehicle, parameter, v, case)
        jobs.append((veh, speed, height, case, model, dt))
    results: dict[int, dict] = dict(
        run_map(_history, jobs, executor=executor, workers=workers, client=client)
    )
    hist_rows, steady_rows = [], []
    for k, v in enumerate(values):
        r = results[k]
        speed = jobs[k][1]
        hist_rows.append(
            pd.DataFrame({"value": v, "t": r["t"], "pitch": r["pitch"], "bounce": r["bounce"]})
        )
        amps = steady_amplitudes(
            r["t"],
            {"pitch": r["pitch"], "bounce": r["bounce"]},
            case.wavelength / speed,
            case.settle,
        )
        keep = r["t"] >= case.settle
        steady_rows.append(
            {
                "value": v,
                **amps,
                "frequency_hz": _zero_crossing_frequency(r["t"][keep], r["pitch"][keep]),
            }
        )
    # -- summary curve (exact linear frequency response) -----------------------------------------
    rows = []
    for v in svals:
        if parameter == "road_height" and v == 0.0:
            veh, speed, height = vehicle, case.speed, 0.0
        else:
            veh, speed, height = _case_args(vehicle, parameter, float(v), case)
        ss = sine_steady_state(veh, speed, case.wavelength, height)
        row = {
            "value": float(v),
            "pitch_amp": ss["pitch_amp"],
            "bounce_amp": ss["bounce_amp"],
            "acc_driver_amp": ss.get("acc_driver_amp", math.nan),
            "stroke_use": ss["stroke_use"],
            "frequency_hz": ss["frequency_hz"],
        }
        if figure == 14:
            sp = np.asarray(
                speeds if speeds is not None else np.arange(0.5, 20.0 + 1e-9, 0.05), float
            )
            amps = np.asarray(road_amplitude(veh, sp, case.wavelength, case.height, "pitch"))
            j = int(np.argmax(amps))
            row["resonant_pitch_amp"] = float(amps[j])
            row["resonant_speed"] = float(sp[j])
        rows.append(row)
    return FigureData(
        figure=figure,
        parameter=parameter,
        label=label,
        unit=unit,
        values=values,
        histories=pd.concat(hist_rows, ignore_index=True),
        summary=pd.DataFrame(rows),
        steady=pd.DataFrame(steady_rows),
        case=case,
        model=model,
    )


def paper_study(
    vehicle: Vehicle, *, case: PaperCase = PAPER_CASE, model: str = "nonlinear", **kwargs
) -> dict[int, FigureData]:
    """All four figures: ``{13: FigureData, 14: ..., 15: ..., 16: ...}`` (see :func:`paper_figure`)."""
    return {f: paper_figure(vehicle, f, case=case, model=model, **kwargs) for f in FIGURES}


def with_case(case: PaperCase = PAPER_CASE, **changes) -> PaperCase:
    """A copy of ``case`` with fields changed (``dataclasses.replace``)."""
    return replace(case, **changes)
