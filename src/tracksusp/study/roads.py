"""Roads as a sweep sees them: a sine road, a stationary random road, or any fixed profile.

A :class:`SweepRoad` is a small picklable description. The frequency-domain route needs only
its parameters (the sine's height and wavelength, the random road's PSD); the time-domain
route builds the profile per case (:func:`build_profile`), with an ISO 8608 realisation long
enough for the drive and seeded by the case's seed.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from tracksusp import road as _road
from tracksusp.errors import DesignError, check_nonnegative, check_positive

__all__ = ["SweepRoad", "as_sweep_road", "as_sweep_roads", "with_road_values", "build_profile"]

#: The paper-like sine road used when a sweep varies sine-road parameters without a road:
#: h = 0.1 m full height, a = 5 m wavelength (see :mod:`tracksusp.study.paper`).
DEFAULT_SINE = (0.10, 5.0)


@dataclass(frozen=True)
class SweepRoad:
    """A road case of a sweep.

    Attributes
    ----------
    name : str
        Label in the results table.
    kind : {"sine", "random", "profile"}
        Paper sine road, ISO 8608 random road, or a fixed profile (time domain only).
    height, wavelength : float
        Sine road: full height h and wavelength a (m).
    gd_n0 : float
        Random road: ``G_d(n0)`` (m³).
    road_class : str or None
        Random road: the ISO 8608 class, when given by class.
    band : (float, float)
        Random road: spatial-frequency band (cycles/m).
    waviness : float
        Random road: ISO 8608 waviness w.
    profile : object
        Fixed profile (a :class:`tracksusp.road.Profile` or ``TwoTrackRoad``).
    """

    name: str
    kind: str
    height: float = math.nan
    wavelength: float = math.nan
    gd_n0: float = math.nan
    road_class: str | None = None
    band: tuple[float, float] = _road.ISO8608_BAND
    waviness: float = _road.ISO8608_WAVINESS
    profile: Any = None

    def psd(self, n):
        """One-sided ``G_d(n)`` (m³) of a random road, 0 outside the band."""
        import numpy as np

        n = np.asarray(n, dtype=float)
        lo, hi = self.band
        inside = (n >= lo) & (n <= hi)
        safe = np.where(inside, n, _road.ISO8608_N0)
        return np.where(inside, self.gd_n0 * (safe / _road.ISO8608_N0) ** (-self.waviness), 0.0)


def as_sweep_road(obj, name: str | None = None) -> SweepRoad:
    """Describe ``obj`` as a :class:`SweepRoad`.

    ``obj`` may be a :class:`SweepRoad`, a :class:`~tracksusp.road.SineRoad`, an
    :class:`~tracksusp.road.Iso8608Road` (its class/PSD and band; its seed and length are
    replaced per case), an ISO 8608 class letter ``"A"``..``"H"``, a design-file
    :class:`~tracksusp.road.RoadCase`, or any other profile (time domain only).
    """
    if isinstance(obj, SweepRoad):
        return obj if name is None else dataclasses.replace(obj, name=name)
    if isinstance(obj, _road.RoadCase):
        return as_sweep_road(obj.road, name or obj.name)
    if isinstance(obj, str):
        cls = obj.strip().upper()
        if cls in _road.ISO8608_CLASSES:
            return SweepRoad(
                name or f"class_{cls}", "random", gd_n0=_road.ISO8608_CLASSES[cls], road_class=cls
            )
        raise DesignError(
            "road", obj, "an ISO 8608 class 'A'..'H', a road of the design file, or a Profile"
        )
    if isinstance(obj, _road.SineRoad):
        if obj.phase != 0.0:
            return SweepRoad(name or "profile", "profile", profile=obj)
        label = name or f"sine_h{obj.h:g}_a{obj.wavelength:g}"
        return SweepRoad(label, "sine", height=obj.h, wavelength=obj.wavelength)
    if isinstance(obj, _road.Iso8608Road):
        label = name or (f"class_{obj.road_class}" if obj.road_class else f"gd{obj.gd:g}")
        return SweepRoad(
            label,
            "random",
            gd_n0=obj.gd,
            road_class=obj.road_class,
            band=tuple(obj.band),
            waviness=obj.waviness,
        )
    if isinstance(obj, (_road.Profile, _road.TwoTrackRoad)):
        return SweepRoad(name or type(obj).__name__, "profile", profile=obj)
    raise DesignError("road", obj, "a SineRoad, an Iso8608Road, a class letter or a Profile")


def as_sweep_roads(roads, vehicle=None) -> dict[str, SweepRoad]:
    """Normalise the ``roads`` argument of a sweep to ``{name: SweepRoad}``.

    Strings that are not class letters are looked up in the design file's ``[roads]``
    (``vehicle.extras["roads"]``).
    """
    if roads is None:
        return {}
    design_roads = {} if vehicle is None else (vehicle.extras.get("roads") or {})
    if isinstance(roads, dict):
        items = list(roads.items())
    elif isinstance(roads, (list, tuple)):
        items = [(None, r) for r in roads]
    else:
        items = [(None, roads)]
    out: dict[str, SweepRoad] = {}
    for name, obj in items:
        if isinstance(obj, str) and obj in design_roads:
            sr = as_sweep_road(design_roads[obj], name or obj)
        elif isinstance(obj, str) and obj.strip().upper() not in _road.ISO8608_CLASSES:
            known = ", ".join(sorted(design_roads)) or "none in this design"
            raise DesignError("road", obj, f"a class A..H or a road of the design file ({known})")
        else:
            sr = as_sweep_road(obj, name)
        if sr.name in out:
            raise DesignError("roads", sr.name, "distinct road names")
        out[sr.name] = sr
    return out


def with_road_values(road: SweepRoad | None, values: dict[str, Any]) -> SweepRoad | None:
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
            road = SweepRoad("sine", "sine", height=DEFAULT_SINE[0], wavelength=DEFAULT_SINE[1])
        if road.kind != "sine":
            raise DesignError(
                "param", sorted(sine)[0], f"a sine road (road {road.name!r} is {road.kind})"
            )
        h = road.height
        if "road_height" in sine:
            h = check_nonnegative("road_height", sine["road_height"], "m")
        if "road_amplitude" in sine:
            h = 2.0 * check_nonnegative("road_amplitude", sine["road_amplitude"], "m")
        a = check_positive("wavelength", sine.get("wavelength", road.wavelength), "m")
        return dataclasses.replace(road, height=h, wavelength=a)
    if road is None:
        road = SweepRoad("random", "random", gd_n0=_road.ISO8608_CLASSES["C"], road_class="C")
    if road.kind != "random":
        raise DesignError(
            "param", sorted(rand)[0], f"a random road (road {road.name!r} is {road.kind})"
        )
    if "road_class" in rand and "gd_n0" in rand:
        raise DesignError("param", "gd_n0", "either road_class or gd_n0")
    if "road_class" in rand:
        cls = str(rand["road_class"]).strip().upper()
        if cls not in _road.ISO8608_CLASSES:
            raise DesignError("road_class", rand["road_class"], "an ISO 8608 class 'A'..'H'")
        return dataclasses.replace(road, gd_n0=_road.ISO8608_CLASSES[cls], road_class=cls)
    return dataclasses.replace(
        road, gd_n0=check_positive("gd_n0", rand["gd_n0"], "m³"), road_class=None
    )


def build_profile(road: SweepRoad, *, length: float, seed: int):
    """The profile a time-domain case drives on.

    Parameters
    ----------
    road : SweepRoad
    length : float
        Length (m) a random road must cover (from x = 0).
    seed : int
        Seed of the random road's phases (the case seed).
    """
    if road.kind == "sine":
        return _road.SineRoad(road.height, road.wavelength)
    if road.kind == "random":
        if road.road_class is not None:
            return _road.Iso8608Road(
                road.road_class, length, seed=int(seed), band=road.band, waviness=road.waviness
            )
        return _road.Iso8608Road(
            None, length, seed=int(seed), gd_n0=road.gd_n0, band=road.band, waviness=road.waviness
        )
    return road.profile
