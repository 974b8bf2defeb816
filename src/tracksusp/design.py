"""Design files: TOML in, a validated :class:`Design` out (and back to TOML).

The format is documented in ``docs/design-files.md`` with the bundled M113 file as the example.
Every error raises :class:`~tracksusp.errors.DesignError` naming the key path
(``vehicle.stations[3].stiffness``; station numbers are 1-based like the paper's), the value and
what was expected; unreadable TOML is reported with its line and column.

Sections other than ``[design]``, ``[vehicle]``, ``[assumptions]`` and ``[sources]`` are parsed by
the module that owns them (``[roads.NAME]`` by :mod:`tracksusp.road`, ``[active]`` and
``[controllers]`` by :mod:`tracksusp.active.spec`, ``[study]`` by :mod:`tracksusp.study.settings`)
and stored, validated, in the :class:`Design`: a design is more than its vehicle.

Layering: this module sits above the vehicle, the roads, the controller specs and the study
settings (it imports their parsers) and below the studies, the report and the CLI, which take a
:class:`Design` (or a bare :class:`~tracksusp.vehicle.Vehicle`, with default roads and
controllers).
"""

from __future__ import annotations

import dataclasses
import importlib.resources
import math
import os
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tracksusp.active.spec import (
    ControllerSpec,
    parse_active_section,
    parse_controllers_section,
    parse_semi_active_section,
)
from tracksusp.controller import ActuatorSpec
from tracksusp.errors import DesignError, check_memory
from tracksusp.linear.model import linear_model
from tracksusp.linear.modes import modes
from tracksusp.loadcase import LoadCase, apply_load_case, parse_crew, parse_load_cases
from tracksusp.road import RoadCase, parse_roads_section
from tracksusp.running_gear import ArmMasses, arm_vehicle
from tracksusp.study.settings import parse_study_section
from tracksusp.torsion_arm import Shock, TorsionArm
from tracksusp.track import Track, track_run
from tracksusp.vehicle import Damper, Station, Vehicle

__all__ = [
    "Design",
    "load_design",
    "loads_design",
    "save_design",
    "dumps_toml",
    "m113",
    "m113_design",
    "as_design",
    "bundled_designs",
    "design_path",
]

