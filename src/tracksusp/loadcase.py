"""Load cases: a payload added to the hull (troops, ammunition, fuel), combined exactly.

A :class:`LoadCase` is a rigid payload of mass ``m_p`` whose centre of gravity sits at
``r_p = (x_p, y_p, z_p)`` from the **empty** hull's centre of gravity (x forward, y left, z up,
m), with its own moments of inertia about its own centre of gravity, and optionally crew points
(seats where ride is assessed) given in the empty hull's frame. :func:`apply_load_case` returns
the loaded :class:`~tracksusp.vehicle.Vehicle`, combined exactly:

* mass ``M = m + m_p``; centre of gravity ``r_c = m_p·r_p / M``;
* inertias about the new centre of gravity by the parallel-axis theorem,
  ``J_y' = J_y + m·(x_c² + z_c²) + J_p,y + m_p·((x_p − x_c)² + (z_p − z_c)²)`` and
  ``J_x' = J_x + m·(y_c² + z_c²) + J_p,x + m_p·((y_p − y_c)² + (z_p − z_c)²)``;
* everything measured from the centre of gravity moves with it: station positions
  ``x_i' = x_i − x_c``, crew points ``(x − x_c, y − y_c, z − z_c)``.

The hull models put the centre of gravity on the centre line between the tracks, so a payload
off the centre line (``y_p ≠ 0``) is refused rather than modelled wrongly. The payload is
sprung (it rides on the hull); road wheels, springs, dampers and the track are unchanged.

Design files (``[[load_cases]]``, parsed by :func:`parse_load_cases`)::

    [[load_cases]]
    name = "troops"                     # identifier, used in tables
    description = "11 troops with kit"  # optional
    mass = 1210.0                       # kg, the payload
    position = [-0.9, 0.0, 0.3]         # m, payload CG from the empty hull's CG (x, y, z)
    # or: cg_shift = [-0.12, 0.0, 0.04] # m, where the loaded CG moves (x, y, z) instead
    pitch_inertia = 364.0               # kg·m², payload's own J_y about its CG (default 0)
    roll_inertia = 774.0                # kg·m², payload's own J_x about its CG (default 0)
    [[load_cases.crew]]                 # optional seats to assess, in the empty hull's frame
    name = "troop_rear"
    x = -1.9
    y = 0.8
    z = 0.3

``cg_shift = s`` is the same payload as ``position = s·(m + m_p)/m_p`` (exact). A crew point of
the load case with the name of one of the vehicle's replaces it.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass

import numpy as np

from tracksusp.errors import DesignError, check_nonnegative
from tracksusp.vehicle import CrewPoint, Vehicle

__all__ = ["LoadCase", "NOMINAL", "apply_load_case", "loaded_cg", "parse_crew", "parse_load_cases"]


@dataclass(frozen=True)
class LoadCase:
    """A payload on the hull (see the module docstring).

    Parameters
    ----------
    name : str
        Identifier used in tables.
    mass : float
        Payload mass m_p (kg, ≥ 0).
    position : tuple of float
        Payload centre of gravity (x, y, z) from the empty hull's centre of gravity (m).
    pitch_inertia, roll_inertia : float
        The payload's own moments of inertia about its centre of gravity (kg·m², ≥ 0).
    crew : tuple of CrewPoint
        Crew points added with the payload, in the empty hull's frame.
    description : str
    """

    name: str
    mass: float = 0.0
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    pitch_inertia: float = 0.0
    roll_inertia: float = 0.0
    crew: tuple[CrewPoint, ...] = ()
    description: str = ""

    def __post_init__(self):
        check_nonnegative("load_case.mass", self.mass, "kg")
        check_nonnegative("load_case.pitch_inertia", self.pitch_inertia, "kg·m²")
        check_nonnegative("load_case.roll_inertia", self.roll_inertia, "kg·m²")
        pos = tuple(float(p) for p in self.position)
        if len(pos) != 3 or not all(math.isfinite(p) for p in pos):
            raise DesignError("load_case.position", self.position, "three finite numbers (m)")
        object.__setattr__(self, "position", pos)

    @classmethod
    def from_cg_shift(cls, name: str, mass: float, shift, vehicle_mass: float, **kw) -> LoadCase:
        """The payload of ``mass`` (kg) that moves the centre of gravity of a hull of
        ``vehicle_mass`` (kg) by ``shift`` (x, y, z in m): ``position = shift·(m + m_p)/m_p``."""
        if not mass > 0:
            raise DesignError("load_case.mass", mass, "a mass > 0 (kg) to move the CG")
        s = np.asarray(shift, dtype=float)
        pos = s * (vehicle_mass + mass) / mass
        return cls(name, mass, tuple(float(p) for p in pos), **kw)


#: The unloaded vehicle.
NOMINAL = LoadCase("nominal", description="the design as given (no payload)")


def loaded_cg(vehicle: Vehicle, case: LoadCase) -> np.ndarray:
    """Centre of gravity of the loaded hull from the empty hull's (x, y, z in m), shape (3,)."""
    total = vehicle.sprung_mass + case.mass
    return case.mass * np.asarray(case.position, dtype=float) / total


