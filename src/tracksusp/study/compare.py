"""What active suspension buys: passive, skyhook, LQR, LQG and MPC on the same roads and metrics.

:func:`compare` drives the design's vehicle with each controller over each road at each speed
through :func:`tracksusp.simulate` (the nonlinear plant by default: spring tables, asymmetric
dampers, stops, lift-off, exact geometry, unsprung wheels when the design has them, while the
controllers are designed on the LTI model) and summarises every run with
:func:`tracksusp.ride.ride_metrics`. One row per road, speed and controller.

Default roads (:func:`default_cases`), from the design's ``[roads]`` where it has them:

* the sine road at the pitch resonance speed (``f_pitch·λ`` of the coupled model),
* ISO 8608 class C and class D at two speeds each,
* the half-round obstacle at its first speed.

Columns (SI; see :data:`COLUMNS`): ``road``, ``speed`` (m/s), ``speed_kmh``, ``controller``,
``pitch_acc_rms`` (rad/s²), ``driver_acc_rms`` (m/s²), ``aw_driver`` (ISO 2631-1 Wk, m/s²),
``absorbed_power`` (W, driver), ``bounce_acc_rms`` (m/s²), ``pitch_peak`` (rad),
``stroke_use`` (largest deflection over the travel to the stop), ``bumpstop_count``,
``force_rms`` and ``force_peak`` (N, per actuator, 0 passive), ``power_mean`` (W, mean
mechanical power the actuators deliver, both sides; negative for dampers), ``power_abs_mean``
(W, mean of its magnitude), ``saturated_fraction`` (fraction of the time an actuator
command is at the force limit), ``liftoff_fraction`` (station-time with a wheel off the
ground), ``fallbacks`` (MPC steps that fell back to the LQR), ``qp_handovers`` (MPC samples
the dual active-set QP handed to DAQP: iteration cap, time budget or stall), the reductions
against the passive vehicle on the same road and speed, ``pitch_acc_reduction`` and
``absorbed_power_reduction`` (``1 − value/passive``), and ``warning`` (plain English, empty
when nothing is wrong): a controller whose absorbed power (by more than
:data:`WORSE_POWER_FLOOR` too) or pitch-acceleration r.m.s. is more than :data:`WORSE_MARGIN`
above the passive vehicle's is flagged, since its settings (for an
LQG the sensor noise, road model and weights; for every model-based controller the weights and
actuator) then make the design worse than no control at all. :attr:`Comparison.warnings`
collects those sentences.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy import signal as _signal

from tracksusp.active.spec import controllers_for, default_wheels
from tracksusp.controller import Controller, Passive
from tracksusp.design import Design, as_design
from tracksusp.errors import DesignError, NumericalError, check_positive
from tracksusp.linear.bands import resonance_speeds
from tracksusp.plots.active import plot_reductions
from tracksusp.ride import ride_metrics
from tracksusp.road import HalfRound, Iso8608Road, Profile, RoadCase, SineRoad, TwoTrackRoad
from tracksusp.sim import simulate
from tracksusp.sim.simulate import MAX_AIRBORNE_S, longest_airborne
from tracksusp.study.roads import named_items
from tracksusp.vehicle import Vehicle

__all__ = [
    "COLUMNS",
    "WORSE_MARGIN",
    "WORSE_POWER_FLOOR",
    "RoadSpec",
    "ComparisonRun",
    "Comparison",
    "default_cases",
    "run_comparison",
    "comparison_table",
    "compare",
    "comparison_warnings",
    "pitch_acc_psd",
]

#: Columns of the comparison table, in order.
COLUMNS = (
    "road",
    "speed",
    "speed_kmh",
    "controller",
    "pitch_acc_rms",
    "driver_acc_rms",
    "aw_driver",
    "absorbed_power",
    "bounce_acc_rms",
    "pitch_peak",
    "stroke_use",
    "bumpstop_count",
    "force_rms",
    "force_peak",
    "power_mean",
    "power_abs_mean",
    "saturated_fraction",
    "liftoff_fraction",
    "fallbacks",
    "qp_handovers",
    "pitch_acc_reduction",
    "absorbed_power_reduction",
    "warning",
)

#: A controller whose absorbed power or pitch-acceleration r.m.s. exceeds the passive
#: vehicle's by more than this fraction (same road and speed) gets a warning.
WORSE_MARGIN = 0.05

#: ... and, for absorbed power, by more than this much (W): 1/60 of the 6 W NRMM limit, below
#: which a threefold rise of a negligible power (0.01 W to 0.03 W) is no practical loss.
WORSE_POWER_FLOOR = 0.1

#: What to check when a controller of this type makes the ride worse than passive.
_ADVICE = {
    "lqg": "check its Kalman filter settings ([controllers.lqg] noise, road_class, "
    "process_noise) and weights for this vehicle",
    "skyhook": "check its damping (c_sky, c_min, c_max) for this vehicle",
}
_ADVICE_DEFAULT = "check its weights and the actuator ([active] force_limit) for this vehicle"

#: Signals kept from each run for figures (time histories, PSDs).
KEPT_SIGNALS = ("phi", "phi_acc", "z_acc", "acc_driver")


#: Kept for compatibility: a comparison road is a :class:`tracksusp.road.RoadCase`.
RoadSpec = RoadCase


@dataclass
class ComparisonRun:
    """One simulated drive: its identification, metrics and a few kept signals."""

    road: str
    speed: float
    controller: str
    metrics: dict
    t: np.ndarray = field(repr=False)
    signals: dict = field(repr=False)
    stats: dict = field(default_factory=dict, repr=False)
    settle: float = 0.0


class Comparison(list):
    """The runs of :func:`run_comparison` (a list of :class:`ComparisonRun`), with their table
    and figure in python-control's manner (``result.plot()``)."""

    def table(self) -> pd.DataFrame:
        """The comparison table (:func:`comparison_table`, columns :data:`COLUMNS`)."""
        return comparison_table(self)

    @property
    def warnings(self) -> list[str]:
        """Plain-English warnings, one per road, speed and controller that makes the ride worse
        than the passive vehicle (see :data:`WORSE_MARGIN`), and one per run in which every
        road wheel left the ground for longer than
        :data:`tracksusp.sim.simulate.MAX_AIRBORNE_S`; empty when there is none."""
        kinds = {r.controller: r.stats.get("kind", r.controller) for r in self}
        jumps = [
            f"every road wheel left the ground for {r.stats['airborne_s']:.2f} s (from "
            f"t = {r.stats['airborne_at']:.2f} s) with {r.controller} on {r.road} at "
            f"{3.6 * r.speed:.0f} km/h: that run's numbers describe a jump and its landing, "
            "not a ride"
            for r in self
            if r.stats.get("airborne_s", 0.0) > MAX_AIRBORNE_S
        ]
        return comparison_warnings(self.table(), kinds) + jumps

    def plot(self, metric: str = "pitch_acc_reduction"):
        """Bar chart of ``metric`` (a reduction against passive) per road, speed and controller
        (:func:`tracksusp.plots.active.plot_reductions`); returns the matplotlib Figure."""
        return plot_reductions(self.table(), metric)