_TOP_KEYS = {
    "design",
    "vehicle",
    "assumptions",
    "sources",
    "roads",
    "active",
    "controllers",
    "study",
    "load_cases",
    "semi_active",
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

#: Section name -> the parser its owner provides: ``f(table, keypath, base_dir, vehicle)``.
_SECTION_PARSERS = {
    "roads": parse_roads_section,
    "active": parse_active_section,
    "controllers": parse_controllers_section,
    "study": parse_study_section,
    "load_cases": parse_load_cases,
    "semi_active": parse_semi_active_section,
}


@dataclass(frozen=True)
class Design:
    """A design file, validated: the vehicle and what the studies of it need.

    Attributes
    ----------
    vehicle : Vehicle
        The vehicle (``[design].name`` is its ``name``).
    description : str
        ``[design].description``.
    roads : dict of str to RoadCase
        ``[roads.NAME]`` (:func:`tracksusp.road.parse_roads_section`); empty when absent.
    actuators : ActuatorSpec or None
        ``[active]``; None when absent (the studies then use
        :func:`tracksusp.active.spec.default_actuator`).
    controllers : dict of str to ControllerSpec
        ``[controllers.NAME]``; empty when absent (the defaults of
        :func:`tracksusp.active.spec.default_controller_specs` are used).
    study : dict
        ``[study]`` settings (:func:`tracksusp.study.settings.parse_study_section`).
    sources, assumptions : dict of str to str
        Where each number comes from; what is assumed and why.
    load_cases : tuple of LoadCase
        ``[[load_cases]]`` (:func:`tracksusp.loadcase.parse_load_cases`), in file order; empty
        when absent. The nominal (empty) case is not listed.
    semi_active : SemiActiveSpec or None
        ``[semi_active]`` (:func:`tracksusp.active.spec.parse_semi_active_section`); None when
        absent (:func:`tracksusp.active.spec.default_semi_active` is then used).
    running_gear : tuple or None
        What :func:`tracksusp.running_gear.arm_vehicle` derived from ``[vehicle.arm]``
        (one :class:`~tracksusp.running_gear.DerivedStation` per station), else None.
    source : str
        The file it was read from (``"<string>"`` for text, ``""`` for a design made in code).
    document : dict
        The TOML document as read (what :meth:`to_toml` writes); not part of equality.
    folder : str
        The folder relative paths in the document (measured roads) are resolved against.
    """

    vehicle: Vehicle
    description: str = ""
    roads: dict[str, RoadCase] = field(default_factory=dict)
    actuators: ActuatorSpec | None = None
    controllers: dict[str, ControllerSpec] = field(default_factory=dict)
    study: dict[str, Any] = field(default_factory=dict)
    sources: dict[str, str] = field(default_factory=dict)
    assumptions: dict[str, str] = field(default_factory=dict)
    running_gear: tuple | None = None
    load_cases: tuple[LoadCase, ...] = ()
    semi_active: Any = None
    source: str = field(default="", compare=False)
    document: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)
    folder: str = field(default="", compare=False, repr=False)

    @property
    def name(self) -> str:
        """The design's name (the vehicle's)."""
        return self.vehicle.name

    def replace(self, **changes) -> Design:
        """Return a copy with fields replaced (``dataclasses.replace``)."""
        return dataclasses.replace(self, **changes)

    def to_toml(self) -> str:
        """The design as TOML text that :func:`loads_design` reads back to an equal Design.

        Written from :attr:`document`, the tables the design was read from (a design file is
        the authoritative form: ``[vehicle.arm]`` or ``[vehicle.dampers]`` describe a vehicle more
        compactly than its stations). Standard library only. The text is read back before it
        is returned, so a design changed after reading (``design.replace(vehicle=...)``), which
        its tables no longer describe, is refused rather than written wrong.

        Raises
        ------
        DesignError
            For a design not read from TOML (no document to write), or changed since.
        """
        if not self.document:
            raise DesignError("design.document", None, "a design read from TOML (load_design)")
        text = dumps_toml(self.document)
        if loads_design(text, self.source, Path(self.folder or ".")) != self:
            raise DesignError(
                "design",
                self.name,
                "a design its TOML tables describe (it was changed after reading: "
                "change design.document, or write a new design file)",
            )
        return text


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
def _parse_vehicle(doc: dict, name: str) -> tuple[Vehicle, list | None]:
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

    crew = parse_crew(veh.get("crew", []), "vehicle.crew")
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
    if arm_table is None:
        return vehicle, None
    arm, shock_stations, masses = _parse_arm(arm_table, "vehicle.arm", len(stations))
    return arm_vehicle(vehicle, arm, shock_stations, masses)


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
def loads_design(
    text: str | bytes, source: str = "<string>", base_dir: Path | None = None
) -> Design:
    """Parse a design from TOML text.

    Parameters
    ----------
    text : str or bytes
        The TOML document (bytes must be UTF-8).
    source : str
        Name used in error messages (usually the file path).
    base_dir : pathlib.Path, optional
        Folder that relative paths in the design (measured road profiles) are relative to.

    Returns
    -------
    Design
        The validated design.

    Raises
    ------
    DesignError
        Text that is not a string (or UTF-8 bytes), not TOML, has an integer no float can hold,
        so many stations that the models would not fit in memory
        (:data:`~tracksusp.errors.MEMORY_CAP_BYTES`), or any wrong field.
    """
    if isinstance(text, bytes | bytearray):
        try:
            text = bytes(text).decode("utf-8")
        except UnicodeDecodeError:
            raise DesignError(
                "design text", _head(text), "UTF-8 TOML text", source=source
            ) from None
    if not isinstance(text, str):
        raise DesignError(
            "design text", type(text).__name__, "TOML text (str or UTF-8 bytes)", source=source
        )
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
    except ValueError as exc:  # an integer beyond Python's digit limit (4300 digits)
        raise DesignError(
            "toml", _head(text), f"numbers a float can hold ({exc})", source=source
        ) from None
    _check_document_size(doc, source)
    try:
        with np.errstate(over="ignore", invalid="ignore"):  # overflow is reported just below
            return _from_document(doc, base_dir or Path.cwd(), source)
    except DesignError as exc:
        if exc.source is None:
            raise DesignError(exc.field, exc.value, exc.expected, source=source) from None
        raise
    except (np.linalg.LinAlgError, FloatingPointError, OverflowError) as exc:
        raise DesignError(
            "design",
            source,
            f"values of physical size (the model's matrices overflowed: {exc})",
            source=source,
        ) from None


def _head(text) -> str:
    return repr(text[:40]) + ("..." if len(text) > 40 else "")


