"""Resonance speeds, critical (forbidden) speed bands and speed × wavelength response maps.

On a sine road of wavelength λ a mode of frequency f is excited at the speed ``V = f·λ``. The
functions here answer "which speeds must the driver avoid on this road?": the speed intervals
in which the steady-state response amplitude exceeds a limit, with edges found by root finding.

Amplitudes are peak values of the steady sine (not r.m.s.), for the paper's road of full height
``h`` (amplitude ``A = h/2``), in the output's SI unit: rad for ``pitch``, m/s² for
``acc_driver`` / ``bounce_acc``, and for ``travel[i]`` (``travel``: the worst station) a
fraction of the station's available travel ``min(jounce_travel, rebound_travel)``.

Every function takes a vehicle or a :class:`~tracksusp.linear.model.LinearModel` and evaluates
the one cached phasor (:func:`tracksusp.linear.phasor.road_phasor`) and modes
(:func:`tracksusp.linear.modes.modes`) of that model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from tracksusp.errors import DesignError, check_array, check_positive
from tracksusp.linear.cases import Model, linear_case
from tracksusp.linear.modes import modes
from tracksusp.linear.outputs import output_unit
from tracksusp.linear.phasor import road_phasor

__all__ = [
    "ResonanceSpeed",
    "resonance_speeds",
    "SpeedBands",
    "critical_speed_bands",
    "ResponseMap",
    "response_map",
    "DEFAULT_MAX_SPEED",
]

_TWO_PI = 2.0 * math.pi

#: Default upper end of the speed range (m/s): 70 km/h, a little above the M113's road speed.
DEFAULT_MAX_SPEED = 70.0 / 3.6

#: Band edges are located to this tolerance (m/s).
EDGE_XTOL = 1e-7


@dataclass(frozen=True)
class ResonanceSpeed:
    """Speeds at which one mode of the coupled model is excited, ``V = f·λ``.

    Attributes
    ----------
    mode : str
        ``"bounce"``, ``"pitch"``, ``"roll"`` or ``"wheel_hop"`` (see
        :mod:`tracksusp.linear.modes`).
    natural_frequency_hz : float
        The mode's undamped natural frequency f_n = |λ_i|/2π (Hz) of the damped coupled model's
        eigenvalue λ_i.
    damped_frequency_hz : float
        The damped frequency f_d = Im λ_i/2π (Hz); 0 for an overdamped mode.
    damping_ratio : float
        ζ = −Re λ_i/|λ_i|.
    wavelength : float or ndarray
        λ (m), as given.
    speed : float or ndarray
        ``f_n·λ`` (m/s), from the **undamped** natural frequency, shape of ``wavelength``.
    damped_speed : float or ndarray
        ``f_d·λ`` (m/s), from the **damped** frequency.
    """

    mode: str
    natural_frequency_hz: float
    damped_frequency_hz: float
    damping_ratio: float
    wavelength: float | np.ndarray
    speed: float | np.ndarray
    damped_speed: float | np.ndarray


def _wavelengths(wavelength) -> np.ndarray:
    lam = check_array("wavelength", wavelength, "m", positive=True)
    if lam.ndim > 1:
        raise DesignError("wavelength", wavelength, "a positive number or a 1-D array (m)")
    return lam


def resonance_speeds(system, wavelength, model=None) -> tuple[ResonanceSpeed, ...]:
    """Resonance speeds ``V = f·λ`` of every mode of the coupled model.

    Parameters
    ----------
    system : Vehicle or LinearModel
    wavelength : float or array_like
        Road wavelength λ (m), > 0; scalar or 1-D.
    model : None, Model, dict or str
        Which hull model's modes (default: coupled bounce–pitch, rigid wheels; roll and wheel
        hop appear with ``"roll"`` / ``"unsprung"``). The road case does not matter.

    Returns
    -------
    tuple of ResonanceSpeed
        One per mode, ascending in natural frequency; each gives both the speed from the
        undamped natural frequency (``speed``) and from the damped one (``damped_speed``).
    """
    lam = _wavelengths(wavelength)
    lm, _ = linear_case(system, model)
    out = []
    for m in modes(lm):
        fn, fd = m.frequency_hz, m.damped_frequency_hz
        out.append(
            ResonanceSpeed(
                mode=m.name,
                natural_frequency_hz=fn,
                damped_frequency_hz=fd,
                damping_ratio=m.damping_ratio,
                wavelength=lam[()],
                speed=(fn * lam)[()],
                damped_speed=(fd * lam)[()],
            )
        )
    return tuple(out)


@dataclass(frozen=True)
class SpeedBands:
    """Forbidden and admissible speed bands on one sine road.

    Attributes
    ----------
    wavelength : float
        λ (m).
    height : float
        Full road height h (m).
    limit : float
        Amplitude limit in the output's SI unit (rad for pitch).
    output : str
    unit : str
        SI unit of ``limit`` and ``peak_amplitude``.
    max_speed : float
        Upper end of the speed range examined (m/s); the range is ``[0, max_speed]``.
    forbidden : tuple of (float, float)
        Speed intervals (m/s) in which the amplitude exceeds ``limit``, ascending. An interval
        starting at 0 means the limit is exceeded even at crawling speed (the static response);
        one ending at ``max_speed`` runs on beyond the range.
    admissible : tuple of (float, float)
        The complement of ``forbidden`` in ``[0, max_speed]``.
    peak_speed : float
        Speed of the largest amplitude found in the range (m/s).
    peak_amplitude : float
        That amplitude (output unit); ``inf`` at an undamped resonance.
    model : Model
    """

    wavelength: float
    height: float
    limit: float
    output: str
    unit: str
    max_speed: float
    forbidden: tuple[tuple[float, float], ...]
    admissible: tuple[tuple[float, float], ...]
    peak_speed: float
    peak_amplitude: float
    model: Model

    def is_admissible(self, speed) -> np.ndarray | bool:
        """True where ``speed`` (m/s) lies in no forbidden band (edges count as admissible)."""
        V = np.asarray(speed, dtype=float)
        bad = np.zeros(V.shape, bool)
        for lo, hi in self.forbidden:
            bad |= (V > lo) & (V < hi) | ((lo == 0.0) & (V == 0.0))
        return (~bad)[()]


def _amplitude_at(ph, wavelength: float, amplitude: float):
    """Vectorised amplitude function of speed (m/s) on one wavelength."""
    k = _TWO_PI / wavelength
    ev = ph.at_wavenumber(np.asarray(k))

    def amp(V):
        V = np.asarray(V, dtype=float)
        a = np.max(np.abs(ev(k * V)), axis=-1) * amplitude
        return np.where(np.isnan(a), np.inf, a)

    return amp


def _bands_one(ph, lam, height, limit, max_speed, n_grid, model, output, unit) -> SpeedBands:
    amp = _amplitude_at(ph, lam, 0.5 * height)
    # grid, plus the resonance points of every mode so that narrow peaks are sampled
    res = np.concatenate([np.abs(ph.poles), np.abs(ph.poles.imag)]) / _TWO_PI * lam
    V = np.unique(
        np.concatenate([np.linspace(0.0, max_speed, n_grid), res[(res > 0) & (res < max_speed)]])
    )
    a = amp(V)
    g = a - limit
    big = 1e6 * limit

    def f(v):
        return float(np.clip(amp(v) - limit, -big, big))

    # refine interior extrema on the wrong side of the limit (a hidden crossing)
    extra = []
    for i in range(1, len(V) - 1):
        # only extrema near the limit: a peak rising from below limit/2 to above the limit
        # within one grid step would be a lightly damped mode, whose resonance is on the grid
        if g[i] > g[i - 1] and g[i] >= g[i + 1] and -0.5 * limit < g[i] <= 0.0:
            r = scipy.optimize.minimize_scalar(
                lambda v: -f(v),
                bounds=(V[i - 1], V[i + 1]),
                method="bounded",
                options={"xatol": 1e-9},
            )
            if -r.fun > 0.0:
                extra.append(r.x)
        elif g[i] < g[i - 1] and g[i] <= g[i + 1] and 0.0 < g[i] < limit:
            r = scipy.optimize.minimize_scalar(
                f, bounds=(V[i - 1], V[i + 1]), method="bounded", options={"xatol": 1e-9}
            )
            if r.fun <= 0.0:
                extra.append(r.x)
    if extra:
        V = np.unique(np.concatenate([V, extra]))
        a = amp(V)
        g = a - limit
    over = g > 0.0
    edges = []
    for i in range(len(V) - 1):
        if over[i] != over[i + 1]:
            lo, hi = V[i], V[i + 1]
            if g[i] == 0.0:
                edges.append(lo)
                continue
            edges.append(scipy.optimize.brentq(f, lo, hi, xtol=EDGE_XTOL, rtol=1e-14))
    # assemble forbidden intervals
    forbidden = []
    start = 0.0 if over[0] else None
    for e in edges:
        if start is None:
            start = float(e)
        else:
            forbidden.append((start, float(e)))
            start = None
    if start is not None:
        forbidden.append((start, float(max_speed)))
    admissible = []
    prev = 0.0
    for lo, hi in forbidden:
        if lo > prev:
            admissible.append((prev, lo))
        prev = hi
    if prev < max_speed:
        admissible.append((prev, float(max_speed)))
    j = int(np.argmax(a))
    return SpeedBands(
        wavelength=float(lam),
        height=float(height),
        limit=float(limit),
        output=output,
        unit=unit,
        max_speed=float(max_speed),
        forbidden=tuple(forbidden),
        admissible=tuple(admissible),
        peak_speed=float(V[j]),
        peak_amplitude=float(a[j]),
        model=model,
    )


def critical_speed_bands(
    system,
    wavelength,
    height: float,
    limit: float,
    output: str = "pitch",
    max_speed: float = DEFAULT_MAX_SPEED,
    model=None,
    n_grid: int = 801,
):
    """Speed bands in which the steady-state amplitude exceeds ``limit`` on a sine road.

    The amplitude is evaluated on a grid of ``n_grid`` speeds in ``[0, max_speed]`` plus every
    mode's resonance speeds (so narrow, lightly damped peaks are sampled); grid extrema lying
    just on the other side of the limit are refined, and each crossing is located with
    ``scipy.optimize.brentq`` to ``EDGE_XTOL`` = 1e-7 m/s.

    Parameters
    ----------
    system : Vehicle or LinearModel
    wavelength : float or array_like
        λ (m), > 0: a scalar gives one :class:`SpeedBands`, a 1-D array a tuple of them.
    height : float
        The paper's **full** road height h (m), > 0; the road amplitude is h/2.
    limit : float
        Amplitude limit, > 0, in the output's SI unit: rad for ``"pitch"`` (3°–5° is the
        paper's usual maximum), m/s² for ``"acc_driver"``, a fraction of the available travel for
        ``"travel"``/``"travel[i]"`` (1.0 = the wheel reaches a stop).
    output : str
        Any output of :func:`tracksusp.linear.transmissibility.road_response`, or ``"travel"``.
    max_speed : float
        Upper end of the speed range (m/s), > 0; default 70 km/h.
    model : None, Model, dict or str
        As in :func:`tracksusp.linear.transmissibility.road_response`.
    n_grid : int
        Grid speeds before refinement (≥ 10).

    Returns
    -------
    SpeedBands or tuple of SpeedBands
    """
    lam = _wavelengths(wavelength)
    h = check_positive("height", height, "m")
    limit = check_positive("limit", limit, output_unit(output) if isinstance(output, str) else "")
    vmax = check_positive("max_speed", max_speed, "m/s")
    if isinstance(n_grid, bool) or not isinstance(n_grid, (int, np.integer)) or n_grid < 10:
        raise DesignError("n_grid", n_grid, "an integer >= 10")
    lm, model = linear_case(system, model)
    ph = road_phasor(lm, output, model)
    unit = output_unit(output)
    results = tuple(
        _bands_one(ph, float(x), h, limit, vmax, int(n_grid), model, output, unit)
        for x in np.atleast_1d(lam)
    )
    return results[0] if lam.ndim == 0 else results


@dataclass(frozen=True)
class ResponseMap:
    """Steady-state amplitude of one output over a speed × wavelength grid.

    Attributes
    ----------
    vehicle_name : str
    output : str
    unit : str
        SI unit of :attr:`amplitude` (rad for pitch).
    height : float
        Full road height h (m).
    speeds : ndarray, shape (n_speeds,)
        V (m/s).
    wavelengths : ndarray, shape (n_wavelengths,)
        λ (m).
    amplitude : ndarray, shape (n_speeds, n_wavelengths)
        Peak amplitude for the road of height h (output unit).
    limit : float or None
        The limit to draw as a contour (output unit).
    resonances : tuple of ResonanceSpeed
        Per mode, evaluated on :attr:`wavelengths`.
    model : Model
    """

    vehicle_name: str
    output: str
    unit: str
    height: float
    speeds: np.ndarray
    wavelengths: np.ndarray
    amplitude: np.ndarray
    limit: float | None
    resonances: tuple[ResonanceSpeed, ...]
    model: Model

    @property
    def speeds_kmh(self) -> np.ndarray:
        """Speeds in km/h (for display)."""
        return self.speeds * 3.6


def response_map(
    system,
    speeds,
    wavelengths,
    height: float,
    output: str = "pitch",
    model=None,
    limit: float | None = None,
) -> ResponseMap:
    """Amplitude map over speeds × wavelengths (the data of the avoidance chart).

    Parameters
    ----------
    system : Vehicle or LinearModel
    speeds : array_like, shape (n_speeds,)
        V (m/s), ≥ 0 (0 gives the static response).
    wavelengths : array_like, shape (n_wavelengths,)
        λ (m), > 0.
    height : float
        Full road height h (m), > 0.
    output : str
        As in :func:`critical_speed_bands`.
    model : None, Model, dict or str
    limit : float, optional
        Limit (output SI unit, > 0) to be drawn as a contour.

    Returns
    -------
    ResponseMap
    """
    V = check_array("speeds", speeds, "m/s", ndim=1)
    if np.any(V < 0):
        raise DesignError("speeds", speeds, "speeds >= 0 (m/s)")
    lam = check_array("wavelengths", wavelengths, "m", positive=True, ndim=1)
    h = check_positive("height", height, "m")
    if limit is not None:
        limit = check_positive("limit", limit)
    lm, model = linear_case(system, model)
    ph = road_phasor(lm, output, model)
    k = _TWO_PI / lam[None, :]
    amp = np.max(np.abs(ph(k * V[:, None], k)), axis=-1) * (0.5 * h)
    return ResponseMap(
        vehicle_name=lm.vehicle.name,
        output=output,
        unit=output_unit(output),
        height=h,
        speeds=V,
        wavelengths=lam,
        amplitude=amp,
        limit=limit,
        resonances=resonance_speeds(lm, lam, model),
        model=model,
    )
