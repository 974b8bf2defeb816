"""Resonance speeds, critical speed bands and response maps.

Kept for compatibility; the code lives in :mod:`tracksusp.linear.bands` (public names also in
:mod:`tracksusp.frequency`).
"""

from tracksusp.linear.bands import (
    DEFAULT_MAX_SPEED,
    EDGE_XTOL,
    ResonanceSpeed,
    ResponseMap,
    SpeedBands,
    critical_speed_bands,
    resonance_speeds,
    response_map,
)

__all__ = [
    "ResonanceSpeed",
    "resonance_speeds",
    "SpeedBands",
    "critical_speed_bands",
    "ResponseMap",
    "response_map",
    "DEFAULT_MAX_SPEED",
    "EDGE_XTOL",
]
