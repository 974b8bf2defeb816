"""The design file's optional ``[study]`` section: default speeds, roads, metrics, parameters."""

from __future__ import annotations

from tracksusp.errors import DesignError, check_positive
from tracksusp.study.parameters import PARAMETERS

__all__ = ["parse_study_section"]


def parse_study_section(table, keypath: str = "study", base_dir=None, vehicle=None) -> dict:
    """Parse a design file's ``[study]`` section (stored as :attr:`tracksusp.design.Design.study`).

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
