"""Ride metrics of a whole drive on a simulated trajectory.

:func:`ride_metrics` summarises a simulated trajectory (:func:`tracksusp.simulate` or anything
with ``.t`` and signals by name): r.m.s., peak and crest factor of pitch, pitch rate, pitch
acceleration, bounce and the vertical acceleration at the CG and at every crew point; ISO 2631-1
a_w (Wk), VDV and MTVV (:mod:`tracksusp.ride.iso2631`) and the absorbed power
(:mod:`tracksusp.ride.absorbed_power`) at the driver; suspension use (peak deflection as a
fraction of the travel, bump-stop contact time and count, wheel lift-off time fraction, dynamic
station load factor); actuator force r.m.s./peak and mean mechanical power when the run has
actuators. The frequency-domain route with the same metric names is
:mod:`tracksusp.ride.spectral`; their units are :data:`tracksusp.ride.units.METRIC_UNITS`.

Signal names read from a trajectory (the first one present is used): pitch ``pitch``/``phi``,
pitch rate ``pitch_rate``/``phi_dot``, pitch acceleration ``pitch_acc``/``phi_acc``, bounce
``bounce``/``z``, bounce acceleration ``bounce_acc``/``z_acc``, crew point ``acc_NAME``,
suspension deflection ``defl[i]`` (extension positive, from static), station force ``force[i]``
(dynamic part, per side, on the hull), absolute station/ground load ``contact_total[i]`` or
``force_total[i]``, lift-off flag ``lift_off[i]`` (1 = wheel off the ground), bump-stop flag
``bump_stop[i]`` (±1 at a stop), actuator force ``u[i]`` and deflection rate ``defl_dot[i]``;
the roll model's ``L[i]``/``R[i]`` corners likewise. Missing signals give missing metrics, not
errors.
"""

from __future__ import annotations

import math

import numpy as np

from tracksusp.errors import DesignError, check_nonnegative
from tracksusp.linear.model import linear_model
from tracksusp.ride.absorbed_power import absorbed_power
from tracksusp.ride.iso2631 import mtvv, vdv, weighted_signal
from tracksusp.vehicle import Vehicle

__all__ = ["ride_metrics", "static_station_loads"]


# =============================================================================================
# helpers
# =============================================================================================
def _signal(traj, *names) -> np.ndarray | None:
    """The first of ``names`` the trajectory has, as a 1-D float array, else None."""
    for name in names:
        try:
            value = traj[name]
        except (KeyError, IndexError, ValueError, TypeError):
            continue
        if value is None:
            continue
        arr = np.asarray(value, dtype=float).reshape(-1)
        return arr
    return None


def _rms_peak_crest(out: dict, key: str, x: np.ndarray | None) -> None:
    if x is None or x.size == 0:
        return
    r = float(np.sqrt(np.mean(x * x)))
    p = float(np.max(np.abs(x)))
    out[f"{key}_rms"] = r
    out[f"{key}_peak"] = p
    out[f"{key}_crest"] = p / r if r > 0.0 else math.nan


def _events(flag: np.ndarray) -> int:
    """Number of rising edges of a boolean record (a record starting True counts once)."""
    f = np.asarray(flag, dtype=bool)
    if f.size == 0:
        return 0
    return int(f[0]) + int(np.count_nonzero(f[1:] & ~f[:-1]))


def static_station_loads(vehicle: Vehicle) -> np.ndarray:
    """Static vertical load of each station on one side (N), shape (n_stations,).

    The linear springs in static equilibrium under the hull weight, rigid wheels, from the one
    linear static solution (:meth:`tracksusp.linear.LinearModel.static_equilibrium`):
    ``K·p0 = −[m_s·g, 0]`` gives the static hull sag ``p0 = (z0, φ0)``, and station ``i``
    carries ``−C_i·(z0 + x_i·φ0)`` per side. They sum to ``m_s·g/2`` per side.
    """
    return linear_model(vehicle).static_equilibrium().force.copy()


