"""The data of the resonance-speed avoidance chart: modes, resonance speeds, speed bands, maps.

:func:`avoidance_chart_data` gives the numbers ``tracksusp chart`` prints (per wavelength: the
resonance speed of every mode and the forbidden/admissible speed bands of each limited output);
:func:`avoidance_chart_maps` the speed × wavelength maps its figure draws. Both evaluate one
cached :class:`~tracksusp.linear.model.LinearModel` (one eigen-decomposition for the whole
chart).
"""

from __future__ import annotations

import numpy as np

from tracksusp.linear.bands import (
    ResponseMap,
    SpeedBands,
    critical_speed_bands,
    resonance_speeds,
    response_map,
)
from tracksusp.linear.cases import linear_case
from tracksusp.linear.modes import modes
from tracksusp.linear.outputs import output_names

__all__ = ["avoidance_chart_data", "avoidance_chart_maps", "mode_keys"]


def mode_keys(names) -> list[str]:
    """Unique keys: ``pitch``, ``bounce``; repeated names numbered (``wheel_hop1``...)."""
    names = list(names)
    seen: dict[str, int] = {}
    keys = []
    for n in names:
        seen[n] = seen.get(n, 0) + 1
        keys.append(n if names.count(n) == 1 else f"{n}{seen[n]}")
    return keys


def _kmh(pairs):
    return [[3.6 * lo, 3.6 * hi] for lo, hi in pairs]


def avoidance_chart_data(
    system, wavelengths, height: float, limits: dict, max_speed: float, model=None
) -> tuple[dict, dict[str, tuple[SpeedBands, ...]]]:
    """Resonance speeds and speed bands per wavelength (the numbers ``tracksusp chart`` prints).

    Parameters
    ----------
    system : Vehicle or LinearModel
    wavelengths : array_like, shape (n,)
        λ (m), > 0.
    height : float
        Full road height h (m), > 0.
    limits : dict of str to float
        Output name (``"pitch"``, ``"acc_driver"``, ``"travel"``...) to its amplitude limit in
        the output's SI unit (rad, m/s², fraction of the travel).
    max_speed : float
        Upper end of the speed range (m/s).
    model : None, Model, dict or str
        See :func:`tracksusp.linear.cases.as_model`.

    Returns
    -------
    data : dict
        JSON-ready: ``design``, ``model`` (label), ``height_m``, ``road_amplitude_m``,
        ``max_speed_kmh``, ``limits``, ``modes`` (natural and damped frequency, Hz, damping
        ratio), ``resonance_speed_note`` and ``wavelengths`` (one row per λ with resonance
        speeds in km/h and, per limited output, its bands in km/h and m/s and the peak).
    bands : dict of str to tuple of SpeedBands
        The band objects per limited output, one per wavelength.
    """
    lm, model = linear_case(system, model)
    wavelengths = np.atleast_1d(np.asarray(wavelengths, dtype=float))
    res = resonance_speeds(lm, wavelengths, model)
    bands = {
        out: critical_speed_bands(lm, wavelengths, height, lim, out, max_speed, model)
        for out, lim in limits.items()
    }
    keys = mode_keys([r.mode for r in res])
    rows = []
    for j, lam in enumerate(wavelengths):
        row = {
            "wavelength_m": float(lam),
            "resonance_speeds_kmh": {
                key: 3.6 * float(np.atleast_1d(r.speed)[j])
                for key, r in zip(keys, res, strict=True)
            },
            "damped_resonance_speeds_kmh": {
                key: 3.6 * float(np.atleast_1d(r.damped_speed)[j])
                for key, r in zip(keys, res, strict=True)
            },
        }
        for out, bl in bands.items():
            b = bl[j]
            row[out] = {
                "limit": b.limit,
                "unit": b.unit,
                "forbidden_kmh": _kmh(b.forbidden),
                "admissible_kmh": _kmh(b.admissible),
                "forbidden_m_s": [list(x) for x in b.forbidden],
                "admissible_m_s": [list(x) for x in b.admissible],
                "peak_amplitude": b.peak_amplitude,
                "peak_speed_kmh": 3.6 * b.peak_speed,
            }
        rows.append(row)
    data = {
        "design": lm.vehicle.name,
        "model": model.label,
        "height_m": height,
        "road_amplitude_m": height / 2,
        "max_speed_kmh": 3.6 * max_speed,
        "limits": limits,
        "modes": [
            {
                "mode": m.name,
                "natural_frequency_hz": m.frequency_hz,
                "damped_frequency_hz": m.damped_frequency_hz,
                "damping_ratio": m.damping_ratio,
            }
            for m in modes(lm)
        ],
        "resonance_speed_note": "V = f_n·λ with f_n the undamped natural frequency |λ_i|/2π of "
        "the coupled model; damped_resonance_speeds use f_d = Im λ_i/2π",
        "wavelengths": rows,
    }
    return data, bands


def avoidance_chart_maps(
    system,
    wavelengths,
    height: float,
    limits: dict,
    max_speed: float,
    model=None,
    bands: dict | None = None,
    n_grid: int = 241,
) -> tuple[list[ResponseMap], list[tuple[SpeedBands, ...]]]:
    """The response maps of the avoidance chart's panels and the bands drawn on each.

    One panel for pitch, one for the driver's acceleration when the design has a driver crew
    point, and one for every other limited output, each a :func:`response_map` over
    ``n_grid`` speeds in ``[0, max_speed]`` and ``n_grid`` wavelengths spanning
    ``wavelengths`` (±50 % around a single wavelength).

    Parameters
    ----------
    system, wavelengths, height, limits, max_speed, model
        As in :func:`avoidance_chart_data`.
    bands : dict of str to tuple of SpeedBands, optional
        The bands of :func:`avoidance_chart_data` to draw per output (none where missing).
    n_grid : int
        Grid points per axis.

    Returns
    -------
    maps : list of ResponseMap
    map_bands : list of tuple of SpeedBands
        For :func:`tracksusp.plots.frequency.plot_avoidance_chart`.
    """
    lm, model = linear_case(system, model)
    bands = bands or {}
    lam = np.atleast_1d(np.asarray(wavelengths, dtype=float))
    lo, hi = float(lam.min()), float(lam.max())
    if hi <= lo:
        lo, hi = 0.5 * lo, 1.5 * hi
    grid_lam = np.linspace(lo, hi, n_grid)
    grid_v = np.linspace(0.0, max_speed, n_grid)
    names = output_names(lm, model)
    panel_outputs = ["pitch"] + (["acc_driver"] if "acc_driver" in names else [])
    panel_outputs += [o for o in limits if o not in panel_outputs]
    maps, map_bands = [], []
    for out in panel_outputs:
        maps.append(response_map(lm, grid_v, grid_lam, height, out, model, limits.get(out)))
        map_bands.append(bands.get(out, ()))
    return maps, map_bands
