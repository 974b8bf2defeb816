"""Design files: TOML in, a validated :class:`~tracksusp.vehicle.Vehicle` out.

The format is documented in ``docs/design-files.md`` with the bundled M113 file as the example.
Every error raises :class:`~tracksusp.errors.DesignError` naming the key path
(``vehicle.stations[3].stiffness``; station numbers are 1-based like the paper's), the value and
what was expected; unreadable TOML is reported with its line and column.

Sections other than ``[design]``, ``[vehicle]`` and ``[assumptions]`` are parsed by the module
that owns them (``[roads.NAME]`` by :mod:`tracksusp.road`, ``[active]`` and ``[controllers]`` by
:mod:`tracksusp.active`) and stored, validated, in ``Vehicle.extras``.
"""

from __future__ import annotations

import importlib
import importlib.resources
import math
import re
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

from tracksusp.errors import DesignError
from tracksusp.running_gear import ArmMasses, arm_vehicle
from tracksusp.torsion_arm import Shock, TorsionArm
from tracksusp.track import Track, track_run
from tracksusp.vehicle import CrewPoint, Damper, Station, Vehicle

__all__ = ["load_design", "loads_design", "m113", "bundled_designs", "design_path"]

_TOP_KEYS = {
    "design",
    "vehicle",
    "assumptions",
    "sources",
    "roads",
    "active",
    "controllers",
    "study",
}
_VEHICLE_KEYS = {
    "sprung_mass",
    "pitch_inertia",
    "roll_inertia",
    "track_width",
    "station_defaults",
    "stations",
    "dampers",
    "spring",
    "crew",
    "wheel_radius",
    "arm",
    "track",
}
_STATION_KEYS = {
    "x",
    "stiffness",
    "unsprung_mass",
    "contact_stiffness",
    "contact_damping",
    "jounce_travel",
    "rebound_travel",
}
_DAMPER_KEYS = {"stations", "compression", "rebound", "velocity", "force"}

#: Section name -> (module, function) parsing it: ``f(table, keypath, base_dir) -> object``.
_SECTION_PARSERS: dict[str, tuple[str, str]] = {
    "roads": ("tracksusp.road", "parse_roads_section"),
    "active": ("tracksusp.active.spec", "parse_active_section"),
    "controllers": ("tracksusp.active.spec", "parse_controllers_section"),
    "study": ("tracksusp.study", "parse_study_section"),
}


# ---------------------------------------------------------------------------------------------
# small typed getters, each naming the key path on failure
# ---------------------------------------------------------------------------------------------
def _number(
    table: dict,
    key: str,
    path: str,
    *,
    minimum: float | None = None,
    strict: bool = True,
    default: Any = ...,
    unit: str = "",
) -> float:
    if key not in table:
        if default is ...:
            raise DesignError(f"{path}.{key}", None, f"a number{_u(unit)} (missing key)")
        return default
    value = table[key]
    expected = "a finite number"
    if minimum is not None:
        expected += f" {'>' if strict else '>='} {minimum:g}"
    expected += _u(unit)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DesignError(f"{path}.{key}", value, expected)
    value = float(value)
    if not math.isfinite(value):
        raise DesignError(f"{path}.{key}", value, expected)
    if minimum is not None and (value <= minimum if strict else value < minimum):
        raise DesignError(f"{path}.{key}", value, expected)
    return value


def _number_list(table: dict, key: str, path: str, *, unit: str = "") -> tuple[float, ...]:
    value = table[key]
    if not isinstance(value, list) or len(value) < 2:
        raise DesignError(f"{path}.{key}", value, f"a list of at least two numbers{_u(unit)}")
    out = []
    for i, v in enumerate(value):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise DesignError(f"{path}.{key}[{i}]", v, f"a finite number{_u(unit)}")
        out.append(float(v))
    return tuple(out)