def pitch_resonance_speed(vehicle: Vehicle, wavelength: float, wheels: str = "rigid") -> float:
    """Speed (m/s) at which a sine road of ``wavelength`` (m) excites the pitch mode."""
    for r in resonance_speeds(vehicle, wavelength, model=wheels):
        if r.mode == "pitch":
            return float(r.speed)
    raise NumericalError("no pitch mode found")


def default_cases(design: Design | Vehicle, wheels: str = "rigid") -> list[RoadCase]:
    """The comparison's default roads (see the module docstring).

    ``design`` is a :class:`~tracksusp.design.Design` (its roads are used) or a bare Vehicle.

    Uses the design's ``[roads]`` cases: its first sine road (at the pitch resonance speed),
    its ISO 8608 class C and D roads (at their speeds, the first two), its first obstacle
    (at its first speed). Missing cases take the M113 design's: sine h = 0.1 m, a = 8 m;
    class C at 20 and 40 km/h; class D at 15 and 30 km/h; a half-round of radius 0.15 m at
    10 km/h.
    """
    design = as_design(design)
    vehicle, cases = design.vehicle, design.roads
    sine = obstacle = None
    by_class: dict[str, object] = {}
    for case in cases.values():
        if case.is_sine and sine is None:
            sine = case
        elif case.kind == "obstacle" and obstacle is None and case.speeds:
            obstacle = case
        elif case.is_spectral and case.road_class in ("C", "D"):
            by_class.setdefault(case.road_class, case)
    out = []
    if sine is not None:
        road, name = sine.road, sine.name
    else:
        road, name = SineRoad(0.1, 8.0), "sine_8m"
    v_res = pitch_resonance_speed(vehicle, road.wavelength, wheels)
    out.append(RoadCase(f"{name}@pitch_resonance", road, (v_res,)))
    defaults = {"C": (1, (20 / 3.6, 40 / 3.6)), "D": (2, (15 / 3.6, 30 / 3.6))}
    for cls, (seed, speeds) in defaults.items():
        case = by_class.get(cls)
        if case is not None and case.speeds:
            out.append(RoadCase(case.name, case.road, tuple(case.speeds[:2])))
        else:
            out.append(
                RoadCase(f"class_{cls.lower()}", Iso8608Road(cls, 1500.0, seed=seed), speeds)
            )
    if obstacle is not None:
        out.append(RoadCase(obstacle.name, obstacle.road, (obstacle.speeds[0],)))
    else:
        road = HalfRound(0.15, 10.0, wheel_radius=0.305)
        out.append(RoadCase("bump", road, (10 / 3.6,)))
    return out