def apply_load_case(vehicle: Vehicle, case: LoadCase) -> Vehicle:
    """The vehicle carrying the payload of ``case`` (see the module docstring).

    Parameters
    ----------
    vehicle : Vehicle
        The empty vehicle.
    case : LoadCase

    Returns
    -------
    Vehicle
        Mass, inertias about the new centre of gravity, station and crew positions measured
        from it; ``vehicle`` itself for an empty case (no mass, no inertia, no crew).

    Raises
    ------
    DesignError
        A payload off the centre line (``y ≠ 0``).
    """
    if not isinstance(case, LoadCase):
        raise DesignError("load_case", case, "a tracksusp LoadCase")
    if case.mass == 0.0 and case.pitch_inertia == 0.0 and case.roll_inertia == 0.0:
        if not case.crew:
            return vehicle
    xp, yp, zp = case.position
    if yp != 0.0 and case.mass > 0.0:
        raise DesignError(
            f"load_cases.{case.name}.position[2]",
            yp,
            "0 m: the hull models keep the centre of gravity on the centre line between the "
            "tracks (a payload off it would need a lateral CG)",
        )
    m, mp = vehicle.sprung_mass, case.mass
    xc, yc, zc = (float(c) for c in loaded_cg(vehicle, case))
    jy = vehicle.pitch_inertia + m * (xc**2 + zc**2)
    jy += case.pitch_inertia + mp * ((xp - xc) ** 2 + (zp - zc) ** 2)
    jx = vehicle.roll_inertia + m * (yc**2 + zc**2)
    jx += case.roll_inertia + mp * ((yp - yc) ** 2 + (zp - zc) ** 2)
    stations = tuple(dataclasses.replace(s, x=s.x - xc) for s in vehicle.stations)
    added = {c.name: c for c in case.crew}
    crew = [added.pop(c.name, c) for c in vehicle.crew] + list(added.values())
    crew = tuple(dataclasses.replace(c, x=c.x - xc, y=c.y - yc, z=c.z - zc) for c in crew)
    return dataclasses.replace(
        vehicle,
        sprung_mass=m + mp,
        pitch_inertia=jy,
        roll_inertia=jx,
        stations=stations,
        crew=crew,
    )


# ---------------------------------------------------------------------------------------------
# [[load_cases]] in design files
# ---------------------------------------------------------------------------------------------
_KEYS = {"name", "description", "mass", "position", "cg_shift", "pitch_inertia", "roll_inertia",
         "crew"}  # fmt: skip


def _num(table: dict, key: str, path: str, unit: str, default=None) -> float:
    if key not in table:
        if default is None:
            raise DesignError(f"{path}.{key}", None, f"a number ({unit}) (missing key)")
        return default
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise DesignError(f"{path}.{key}", v, f"a finite number ({unit})")
    return float(v)


def _vector(table: dict, key: str, path: str) -> tuple[float, float, float]:
    v = table[key]
    if (
        not isinstance(v, list)
        or len(v) != 3
        or not all(
            not isinstance(e, bool) and isinstance(e, int | float) and math.isfinite(e) for e in v
        )
    ):
        raise DesignError(f"{path}.{key}", v, "three finite numbers [x, y, z] (m)")
    return (float(v[0]), float(v[1]), float(v[2]))


