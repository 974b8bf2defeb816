"""The hull equations as python-control state-space systems (the public module).

The code lives in :mod:`tracksusp.linear.hull`; this module re-exports it so that
``tracksusp.lti.hull_model`` and ``tracksusp.lti.pitch_model`` keep working. For the analyses
(modes, phasors, bands) use the cached :func:`tracksusp.linear.linear_model`.
"""

from tracksusp.linear.hull import (
    HullMatrices,
    actuated_stations,
    dot_name,
    hull_matrices,
    hull_model,
    hull_state_space,
    pitch_model,
)

__all__ = [
    "HullMatrices",
    "hull_matrices",
    "hull_state_space",
    "hull_model",
    "pitch_model",
    "actuated_stations",
    "dot_name",
]
