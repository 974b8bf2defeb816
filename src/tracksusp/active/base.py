"""The controller interface, re-exported for the controllers of :mod:`tracksusp.active`.

Kept for compatibility; the code lives in :mod:`tracksusp.controller` (below both the
simulator and the controllers, so the plant does not import :mod:`tracksusp.active`).
"""

from tracksusp.controller import ActuatorSpec, Controller, Measurement, Passive

__all__ = ["ActuatorSpec", "Measurement", "Controller", "Passive"]
