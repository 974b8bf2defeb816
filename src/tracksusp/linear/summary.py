"""Natural frequencies, damping and static deflection of a design: the paper against the exact.

:func:`natural_frequencies_summary` gives the numbers ``tracksusp info`` prints: the paper's
decoupled formulas (:mod:`tracksusp.analytic`, verbatim), the coupled undamped frequencies and
the damped modes of the exact linear model (:func:`tracksusp.linear.modes.modes`).
"""

from __future__ import annotations

import math

from tracksusp import analytic
from tracksusp.linear.model import LinearModel, linear_model
from tracksusp.linear.modes import modes

__all__ = ["natural_frequencies_summary"]


def natural_frequencies_summary(system, decrement: float | None = None) -> dict:
    """Natural frequencies (Hz), damping and static deflection of a design, as a dict.

    Parameters
    ----------
    system : Vehicle or LinearModel
        The vehicle (the coupled bounce–pitch model with rigid wheels is used for the modes) or
        a linear model (its modes; the paper's formulas use its vehicle).
    decrement : float, optional
        Amplitude ratio φ1/φ2 per period: also give the damper coefficient (N·s/m) the paper's
        formula assigns to it.

    Returns
    -------
    dict
        ``design``; ``paper`` (pitch and bounce natural frequencies, Hz; pitch damping rate,
        1/s, and ratio; the coefficients a, b, e...; the damped pitch frequency, Hz, or None
        when overdamped); ``coupled_undamped_hz``; ``coupled_modes`` (mode, natural and damped
        frequency in Hz, damping ratio); ``static_deflection_m``; ``damper_stations``; and with
        ``decrement`` a ``decrement`` entry (``delta``, ``damper_coefficient_Ns_per_m``).
    """
    lm = system if isinstance(system, LinearModel) else linear_model(system)
    vehicle = lm.vehicle
    coupled = modes(lm)
    out = {
        "design": vehicle.name,
        "paper": {
            "pitch_natural_frequency_hz": analytic.pitch_natural_frequency(vehicle) / (2 * math.pi),
            "bounce_natural_frequency_hz": analytic.bounce_natural_frequency(vehicle)
            / (2 * math.pi),
            "pitch_damping_rate_per_s": analytic.pitch_damping_rate(vehicle),
            "pitch_damping_ratio": analytic.pitch_damping_rate(vehicle)
            / analytic.pitch_natural_frequency(vehicle),
            "coefficients": analytic.coefficients(vehicle).__dict__,
        },
        "coupled_undamped_hz": [
            w / (2 * math.pi) for w in analytic.coupled_natural_frequencies(vehicle)
        ],
        "coupled_modes": [
            {
                "mode": m.name,
                "natural_frequency_hz": m.frequency_hz,
                "damped_frequency_hz": m.damped_frequency_hz,
                "damping_ratio": m.damping_ratio,
            }
            for m in coupled
        ],
        "static_deflection_m": vehicle.static_deflection,
        "damper_stations": list(vehicle.damper_stations),
    }
    try:
        out["paper"]["pitch_damped_frequency_hz"] = analytic.pitch_damped_frequency(vehicle) / (
            2 * math.pi
        )
    except ValueError:
        out["paper"]["pitch_damped_frequency_hz"] = None
    if decrement is not None:
        out["decrement"] = {
            "delta": decrement,
            "damper_coefficient_Ns_per_m": analytic.damping_from_decrement(vehicle, decrement),
        }
    return out
