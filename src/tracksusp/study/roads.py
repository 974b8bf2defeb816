"""Roads as a sweep sees them: :class:`~tracksusp.road.RoadCase` objects, normalised.

A sweep's road axis holds :class:`~tracksusp.road.RoadCase` objects (the one road case of the
project). The frequency-domain route needs only their parameters (a sine road's height and
wavelength, a random road's PSD, :meth:`RoadCase.psd`); the time-domain route draws the profile
per case (:meth:`RoadCase.realise`, here :func:`build_profile`), with an ISO 8608 realisation
long enough for the drive and seeded by the case's seed.

``SweepRoad`` is kept for compatibility: it is :class:`~tracksusp.road.RoadCase`.
"""

from __future__ import annotations

from typing import Any

from tracksusp import road as _road
from tracksusp.errors import DesignError, check_nonnegative, check_positive
from tracksusp.road import RoadCase

__all__ = [
    "SweepRoad",
    "as_sweep_road",
    "as_sweep_roads",
    "named_items",
    "with_road_values",
    "build_profile",
]

#: The paper-like sine road used when a sweep varies sine-road parameters without a road:
#: h = 0.1 m full height, a = 5 m wavelength (see :mod:`tracksusp.study.paper`).
DEFAULT_SINE = (0.10, 5.0)

#: Kept for compatibility: a sweep road is a :class:`~tracksusp.road.RoadCase`.
SweepRoad = RoadCase


def _spectral_case(road: _road.Iso8608Road, name: str, case: RoadCase | None = None) -> RoadCase:
    """The random case of ``road``'s spectrum (class or G_d(n0), band, waviness)."""
    extra = {} if case is None else {"speeds": case.speeds, "description": case.description}
    if road.road_class is not None:
        return RoadCase.iso8608(
            name, road.road_class, band=road.band, waviness=road.waviness, **extra
        )
    return RoadCase.iso8608(name, gd_n0=road.gd, band=road.band, waviness=road.waviness, **extra)


def as_sweep_road(obj, name: str | None = None) -> RoadCase:
    """Describe ``obj`` as a sweep's :class:`~tracksusp.road.RoadCase`.

    ``obj`` may be a RoadCase (a design file's or a parsed ``--road`` spec), a
    :class:`~tracksusp.road.SineRoad`, an :class:`~tracksusp.road.Iso8608Road` (its class/PSD
    and band; its seed and length are replaced per case), an ISO 8608 class letter
    ``"A"``..``"H"``, or any other profile whose class declares its ``road_kind`` (time domain
    only).
    """
    if isinstance(obj, RoadCase):
        label = name or obj.name
        if obj.is_spectral:
            return _spectral_case(obj.road, label, obj)
        return obj if label == obj.name else obj.with_road(obj.road, label)
    if isinstance(obj, str):
        cls = obj.strip().upper()
        if cls in _road.ISO8608_CLASSES:
            return RoadCase.iso8608(name or f"class_{cls}", cls)
        raise DesignError(
            "road", obj, "an ISO 8608 class 'A'..'H', a road of the design file, or a Profile"
        )
    if isinstance(obj, _road.SineRoad):
        if obj.phase != 0.0:
            return RoadCase(name or "profile", obj)
        return RoadCase(name or f"sine_h{obj.h:g}_a{obj.wavelength:g}", obj)
    if isinstance(obj, _road.Iso8608Road):
        label = name or (f"class_{obj.road_class}" if obj.road_class else f"gd{obj.gd:g}")
        return _spectral_case(obj, label)
    if isinstance(obj, (_road.Profile, _road.TwoTrackRoad)):
        return RoadCase(name or type(obj).__name__, obj)
    raise DesignError("road", obj, "a SineRoad, an Iso8608Road, a class letter or a Profile")


def named_items(roads) -> list[tuple[str | None, Any]]:
    """``[(name or None, road), ...]`` of a roads argument: a dict name -> road, a list or
    tuple of roads (unnamed), or one road."""
    if isinstance(roads, dict):
        return list(roads.items())
    if isinstance(roads, list | tuple):
        return [(None, r) for r in roads]
    return [(None, roads)]