def parse_crew(raw, path: str) -> tuple[CrewPoint, ...]:
    """Crew points from an array of ``{name, x, y = 0, z = 0}`` tables (m, from the CG).

    The one parser of ``[[vehicle.crew]]`` and ``[[load_cases.crew]]``: names are unique
    identifiers, every key is known, coordinates are finite numbers.

    Parameters
    ----------
    raw : list of dict
        The TOML array of tables.
    path : str
        Its key path in errors (``"vehicle.crew"``, ``"load_cases[1].crew"``).
    """
    if not isinstance(raw, list) or not all(isinstance(c, dict) for c in raw):
        table = re.sub(r"\[\d+\]", "", path)  # load_cases[1].crew -> load_cases.crew
        raise DesignError(path, raw, f"an array of tables ([[{table}]])")
    out, names = [], set()
    for i, c in enumerate(raw, start=1):
        p = f"{path}[{i}]"
        for k in c:
            if k not in ("name", "x", "y", "z"):
                raise DesignError(f"{p}.{k}", c[k], "no such key; allowed: name, x, y, z")
        name = c.get("name")
        if not isinstance(name, str) or not name.isidentifier():
            raise DesignError(f"{p}.name", name, "an identifier such as 'driver'")
        if name in names:
            raise DesignError(f"{p}.name", name, "a name not used by another crew point")
        names.add(name)
        out.append(
            CrewPoint(name, _num(c, "x", p, "m"), _num(c, "y", p, "m", 0.0), _num(c, "z", p, "m", 0.0))
        )  # fmt: skip
    return tuple(out)


def parse_load_cases(value, keypath: str, base_dir, vehicle: Vehicle) -> tuple[LoadCase, ...]:
    """Parse ``[[load_cases]]`` (see the module docstring) into load cases, in file order.

    Parameters
    ----------
    value : list of dict
        The TOML array of tables.
    keypath : str
        ``"load_cases"`` (for error messages: ``load_cases[2].mass``, 1-based).
    base_dir : path
        Unused (the section-parser signature of :mod:`tracksusp.design`).
    vehicle : Vehicle
        The empty vehicle (its mass converts a ``cg_shift``).

    Raises
    ------
    DesignError
        Naming the key path, the value and what was expected.
    """
    if not isinstance(value, list) or not all(isinstance(t, dict) for t in value):
        raise DesignError(keypath, value, "an array of tables ([[load_cases]])")
    out, names = [], {"nominal"}
    for i, t in enumerate(value, start=1):
        path = f"{keypath}[{i}]"
        for k in t:
            if k not in _KEYS:
                raise DesignError(
                    f"{path}.{k}", t[k], "no such key; allowed: " + ", ".join(sorted(_KEYS))
                )
        name = t.get("name")
        if not isinstance(name, str) or not name.replace("_", "").replace("-", "").isalnum():
            raise DesignError(f"{path}.name", name, "a name of letters, digits, '_' and '-'")
        if name in names:
            raise DesignError(
                f"{path}.name", name, "a name not used by another load case (nor 'nominal')"
            )
        names.add(name)
        desc = t.get("description", "")
        if not isinstance(desc, str):
            raise DesignError(f"{path}.description", desc, "a string")
        mass = _num(t, "mass", path, "kg")
        if mass < 0:
            raise DesignError(f"{path}.mass", mass, "a payload mass >= 0 (kg)")
        if "position" in t and "cg_shift" in t:
            raise DesignError(f"{path}.cg_shift", t["cg_shift"], "either position or cg_shift")
        kw = {
            "crew": parse_crew(t["crew"], f"{path}.crew") if "crew" in t else (),
            "description": desc,
        }
        for k in ("pitch_inertia", "roll_inertia"):
            kw[k] = _num(t, k, path, "kg·m²", 0.0)
            if kw[k] < 0:
                raise DesignError(f"{path}.{k}", kw[k], "an inertia >= 0 (kg·m²)")
        if "cg_shift" in t:
            shift = _vector(t, "cg_shift", path)
            if mass == 0.0:
                raise DesignError(f"{path}.mass", mass, "a mass > 0 (kg) to move the CG")
            case = LoadCase.from_cg_shift(name, mass, shift, vehicle.sprung_mass, **kw)
        else:
            pos = _vector(t, "position", path) if "position" in t else (0.0, 0.0, 0.0)
            case = LoadCase(name, mass, pos, **kw)
        if case.position[1] != 0.0 and case.mass > 0.0:
            key = "cg_shift" if "cg_shift" in t else "position"
            raise DesignError(
                f"{path}.{key}[2]",
                t[key][1],
                "0 m (y): the hull models keep the centre of gravity on the centre line",
            )
        out.append(case)
    return tuple(out)
