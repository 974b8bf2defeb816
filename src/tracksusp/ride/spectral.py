"""Stationary ride metrics on a random road by the frequency-domain (PSD) route.

:func:`spectral_ride_metrics` takes a stationary random road of one-sided displacement PSD
``G_d(n)`` (an :class:`~tracksusp.road.Iso8608Road`, a class letter or ``G_d(n0)``:
:func:`road_psd`, which uses the road's own ``psd`` or the one ISO 8608 law
:func:`tracksusp.road.iso8608.iso8608_psd`), the steady-state road response ``H`` of the
linear model per unit road amplitude at wavelength ``1/n`` (the one steady-state solver,
:func:`tracksusp.linear.phasor.road_phasors`, every output in one modal evaluation), and forms
the output PSD ``S_y(f) = |H|²·G_d(n)/V`` at ``f = V·n`` (:func:`output_psd`); the r.m.s. is
``sqrt(∫ S_y df)``, a_w and the absorbed power follow with the ISO 2631-1 Wk weighting
(:mod:`tracksusp.ride.iso2631`) and the WES filter (:mod:`tracksusp.ride.absorbed_power`).

The metric names are those of the time-domain route (:func:`tracksusp.ride.drive.ride_metrics`:
``pitch_rms``, ``acc_driver_rms``, ``aw_driver``, ``absorbed_power_driver``...), so a sweep can
mix them; units are SI and say so in :data:`tracksusp.ride.units.METRIC_UNITS`.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import trapezoid

from tracksusp.errors import DesignError, check_choice, check_positive
from tracksusp.linear.model import LinearModel, linear_model
from tracksusp.linear.phasor import road_phasors
from tracksusp.linear.transmissibility import road_response
from tracksusp.ride.absorbed_power import absorbed_power_from_psd
from tracksusp.ride.drive import static_station_loads
from tracksusp.ride.iso2631 import weighted_rms_from_psd
from tracksusp.road.iso8608 import ISO8608_BAND, iso8608_gd, iso8608_psd

__all__ = [
    "spectral_ride_metrics",
    "output_psd",
    "road_psd",
    "phasors",
    "SPECTRAL_OUTPUTS",
    "PHASOR_METHODS",
]

#: Whole-hull outputs of the frequency route (with ``acc_NAME`` per crew point and
#: ``defl[i]`` per station).
SPECTRAL_OUTPUTS = ("pitch", "pitch_rate", "pitch_acc", "bounce", "bounce_acc")

#: How the frequency route gets its phasors from the one solver
#: (:mod:`tracksusp.linear.phasor`): ``"batched"`` -- every output in one modal evaluation
#: (fast: sweeps); ``"road_response"`` -- :func:`tracksusp.frequency.road_response` once per
#: output (the obvious alternative the benchmark compares against).
PHASOR_METHODS = ("batched", "road_response")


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
    if isinstance(road, str):
        gd = iso8608_gd(road)
    elif isinstance(road, (int, float, np.integer, np.floating)) and not isinstance(road, bool):
        gd = check_positive("road", road, "m³ (G_d(n0))")
    elif hasattr(road, "psd") and hasattr(road, "band"):
        return road.psd, tuple(road.band)
    else:
        raise DesignError(
            "road", road, "an Iso8608Road, an ISO 8608 class 'A'..'H' or G_d(n0) in m³"
        )
    band = ISO8608_BAND

    def psd(n):
        return iso8608_psd(n, gd, band=band)

    return psd, band


def phasors(
    system, speed: float, n: np.ndarray, names, method: str = "batched", model=None
) -> dict[str, np.ndarray]:
    """Steady-state phasors per unit road amplitude at spatial frequencies ``n`` (cycles/m).

    Parameters
    ----------
    system : Vehicle or LinearModel
    speed : float
        V (m/s), > 0.
    n : ndarray, shape (m,)
        Spatial frequencies (cycles/m), > 0: wavelengths ``1/n``.
    names : sequence of str
        Single-phasor outputs (:func:`tracksusp.frequency.output_names`).
    method : {"batched", "road_response"}
        See :data:`PHASOR_METHODS` (same solver, same numbers).
    model : optional
        The hull model (:func:`tracksusp.linear.cases.as_model`).

    Returns
    -------
    dict of str to ndarray of complex, shape (m,)
    """
    check_choice("method", method, PHASOR_METHODS)
    lam = 1.0 / np.asarray(n, dtype=float)
    if method == "batched":
        return road_phasors(system, names, speed, lam, model)
    return {
        name: np.asarray(road_response(system, speed, lam, name, model=model)) for name in names
    }


def _n_grid(band, n_points: int) -> np.ndarray:
    lo, hi = band
    return np.geomspace(lo, hi, int(n_points))


def output_psd(
    system,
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
    system : Vehicle or LinearModel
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
        The hull model (default: coupled bounce-pitch, rigid wheels); see
        :func:`tracksusp.linear.cases.as_model`.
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
    h = phasors(system, speed, n, [output], method, model)[output]
    return speed * n, np.abs(h) ** 2 * psd(n) / speed


def spectral_ride_metrics(
    system,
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
    system : Vehicle or LinearModel
        The vehicle (its linear model: coupled bounce-pitch, rigid wheels, average damper
        coefficients) or a bounce-pitch :class:`~tracksusp.linear.model.LinearModel`.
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
    lm = system if isinstance(system, LinearModel) else linear_model(system)
    vehicle = lm.vehicle
    speed = check_positive("speed", speed, "m/s")
    sigma = check_positive("sigma", sigma)
    psd, band = road_psd(road)
    n = _n_grid(band, n_points)
    f = speed * n
    g = psd(n) / speed  # road height time PSD (m²/Hz)
    names = list(SPECTRAL_OUTPUTS)
    names += [f"acc_{c.name}" for c in vehicle.crew]
    names += [f"defl[{i}]" for i in range(1, vehicle.n_stations + 1)]
    H = phasors(lm, speed, n, names, method)
    out: dict[str, float] = {}
    stations = vehicle.stations
    omega = 2.0 * math.pi * f
    # every variance in one trapezoidal integral: outputs, then station forces
    force = [
        -(st.stiffness + 1j * omega * st.damping) * H[f"defl[{i}]"]
        for i, st in enumerate(stations, start=1)
    ]
    rows = np.stack([H[name] for name in names] + force)
    S = np.abs(rows) ** 2 * g  # one-sided PSDs, shape (n_rows, n_points)
    var = dict(
        zip(
            names + [f"force[{i}]" for i in range(1, len(stations) + 1)],
            trapezoid(S, f, axis=-1).tolist(),
            strict=True,
        )
    )
    for name in SPECTRAL_OUTPUTS:
        out[f"{name}_rms"] = math.sqrt(var[name])
    for c in vehicle.crew:
        key = f"acc_{c.name}"
        s_acc = S[names.index(key)]
        out[f"{key}_rms"] = math.sqrt(var[key])
        out[f"aw_{c.name}"] = weighted_rms_from_psd(f, s_acc, "Wk")
        out[f"absorbed_power_{c.name}"] = absorbed_power_from_psd(f, s_acc)
    loads = static_station_loads(vehicle)
    uses, lfr = [], []
    for i, st in enumerate(stations, start=1):
        s = math.sqrt(var[f"defl[{i}]"])
        out[f"defl_rms[{i}]"] = s
        use = sigma * s / min(st.jounce_travel, st.rebound_travel)
        out[f"stroke_use[{i}]"] = use
        uses.append(use)
        if loads[i - 1] > 0:
            lfr.append(math.sqrt(var[f"force[{i}]"]) / loads[i - 1])
    out["stroke_use"] = max(uses)
    if lfr:
        out["load_factor_rms"] = max(lfr)
    return out
