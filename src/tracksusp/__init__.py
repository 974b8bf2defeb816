"""tracksusp: suspension dynamics and control design for tracked vehicles (reference: M113 APC).

Quick start::

    import tracksusp
    v = tracksusp.m113()                       # the seed paper's M113
    sys = tracksusp.lti.hull_model(v)          # python-control StateSpace, named signals
    traj = tracksusp.simulate(v, tracksusp.road.SineRoad(0.1, 8.0), 8.0, 10.0)  # Trajectory
"""

import numpy as _np  # noqa: F401  (numpy and scipy load the BLAS the limit below applies to)
import scipy.linalg as _scipy_linalg  # noqa: F401

from tracksusp.blas import limit_blas_threads

limit_blas_threads()

from tracksusp import analytic, lti  # noqa: E402
from tracksusp.design import Design, load_design, m113  # noqa: E402
from tracksusp.errors import DesignError, NumericalError  # noqa: E402
from tracksusp.sim import simulate  # noqa: E402
from tracksusp.study.compare import compare  # noqa: E402
from tracksusp.vehicle import CrewPoint, Damper, Station, Vehicle  # noqa: E402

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