def _table(parent: dict, key: str, path: str, *, required: bool = True) -> dict | None:
    if key not in parent:
        if required:
            raise DesignError(f"{path}.{key}" if path else key, None, "a table (missing)")
        return None
    value = parent[key]
    if not isinstance(value, dict):
        raise DesignError(f"{path}.{key}" if path else key, value, "a table")
    return value


def _no_unknown(table: dict, allowed: set[str], path: str) -> None:
    for key in table:
        if key not in allowed:
            where = f"{path}.{key}" if path else key
            raise DesignError(
                where, table[key], "no such key; allowed: " + ", ".join(sorted(allowed))
            )


def _u(unit: str) -> str:
    return f" ({unit})" if unit else ""


def _monotone_increasing(values: tuple[float, ...], path: str, strict: bool = True) -> None:
    for i in range(1, len(values)):
        if values[i] < values[i - 1] or (strict and values[i] == values[i - 1]):
            raise DesignError(
                f"{path}[{i + 1}]", values[i], f"{'strictly ' if strict else ''}increasing values"
            )


# ---------------------------------------------------------------------------------------------
# the vehicle section
# ---------------------------------------------------------------------------------------------
def _parse_vehicle(doc: dict, name: str) -> Vehicle:
    veh = _table(doc, "vehicle", "")
    _no_unknown(veh, _VEHICLE_KEYS, "vehicle")
    mass = _number(veh, "sprung_mass", "vehicle", minimum=0.0, unit="kg")
    jy = _number(veh, "pitch_inertia", "vehicle", minimum=0.0, unit="kg·m²")
    jx = _number(veh, "roll_inertia", "vehicle", minimum=0.0, unit="kg·m²")
    width = _number(veh, "track_width", "vehicle", minimum=0.0, unit="m")

    defaults = _table(veh, "station_defaults", "vehicle", required=False) or {}
    _no_unknown(defaults, _STATION_KEYS - {"x"}, "vehicle.station_defaults")

    raw_stations = veh.get("stations")
    if not isinstance(raw_stations, list) or not all(isinstance(s, dict) for s in raw_stations):
        raise DesignError(
            "vehicle.stations",
            raw_stations,
            "an array of tables ([[vehicle.stations]]), front to rear",
        )
    if len(raw_stations) < 2:
        raise DesignError("vehicle.stations", len(raw_stations), "at least two stations")

    arm_table = _table(veh, "arm", "vehicle", required=False)
    spring = _table(veh, "spring", "vehicle", required=False)
    if arm_table is not None and spring is not None:
        raise DesignError(
            "vehicle.spring", "...", "no [vehicle.spring] with [vehicle.arm] (derived from the arm)"
        )
    spring_defl = spring_force = None
    if spring is not None:
        _no_unknown(spring, {"deflection", "force"}, "vehicle.spring")
        for key in ("deflection", "force"):
            if key not in spring:
                raise DesignError(f"vehicle.spring.{key}", None, "a list of numbers (missing key)")
        spring_defl = _number_list(spring, "deflection", "vehicle.spring", unit="m")
        spring_force = _number_list(spring, "force", "vehicle.spring", unit="N")
        if len(spring_defl) != len(spring_force):
            raise DesignError(
                "vehicle.spring.force",
                len(spring_force),
                f"{len(spring_defl)} values, one per deflection",
            )
        _monotone_increasing(spring_defl, "vehicle.spring.deflection")
        _monotone_increasing(spring_force, "vehicle.spring.force")

    stations = []
    seen_x: dict[float, int] = {}
    for i, raw in enumerate(raw_stations, start=1):
        path = f"vehicle.stations[{i}]"
        _no_unknown(raw, _STATION_KEYS, path)
        merged = {**defaults, **raw}
        x = _number(merged, "x", path, unit="m")
        if x in seen_x:
            raise DesignError(f"{path}.x", x, f"a position distinct from station {seen_x[x]}")
        seen_x[x] = i

        def src(key, path=path, raw=raw):
            return path if key in raw else "vehicle.station_defaults"

        if arm_table is not None:
            if "stiffness" in merged:
                raise DesignError(
                    f"{src('stiffness')}.stiffness",
                    merged["stiffness"],
                    "no stiffness: with [vehicle.arm] the wheel rate is derived from the arm",
                )
            stiffness = 1.0  # placeholder, derived from the arm below
        else:
            stiffness = _number(merged, "stiffness", src("stiffness"), minimum=0.0, unit="N/m")
        stations.append(
            Station(
                x=x,
                stiffness=stiffness,
                damper=None,
                unsprung_mass=_number(
                    merged,
                    "unsprung_mass",
                    src("unsprung_mass"),
                    minimum=0.0,
                    strict=False,
                    default=0.0,
                    unit="kg",
                ),
                contact_stiffness=_number(
                    merged,
                    "contact_stiffness",
                    src("contact_stiffness"),
                    minimum=0.0,
                    strict=False,
                    default=0.0,
                    unit="N/m",
                ),
                contact_damping=_number(
                    merged,
                    "contact_damping",
                    src("contact_damping"),
                    minimum=0.0,
                    strict=False,
                    default=0.0,
                    unit="N·s/m",
                ),
                jounce_travel=_number(
                    merged,
                    "jounce_travel",
                    src("jounce_travel"),
                    minimum=0.0,
                    default=math.inf,
                    unit="m",
                ),
                rebound_travel=_number(
                    merged,
                    "rebound_travel",
                    src("rebound_travel"),
                    minimum=0.0,
                    default=math.inf,
                    unit="m",
                ),
                spring_deflection=spring_defl,
                spring_force=spring_force,
            )
        )
    order = [s.x for s in stations]
    if order != sorted(order, reverse=True):
        raise DesignError(
            "vehicle.stations", order, "stations listed front to rear (x decreasing from station 1)"
        )

    dampers = _table(veh, "dampers", "vehicle", required=False)
    if dampers is not None:
        if arm_table is not None:
            raise DesignError(
                "vehicle.dampers", "...", "no [vehicle.dampers] with [vehicle.arm] (use arm.shock)"
            )
        stations = _apply_dampers(dampers, stations)
    wheel_radius = _number(
        veh, "wheel_radius", "vehicle", minimum=0.0, strict=False, default=0.0, unit="m"
    )
    track_table = _table(veh, "track", "vehicle", required=False)
    track = (
        None if track_table is None else _parse_track(track_table, "vehicle.track", wheel_radius)
    )

    crew = []
    raw_crew = veh.get("crew", [])
    if not isinstance(raw_crew, list) or not all(isinstance(c, dict) for c in raw_crew):
        raise DesignError("vehicle.crew", raw_crew, "an array of tables ([[vehicle.crew]])")
    names = set()
    for i, raw in enumerate(raw_crew, start=1):
        path = f"vehicle.crew[{i}]"
        _no_unknown(raw, {"name", "x", "y", "z"}, path)
        cname = raw.get("name")
        if not isinstance(cname, str) or not cname.isidentifier():
            raise DesignError(f"{path}.name", cname, "an identifier such as 'driver'")
        if cname in names:
            raise DesignError(f"{path}.name", cname, "a name not used by another crew point")
        names.add(cname)
        crew.append(
            CrewPoint(
                cname,
                _number(raw, "x", path, unit="m"),
                _number(raw, "y", path, default=0.0, unit="m"),
                _number(raw, "z", path, default=0.0, unit="m"),
            )
        )
    vehicle = Vehicle(
        name=name,
        sprung_mass=mass,
        pitch_inertia=jy,
        roll_inertia=jx,
        track_width=width,
        stations=tuple(stations),
        crew=tuple(crew),
        wheel_radius=wheel_radius,
        track=track,
    )
    if arm_table is not None:
        arm, shock_stations, masses = _parse_arm(arm_table, "vehicle.arm", len(stations))
        vehicle, derived = arm_vehicle(vehicle, arm, shock_stations, masses)
        vehicle = Vehicle(**{**vehicle.__dict__, "extras": {"running_gear": derived}})
    return vehicle