def _as_cases(roads, speeds, design: Design, wheels) -> list[RoadCase]:
    if roads is None:
        cases = default_cases(design, wheels)
        if speeds is not None:
            sp = _speeds(speeds)
            cases = [dataclasses.replace(c, speeds=sp) for c in cases]
        return cases
    items = named_items(roads)
    design_cases = design.roads
    out = []
    for j, (name, r) in enumerate(items):
        if isinstance(r, RoadCase) and speeds is None and name is None:
            out.append(r)
            continue
        if isinstance(r, str):
            if r not in design_cases:
                raise DesignError(
                    "roads", r, "a road case of the design (" + ", ".join(design_cases) + ")"
                )
            name, r = r, design_cases[r]
        own = tuple(getattr(r, "speeds", ()) or ())
        prof = getattr(r, "road", r)
        if not isinstance(prof, Profile | TwoTrackRoad):
            raise DesignError(f"roads[{j}]", r, "a road Profile, a RoadCase or a case name")
        name = name or getattr(r, "name", None) or f"{type(prof).__name__.lower()}_{j}"
        sp = _speeds(speeds) if speeds is not None else own
        if not sp:
            raise DesignError("speeds", None, f"speeds (m/s) for road {name!r}")
        out.append(RoadCase(name, prof, sp))
    return out


def _speeds(speeds) -> tuple[float, ...]:
    arr = np.atleast_1d(np.asarray(speeds, dtype=float))
    if arr.size == 0 or not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise DesignError("speeds", speeds, "positive speeds (m/s)")
    return tuple(float(s) for s in arr)


def run_comparison(
    design_or_vehicle=None,
    roads=None,
    speeds=None,
    controllers=None,
    *,
    model: str = "nonlinear",
    wheels: str | None = None,
    duration: float | None = None,
    settle: float | None = None,
    quick: bool = False,
    dt: float = 2.0e-3,
    progress=None,
) -> Comparison:
    """Simulate every road × speed × controller (see :func:`compare`).

    Returns
    -------
    Comparison
        The runs in order (road, speed, controller), a list with ``.table()`` and ``.plot()``.
    """
    design = as_design(design_or_vehicle)
    vehicle = design.vehicle
    wheels = wheels or default_wheels(vehicle)
    ctrls = _controllers(design, controllers)
    cases = _as_cases(roads, speeds, design, wheels)
    runs = Comparison()
    for case in cases:
        for v in case.speeds:
            if duration is not None:
                T = check_positive("duration", duration, "s")
            else:
                T = case.duration(v, float(np.max(vehicle.x) - np.min(vehicle.x)), quick)
            s = case.settle(T) if settle is None else min(float(settle), 0.5 * T)
            for cname, c in ctrls.items():
                traj = simulate(
                    vehicle,
                    case.road,
                    v,
                    T,
                    model=model,
                    controller=c,
                    wheels=wheels,
                    dt=dt,
                )
                met = ride_metrics(traj, vehicle, settle=s)
                stats = dict(traj.meta.get("controller_stats") or {})
                stats["saturated_fraction"] = _saturated_fraction(traj, c)
                stats["airborne_s"], stats["airborne_at"] = longest_airborne(traj)
                stats["kind"] = _kind(c)
                kept = {n: np.asarray(traj[n]) for n in KEPT_SIGNALS if n in traj}
                runs.append(ComparisonRun(case.name, v, cname, met, traj.t, kept, stats, s))
                if progress is not None:
                    progress(case.name, v, cname)
    return runs


def _saturated_fraction(traj, controller) -> float:
    """Fraction of the time any actuator command is at the force limit."""
    act = getattr(controller, "actuator", None)
    names = [n for n in traj.signals if n.startswith("u_cmd")]
    if act is None or not names:
        return 0.0
    u = np.abs(np.stack([traj[n] for n in names]))
    return float(np.mean(np.any(u >= act.force_limit * (1 - 1e-6), axis=0)))


