"""The one road spec grammar: ``--road`` text → :class:`~tracksusp.road.RoadCase`.

Part of :mod:`tracksusp.road` (see its docstring for the conventions). Every CLI command that
takes a road (``tracksusp simulate``, ``sweep``, ``compare`` and ``ride-speed --road``) parses
it here, with :func:`parse_road`; :data:`ROAD_SPEC_HELP` is the grammar's help text they share.

Old forms: the bare class letter ``C`` is kept as shorthand for ``iso:C`` (unambiguous: a
design road of that name wins, as every design road does); ``sine:H:A`` and ``iso:C:SEED`` are
refused with the new form in the message.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from tracksusp.errors import DesignError
from tracksusp.road.case import RoadCase
from tracksusp.road.crg import CrgRoad
from tracksusp.road.iso8608 import ISO8608_BAND, ISO8608_CLASSES, Iso8608Road
from tracksusp.road.measured import MeasuredProfile
from tracksusp.road.obstacles import HalfRound
from tracksusp.road.profile import Flat, SineRoad

__all__ = ["parse_road", "ROAD_SPEC_HELP", "ROAD_SPEC_FORMS"]

#: The accepted forms: ``(form, meaning)`` (SI: m; phase in degrees).
ROAD_SPEC_FORMS = (
    ("NAME", "a [roads.NAME] table of the design"),
    (
        "iso:CLASS[,seed=N][,length=L]",
        "ISO 8608 random road, class A..H (seed 1; length: the drive's)",
    ),
    ("A .. H", "shorthand for iso:A .. iso:H (a design road of that name wins)"),
    ("sine:h=H,a=A[,phase=DEG]", "sine road: full height H, wavelength A (m), phase (deg)"),
    (
        "bump:h=H[,x=X][,wheel=RW]",
        "half-round, height = radius H, at X m (10): the path of a road wheel of radius RW\n"
        "      (the vehicle's); RW = 0 is the bare bump, which point-contact runs refuse",
    ),
    ("csv:PATH", "measured profile: two columns x, height, units in the header"),
    ("crg:PATH", "OpenCRG road (.crg): its centre long section"),
    ("flat", "flat road"),
)

#: Help text of the ``--road`` grammar, shared by the commands that take a road.
ROAD_SPEC_HELP = "road specs:\n" + "".join(
    f"  {form}\n      {meaning}\n" for form, meaning in ROAD_SPEC_FORMS
)

_SHORT = "NAME, iso:C[,seed=N][,length=L], A..H, sine:h=H,a=A[,phase=DEG], bump:h=H[,x=X][,wheel=RW], csv:PATH, crg:PATH or flat"

# kind -> (required keys, optional keys)
_KEYS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "sine": (("h", "a"), ("phase",)),
    "bump": ((), ("h", "r", "x", "wheel")),
    "iso": ((), ("seed", "length")),
}


def _fail(flag: str, spec: str, expected: str) -> DesignError:
    return DesignError(flag, spec, expected)


def _number(flag: str, spec: str, key: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise _fail(flag, spec, f"a number for {key}= (got {text!r})") from None
    if not math.isfinite(value):
        raise _fail(flag, spec, f"a finite number for {key}= (got {text!r})")
    return value


def _pairs(flag: str, spec: str, kind: str, parts: list[str]) -> dict[str, str]:
    required, optional = _KEYS[kind]
    allowed = (*required, *optional)
    out: dict[str, str] = {}
    for part in parts:
        key, eq, value = (p.strip() for p in part.partition("="))
        if not eq or not key or not value:
            raise _fail(flag, spec, f"key=value pairs after '{kind}:' ({_form(kind)})")
        if key not in allowed:
            raise _fail(
                flag,
                spec,
                f"keys {', '.join(allowed)} for '{kind}:' (unknown key {key!r}; {_form(kind)})",
            )
        if key in out:
            raise _fail(flag, spec, f"each key once (repeated {key!r})")
        out[key] = value
    for key in required:
        if key not in out:
            raise _fail(flag, spec, f"{_form(kind)} (missing {key}=)")
    return out


def _form(kind: str) -> str:
    return {
        "sine": "sine:h=H,a=A[,phase=DEG] (full height, wavelength in m; phase in degrees)",
        "bump": "bump:h=H[,x=X][,wheel=RW] (m)",
        "iso": "iso:CLASS[,seed=N][,length=L] (class A..H, integer seed, length in m)",
    }[kind]


def parse_road(
    spec: str,
    *,
    design_roads: Mapping[str, RoadCase] | None = None,
    speed: float | None = None,
    duration: float | None = None,
    vehicle: Any = None,
    wheel_radius: float | None = None,
    flag: str = "--road",
) -> RoadCase:
    """Parse a road spec (the ``--road`` grammar, :data:`ROAD_SPEC_HELP`) into a RoadCase.

    Parameters
    ----------
    spec : str
        ``NAME`` (a design road case), ``iso:C[,seed=N][,length=L]``, a bare class letter
        ``A``..``H`` (= ``iso:X``), ``sine:h=H,a=A[,phase=DEG]``, ``bump:h=H[,x=X][,wheel=RW]``
        (``r=`` for ``h=``), ``csv:PATH``, ``crg:PATH`` (an OpenCRG file's centre section) or
        ``flat``. Keys are case-sensitive; class letters
        and the road type are not.
    design_roads : mapping of str to RoadCase, optional
        The design's ``[roads]`` cases; a name found here wins over every other reading.
    speed : float, optional
        Speed (m/s). The case's ``speeds`` become ``(speed,)``; a design case keeps its own
        speeds when it is None.
    duration : float, optional
        Drive duration (s). With ``speed`` it sets the default length of an ``iso:`` road
        (``ceil(V·T + vehicle length + 10)`` m); without, the road is one synthesis period long
        (studies draw their own realisation with :meth:`RoadCase.realise`).
    vehicle : Vehicle, optional
        For the vehicle length (``vehicle.x``) and, if it has one, ``vehicle.wheel_radius``.
    wheel_radius : float, optional
        Road-wheel radius (m) of a ``bump:`` without ``wheel=``; default
        ``vehicle.wheel_radius``. A bump with neither is refused. The bump is the path of
        that wheel's centre over the half-round (:class:`~tracksusp.road.HalfRound`'s
        ``wheel_radius``); ``wheel=0`` gives the bare half-round, whose unbounded slope
        :func:`tracksusp.simulate` refuses for point-contact wheels (it is for the wheel
        envelope, ``envelope=True``).
    flag : str, default "--road"
        The option named in error messages.

    Returns
    -------
    RoadCase
        Named after the design case or the spec text.

    Raises
    ------
    DesignError
        Naming ``flag`` and the spec: unknown form or key, a missing key, ``iso:`` without a
        class, a non-integer seed, a non-finite or malformed number, the old sweep form
        ``sine:H:A`` or ``iso:C:SEED``, a missing or unreadable CSV or CRG file.
    """
    if not isinstance(spec, str) or not spec.strip():
        raise _fail(flag, spec, f"a road spec: {_SHORT}")
    text = spec.strip()
    cases = dict(design_roads or {})
    speeds = () if speed is None else (speed,)
    if text in cases:
        case = cases[text]
        return case if speed is None else dataclasses.replace(case, speeds=speeds)
    head, colon, rest = text.partition(":")
    kind = head.strip().lower()
    if not colon and kind.upper() in ISO8608_CLASSES:
        return _iso(flag, text, kind.upper(), {}, speed, duration, vehicle, speeds)
    if kind == "flat" and not colon:
        return RoadCase(text, Flat(), speeds)
    if kind == "csv" and colon:
        return _csv(flag, text, rest.strip(), speeds)
    if kind == "crg" and colon:
        return _crg(flag, text, rest.strip(), speeds)
    if kind == "sine" and colon:
        parts = rest.split(",")
        if "=" not in rest:
            raise _fail(flag, text, _old_sine_hint(rest))
        a = _pairs(flag, text, "sine", parts)
        h = _number(flag, text, "h", a["h"])
        lam = _number(flag, text, "a", a["a"])
        phase = math.radians(_number(flag, text, "phase", a["phase"])) if "phase" in a else 0.0
        try:
            road = SineRoad(h, lam, phase)
        except DesignError as exc:
            raise _fail(flag, text, f"{_form('sine')}: {exc.field} {exc.expected}") from None
        return RoadCase(text, road, speeds)
    if kind == "iso" and colon:
        cls, comma, more = rest.partition(",")
        cls = cls.strip()
        if not cls or "=" in cls:
            raise _fail(flag, text, f"a class letter after 'iso:' ({_form('iso')})")
        if cls.upper() not in ISO8608_CLASSES:
            old = cls.split(":")
            if len(old) == 2 and old[0].upper() in ISO8608_CLASSES:
                raise _fail(flag, text, f"iso:{old[0].upper()},seed={old[1]} (the form "
                            f"iso:C:SEED is gone; {_form('iso')})")  # fmt: skip
            raise _fail(flag, text, f"an ISO 8608 class A..H after 'iso:' (got {cls!r})")
        a = _pairs(flag, text, "iso", more.split(",")) if comma else {}
        return _iso(flag, text, cls.upper(), a, speed, duration, vehicle, speeds)
    if kind == "bump" and colon:
        a = _pairs(flag, text, "bump", rest.split(","))
        if ("h" in a) == ("r" in a):
            raise _fail(flag, text, f"{_form('bump')}: the height h= (or r=), once")
        h = _number(flag, text, "h", a.get("h", a.get("r")))
        x = _number(flag, text, "x", a["x"]) if "x" in a else 10.0
        if "wheel" in a:
            rw = _number(flag, text, "wheel", a["wheel"])
        elif wheel_radius is not None:
            rw = float(wheel_radius)
        elif getattr(vehicle, "wheel_radius", None) is not None:
            rw = float(vehicle.wheel_radius)
        else:
            raise _fail(flag, text, "bump:...,wheel=RW: the road-wheel radius (m) of the vehicle")
        try:
            road = HalfRound(h, x, wheel_radius=rw)
        except DesignError as exc:
            raise _fail(flag, text, f"{_form('bump')}: {exc.field} {exc.expected}") from None
        return RoadCase(text, road, speeds)
    known = ", ".join(cases) if cases else "none in this design"
    raise _fail(flag, text, f"a design road ({known}) or a road spec: {_SHORT}")


def _old_sine_hint(rest: str) -> str:
    parts = [p.strip() for p in rest.split(":")]
    if len(parts) == 2 and all(parts):
        return f"sine:h={parts[0]},a={parts[1]} (the form sine:H:A is gone; {_form('sine')})"
    return _form("sine")


def _iso(flag, text, cls, a, speed, duration, vehicle, speeds) -> RoadCase:
    seed = 1
    if "seed" in a:
        raw = a["seed"]
        if not raw.isdigit():
            raise _fail(flag, text, f"an integer seed >= 0 (got seed={raw})")
        seed = int(raw)
    if "length" in a:
        length = _number(flag, text, "length", a["length"])
        if length <= 0:
            raise _fail(flag, text, f"a positive length in m (got length={a['length']})")
    elif speed is not None and duration is not None:
        span = float(np.ptp(vehicle.x)) if vehicle is not None else 0.0
        length = math.ceil(speed * duration + span + 10.0)
    else:  # one synthesis period: studies draw their own realisation (RoadCase.realise)
        length = 1.0 / ISO8608_BAND[0]
    return RoadCase(text, Iso8608Road(cls, length, seed=seed), speeds)


def _csv(flag: str, text: str, path: str, speeds) -> RoadCase:
    if not path:
        raise _fail(flag, text, "csv:PATH (a two-column x, height file)")
    p = Path(path)
    if not p.is_file():
        raise _fail(flag, text, f"an existing CSV file after 'csv:' (looked for {p.resolve()})")
    try:
        road = MeasuredProfile.from_csv(p)
    except DesignError as exc:
        raise _fail(flag, text, f"a readable profile: {exc}") from None
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise _fail(flag, text, f"a readable two-column CSV profile ({exc})") from None
    return RoadCase(text, road, speeds)


def _crg(flag: str, text: str, path: str, speeds) -> RoadCase:
    if not path:
        raise _fail(flag, text, "crg:PATH (an OpenCRG .crg file)")
    p = Path(path)
    if not p.is_file():
        raise _fail(flag, text, f"an existing OpenCRG file after 'crg:' (looked for {p.resolve()})")
    try:
        road = CrgRoad(p)
    except DesignError as exc:
        raise _fail(flag, text, f"a readable OpenCRG file: {exc}") from None
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise _fail(flag, text, f"a readable OpenCRG file ({exc})") from None
    return RoadCase(text, road, speeds)
