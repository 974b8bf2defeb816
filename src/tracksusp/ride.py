"""Ride metrics of a whole drive: on a simulated trajectory, and from a road PSD.

Two routes to the same numbers:

* **Time domain** -- :func:`ride_metrics` summarises a simulated trajectory
  (:func:`tracksusp.simulate.simulate` or anything with ``.t`` and signals by name): r.m.s.,
  peak and crest factor of pitch, pitch rate, pitch acceleration, bounce and the vertical
  acceleration at the CG and at every crew point; ISO 2631-1 a_w (Wk), VDV and MTVV and the
  absorbed power at the driver; suspension use (peak deflection as a fraction of the travel,
  bump-stop contact time and count, wheel lift-off time fraction, dynamic station load factor);
  actuator force r.m.s./peak and mean mechanical power when the run has actuators.
* **Frequency domain** -- :func:`spectral_ride_metrics` takes a stationary random road of
  one-sided displacement PSD ``G_d(n)`` (an :class:`~tracksusp.road.Iso8608Road`, a class letter
  or ``G_d(n0)``), the steady-state road response ``H`` of the linear model per unit road
  amplitude at wavelength ``1/n`` (:func:`tracksusp.frequency.road_response`), and forms the
  output PSD ``S_y(f) = |H|²·G_d(n)/V`` at ``f = V·n`` (:func:`output_psd`); the r.m.s. is
  ``sqrt(∫ S_y df)``, a_w and the absorbed power follow with the ISO 2631-1 Wk weighting and the
  WES filter (:mod:`tracksusp.metrics`).

Both routes use the same metric names (``pitch_rms``, ``acc_driver_rms``, ``aw_driver``,
``absorbed_power_driver``...), so a sweep can mix them; units are SI (rad, rad/s, rad/s², m,
m/s², W, s) and say so in :data:`METRIC_UNITS`.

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
from scipy.integrate import trapezoid

from tracksusp import metrics as _m
from tracksusp.errors import DesignError, check_choice, check_nonnegative, check_positive
from tracksusp.lti import hull_matrices
from tracksusp.vehicle import GRAVITY, Vehicle

__all__ = [
    "METRIC_UNITS",
    "ride_metrics",
    "static_station_loads",
    "spectral_ride_metrics",
    "output_psd",
    "road_psd",
    "sine_steady_state",
    "SPECTRAL_OUTPUTS",
    "PHASOR_METHODS",
]

#: Units of the metrics both routes produce (per-station and per-crew names share a unit).
METRIC_UNITS: dict[str, str] = {
    "pitch": "rad",
    "pitch_rate": "rad/s",
    "pitch_acc": "rad/s²",
    "bounce": "m",
    "bounce_acc": "m/s²",
    "acc": "m/s²",
    "aw": "m/s²",
    "vdv": "m/s^1.75",
    "mtvv": "m/s²",
    "absorbed_power": "W",
    "defl": "m",
    "stroke_use": "1 (fraction of the travel to the stop)",
    "bumpstop_time": "s",
    "bumpstop_count": "1",
    "liftoff_fraction": "1 (fraction of station-time)",
    "load_factor": "1 (peak station load / static load)",
    "load_factor_rms": "1 (r.m.s. dynamic load / static load)",
    "actuator_force": "N",
    "actuator_power": "W",
}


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

    The linear springs in static equilibrium under the hull weight, rigid wheels:
    ``K·p0 = −[m_s·g, 0]`` gives the static hull sag ``p0 = (z0, φ0)``, and station ``i``
    carries ``−C_i·(z0 + x_i·φ0)`` per side. They sum to ``m_s·g/2`` per side.
    """
    hm = hull_matrices(vehicle)
    p0 = np.linalg.solve(hm.K, np.array([-vehicle.sprung_mass * GRAVITY, 0.0]))
    return -vehicle.stiffness * (hm.geometry.G @ p0)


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
            aw = _m.weighted_signal(tk, a, weighting)
            out[f"aw_{crew.name}"] = float(np.sqrt(np.mean(aw * aw)))
            out[f"vdv_{crew.name}"] = _m.vdv(tk, aw)
            out[f"mtvv_{crew.name}"] = _m.mtvv(tk, aw)
        except DesignError:  # sampled too coarsely for the weighting
            pass
        try:
            out[f"absorbed_power_{crew.name}"] = _m.absorbed_power(tk, a, settle=0.0)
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