def _check_document_size(doc: dict, source: str) -> None:
    """Refuse integers no float holds (a 400-digit number) and a station count whose models
    would not fit in memory, before anything is built from them."""

    def walk(node, path):
        if isinstance(node, dict):
            for k, v in node.items():
                walk(v, f"{path}.{k}" if path else str(k))
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, f"{path}[{i}]")
        elif isinstance(node, int) and not isinstance(node, bool) and abs(node) > _FLOAT_MAX:
            raise DesignError(
                path, node, "a number a float can hold (|x| < 1.8e308)", source=source
            )

    walk(doc, "")
    stations = (
        doc.get("vehicle", {}).get("stations") if isinstance(doc.get("vehicle"), dict) else None
    )
    if isinstance(stations, list):
        n = len(stations)
        states = 6 + 4 * n  # bounce, pitch, roll and their rates; 2 unsprung states per wheel
        check_memory(
            "vehicle.stations",
            f"{n} stations",
            8.0 * states**2,
            f"a model of {states} states: {states}² x 8 bytes per matrix",
        )


_FLOAT_MAX = 1.7976931348623157e308


#: A design name: safe as a folder name and as a python-control system name.
_DESIGN_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]{0,63}")


#: Physical sanity limits of a design (see :func:`check_vehicle_physics`).
MAX_STATIC_PITCH_DEG = 10.0
MAX_STATIC_COMPRESSION = 0.5  # m
MIN_MODE_HZ = 0.1


def check_vehicle_physics(vehicle: Vehicle) -> None:
    """Refuse a vehicle that validates field by field but cannot stand or ride.

    Raises
    ------
    DesignError
        Every station on one side of the centre of gravity (the hull tips over); springs too
        weak for the hull (static pitch beyond :data:`MAX_STATIC_PITCH_DEG` or a spring
        compressed more than :data:`MAX_STATIC_COMPRESSION` at rest, from the linear static
        equilibrium); a mode below :data:`MIN_MODE_HZ` (stations bunched together).
    """
    xs = vehicle.x
    if xs.min() >= 0.0 or xs.max() <= 0.0:
        raise DesignError(
            "vehicle.stations.x",
            [float(x) for x in xs],
            "stations both ahead of and behind the centre of gravity (all on one side: the "
            "hull would tip over)",
        )
    rest = linear_model(vehicle).static_equilibrium()
    pitch = math.degrees(float(rest.q[1]))
    squeeze = float(np.max(rest.compression))
    if abs(pitch) > MAX_STATIC_PITCH_DEG or squeeze > MAX_STATIC_COMPRESSION:
        raise DesignError(
            "vehicle.stations.stiffness",
            [float(c) for c in vehicle.stiffness],
            f"springs that carry the hull: at rest it would pitch {pitch:.1f}° with a spring "
            f"compressed {squeeze:.3g} m (limits {MAX_STATIC_PITCH_DEG:g}°, "
            f"{MAX_STATIC_COMPRESSION:g} m)",
        )
    for mode in modes(vehicle):
        if mode.frequency_hz < MIN_MODE_HZ:
            raise DesignError(
                "vehicle.stations",
                f"a {mode.name} mode at {mode.frequency_hz:.3g} Hz",
                f"every mode above {MIN_MODE_HZ:g} Hz (stations spread along the hull)",
            )


def _check_load_cases(vehicle: Vehicle, cases) -> None:
    """Refuse a load case under which the vehicle cannot stand (:func:`check_vehicle_physics`
    of the loaded vehicle), naming the case."""
    for i, case in enumerate(cases, start=1):
        try:
            check_vehicle_physics(apply_load_case(vehicle, case))
        except DesignError as exc:
            raise DesignError(
                f"load_cases[{i}]", case.name, f"a payload the vehicle carries ({exc})"
            ) from None


def _from_document(doc: dict, base_dir: Path, source: str) -> Design:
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
    vehicle, running_gear = _parse_vehicle(doc, name)
    check_vehicle_physics(vehicle)
    texts = {}
    for key, what in (("assumptions", "why it is assumed"), ("sources", "where it comes from")):
        table = doc.get(key, {})
        if not isinstance(table, dict) or not all(isinstance(v, str) for v in table.values()):
            raise DesignError(key, table, f"a table of strings (value = {what})")
        texts[key] = dict(table)
    sections = {
        key: parser(doc[key], key, base_dir, vehicle)
        for key, parser in _SECTION_PARSERS.items()
        if key in doc
    }
    _check_load_cases(vehicle, sections.get("load_cases", ()))
    return Design(
        vehicle=vehicle,
        description=description,
        roads=sections.get("roads", {}),
        actuators=sections.get("active"),
        controllers=sections.get("controllers", {}),
        study=sections.get("study", {}),
        sources=texts["sources"],
        assumptions=texts["assumptions"],
        running_gear=None if running_gear is None else tuple(running_gear),
        load_cases=sections.get("load_cases", ()),
        semi_active=sections.get("semi_active"),
        source=source,
        document=doc,
        folder=str(base_dir),
    )