# =============================================================================================
# time domain
# =============================================================================================
def ride_metrics(
    traj,
    vehicle: Vehicle,
    *,
    settle: float = 0.0,
    weighting: str = "Wk",
) -> dict[str, float]:
    """Ride and suspension-use metrics of a simulated drive.

    Parameters
    ----------
    traj : Trajectory or mapping
        Has ``.t`` (s, shape (n,), uniform) and signals by name (``traj["pitch"]``; see the
        module docstring for the names read), each shape (n,), SI units, deviations from
        static equilibrium.
    vehicle : Vehicle
        The simulated design (crew points, station travel limits, static loads).
    settle : float, default 0
        Initial time (s) left out of every metric (start transient).
    weighting : str, default "Wk"
        ISO 2631-1 weighting for a_w, VDV and MTVV at the crew points (vertical, seated).

    Returns
    -------
    dict of str to float
        ``pitch_rms/peak/crest`` (rad), ``pitch_rate_*`` (rad/s), ``pitch_acc_*`` (rad/s²),
        ``bounce_*`` (m), ``bounce_acc_*`` (m/s², at the CG), ``acc_NAME_*`` (m/s², each crew
        point), ``aw_NAME``, ``vdv_NAME``, ``mtvv_NAME`` (ISO 2631-1, each crew point) and
        ``absorbed_power_NAME`` (W) -- the driver's are the ride figures;
        suspension use: ``defl_peak[i]`` (m), ``stroke_use[i]`` and ``stroke_use`` (largest
        peak compression over the jounce travel or extension over the rebound travel; 1 = at a
        stop), ``bumpstop_time`` (s of any station beyond its travel, or flagged by the
        simulator), ``bumpstop_count`` (contact events, all stations), ``liftoff_fraction``
        (fraction of station-time with a wheel off the ground), ``load_factor`` (largest peak
        station load over its static load) and ``load_factor_rms`` (largest r.m.s. dynamic
        load over the static load); with actuators ``actuator_force_rms``/``_peak`` (N, over
        the actuated stations) and ``actuator_power_mean`` (W, mean mechanical power the
        actuators deliver, both sides: ``Σ 2·u_i·ḋ_i``) and ``actuator_power_abs_mean``;
        ``duration`` (s, the averaged span).

    Notes
    -----
    Lift-off without a ``lift_off[i]`` flag is detected as a total station load (static +
    dynamic) below zero; bump-stop contact without a ``bump_stop[i]`` flag as the deflection
    beyond the travel. The load factor uses the absolute ground load when the trajectory has it
    (``contact_total``, unsprung wheels) or the hull load (``force_total``).
    """
    settle = check_nonnegative("settle", settle, "s")
    t = np.asarray(traj.t, dtype=float).reshape(-1)
    if t.size < 2:
        raise DesignError("traj.t", t, "at least 2 sample times (s)")
    keep = t >= t[0] + settle - 1e-12 * max(1.0, abs(t[-1]))
    if np.count_nonzero(keep) < 2:
        raise DesignError(
            "settle", settle, f"a time shorter than the record ({t[-1] - t[0]:.6g} s)"
        )
    tk = t[keep]

    def sig(*names):
        x = _signal(traj, *names)
        if x is None:
            return None
        if x.size != t.size:
            raise DesignError(f"traj[{names[0]!r}]", x.size, f"{t.size} samples, one per time")
        return x[keep]

    out: dict[str, float] = {"duration": float(tk[-1] - tk[0])}
    _rms_peak_crest(out, "pitch", sig("pitch", "phi"))
    _rms_peak_crest(out, "pitch_rate", sig("pitch_rate", "phi_dot", "pitch_dot"))
    _rms_peak_crest(out, "pitch_acc", sig("pitch_acc", "phi_acc"))
    _rms_peak_crest(out, "bounce", sig("bounce", "z"))
    _rms_peak_crest(out, "bounce_acc", sig("bounce_acc", "z_acc"))

    for crew in vehicle.crew:
        a = sig(f"acc_{crew.name}")
        if a is None:
            continue
        _rms_peak_crest(out, f"acc_{crew.name}", a)
        try:
            aw = weighted_signal(tk, a, weighting)
            out[f"aw_{crew.name}"] = float(np.sqrt(np.mean(aw * aw)))
            out[f"vdv_{crew.name}"] = vdv(tk, aw)
            out[f"mtvv_{crew.name}"] = mtvv(tk, aw)
        except DesignError:  # sampled too coarsely for the weighting
            pass
        try:
            out[f"absorbed_power_{crew.name}"] = absorbed_power(tk, a, settle=0.0)
        except DesignError:
            pass

    # -- suspension use (per corner: "[i]" both sides lumped, or "L[i]"/"R[i]" with roll) --
    loads = static_station_loads(vehicle)
    uses, lift_flags, lf, lf_rms = [], [], [], []
    bump_any = None
    n_bump = 0
    for i, st in enumerate(vehicle.stations, start=1):
        station_use = None
        for side in ("", "L", "R"):
            sfx = f"{side}[{i}]"
            d = sig(f"defl{sfx}")
            if d is not None:
                comp = max(0.0, float(-d.min()))
                ext = max(0.0, float(d.max()))
                use = max(comp / st.jounce_travel, ext / st.rebound_travel)
                station_use = use if station_use is None else max(station_use, use)
                out[f"defl_peak{sfx}"] = max(comp, ext)
                flag = sig(f"bump_stop{sfx}", f"bumpstop{sfx}")
                if flag is None:
                    flag = (d < -st.jounce_travel) | (d > st.rebound_travel)
                else:
                    flag = np.abs(flag) > 0.5
                n_bump += _events(flag)
                bump_any = flag if bump_any is None else (bump_any | flag)
            f = sig(f"force{sfx}")
            lifted = sig(f"lift_off{sfx}")
            if lifted is not None:
                lift_flags.append(lifted > 0.5)
            elif f is not None:
                lift_flags.append(loads[i - 1] + f < 0.0)
            total = sig(f"contact_total{sfx}", f"force_total{sfx}")
            if total is None and f is not None:
                total = loads[i - 1] + f
            if total is not None and loads[i - 1] > 0.0:
                lf.append(float(np.max(total)) / loads[i - 1])
                lf_rms.append(float(np.std(total)) / loads[i - 1])
        if station_use is not None:
            out[f"stroke_use[{i}]"] = station_use
            uses.append(station_use)
    if uses:
        out["stroke_use"] = max(uses)
    if bump_any is not None:
        dt = float(np.mean(np.diff(tk)))
        out["bumpstop_time"] = float(np.count_nonzero(bump_any)) * dt
        out["bumpstop_count"] = float(n_bump)
    if lift_flags:
        out["liftoff_fraction"] = float(np.mean(np.stack(lift_flags)))
    if lf:
        out["load_factor"] = max(lf)
        out["load_factor_rms"] = max(lf_rms)

    # -- actuators ------------------------------------------------------------------------
    forces, powers = [], []
    for i in range(1, vehicle.n_stations + 1):
        for side, mult in (("", 2.0), ("L", 1.0), ("R", 1.0)):
            u = sig(f"u{side}[{i}]")
            if u is None:
                continue
            forces.append(u)
            ddot = sig(f"defl_dot{side}[{i}]")
            if ddot is not None:
                powers.append(mult * u * ddot)
    if forces:
        fa = np.stack(forces)
        out["actuator_force_rms"] = float(np.sqrt(np.mean(fa * fa)))
        out["actuator_force_peak"] = float(np.max(np.abs(fa)))
    if powers:
        p = np.sum(np.stack(powers), axis=0)
        out["actuator_power_mean"] = float(np.mean(p))
        out["actuator_power_abs_mean"] = float(np.mean(np.abs(p)))
    return out
