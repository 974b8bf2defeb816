"""Studies: parameter sweeps that scale out, the paper's parametric study, ride-limited speed.

* :func:`sweep` -- any design or road parameter × speed × road × controller, frequency- or
  time-domain, serial / process pool / Dask, as a tidy pandas DataFrame (one row per case),
  written to CSV as it goes and resumable. Lower level: :func:`make_cases`, :func:`run_cases`.
"""

from tracksusp.study.cases import SweepContext, evaluate_case
from tracksusp.study.engine import (
    Case,
    SweepInterrupted,
    case_seed,
    make_cases,
    run_cases,
    write_csv,
)
from tracksusp.study.executors import available_workers, run_map
from tracksusp.study.parameters import DESIGN_PARAMETERS, PARAMETERS, ROAD_PARAMETERS, Parameter
from tracksusp.study.roads import SweepRoad, as_sweep_road
from tracksusp.study.sweep import sweep, sweep_cases

__all__ = [
    "sweep",
    "sweep_cases",
    "make_cases",
    "run_cases",
    "run_map",
    "Case",
    "case_seed",
    "SweepInterrupted",
    "SweepContext",
    "evaluate_case",
    "write_csv",
    "available_workers",
    "Parameter",
    "PARAMETERS",
    "DESIGN_PARAMETERS",
    "ROAD_PARAMETERS",
    "SweepRoad",
    "as_sweep_road",
]