# =============================================================================================
# frequency domain
# =============================================================================================
#: Outputs of the frequency route: name -> (phasor kind, unit).
SPECTRAL_OUTPUTS = ("pitch", "pitch_rate", "pitch_acc", "bounce", "bounce_acc")


def road_psd(road) -> tuple[object, tuple[float, float]]:
    """The one-sided spatial PSD function ``G_d(n)`` (m³) and band (cycles/m) of a road.

    Parameters
    ----------
    road : Iso8608Road, str or float
        A random road (its ``psd`` and ``band``), an ISO 8608 class letter (geometric mean
        ``G_d(n0)``, standard band) or ``G_d(n0)`` itself (m³, standard band, waviness 2).

    Returns
    -------
    psd : callable
        ``psd(n)`` (m³) for an array of spatial frequencies (cycles/m), 0 outside the band.
    band : (float, float)
        ``(n_min, n_max)`` (cycles/m).
    """
    from tracksusp import road as _road

    if isinstance(road, str):
        gd = _road.iso8608_gd(road)
    elif isinstance(road, (int, float, np.integer, np.floating)) and not isinstance(road, bool):
        gd = check_positive("road", road, "m³ (G_d(n0))")
    elif hasattr(road, "psd") and hasattr(road, "band"):
        return road.psd, tuple(road.band)
    else:
        raise DesignError(
            "road", road, "an Iso8608Road, an ISO 8608 class 'A'..'H' or G_d(n0) in m³"
        )
    band = _road.ISO8608_BAND
    n0, w = _road.ISO8608_N0, _road.ISO8608_WAVINESS

    def psd(n):
        n = np.asarray(n, dtype=float)
        inside = (n >= band[0]) & (n <= band[1])
        return np.where(inside, gd * (np.where(inside, n, n0) / n0) ** (-w), 0.0)

    return psd, band


#: How the frequency route gets its phasors: ``"batched"`` -- one batched second-order solve
#: for every output at once (fast: sweeps); ``"road_response"`` --
#: :func:`tracksusp.frequency.road_response` once per output (any of its models).
PHASOR_METHODS = ("batched", "road_response")


def _phasors(
    vehicle: Vehicle, speed: float, n: np.ndarray, names, method: str = "batched", model=None
) -> dict[str, np.ndarray]:
    """Steady-state phasors per unit road amplitude at spatial frequencies ``n`` (cycles/m).

    ``"batched"`` solves the coupled bounce-pitch, rigid-wheel equations for all outputs at once
    (:func:`_phasors_second_order`); ``"road_response"`` calls
    :func:`tracksusp.frequency.road_response` for each output (and takes its ``model``). The two
    agree to rounding (tests/test_ride.py).
    """
    check_choice("method", method, PHASOR_METHODS)
    if method == "batched":
        if model is not None:
            raise DesignError("model", model, "None with method='batched' (use 'road_response')")
        return _phasors_second_order(vehicle, speed, n, names)
    from tracksusp.frequency import road_response

    lam = 1.0 / n
    return {
        name: np.asarray(road_response(vehicle, speed, lam, name, model=model)) for name in names
    }


def _phasors_second_order(vehicle: Vehicle, speed: float, n: np.ndarray, names) -> dict:
    """``(−ω²M + jωD + K)·p̂ = (Bw + jω·Bwd)·ŵ`` with ``ŵ_i = e^{j2πn·x_i}``, ω = 2πVn."""
    hm = hull_matrices(vehicle)
    G = hm.geometry.G
    x = vehicle.x
    omega = 2.0 * math.pi * speed * n  # (m,)
    jw = 1j * omega
    what = np.exp(1j * 2.0 * math.pi * n[:, None] * x[None, :])  # (m, n_st)
    Z = (
        -(omega**2)[:, None, None] * hm.M[None]
        + jw[:, None, None] * hm.D[None]
        + hm.K[None].astype(complex)
    )
    rhs = what @ hm.Bw.T + (jw[:, None] * what) @ hm.Bwd.T  # (m, n_dofs)
    p = np.linalg.solve(Z, rhs[..., None])[..., 0]  # (m, 2): z, phi
    acc = -(omega**2)[:, None] * p
    out: dict[str, np.ndarray] = {}
    for name in names:
        if name == "bounce":
            out[name] = p[:, 0]
        elif name == "pitch":
            out[name] = p[:, 1]
        elif name == "pitch_rate":
            out[name] = jw * p[:, 1]
        elif name == "pitch_acc":
            out[name] = acc[:, 1]
        elif name == "bounce_acc":
            out[name] = acc[:, 0]
        elif name.startswith("acc_"):
            crew = {c.name: c for c in vehicle.crew}.get(name[4:])
            if crew is None:
                raise DesignError("output", name, "acc_NAME for a crew point of the vehicle")
            out[name] = acc[:, 0] + crew.x * acc[:, 1]
        elif name.startswith("defl[") and name.endswith("]"):
            i = int(name[5:-1])
            out[name] = p @ G[i - 1] - what[:, i - 1]
        else:
            raise DesignError("output", name, "a known output")
    return out


