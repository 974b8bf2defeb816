"""Studies: parameter sweeps that scale out, ride-limited speed, controller comparisons.

* :func:`sweep` -- any design or road parameter × speed × road × controller, frequency- or
  time-domain, serial / process pool / Dask, as a tidy pandas DataFrame (one row per case),
  written to CSV as it goes and resumable. Lower level: :func:`make_cases`, :func:`run_cases`.
* :mod:`tracksusp.study.compare` -- the controller comparison (:func:`tracksusp.compare`) and
  :mod:`tracksusp.study.active_speed` -- ride-limited speeds with active suspension. They read
  a :class:`~tracksusp.design.Design`, so they sit above :mod:`tracksusp.design` (which imports
  :mod:`tracksusp.study.settings`) and are not imported here: import them by module.
* The seed paper's Figs. 13–16 study lives in :mod:`tracksusp.paper.study` (a layer above).
* :func:`ride_limited_speed` / :func:`ride_speed_table` -- speed at 6 W absorbed power or at
  ISO 2631-1 comfort levels per roughness.
* :func:`optimise_damping` -- damper coefficient for the least absorbed power within a stroke
  limit.
* :func:`parse_study_section` -- the design file's optional ``[study]`` section
  (:mod:`tracksusp.study.settings`).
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
from tracksusp.study.optimise import DamperOptimum, optimise_damping
from tracksusp.study.parameters import DESIGN_PARAMETERS, PARAMETERS, ROAD_PARAMETERS, Parameter
from tracksusp.study.ride_speed import (
    COMFORT_LEVELS,
    DEFAULT_CRITERIA,
    Criterion,
    RideSpeed,
    ride_limited_speed,
    ride_speed_table,
    road_for_roughness,
    roughness_rms,
    time_domain_evaluator,
)
from tracksusp.study.roads import SweepRoad, as_sweep_road
from tracksusp.study.settings import parse_study_section
from tracksusp.study.sweeps import sweep, sweep_cases

__all__ = [
    "ride_limited_speed",
    "ride_speed_table",
    "Criterion",
    "RideSpeed",
    "DEFAULT_CRITERIA",
    "COMFORT_LEVELS",
    "roughness_rms",
    "road_for_roughness",
    "time_domain_evaluator",
    "optimise_damping",
    "DamperOptimum",
    "parse_study_section",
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
