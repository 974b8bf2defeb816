"""The seed paper's analytic model (public name; the code lives in :mod:`tracksusp.paper.analytic`).

``tracksusp.analytic.<function>`` is the public spelling of the paper's closed forms; this module
re-exports every public name of :mod:`tracksusp.paper.analytic` unchanged.
"""

from tracksusp.paper.analytic import (
    ForcedPitchSolution,
    PaperCoefficients,
    bounce_natural_frequency,
    coefficients,
    coupled_natural_frequencies,
    damping_from_decrement,
    decrement_from_damping,
    forced_pitch_amplitude,
    forced_pitch_response,
    forced_pitch_solution,
    free_pitch_response,
    pitch_damped_frequency,
    pitch_damping_rate,
    pitch_natural_frequency,
)

__all__ = [
    "PaperCoefficients",
    "coefficients",
    "pitch_natural_frequency",
    "bounce_natural_frequency",
    "coupled_natural_frequencies",
    "pitch_damping_rate",
    "pitch_damped_frequency",
    "damping_from_decrement",
    "decrement_from_damping",
    "free_pitch_response",
    "ForcedPitchSolution",
    "forced_pitch_solution",
    "forced_pitch_response",
    "forced_pitch_amplitude",
]
