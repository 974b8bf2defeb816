"""Steady-state phasors of the hull models on a sine road.

Kept for compatibility; the code lives in :mod:`tracksusp.linear.phasor` (the solver),
:mod:`tracksusp.linear.cases` (``Model``, ``as_model``) and :mod:`tracksusp.linear.outputs`
(output names; aliases and units come from :mod:`tracksusp.signals`).
"""

from tracksusp.linear.cases import Model, as_model
from tracksusp.linear.outputs import AMPLITUDE_OUTPUTS, output_names, output_unit
from tracksusp.linear.phasor import RoadPhasor, road_phasor, road_phasors

__all__ = [
    "Model",
    "as_model",
    "output_names",
    "output_unit",
    "RoadPhasor",
    "road_phasor",
    "road_phasors",
    "AMPLITUDE_OUTPUTS",
]