def _controllers(design: Design, controllers) -> dict[str, Controller]:
    """The controllers asked for, by name (built from ``design``), ``passive`` first."""
    if controllers is None:
        out = controllers_for(design)
    elif isinstance(controllers, dict):
        out = {}
        for k, c in controllers.items():
            if c is None:
                c = Passive()
            if not isinstance(c, Controller):
                raise DesignError(f"controllers[{k!r}]", c, "a Controller or None")
            out[str(k)] = c
    else:
        items = [controllers] if isinstance(controllers, str | Controller) else list(controllers)
        names = [c for c in items if isinstance(c, str)]
        built = controllers_for(design, names) if names else {}
        out = {}
        for c in items:
            if isinstance(c, str):
                out[c] = built[c]
            elif isinstance(c, Controller):
                out[c.name] = c
            else:
                raise DesignError("controllers", c, "controller names or Controller objects")
    passive = out.pop("passive", None) or Passive()
    return {"passive": passive, **out}


def comparison_table(runs: list[ComparisonRun]) -> pd.DataFrame:
    """The comparison table (see :data:`COLUMNS`) of :func:`run_comparison`'s runs."""
    rows = []
    for r in runs:
        m = r.metrics
        rows.append(
            {
                "road": r.road,
                "speed": r.speed,
                "speed_kmh": 3.6 * r.speed,
                "controller": r.controller,
                "pitch_acc_rms": m.get("pitch_acc_rms", math.nan),
                "driver_acc_rms": m.get("acc_driver_rms", math.nan),
                "aw_driver": m.get("aw_driver", math.nan),
                "absorbed_power": m.get("absorbed_power_driver", math.nan),
                "bounce_acc_rms": m.get("bounce_acc_rms", math.nan),
                "pitch_peak": m.get("pitch_peak", math.nan),
                "stroke_use": m.get("stroke_use", math.nan),
                "bumpstop_count": m.get("bumpstop_count", 0.0),
                "force_rms": m.get("actuator_force_rms", 0.0),
                "force_peak": m.get("actuator_force_peak", 0.0),
                "power_mean": m.get("actuator_power_mean", 0.0),
                "power_abs_mean": m.get("actuator_power_abs_mean", 0.0),
                "saturated_fraction": r.stats.get("saturated_fraction", 0.0),
                "liftoff_fraction": m.get("liftoff_fraction", 0.0),
                "fallbacks": int(r.stats.get("fallbacks", 0)),
                "qp_handovers": int(r.stats.get("qp_handovers", 0)),
            }
        )
    df = pd.DataFrame(rows)
    if df.empty:
        return pd.DataFrame(columns=list(COLUMNS))
    base = df[df["controller"] == "passive"].set_index(["road", "speed"])
    for col, out in (
        ("pitch_acc_rms", "pitch_acc_reduction"),
        ("absorbed_power", "absorbed_power_reduction"),
    ):
        ref = [
            base[col].get((rd, sp), math.nan)
            for rd, sp in zip(df["road"], df["speed"], strict=True)
        ]
        df[out] = 1.0 - df[col] / np.asarray(ref, dtype=float)
    p_ref = df["absorbed_power"] / (1.0 - df["absorbed_power_reduction"])
    df["warning"] = [
        _warning(c, a, p, dp)
        for c, a, p, dp in zip(
            df["controller"],
            df["absorbed_power_reduction"],
            df["pitch_acc_reduction"],
            df["absorbed_power"] - p_ref,
            strict=True,
        )
    ]
    return df[list(COLUMNS)]


def _kind(controller) -> str:
    """``"lqg"``, ``"lqr"``, ``"mpc"``, ``"skyhook"`` or ``"passive"`` (for the advice)."""
    name = type(controller).__name__.lower()
    return name if name in ("lqg", "lqr", "mpc", "skyhook", "passive") else "other"


def _warning(controller: str, power_red: float, pitch_red: float, power_rise: float) -> str:
    """The table's warning for one row (see :data:`WORSE_MARGIN`, :data:`WORSE_POWER_FLOOR`)."""
    if controller == "passive":
        return ""
    worse = []
    power_matters = math.isfinite(power_rise) and power_rise > WORSE_POWER_FLOOR
    for what, red, matters in (
        ("absorbed power", power_red, power_matters),
        ("pitch acceleration", pitch_red, True),
    ):
        if matters and math.isfinite(red) and -red > WORSE_MARGIN:
            worse.append(f"{what} {100 * -red:+.0f} %")
    if not worse:
        return ""
    return "worse than passive: " + ", ".join(worse)