def as_sweep_roads(roads, design=None) -> dict[str, RoadCase]:
    """Normalise the ``roads`` argument of a sweep to ``{name: RoadCase}``.

    Strings are class letters (named ``class_X``), names of the design file's ``[roads]``
    (``design.roads`` of a :class:`~tracksusp.design.Design`; a bare Vehicle has none) or road
    specs of :func:`tracksusp.road.parse_road`.
    """
    if roads is None:
        return {}
    # duck-typed on Design: the design loader imports the study package (its [study] parser)
    vehicle = getattr(design, "vehicle", design)
    design_roads = dict(getattr(design, "roads", None) or {})
    items = named_items(roads)
    out: dict[str, RoadCase] = {}
    for name, obj in items:
        if isinstance(obj, str) and obj in design_roads:
            sr = as_sweep_road(design_roads[obj], name or obj)
        elif isinstance(obj, str) and obj.strip().upper() not in _road.ISO8608_CLASSES:
            # any other road spec of the one grammar (sine:h=..,a=.., iso:C, csv:PATH...)
            case = _road.parse_road(obj, design_roads=design_roads, vehicle=vehicle, flag="road")
            sr = as_sweep_road(case, name)
        else:
            sr = as_sweep_road(obj, name)
        if sr.name in out:
            raise DesignError("roads", sr.name, "distinct road names")
        out[sr.name] = sr
    return out


def with_road_values(road: RoadCase | None, values: dict[str, Any]) -> RoadCase | None:
    """``road`` with the road parameters in ``values`` applied (a new sine/random road if None)."""
    sine = {k: values[k] for k in ("road_height", "road_amplitude", "wavelength") if k in values}
    rand = {k: values[k] for k in ("road_class", "gd_n0") if k in values}
    if not sine and not rand:
        return road
    if sine and rand:
        raise DesignError(
            "param", sorted(sine) + sorted(rand), "sine-road or random-road parameters, not both"
        )
    if "road_height" in sine and "road_amplitude" in sine:
        raise DesignError("param", "road_amplitude", "either road_height or road_amplitude")
    if sine:
        if road is None:
            road = RoadCase.sine("sine", *DEFAULT_SINE)
        if not road.is_sine:
            raise DesignError(
                "param", sorted(sine)[0], f"a sine road (road {road.name!r} is {road.kind})"
            )
        h = road.height
        if "road_height" in sine:
            h = check_nonnegative("road_height", sine["road_height"], "m")
        if "road_amplitude" in sine:
            h = 2.0 * check_nonnegative("road_amplitude", sine["road_amplitude"], "m")
        a = check_positive("wavelength", sine.get("wavelength", road.wavelength), "m")
        return road.with_road(_road.SineRoad(h, a, road.road.phase))
    if road is None:
        road = RoadCase.iso8608("random", "C")
    if not road.is_spectral:
        raise DesignError(
            "param", sorted(rand)[0], f"a random road (road {road.name!r} is {road.kind})"
        )
    if "road_class" in rand and "gd_n0" in rand:
        raise DesignError("param", "gd_n0", "either road_class or gd_n0")
    keep = {"band": road.band, "waviness": road.waviness, "speeds": road.speeds}
    keep["description"] = road.description
    if "road_class" in rand:
        cls = str(rand["road_class"]).strip().upper()
        if cls not in _road.ISO8608_CLASSES:
            raise DesignError("road_class", rand["road_class"], "an ISO 8608 class 'A'..'H'")
        return RoadCase.iso8608(road.name, cls, **keep)
    gd = check_positive("gd_n0", rand["gd_n0"], "m³")
    return RoadCase.iso8608(road.name, gd_n0=gd, **keep)


def build_profile(road: RoadCase, *, length: float, seed: int):
    """The profile a time-domain case drives on (:meth:`RoadCase.realise`).

    Parameters
    ----------
    road : RoadCase
    length : float
        Length (m) a random road must cover (from x = 0).
    seed : int
        Seed of the random road's phases (the case seed).
    """
    return road.realise(length=length, seed=seed)
