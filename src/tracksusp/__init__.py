"""tracksusp: suspension dynamics and control design for tracked vehicles (reference: M113 APC).

Quick start::

    import tracksusp
    v = tracksusp.m113()                       # the seed paper's M113
    sys = tracksusp.lti.hull_model(v)          # python-control StateSpace, named signals
    traj = tracksusp.simulate(v, tracksusp.road.SineRoad(0.1, 8.0), 8.0, 10.0)  # Trajectory
"""

from tracksusp import analytic, lti
from tracksusp.design import Design, load_design, m113
from tracksusp.errors import DesignError, NumericalError
from tracksusp.sim import simulate
from tracksusp.study.compare import compare
from tracksusp.vehicle import CrewPoint, Damper, Station, Vehicle

__version__ = "0.1.0"

__all__ = [
    "DesignError",
    "NumericalError",
    "Vehicle",
    "Station",
    "Damper",
    "CrewPoint",
    "Design",
    "load_design",
    "m113",
    "analytic",
    "lti",
    "simulate",
    "compare",
    "__version__",
]