def comparison_warnings(table: pd.DataFrame, kinds: dict | None = None) -> list[str]:
    """The warnings of a comparison table (its ``warning`` column) as sentences.

    Each names the controller, road and speed, the metric against the passive vehicle's
    (absorbed power at the driver in W, pitch-acceleration r.m.s. in rad/s²) and what to check.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`comparison_table`'s table.
    kinds : dict, optional
        Controller name -> type (``"lqg"``, ``"skyhook"``...) for the advice; default the name.
    """
    if table.empty or "warning" not in table:
        return []
    base = table[table["controller"] == "passive"].set_index(["road", "speed"])
    out = []
    for r in table.itertuples(index=False):
        if not r.warning:
            continue
        ref = base.loc[(r.road, r.speed)] if (r.road, r.speed) in base.index else None
        detail = f"absorbed power {r.absorbed_power:.3g} W"
        detail += f" against {ref.absorbed_power:.3g} W passive" if ref is not None else ""
        detail += f", pitch acceleration {r.pitch_acc_rms:.3g} rad/s²"
        detail += f" against {ref.pitch_acc_rms:.3g} rad/s²" if ref is not None else ""
        kind = (kinds or {}).get(r.controller, r.controller)
        advice = _ADVICE.get(kind, _ADVICE_DEFAULT)
        out.append(
            f"{r.controller} makes the ride worse than the passive vehicle on {r.road} at "
            f"{r.speed_kmh:.0f} km/h ({detail}): {advice}."
        )
    return out


def compare(
    design_or_vehicle=None,
    roads=None,
    speeds=None,
    controllers=None,
    *,
    model: str = "nonlinear",
    wheels: str | None = None,
    duration: float | None = None,
    settle: float | None = None,
    quick: bool = False,
    dt: float = 2.0e-3,
) -> pd.DataFrame:
    """Passive against the design's controllers (skyhook, LQR, LQG, MPC...) on the same roads and
    metrics (semi-active damper laws: :func:`tracksusp.study.semiactive.semiactive_comparison`).

    Parameters
    ----------
    design_or_vehicle : Design, Vehicle, str or path, optional
        The design (default the bundled M113; a bare Vehicle has no roads and the default
        controllers). Its ``[active]`` and ``[controllers]``
        sections define the actuators and controllers (defaults:
        :func:`~tracksusp.active.spec.default_actuator`,
        :func:`~tracksusp.active.spec.default_controller_specs`).
    roads : None, list or dict
        Roads: profiles, :class:`~tracksusp.road.RoadCase` objects, names of the design's
        road cases, or :class:`RoadSpec`; a dict maps names to roads. Default
        :func:`default_cases`.
    speeds : float or list of float, optional
        Speeds (m/s) for every road (default: each road's own speeds).
    controllers : None, list or dict
        Controller names of the design (``"passive"``, ``"skyhook"``, ``"lqr"``, ``"lqg"``,
        ``"mpc"``...), Controller objects, or a dict name → Controller. ``passive`` is always
        included (the reference).
    model : {"nonlinear", "linear"}
        The simulated plant.
    wheels : {"rigid", "unsprung"}, optional
        Plant wheels; default unsprung when the design has wheel masses.
    duration : float, optional
        Drive time (s); default 25 s (8 s with ``quick``), obstacles until 5 s after the
        obstacle has passed under the rear station.
    settle : float, optional
        Start transient left out of the metrics (s); default 4 s on the sine road, 2 s on
        random roads, 0 on obstacles.
    quick : bool
        Shorter drives (for a first look and tests).
    dt : float
        Output step (s); 2 ms (500 Hz, the sampling the ride filters need).

    Returns
    -------
    pandas.DataFrame
        One row per road, speed and controller; columns :data:`COLUMNS`.
    """
    runs = run_comparison(
        design_or_vehicle,
        roads,
        speeds,
        controllers,
        model=model,
        wheels=wheels,
        duration=duration,
        settle=settle,
        quick=quick,
        dt=dt,
    )
    return comparison_table(runs)


def pitch_acc_psd(run: ComparisonRun, segment: float = 4.0) -> tuple[np.ndarray, np.ndarray]:
    """One-sided PSD of the pitch acceleration of a run after its settle time (Welch).

    Returns
    -------
    f : ndarray
        Frequencies (Hz).
    psd : ndarray
        PSD ((rad/s²)²/Hz).
    """
    t = run.t
    a = run.signals["phi_acc"][t >= t[0] + run.settle]
    fs = 1.0 / float(np.mean(np.diff(t)))
    nper = int(min(a.size, max(16, round(segment * fs))))
    f, p = _signal.welch(a, fs=fs, nperseg=nper)
    return f, p
