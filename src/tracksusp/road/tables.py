"""Road cases from design files: ``[roads.NAME]`` tables → :class:`~tracksusp.road.RoadCase`.

Part of :mod:`tracksusp.road` (see its docstring for the conventions). The case itself lives in
:mod:`tracksusp.road.case` (``RoadCase`` is re-exported here for compatibility).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from tracksusp.errors import (
    DesignError,
    check_choice,
    check_finite,
    check_positive,
)
from tracksusp.road.case import RoadCase
from tracksusp.road.iso8608 import ISO8608_BAND, ISO8608_WAVINESS, Iso8608Road
from tracksusp.road.measured import MeasuredProfile
from tracksusp.road.obstacles import HalfRound, Pothole, Ramp, Step, TrapezoidalBump
from tracksusp.road.profile import Flat, Profile, Sequence, SineRoad, SumProfile, _is_number
from tracksusp.road.two_track import TwoTrackRoad

# ---------------------------------------------------------------------------------------------
# design files
# ---------------------------------------------------------------------------------------------
# type -> (required keys, optional keys); keys map 1:1 onto constructor arguments
_TYPES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "flat": ((), ()),
    "sine": (("height", "wavelength"), ("phase_deg",)),
    "iso8608": (("length",), ("class", "gd_n0", "seed", "band", "dx", "waviness", "outside")),
    "half_round": (("radius", "position"), ("wheel_radius",)),
    "trapezoid": (("height", "top_length", "ramp_length", "position"), ()),
    "step": (("height", "position"), ("rise_length",)),
    "ramp": (("height", "length", "position"), ()),
    "pothole": (("depth", "width", "position"), ()),
    "csv": (("path",), ("units", "interpolation", "outside")),
    "sequence": (("segments",), ("start", "continuous", "outside")),
    "sum": (("terms",), ()),
}
_CASE_KEYS = ("speed_kmh", "tracks", "correlation", "description")
_ARG_TO_KEY = {"road_class": "class", "kind": "interpolation"}


def _rekey(keypath: str, exc: DesignError) -> DesignError:
    head = exc.field.split("[")[0].split(".")[0]
    key = _ARG_TO_KEY.get(head, head)
    return DesignError(f"{keypath}.{key}{exc.field[len(head) :]}", exc.value, exc.expected)


def _need_table(value: Any, keypath: str) -> Mapping:
    if not isinstance(value, Mapping):
        raise DesignError(keypath, value, "a table (a [section] or an inline { ... } table)")
    return value


def _check_keys(table: Mapping, keypath: str, allowed: Iterable[str], what: str) -> None:
    allowed = tuple(allowed)
    for key in table:
        if key not in allowed:
            raise DesignError(
                f"{keypath}.{key}",
                table[key],
                f"one of the keys {', '.join(allowed)} (unknown key for {what})",
            )


def _string(table: Mapping, key: str, keypath: str) -> str:
    value = table[key]
    if not isinstance(value, str):
        raise DesignError(f"{keypath}.{key}", value, "a string")
    return value


def _parse_profile(
    table: Any, keypath: str, base_dir: Path, extra: tuple[str, ...] = ()
) -> Profile:
    table = _need_table(table, keypath)
    if "type" not in table:
        raise DesignError(
            f"{keypath}.type", None, f"a road type, one of {', '.join(_TYPES)} (missing key)"
        )
    kind = table["type"]
    check_choice(f"{keypath}.type", kind, tuple(_TYPES))
    required, optional = _TYPES[kind]
    _check_keys(table, keypath, ("type", *required, *optional, *extra), f"type = {kind!r}")
    for key in required:
        if key not in table:
            raise DesignError(f"{keypath}.{key}", None, f"a value (required for type = {kind!r})")
    args = {k: table[k] for k in (*required, *optional) if k in table}
    try:
        return _build(kind, args, table, keypath, base_dir)
    except DesignError as exc:
        if exc.field.startswith(keypath) or exc.source is not None:
            raise
        raise _rekey(keypath, exc) from None


def _build(kind: str, a: dict, table: Mapping, keypath: str, base_dir: Path) -> Profile:
    if kind == "flat":
        return Flat()
    if kind == "sine":
        phase = math.radians(check_finite("phase_deg", a.get("phase_deg", 0.0), "deg"))
        return SineRoad(a["height"], a["wavelength"], phase)
    if kind == "iso8608":
        if ("class" in a) == ("gd_n0" in a):
            raise DesignError(
                f"{keypath}.class",
                a.get("class"),
                "an ISO 8608 class 'A'..'H' or gd_n0 (one of them)",
            )
        band = a.get("band", ISO8608_BAND)
        if isinstance(band, list):
            band = tuple(band)
        return Iso8608Road(
            a.get("class"),
            a["length"],
            a.get("seed"),
            gd_n0=a.get("gd_n0"),
            band=band,
            dx=a.get("dx"),
            waviness=a.get("waviness", ISO8608_WAVINESS),
            outside=a.get("outside", "error"),
        )
    if kind == "half_round":
        return HalfRound(a["radius"], a["position"], a.get("wheel_radius", 0.0))
    if kind == "trapezoid":
        return TrapezoidalBump(a["height"], a["top_length"], a["ramp_length"], a["position"])
    if kind == "step":
        return Step(a["height"], a["position"], a.get("rise_length", 0.05))
    if kind == "ramp":
        return Ramp(a["height"], a["length"], a["position"])
    if kind == "pothole":
        return Pothole(a["depth"], a["width"], a["position"])
    if kind == "csv":
        rel = _string(table, "path", keypath)
        path = Path(rel) if Path(rel).is_absolute() else Path(base_dir) / rel
        if not path.is_file():
            raise DesignError(f"{keypath}.path", rel, f"an existing CSV file (looked for {path})")
        units = a.get("units")
        if isinstance(units, list):
            units = tuple(units)
        return MeasuredProfile.from_csv(
            path,
            units,
            kind=a.get("interpolation", "linear"),
            outside=a.get("outside", "error"),
        )
    if kind == "sequence":
        segs = table["segments"]
        if not isinstance(segs, list) or not segs:
            raise DesignError(f"{keypath}.segments", segs, "a non-empty array of road tables")
        items: list[Any] = []
        for k, seg in enumerate(segs):
            kp = f"{keypath}.segments[{k}]"
            prof = _parse_profile(seg, kp, base_dir, extra=("segment_length",))
            if "segment_length" in seg:
                items.append((prof, check_positive(f"{kp}.segment_length", seg["segment_length"])))
            elif prof.extent is None:
                raise DesignError(
                    f"{kp}.segment_length", None, "a length (m): this segment's road is infinite"
                )
            else:
                items.append(prof)
        try:
            return Sequence(
                items,
                start=a.get("start", 0.0),
                continuous=a.get("continuous", True),
                outside=a.get("outside", "error"),
            )
        except DesignError as exc:
            if exc.field.startswith("segments["):  # e.g. segments[2].length
                idx, _, rest = exc.field.partition("].")
                raise DesignError(
                    f"{keypath}.{idx}].segment_length", exc.value, exc.expected
                ) from None
            raise
    if kind == "sum":
        terms = table["terms"]
        if not isinstance(terms, list) or not terms:
            raise DesignError(f"{keypath}.terms", terms, "a non-empty array of road tables")
        profiles = [
            _parse_profile(t, f"{keypath}.terms[{k}]", base_dir) for k, t in enumerate(terms)
        ]
        return SumProfile(tuple(profiles))
    raise AssertionError(kind)  # pragma: no cover


def _speeds(value: Any, keypath: str) -> tuple[float, ...]:
    if isinstance(value, list):
        return tuple(
            check_positive(f"{keypath}[{i}]", v, "km/h") / 3.6 for i, v in enumerate(value)
        )
    return (check_positive(keypath, value, "km/h") / 3.6,)


def road_from_table(table: Mapping, keypath: str, base_dir: str | Path | None = None) -> RoadCase:
    """Parse one road table of a design file into a :class:`RoadCase`.

    Parameters
    ----------
    table : dict
        The TOML table (``doc["roads"]["class_c"]``).
    keypath : str
        Its key path (``"roads.class_c"``), used in error messages; the last component is
        the case name.
    base_dir : str or pathlib.Path, optional
        Folder that a ``csv`` road's ``path`` is relative to (the design file's folder);
        default the current directory.

    Returns
    -------
    RoadCase
        ``name``, ``road`` (a :class:`Profile`, or a :class:`TwoTrackRoad` when ``tracks`` is
        given), ``speeds`` (m/s, from ``speed_kmh``; empty tuple if absent), ``description``.

    Raises
    ------
    DesignError
        Unknown key, missing key, wrong type or value; the field is the key path
        (``roads.class_c.class``).

    Notes
    -----
    Format (SI: m; ``speed_kmh`` in km/h, ``phase_deg`` in degrees)::

        [roads.NAME]
        type = "..."              # see below (omit when giving left/right tables)
        speed_kmh = [20, 40, 60]  # optional, a number or a list: speeds to study this road at
        description = "..."       # optional
        tracks = "same"           # optional: "same" | "independent" | "correlated"
        correlation = 0.8         # with tracks = "correlated" (type = "iso8608" only)

    ============  ======================================================  ======================
    type          required keys                                           optional keys
    ============  ======================================================  ======================
    flat          --                                                      --
    sine          height (full, peak-to-peak), wavelength                 phase_deg (0)
    iso8608       length, and class ("A".."H") or gd_n0 (m³)              seed, band = [n_min,
                                                                          n_max] (cycles/m), dx,
                                                                          waviness (2), outside
    half_round    radius, position                                        wheel_radius (0)
    trapezoid     height, top_length, ramp_length, position               --
    step          height, position                                        rise_length (0.05)
    ramp          height, length, position                                --
    pothole       depth, width, position                                  --
    csv           path (relative to the design file)                      units ("m"|"mm"|"cm" or
                                                                          [x, height]),
                                                                          interpolation
                                                                          ("linear"|"cubic"),
                                                                          outside
    sequence      segments = [ {type=..., segment_length=...}, ... ]      start (0), continuous
                                                                          (true), outside
    sum           terms = [ {type=...}, ... ]                             --
    ============  ======================================================  ======================

    ``outside`` is ``"error"`` (default) or ``"flat"``. A sequence segment is a road table
    (no ``speed_kmh``/``tracks``) plus ``segment_length`` (m), required for infinite roads.

    Two tracks:

    * ``tracks = "same"``: both tracks on the road described (any type).
    * ``tracks = "independent"`` with ``type = "iso8608"``: the left track is that road, the
      right an independent realisation (seed derived from ``seed``). Or, without ``type``,
      give one road table per track: ``left = {type = ...}``, ``right = {type = ...}``.
    * ``tracks = "correlated"`` with ``type = "iso8608"`` and ``correlation`` (ρ in [−1, 1]):
      :meth:`TwoTrackRoad.correlated`.
    """
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    table = _need_table(table, keypath)
    name = keypath.rsplit(".", 1)[-1]
    speeds: tuple[float, ...] = ()
    if "speed_kmh" in table:
        speeds = _speeds(table["speed_kmh"], f"{keypath}.speed_kmh")
    description = ""
    if "description" in table:
        description = _string(table, "description", keypath)
    tracks = None
    if "tracks" in table:
        tracks = check_choice(
            f"{keypath}.tracks", table["tracks"], ("same", "independent", "correlated")
        )
    if "correlation" in table and tracks != "correlated":
        raise DesignError(
            f"{keypath}.correlation",
            table["correlation"],
            "no correlation unless tracks = 'correlated'",
        )

    if "left" in table or "right" in table:
        _check_keys(table, keypath, ("left", "right", *_CASE_KEYS), "a left/right road")
        if tracks not in (None, "independent"):
            raise DesignError(
                f"{keypath}.tracks", tracks, "'independent' (or nothing) with left/right tables"
            )
        for side in ("left", "right"):
            if side not in table:
                raise DesignError(f"{keypath}.{side}", None, "a road table (both left and right)")
        road: Profile | TwoTrackRoad = TwoTrackRoad.independent(
            _parse_profile(table["left"], f"{keypath}.left", base),
            _parse_profile(table["right"], f"{keypath}.right", base),
        )
        return RoadCase(name, road, speeds, description, tracks="independent")

    body = {k: v for k, v in table.items() if k not in _CASE_KEYS}
    profile = _parse_profile(body, keypath, base)
    if tracks is None:
        road = profile
    elif tracks == "same":
        road = TwoTrackRoad.same(profile)
    else:
        if not isinstance(profile, Iso8608Road):
            raise DesignError(
                f"{keypath}.tracks",
                tracks,
                "'same' for this type ('independent' needs type = 'iso8608' or left/right "
                "tables, 'correlated' needs type = 'iso8608')",
            )
        if tracks == "independent":
            rho: Any = 0.0
        else:
            if "correlation" not in table:
                raise DesignError(
                    f"{keypath}.correlation",
                    None,
                    "a correlation in [-1, 1] (tracks = 'correlated')",
                )
            rho = table["correlation"]
            if not _is_number(rho) or not -1.0 <= float(rho) <= 1.0:
                raise DesignError(f"{keypath}.correlation", rho, "a correlation in [-1, 1]")
        road = TwoTrackRoad.correlated(
            profile.road_class,
            profile.length,
            float(rho),
            profile.seed_used,
            gd_n0=profile.gd_n0,
            band=profile.band,
            dx=profile.dx,
            waviness=profile.waviness,
            outside=profile.outside,
        )
    return RoadCase(
        name,
        road,
        speeds,
        description,
        tracks=tracks,
        correlation=float(rho) if tracks == "correlated" else None,
    )


def parse_roads_section(
    section: Mapping,
    keypath: str = "roads",
    base_dir: str | Path | None = None,
    vehicle: Any = None,
) -> dict[str, RoadCase]:
    """Parse a design file's ``[roads]`` section: ``{name: RoadCase}``.

    Parameters
    ----------
    section : dict
        ``doc["roads"]``: one table per road case (see :func:`road_from_table`).
    keypath : str, default "roads"
    base_dir : str or pathlib.Path, optional
        Folder relative ``csv`` paths are resolved against (the design file's folder).
    vehicle : optional
        Unused (the signature the design loader calls).
    """
    section = _need_table(section, keypath)
    return {
        str(name): road_from_table(tab, f"{keypath}.{name}", base_dir)
        for name, tab in section.items()
    }