_TRACK_KEYS = {
    "tension",
    "shoe_pitch",
    "front_pulley",
    "front_pulley_radius",
    "rear_pulley",
    "rear_pulley_radius",
}


def _parse_track(table: dict, path: str, wheel_radius: float) -> Track:
    """``[vehicle.track]``: belt tension, shoe pitch and the pulleys the end runs go to.

    ``front_pulley``/``rear_pulley`` are the centres (x, z) of the sprocket or idler relative
    to the first/last road-wheel centre (m); the run angles and lengths follow from the
    tangent to both circles (:func:`tracksusp.track.track_run`).
    """
    _no_unknown(table, _TRACK_KEYS, path)
    if wheel_radius <= 0:
        raise DesignError(
            "vehicle.wheel_radius", wheel_radius, "a road-wheel radius > 0 (m) with a track"
        )
    tension = _number(table, "tension", path, minimum=0.0, strict=False, unit="N")
    runs = []
    for end in ("front", "rear"):
        centre = _point(table, f"{end}_pulley", path)
        radius = _number(table, f"{end}_pulley_radius", path, minimum=0.0, unit="m")
        dx = abs(centre[0])
        runs.append(track_run((0.0, 0.0), wheel_radius, (dx, centre[1]), radius))
    return Track(
        tension,
        runs[0][0],
        runs[1][0],
        runs[0][1],
        runs[1][1],
        _number(table, "shoe_pitch", path, minimum=0.0, strict=False, default=0.0, unit="m"),
    )