def _n_grid(band, n_points: int) -> np.ndarray:
    lo, hi = band
    return np.geomspace(lo, hi, int(n_points))


def output_psd(
    vehicle: Vehicle,
    road,
    speed: float,
    output: str = "pitch",
    *,
    n_points: int = 800,
    model=None,
    method: str = "road_response",
) -> tuple[np.ndarray, np.ndarray]:
    """Temporal one-sided PSD of an output on a random road: ``S_y(f) = |H|²·G_d(n)/V``.

    Parameters
    ----------
    vehicle : Vehicle
    road : Iso8608Road, str or float
        See :func:`road_psd`.
    speed : float
        V (m/s), > 0.
    output : str
        An output of :func:`tracksusp.frequency.road_response` (``"pitch"``, ``"pitch_acc"``,
        ``"bounce_acc"``, ``"acc_driver"``, ``"defl[3]"``...).
    n_points : int
        Log-spaced spatial frequencies over the road's band.
    model : optional
        The ``road_response`` model (default: coupled bounce-pitch, rigid wheels).
    method : {"road_response", "batched"}
        See :data:`PHASOR_METHODS`.

    Returns
    -------
    f : ndarray, shape (n_points,)
        Frequencies ``V·n`` (Hz).
    S : ndarray, shape (n_points,)
        One-sided PSD ((unit)²/Hz), ``∫ S df`` the output's variance.
    """
    speed = check_positive("speed", speed, "m/s")
    psd, band = road_psd(road)
    n = _n_grid(band, n_points)
    h = _phasors(vehicle, speed, n, [output], method, model)[output]
    return speed * n, np.abs(h) ** 2 * psd(n) / speed


