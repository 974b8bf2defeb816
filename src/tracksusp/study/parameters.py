"""The parameters a sweep can vary: design, road and run parameters, by name.

Design parameters turn the base :class:`~tracksusp.vehicle.Vehicle` into a variant
(:func:`~tracksusp.vehicle.scale_stiffness`, :func:`~tracksusp.vehicle.with_damper`,
:func:`~tracksusp.vehicle.with_dampers_on`, :func:`dataclasses.replace`); road parameters change
the road of a case (height, wavelength, ISO 8608 class...); ``speed`` is the run parameter.
Users add their own design parameters with ``modifiers={"name": func}`` in
:func:`tracksusp.study.sweep` (``func(vehicle, value) -> vehicle``, module-level so that
process pools can pickle it).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from tracksusp.errors import DesignError, check_finite, check_nonnegative, check_positive
from tracksusp.vehicle import Damper, Vehicle, scale_stiffness, with_damper, with_dampers_on

__all__ = [
    "Parameter",
    "DESIGN_PARAMETERS",
    "ROAD_PARAMETERS",
    "PARAMETERS",
    "parameter",
    "apply_design",
]


@dataclass(frozen=True)
class Parameter:
    """A named sweep parameter.

    Attributes
    ----------
    name : str
        Column name in the results table.
    kind : {"design", "road", "run"}
        What it changes.
    unit : str
        SI unit of its values ("1" for factors, "" for labels).
    description : str
        One line for help texts.
    apply : callable or None
        For design parameters, ``apply(vehicle, value) -> vehicle``.
    numeric : bool
        Whether the CLI parses its values as numbers (else as text labels).
    """

    name: str
    kind: str
    unit: str
    description: str
    apply: Callable[[Vehicle, Any], Vehicle] | None = None
    numeric: bool = True


# -- design modifiers (module level: picklable) --------------------------------------------
def _stiffness_scale(v: Vehicle, value) -> Vehicle:
    return scale_stiffness(v, check_positive("stiffness_scale", value))


def _stiffness(v: Vehicle, value) -> Vehicle:
    c = check_positive("stiffness", value, "N/m")
    stations = []
    for s in v.stations:
        f = c / s.stiffness
        force = None if s.spring_force is None else tuple(x * f for x in s.spring_force)
        stations.append(dataclasses.replace(s, stiffness=c, spring_force=force))
    return dataclasses.replace(v, stations=tuple(stations))


def _damping(v: Vehicle, value) -> Vehicle:
    _need_dampers(v, "damping")
    return with_damper(v, check_nonnegative("damping", value, "N·s/m"))


def _need_dampers(v: Vehicle, name: str) -> None:
    if not v.damper_stations:
        raise DesignError(name, None, "a vehicle with dampers (set damper_stations first)")


def _scaled_damper(d: Damper, f: float) -> Damper:
    force = None if d.force_table is None else tuple(x * f for x in d.force_table)
    return dataclasses.replace(
        d, compression=d.compression * f, rebound=d.rebound * f, force_table=force
    )


def _damping_scale(v: Vehicle, value) -> Vehicle:
    f = check_nonnegative("damping_scale", value)
    _need_dampers(v, "damping_scale")
    return dataclasses.replace(
        v,
        stations=tuple(
            s if s.damper is None else dataclasses.replace(s, damper=_scaled_damper(s.damper, f))
            for s in v.stations
        ),
    )


def _one_coefficient(which: str):
    def apply(v: Vehicle, value) -> Vehicle:
        c = check_nonnegative(which, value, "N·s/m")
        _need_dampers(v, which)
        return dataclasses.replace(
            v,
            stations=tuple(
                s
                if s.damper is None
                else dataclasses.replace(
                    s,
                    damper=dataclasses.replace(
                        s.damper, **{which: c}, velocity_table=None, force_table=None
                    ),
                )
                for s in v.stations
            ),
        )

    return apply


_compression = _one_coefficient("compression")
_rebound = _one_coefficient("rebound")


def _damper_stations(v: Vehicle, value) -> Vehicle:
    if isinstance(value, str):
        text = value.strip().strip("()[]")
        try:
            value = (
                tuple(int(p) for p in text.replace("+", " ").replace(",", " ").split())
                if text
                else ()
            )
        except ValueError:
            raise DesignError("damper_stations", value, "station numbers such as '1+2+5'") from None
    if isinstance(value, int):
        value = (value,)
    stations = tuple(value)
    if not stations:
        return dataclasses.replace(
            v, stations=tuple(dataclasses.replace(s, damper=None) for s in v.stations)
        )
    return with_dampers_on(v, stations)


def _field(name: str, unit: str):
    def apply(v: Vehicle, value) -> Vehicle:
        return dataclasses.replace(v, **{name: check_positive(name, value, unit)})

    return apply


def _station_field(name: str, unit: str, positive: bool = True):
    def apply(v: Vehicle, value) -> Vehicle:
        x = check_positive(name, value, unit) if positive else check_nonnegative(name, value, unit)
        return dataclasses.replace(
            v, stations=tuple(dataclasses.replace(s, **{name: x}) for s in v.stations)
        )

    return apply


def _mass_scale(v: Vehicle, value) -> Vehicle:
    f = check_positive("mass_scale", value)
    return dataclasses.replace(
        v,
        sprung_mass=v.sprung_mass * f,
        pitch_inertia=v.pitch_inertia * f,
        roll_inertia=v.roll_inertia * f,
    )


_DESIGN = [
    Parameter(
        "stiffness_scale", "design", "1", "every wheel rate C_i times this factor", _stiffness_scale
    ),
    Parameter("stiffness", "design", "N/m", "every wheel rate C_i set to this value", _stiffness),
    Parameter(
        "damping", "design", "N·s/m", "every damper symmetric with this coefficient μ", _damping
    ),
    Parameter(
        "damping_scale",
        "design",
        "1",
        "every damper's coefficients times this factor",
        _damping_scale,
    ),
    Parameter(
        "compression", "design", "N·s/m", "every damper's compression coefficient μ1", _compression
    ),
    Parameter("rebound", "design", "N·s/m", "every damper's rebound coefficient μ2", _rebound),
    Parameter(
        "damper_stations",
        "design",
        "",
        "stations carrying the (first) damper, e.g. '1+2+5'",
        _damper_stations,
        numeric=False,
    ),
    Parameter("sprung_mass", "design", "kg", "hull mass m_s", _field("sprung_mass", "kg")),
    Parameter(
        "pitch_inertia", "design", "kg·m²", "pitch inertia J_y", _field("pitch_inertia", "kg·m²")
    ),
    Parameter(
        "roll_inertia", "design", "kg·m²", "roll inertia J_x", _field("roll_inertia", "kg·m²")
    ),
    Parameter("track_width", "design", "m", "track centre distance B", _field("track_width", "m")),
    Parameter(
        "mass_scale",
        "design",
        "1",
        "hull mass and inertias times this factor (payload)",
        _mass_scale,
    ),
    Parameter(
        "jounce_travel",
        "design",
        "m",
        "travel to the bump stop, every station",
        _station_field("jounce_travel", "m"),
    ),
    Parameter(
        "rebound_travel",
        "design",
        "m",
        "travel to the rebound stop, every station",
        _station_field("rebound_travel", "m"),
    ),
    Parameter(
        "unsprung_mass",
        "design",
        "kg",
        "road-wheel mass per station per side",
        _station_field("unsprung_mass", "kg", False),
    ),
    Parameter(
        "contact_stiffness",
        "design",
        "N/m",
        "wheel-ground stiffness per station per side",
        _station_field("contact_stiffness", "N/m"),
    ),
]
_ROAD = [
    Parameter("road_height", "road", "m", "sine road full (peak-to-peak) height h"),
    Parameter("road_amplitude", "road", "m", "sine road amplitude h/2"),
    Parameter("wavelength", "road", "m", "sine road wavelength a"),
    Parameter("road_class", "road", "", "ISO 8608 class A..H (random road)", numeric=False),
    Parameter("gd_n0", "road", "m³", "ISO 8608 G_d(n0) (random road)"),
]
_RUN = [Parameter("speed", "run", "m/s", "forward speed V")]

#: Design parameters by name.
DESIGN_PARAMETERS: dict[str, Parameter] = {p.name: p for p in _DESIGN}
#: Road parameters by name.
ROAD_PARAMETERS: dict[str, Parameter] = {p.name: p for p in _ROAD}
#: Every built-in parameter by name.
PARAMETERS: dict[str, Parameter] = {
    **DESIGN_PARAMETERS,
    **ROAD_PARAMETERS,
    **{p.name: p for p in _RUN},
}


def parameter(name: str, modifiers: dict | None = None) -> Parameter:
    """The :class:`Parameter` called ``name`` (built-in, or a user modifier); DesignError if unknown."""
    if modifiers and name in modifiers:
        func = modifiers[name]
        if not callable(func):
            raise DesignError(
                f"modifiers[{name!r}]", func, "a function f(vehicle, value) -> vehicle"
            )
        return Parameter(name, "design", "", "user modifier", func)
    if name in PARAMETERS:
        return PARAMETERS[name]
    known = sorted(n for n, q in PARAMETERS.items() if q.kind != "run")
    raise DesignError("param", name, "a sweep parameter: " + ", ".join(known) + " (or a modifier)")


#: Sweep axes that are not parameters.
_AXES = ("road", "controller", "speed")


def apply_design(
    vehicle: Vehicle, values: dict[str, Any], modifiers: dict | None = None
) -> Vehicle:
    """Apply the design parameters among ``values`` to ``vehicle``, in their order."""
    for name, value in values.items():
        if name in _AXES:
            continue
        p = parameter(name, modifiers)
        if p.kind == "design":
            try:
                vehicle = p.apply(vehicle, value)
            except DesignError:
                raise
            except (TypeError, ValueError) as exc:
                raise DesignError(name, value, f"a valid value ({exc})") from None
    return vehicle


def check_speed(value) -> float:
    """A positive finite speed (m/s)."""
    return check_positive("speed", check_finite("speed", value, "m/s"), "m/s")