_ARM_KEYS = {
    "pivot",
    "torsion_rate",
    "preload",
    "torsion_damping",
    "stop_angles_deg",
    "stop_rate",
    "wheel_mass",
    "arm_mass",
    "arm_inertia",
    "arm_com",
    "shock",
}
_SHOCK_KEYS = {"stations", "arm_point", "hull_point", "extension", "compression", "clip_velocity"}


def _point(table: dict, key: str, path: str, required: bool = True) -> tuple[float, float] | None:
    if key not in table:
        if required:
            raise DesignError(f"{path}.{key}", None, "a point [x, z] in m (missing key)")
        return None
    value = table[key]
    if not isinstance(value, list) or len(value) != 2:
        raise DesignError(f"{path}.{key}", value, "a point [x, z] in m")
    return _number_list(table, key, path, unit="m")  # type: ignore[return-value]


def _parse_arm(table: dict, path: str, n_stations: int):
    """``[vehicle.arm]``: the torsion arm of every station and its shock (see design-files.md)."""
    _no_unknown(table, _ARM_KEYS, path)
    pivot = _point(table, "pivot", path)
    stops = None
    if "stop_angles_deg" in table:
        lo, hi = _number_list(table, "stop_angles_deg", path, unit="deg")[:2]
        stops = (math.radians(lo), math.radians(hi))
    shock = None
    shock_stations: tuple[int, ...] = ()
    sh = _table(table, "shock", path, required=False)
    if sh is not None:
        sp = f"{path}.shock"
        _no_unknown(sh, _SHOCK_KEYS, sp)
        where = sh.get("stations")
        if (
            not isinstance(where, list)
            or not where
            or not all(
                isinstance(i, int) and not isinstance(i, bool) and 1 <= i <= n_stations
                for i in where
            )
        ):
            raise DesignError(f"{sp}.stations", where, f"station numbers from 1 to {n_stations}")
        shock_stations = tuple(where)
        shock = Shock(
            _point(sh, "arm_point", sp) if "hull_point" in sh else (0.0, 0.0),
            _point(sh, "hull_point", sp, required=False),
            _number(sh, "extension", sp, minimum=0.0, strict=False, unit="N·s/m"),
            _number(sh, "compression", sp, minimum=0.0, strict=False, unit="N·s/m"),
            _number(sh, "clip_velocity", sp, minimum=0.0, default=math.inf, unit="m/s"),
        )
    arm = TorsionArm(
        pivot,
        _number(table, "torsion_rate", path, minimum=0.0, unit="N·m/rad"),
        _number(table, "preload", path, default=0.0, unit="N·m"),
        _number(table, "torsion_damping", path, minimum=0.0, strict=False, default=0.0,
                unit="N·m·s/rad"),
        shock,
        stops,
        _number(table, "stop_rate", path, minimum=0.0, strict=False, default=0.0, unit="N·m/rad"),
    )  # fmt: skip
    masses = None
    if "wheel_mass" in table:
        masses = ArmMasses(
            _number(table, "wheel_mass", path, minimum=0.0, unit="kg"),
            _number(table, "arm_mass", path, minimum=0.0, strict=False, default=0.0, unit="kg"),
            _number(table, "arm_inertia", path, minimum=0.0, strict=False, default=0.0,
                    unit="kg·m²"),
            _point(table, "arm_com", path, required=False) or pivot,
        )  # fmt: skip
    return arm, shock_stations, masses


