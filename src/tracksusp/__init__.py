"""tracksusp: suspension dynamics and control design for tracked vehicles (reference: M113 APC).

Quick start::

    import tracksusp
    v = tracksusp.m113()                       # the seed paper's M113
    sys = tracksusp.lti.hull_model(v)          # python-control StateSpace, named signals
"""

from tracksusp import analytic, lti, simulate  # simulate: a callable module
from tracksusp.active.compare import compare
from tracksusp.design import load_design, m113
from tracksusp.errors import DesignError, NumericalError
from tracksusp.vehicle import CrewPoint, Damper, Station, Vehicle

__version__ = "0.1.0"

__all__ = [
    "DesignError",
    "NumericalError",
    "Vehicle",
    "Station",
    "Damper",
    "CrewPoint",
    "load_design",
    "m113",
    "analytic",
    "lti",
    "simulate",
    "compare",
    "__version__",
]