def load_design(path: str | Path) -> Design:
    """Read and validate a design file.

    Parameters
    ----------
    path : str or os.PathLike
        A TOML design file, or the name of a bundled design (``"m113"``, ``"m113_soft"``...).
        Design text (str or bytes) goes to :func:`loads_design` instead.

    Returns
    -------
    Design

    Raises
    ------
    DesignError
        If ``path`` is not a path (None, a number, bytes), the file is missing or unreadable,
        or any field is wrong.
    """
    if isinstance(path, bytes | bytearray):
        raise DesignError(
            "design file",
            _head(path),
            "a path (str or os.PathLike); design text goes to loads_design",
        )
    if not isinstance(path, str | os.PathLike) or not str(path).strip():
        raise DesignError(
            "design file", path, "a path (str or os.PathLike) or a bundled design name"
        )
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


def m113_design() -> Design:
    """The bundled M113 design of the seed paper (``designs/m113.toml``)."""
    return load_design(design_path("m113"))


def m113() -> Vehicle:
    """The bundled M113 of the seed paper (``designs/m113.toml``), its vehicle."""
    return m113_design().vehicle


def as_design(design: Design | Vehicle | str | Path | None) -> Design:
    """A :class:`Design` from a Design, a bare Vehicle (no roads, default controllers), a design
    file path or bundled name, or None (the bundled M113)."""
    if design is None:
        return m113_design()
    if isinstance(design, Design):
        return design
    if isinstance(design, Vehicle):
        return Design(design)
    if isinstance(design, str | Path):
        return load_design(design)
    raise DesignError("design", type(design).__name__, "a Design, a Vehicle or a design file")


def save_design(design: Design, path: str | Path) -> Path:
    """Write ``design`` as a TOML design file (:meth:`Design.to_toml`); returns the path.

    Relative paths inside the design (measured road profiles) stay as written: save next to
    the original file, or load the copy with the original folder as ``base_dir``.
    """
    path = Path(path)
    path.write_text(design.to_toml(), encoding="utf-8")
    return path


# ---------------------------------------------------------------------------------------------
# a TOML writer (standard library only: tomllib reads, nothing in it writes)
# ---------------------------------------------------------------------------------------------
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def _key(key: str) -> str:
    return key if _BARE_KEY.fullmatch(key) else _string(key)


def _string(text: str) -> str:
    out = ['"']
    for ch in text:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ch == "\n":
            out.append("\\n")
        elif ch == "\t":
            out.append("\\t")
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def _value(value: Any, where: str) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_value(v, f"{where}[{i}]") for i, v in enumerate(value)) + "]"
    if isinstance(value, dict):
        items = ", ".join(f"{_key(k)} = {_value(v, f'{where}.{k}')}" for k, v in value.items())
        return "{" + items + "}"
    raise DesignError(where, value, "a TOML value (string, number, boolean, list or table)")


def _is_table_array(value: Any) -> bool:
    return isinstance(value, list) and bool(value) and all(isinstance(v, dict) for v in value)


def _emit_table(table: dict, path: list[str], lines: list[str]) -> None:
    subs = []
    for k, v in table.items():
        if isinstance(v, dict) or _is_table_array(v):
            subs.append((k, v))
        else:
            lines.append(f"{_key(k)} = {_value(v, '.'.join([*path, k]))}")
    for k, v in subs:
        name = ".".join(_key(p) for p in [*path, k])
        if isinstance(v, dict):
            lines.extend(["", f"[{name}]"])
            _emit_table(v, [*path, k], lines)
        else:
            for item in v:
                lines.extend(["", f"[[{name}]]"])
                _emit_table(item, [*path, k], lines)


def dumps_toml(document: dict) -> str:
    """TOML text of a document of tables, arrays, strings, numbers and booleans.

    ``tomllib.loads(dumps_toml(doc)) == doc`` for every document ``tomllib`` returns (without
    dates): floats are written with :func:`repr` (shortest round-tripping form), ``inf`` and
    ``nan`` as TOML's special floats, strings with TOML basic-string escapes.
    """
    lines: list[str] = []
    _emit_table(document, [], lines)
    return "\n".join(lines).lstrip("\n") + "\n"