def _apply_dampers(dampers: dict, stations: list[Station]) -> list[Station]:
    path = "vehicle.dampers"
    _no_unknown(dampers, _DAMPER_KEYS, path)
    where = dampers.get("stations")
    if not isinstance(where, list) or not where:
        raise DesignError(
            f"{path}.stations", where, "a non-empty list of station numbers (1-based)"
        )
    for j, idx in enumerate(where):
        if isinstance(idx, bool) or not isinstance(idx, int) or not 1 <= idx <= len(stations):
            raise DesignError(
                f"{path}.stations[{j}]",
                idx,
                f"an existing station number from 1 to {len(stations)}",
            )
    if len(set(where)) != len(where):
        raise DesignError(f"{path}.stations", where, "each station listed once")
    compression = _number(dampers, "compression", path, minimum=0.0, strict=False, unit="N·s/m")
    rebound = _number(dampers, "rebound", path, minimum=0.0, strict=False, unit="N·s/m")
    vel = force = None
    if ("velocity" in dampers) != ("force" in dampers):
        missing = "force" if "velocity" in dampers else "velocity"
        raise DesignError(
            f"{path}.{missing}", None, "a list of numbers (velocity and force go together)"
        )
    if "velocity" in dampers:
        vel = _number_list(dampers, "velocity", path, unit="m/s")
        force = _number_list(dampers, "force", path, unit="N")
        if len(vel) != len(force):
            raise DesignError(f"{path}.force", len(force), f"{len(vel)} values, one per velocity")
        _monotone_increasing(vel, f"{path}.velocity")
        _monotone_increasing(force, f"{path}.force", strict=False)
    damper = Damper(compression, rebound, vel, force)
    return [
        Station(**{**s.__dict__, "damper": damper}) if i in where else s
        for i, s in enumerate(stations, start=1)
    ]


# ---------------------------------------------------------------------------------------------
# public entry points
# ---------------------------------------------------------------------------------------------
def loads_design(text: str, source: str = "<string>", base_dir: Path | None = None) -> Vehicle:
    """Parse a design from TOML text.

    Parameters
    ----------
    text : str
        The TOML document.
    source : str
        Name used in error messages (usually the file path).
    base_dir : pathlib.Path, optional
        Folder that relative paths in the design (measured road profiles) are relative to.

    Returns
    -------
    Vehicle
        The validated vehicle; other sections in ``vehicle.extras``.
    """
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        found = re.search(r"line (\d+)", str(exc))
        lineno = int(found.group(1)) if found else None
        lines = text.splitlines()
        bad = lines[lineno - 1].strip() if lineno and 0 < lineno <= len(lines) else ""
        raise DesignError(
            f"line {lineno}" if lineno else "toml", bad, f"valid TOML ({exc})", source=source
        ) from None
    try:
        return _from_document(doc, base_dir or Path.cwd())
    except DesignError as exc:
        if exc.source is None:
            raise DesignError(exc.field, exc.value, exc.expected, source=source) from None
        raise