def spectral_ride_metrics(
    vehicle: Vehicle,
    road,
    speed: float,
    *,
    n_points: int = 800,
    sigma: float = 3.0,
    method: str = "batched",
) -> dict[str, float]:
    """Stationary ride metrics on a random road by the frequency-domain route.

    Parameters
    ----------
    vehicle : Vehicle
        Linear model: coupled bounce-pitch, rigid wheels, average damper coefficients.
    road : Iso8608Road, str or float
        Road PSD source (:func:`road_psd`); the realisation (seed) plays no part.
    speed : float
        V (m/s), > 0.
    n_points : int, default 800
        Log-spaced spatial frequencies over the band for the integrals (trapezoidal rule).
    sigma : float, default 3
        Multiple of the deflection r.m.s. taken as its "peak" for ``stroke_use``.
    method : {"batched", "road_response"}
        How the phasors are computed (:data:`PHASOR_METHODS`; same numbers, batched is faster).

    Returns
    -------
    dict of str to float
        ``pitch_rms`` (rad), ``pitch_rate_rms`` (rad/s), ``pitch_acc_rms`` (rad/s²),
        ``bounce_rms`` (m), ``bounce_acc_rms`` (m/s²), ``acc_NAME_rms`` (m/s²), ``aw_NAME``
        (ISO 2631-1 Wk, m/s²) and ``absorbed_power_NAME`` (W) per crew point,
        ``defl_rms[i]`` (m), ``stroke_use[i]`` and ``stroke_use`` (``sigma``·r.m.s. over the
        smaller of the two travels), ``load_factor_rms`` (largest r.m.s. dynamic station load
        over its static load).

    Notes
    -----
    ``σ_y² = ∫ |H(V, 1/n)|²·G_d(n) dn = ∫ S_y(f) df`` with ``S_y(f) = |H|²·G_d(f/V)/V``
    (variance conserved under ``f = V·n``). The integrals use the frequency grid ``f = V·n`` of
    the spatial grid, so the road's band edges are honoured exactly.
    """
    speed = check_positive("speed", speed, "m/s")
    sigma = check_positive("sigma", sigma)
    psd, band = road_psd(road)
    n = _n_grid(band, n_points)
    f = speed * n
    g = psd(n) / speed  # road height time PSD (m²/Hz)
    names = list(SPECTRAL_OUTPUTS)
    names += [f"acc_{c.name}" for c in vehicle.crew]
    names += [f"defl[{i}]" for i in range(1, vehicle.n_stations + 1)]
    H = _phasors(vehicle, speed, n, names, method)
    out: dict[str, float] = {}

    def var(h):
        return float(trapezoid(np.abs(h) ** 2 * g, f))

    for name in SPECTRAL_OUTPUTS:
        out[f"{name}_rms"] = math.sqrt(var(H[name]))
    for c in vehicle.crew:
        s_acc = np.abs(H[f"acc_{c.name}"]) ** 2 * g
        out[f"acc_{c.name}_rms"] = math.sqrt(float(trapezoid(s_acc, f)))
        out[f"aw_{c.name}"] = _m.weighted_rms_from_psd(f, s_acc, "Wk")
        out[f"absorbed_power_{c.name}"] = _m.absorbed_power_from_psd(f, s_acc)
    loads = static_station_loads(vehicle)
    uses, lfr = [], []
    omega = 2.0 * math.pi * f
    for i, st in enumerate(vehicle.stations, start=1):
        h = H[f"defl[{i}]"]
        s = math.sqrt(var(h))
        out[f"defl_rms[{i}]"] = s
        use = sigma * s / min(st.jounce_travel, st.rebound_travel)
        out[f"stroke_use[{i}]"] = use
        uses.append(use)
        force = -(st.stiffness + 1j * omega * st.damping) * h
        if loads[i - 1] > 0:
            lfr.append(math.sqrt(var(force)) / loads[i - 1])
    out["stroke_use"] = max(uses)
    if lfr:
        out["load_factor_rms"] = max(lfr)
    return out


def sine_steady_state(
    vehicle: Vehicle, speed: float, wavelength: float, height: float
) -> dict[str, float]:
    """Steady-state amplitudes on the paper's sine road ``w = (h/2)·sin(2πx/a)``.

    Parameters
    ----------
    vehicle : Vehicle
        Linear model (coupled bounce-pitch, rigid wheels).
    speed : float
        V (m/s).
    wavelength : float
        a (m).
    height : float
        h, the FULL (peak-to-peak) road height (m).

    Returns
    -------
    dict of str to float
        ``pitch_amp`` (rad), ``pitch_rate_amp``, ``pitch_acc_amp``, ``bounce_amp`` (m),
        ``bounce_acc_amp``, ``acc_NAME_amp`` (m/s²), ``defl_amp[i]`` (m), ``stroke_use``
        (largest deflection amplitude over the smaller travel of its station),
        ``frequency_hz`` (the excitation V/a) -- amplitudes are ``(h/2)·|H|``.
    """
    speed = check_positive("speed", speed, "m/s")
    wavelength = check_positive("wavelength", wavelength, "m")
    height = check_nonnegative("height", height, "m")
    names = list(SPECTRAL_OUTPUTS) + [f"acc_{c.name}" for c in vehicle.crew]
    names += [f"defl[{i}]" for i in range(1, vehicle.n_stations + 1)]
    H = _phasors(vehicle, speed, np.array([1.0 / wavelength]), names)
    amp = 0.5 * height
    out = {"frequency_hz": speed / wavelength}
    for name in names:
        key = f"defl_amp{name[4:]}" if name.startswith("defl[") else f"{name}_amp"
        out[key] = amp * float(np.abs(H[name][0]))
    out["stroke_use"] = max(
        out[f"defl_amp[{i}]"] / min(st.jounce_travel, st.rebound_travel)
        for i, st in enumerate(vehicle.stations, start=1)
    )
    return out
