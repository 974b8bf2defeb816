"""Studies: parameter sweeps that scale out, the paper's parametric study, ride-limited speed.

* :func:`sweep` -- any design or road parameter × speed × road × controller, frequency- or
  time-domain, serial / process pool / Dask, as a tidy pandas DataFrame (one row per case),
  written to CSV as it goes and resumable. Lower level: :func:`make_cases`, :func:`run_cases`.
* :func:`paper_figure` / :func:`paper_study` -- the seed paper's Figs. 13–16 (stiffness,
  damping, excitation frequency, road amplitude) as time histories and summary curves; kept
  here for compatibility, the code lives in :mod:`tracksusp.paper.study` (see ``__getattr__``).
* :func:`ride_limited_speed` / :func:`ride_speed_table` -- speed at 6 W absorbed power or at
  ISO 2631-1 comfort levels per roughness.
* :func:`optimise_damping` -- damper coefficient for the least absorbed power within a stroke
  limit.
* :func:`parse_study_section` -- the design file's optional ``[study]`` section.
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
from tracksusp.study.sweeps import sweep, sweep_cases

__all__ = [
    "paper_figure",
    "paper_study",
    "PaperCase",
    "PAPER_CASE",
    "FigureData",
    "FIGURES",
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


#: Names of :mod:`tracksusp.paper.study` still offered here for compatibility.
_PAPER_NAMES = frozenset(
    {"FIGURES", "PAPER_CASE", "FigureData", "PaperCase", "paper_figure", "paper_study"}
)


def __getattr__(name: str):
    """``tracksusp.study.paper_figure`` and friends, kept for compatibility.

    The paper's study lives in :mod:`tracksusp.paper.study`, a layer above this package (it
    runs on :func:`run_map` and :func:`steady_amplitudes`), so it is imported on first use
    rather than here: the study machinery never depends on the paper.
    """
    if name in _PAPER_NAMES:
        from tracksusp.paper import study as paper_study  # compatibility alias to a higher layer

        return getattr(paper_study, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def parse_study_section(table, keypath: str = "study", base_dir=None, vehicle=None) -> dict:
    """Parse a design file's ``[study]`` section (stored in ``vehicle.extras["study"]``).

    Recognised keys (all optional)::

        [study]
        speed_kmh = [10, 20, 30]          # speeds of `tracksusp sweep` when --speed-kmh is absent
        roads = ["C", "D"]                # class letters or [roads.NAME] names
        metrics = ["aw_driver", "absorbed_power_driver"]
        classes = ["B", "C", "D", "E"]    # `tracksusp ride-speed` roughness classes
        max_speed_kmh = 100               # ride-speed search limit
        [study.params]                    # sweep parameters: name = [values]
        stiffness_scale = [0.5, 1.0, 1.5]

    Returns
    -------
    dict
        The validated settings (speeds in m/s under ``speeds``).
    """
    from tracksusp.errors import DesignError, check_positive

    if not isinstance(table, dict):
        raise DesignError(keypath, table, "a table")
    allowed = {"speed_kmh", "roads", "metrics", "classes", "max_speed_kmh", "params"}
    out: dict = {}
    for key, value in table.items():
        path = f"{keypath}.{key}"
        if key not in allowed:
            raise DesignError(path, value, "no such key; allowed: " + ", ".join(sorted(allowed)))
        if key == "speed_kmh":
            vals = value if isinstance(value, list) else [value]
            out["speeds"] = [
                check_positive(f"{path}[{i}]", v, "km/h") / 3.6 for i, v in enumerate(vals)
            ]
        elif key == "max_speed_kmh":
            out["max_speed"] = check_positive(path, value, "km/h") / 3.6
        elif key in ("roads", "metrics", "classes"):
            if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
                raise DesignError(path, value, "a list of strings")
            out[key] = list(value)
        else:
            if not isinstance(value, dict):
                raise DesignError(path, value, "a table of parameter = [values]")
            params = {}
            for name, vals in value.items():
                if name not in PARAMETERS:
                    raise DesignError(
                        f"{path}.{name}",
                        vals,
                        "a sweep parameter: " + ", ".join(sorted(PARAMETERS)),
                    )
                params[name] = vals if isinstance(vals, list) else [vals]
            out["params"] = params
    return out