#: A design name: safe as a folder name and as a python-control system name.
_DESIGN_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]{0,63}")


def _from_document(doc: dict, base_dir: Path) -> Vehicle:
    _no_unknown(doc, _TOP_KEYS, "")
    meta = _table(doc, "design", "", required=False) or {}
    _no_unknown(meta, {"name", "description"}, "design")
    name = meta.get("name", "unnamed")
    if not isinstance(name, str) or not _DESIGN_NAME.fullmatch(name):
        raise DesignError(
            "design.name",
            name,
            "1-64 letters, digits, '_' or '-', starting with a letter or digit "
            "(it names the report folder and the python-control systems)",
        )
    description = meta.get("description", "")
    if not isinstance(description, str):
        raise DesignError("design.description", description, "a string")
    vehicle = _parse_vehicle(doc, name)

    extras: dict[str, Any] = {"description": description, **vehicle.extras}
    assumptions = doc.get("assumptions", {})
    if not isinstance(assumptions, dict) or not all(
        isinstance(v, str) for v in assumptions.values()
    ):
        raise DesignError(
            "assumptions", assumptions, "a table of strings (value = why it is assumed)"
        )
    extras["assumptions"] = dict(assumptions)
    sources = doc.get("sources", {})
    if not isinstance(sources, dict) or not all(isinstance(v, str) for v in sources.values()):
        raise DesignError(
            "sources", sources, "a table of strings (value = where the number comes from)"
        )
    extras["sources"] = dict(sources)
    for section, (module, func) in _SECTION_PARSERS.items():
        if section in doc:
            parser = _section_parser(section, module, func)
            extras[section] = parser(doc[section], section, base_dir, vehicle)
    return Vehicle(**{**vehicle.__dict__, "extras": extras})


def _section_parser(section: str, module: str, func: str) -> Callable:
    try:
        return getattr(importlib.import_module(module), func)
    except (ImportError, AttributeError):
        raise DesignError(section, "...", "a section this version of tracksusp supports") from None


def load_design(path: str | Path) -> Vehicle:
    """Read and validate a design file.

    Parameters
    ----------
    path : str or pathlib.Path
        A TOML design file, or the name of a bundled design (``"m113"``, ``"m113_soft"``...).

    Returns
    -------
    Vehicle

    Raises
    ------
    DesignError
        If the file is missing or unreadable, or any field is wrong.
    """
    p = Path(path)
    if not p.exists() and p.suffix == "" and str(path) in bundled_designs():
        p = design_path(str(path))
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise DesignError("design file", str(path), f"a readable file ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise DesignError("design file", str(path), "a UTF-8 text file") from None
    return loads_design(text, source=str(path), base_dir=p.parent)


def bundled_designs() -> tuple[str, ...]:
    """Names of the design files shipped with the package (``m113``, variants...)."""
    folder = importlib.resources.files("tracksusp") / "designs"
    return tuple(sorted(f.name[:-5] for f in folder.iterdir() if f.name.endswith(".toml")))


def design_path(name: str) -> Path:
    """Filesystem path of the bundled design ``name`` (without ``.toml``)."""
    if name not in bundled_designs():
        raise DesignError("design", name, "one of " + ", ".join(bundled_designs()))
    return Path(str(importlib.resources.files("tracksusp") / "designs" / f"{name}.toml"))


def m113() -> Vehicle:
    """The bundled M113 of the seed paper (``designs/m113.toml``)."""
    return load_design(design_path("m113"))
