"""Steady-state ride amplitudes on the paper's sine road ``w = (h/2)·sin(2πx/a)``.

The amplitudes of every ride output (the names of :data:`tracksusp.ride.spectral.SPECTRAL_OUTPUTS`,
the crew points and the station deflections) from the one steady-state solver
(:func:`tracksusp.linear.phasor.road_phasors`): ``(h/2)·|H|``, as
:func:`tracksusp.frequency.road_amplitude` gives them one output at a time.
"""

from __future__ import annotations

import numpy as np

from tracksusp.errors import check_nonnegative, check_positive
from tracksusp.linear.model import LinearModel, linear_model
from tracksusp.linear.phasor import road_phasors
from tracksusp.ride.spectral import SPECTRAL_OUTPUTS

__all__ = ["sine_steady_state"]


def sine_steady_state(system, speed: float, wavelength: float, height: float) -> dict[str, float]:
    """Steady-state amplitudes on the paper's sine road ``w = (h/2)·sin(2πx/a)``.

    Parameters
    ----------
    system : Vehicle or LinearModel
        The vehicle (its linear model: coupled bounce-pitch, rigid wheels) or a bounce-pitch
        :class:`~tracksusp.linear.model.LinearModel`.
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
    lm = system if isinstance(system, LinearModel) else linear_model(system)
    vehicle = lm.vehicle
    names = list(SPECTRAL_OUTPUTS) + [f"acc_{c.name}" for c in vehicle.crew]
    names += [f"defl[{i}]" for i in range(1, vehicle.n_stations + 1)]
    H = road_phasors(lm, names, speed, wavelength)
    amp = 0.5 * height
    out = {"frequency_hz": speed / wavelength}
    for name in names:
        key = f"defl_amp{name[4:]}" if name.startswith("defl[") else f"{name}_amp"
        out[key] = amp * float(np.abs(H[name]))
    out["stroke_use"] = max(
        out[f"defl_amp[{i}]"] / min(st.jounce_travel, st.rebound_travel)
        for i, st in enumerate(vehicle.stations, start=1)
    )
    return out
