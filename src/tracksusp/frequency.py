"""Exact steady-state response to sine roads: the public frequency-domain module.

The code lives in :mod:`tracksusp.linear` (:mod:`~tracksusp.linear.transmissibility`:
phasors, transmissibility and Bode data; :mod:`~tracksusp.linear.bands`: resonance speeds,
critical speed bands and response maps; :mod:`~tracksusp.linear.phasor`: the one steady-state
solver; :mod:`~tracksusp.linear.cases`: the model and road case). This module re-exports it
so that ``tracksusp.frequency.road_response`` and friends keep working. Every function takes a
:class:`~tracksusp.vehicle.Vehicle` or a :class:`~tracksusp.linear.model.LinearModel`.
"""

from tracksusp.linear.bands import (
    ResonanceSpeed,
    ResponseMap,
    SpeedBands,
    critical_speed_bands,
    resonance_speeds,
    response_map,
)
from tracksusp.linear.cases import Model, as_model
from tracksusp.linear.outputs import output_names, output_unit
from tracksusp.linear.transmissibility import (
    Transmissibility,
    road_amplitude,
    road_response,
    speed_sweep,
    station_frequency_response,
    station_system,
    transmissibility,
)

__all__ = [
    "Model",
    "as_model",
    "output_names",
    "output_unit",
    "road_response",
    "road_amplitude",
    "Transmissibility",
    "transmissibility",
    "speed_sweep",
    "station_system",
    "station_frequency_response",
    "ResonanceSpeed",
    "resonance_speeds",
    "SpeedBands",
    "critical_speed_bands",
    "ResponseMap",
    "response_map",
]
