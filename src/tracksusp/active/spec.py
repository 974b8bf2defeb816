"""Design-file sections ``[active]`` and ``[controllers.*]``, and building controllers from them.

``[active]`` (an :class:`~tracksusp.controller.ActuatorSpec`)::

    [active]
    stations = [1, 2, 3, 4, 5]   # 1-based stations with an actuator (both sides)
    force_limit = 10000.0        # N, largest force per actuator
    bandwidth_hz = 10.0          # Hz, first-order lag; omit for an ideal actuator
    replaces_damper = true       # the passive dampers at these stations are removed

``[controllers.NAME]`` (one table per controller; ``type`` defaults to ``NAME``)::

    [controllers.skyhook]        # semi-active dampers (tracksusp.active.skyhook)
    c_sky = 30.0e3               # N·s/m
    c_min = 1.0e3                # N·s/m
    c_max = 40.0e3               # N·s/m
    stations = [1, 2, 5]         # default: the vehicle's damper stations
    force_limit = 40000.0        # N, default c_max × 1 m/s
    bandwidth_hz = 20.0          # Hz, valve lag (default ideal)

    [controllers.lqr]            # tracksusp.active.lqr.LQR
    preview = 3.0                # "none", "wheelbase" or a look-ahead distance (m)
    dt = 0.02                    # s
    wheels = "unsprung"          # design model: "rigid" or "unsprung"
    [controllers.lqr.weights]    # Bryson relative weights (dimensionless)
    bounce_acc = 1.0
    pitch_acc = 1.0
    driver_acc = 0.0
    stroke = 1.0
    force = 1.0
    [controllers.lqr.allowed]    # Bryson scales: the allowed value of each term (SI)
    bounce_acc = 1.0             # m/s²
    stroke = 0.1                 # m

    [controllers.lqg]            # tracksusp.active.lqg.LQG (as lqr, without preview), plus
    road_class = "D"             # ISO 8608 class of the estimator's road model
    seed = 0
    [controllers.lqg.noise]      # sensor noise standard deviations (SI)
    pitch_rate = 0.002           # rad/s
    acc = 0.05                   # m/s²
    defl = 0.0005                # m
    force = 20.0                 # N

    [controllers.mpc]            # tracksusp.active.mpc.MPC (as lqr), plus
    horizon = 50                 # samples
    solver = "dual"              # QP solver (tracksusp.active.qp_solvers.SOLVERS)
    stroke = 0.1                 # m, soft stroke limit (default: each station's travel)

``[semi_active]`` (a :class:`~tracksusp.semi_active_damper.SemiActiveSpec`: controllable
dampers replacing the passive ones at their stations; :func:`parse_semi_active_section`)::

    [semi_active]
    stations = [1, 2, 5]         # default: the vehicle's damper stations
    c_min = 3.0e3                # N·s/m, valve open (> 0)
    c_max = 55.0e3               # N·s/m, valve closed
    bandwidth_hz = 30.0          # Hz, first-order lag of the coefficient; omit for ideal

Bryson's-rule defaults (:mod:`tracksusp.active.cost`): a term at its allowed value costs its
relative weight; allowed bounce acceleration 1 m/s², pitch acceleration the one giving that
at the driver, stroke the smaller of jounce and rebound travel, force the force limit.

Every error is a :class:`~tracksusp.errors.DesignError` naming the key path
(``active.force_limit``, ``controllers.lqr.weights.stroke``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tracksusp.active.cost import TERMS, CostWeights
from tracksusp.active.lqg import LQG
from tracksusp.active.lqr import LQR
from tracksusp.active.mpc import MPC
from tracksusp.active.qp_solvers import SOLVERS
from tracksusp.active.semiactive import (
    ClippedLQR,
    Groundhook,
    OnOffSkyhook,
    SemiActiveMPC,
    SkyhookDamper,
    design_actuator,
)
from tracksusp.active.skyhook import Skyhook
from tracksusp.controller import ActuatorSpec, Controller, Passive
from tracksusp.errors import DesignError
from tracksusp.linear import linear_model
from tracksusp.semi_active_damper import SemiActiveSpec, semi_active_spec

__all__ = [
    "SEMI_ACTIVE_LAWS",
    "semi_active_controllers",
    "controller_options",
    "ControllerSpec",
    "CONTROLLER_TYPES",
    "parse_active_section",
    "parse_controllers_section",
    "default_actuator",
    "default_controller_specs",
    "default_wheels",
    "build_controller",
    "controllers_for",
    "actuator_for",
    "parse_semi_active_section",
    "default_semi_active",
    "semi_active_for",
]

#: Controller types a design file may name.
CONTROLLER_TYPES = ("passive", "skyhook", "lqr", "lqg", "mpc")

_COMMON = {"type", "dt", "wheels", "description"}
_MODEL_BASED = _COMMON | {"preview", "weights", "allowed"}
_KEYS = {
    "passive": _COMMON,
    "skyhook": _COMMON | {"c_sky", "c_min", "c_max", "stations", "force_limit", "bandwidth_hz"},
    "lqr": _MODEL_BASED,
    "lqg": (_MODEL_BASED - {"preview"}) | {"noise", "road_class", "seed", "process_noise"},
    "mpc": _MODEL_BASED | {"horizon", "solver", "stroke", "solver_options"},
}
_NOISE_KEYS = {"pitch_rate", "acc", "defl", "force"}


@dataclass(frozen=True)
class ControllerSpec:
    """A controller described by a design file (or the defaults).

    Attributes
    ----------
    name : str
        Name in tables (the table key, ``controllers.NAME``).
    kind : str
        One of :data:`CONTROLLER_TYPES`.
    options : dict
        Constructor keyword arguments, validated (SI units).
    """

    name: str
    kind: str
    options: dict = field(default_factory=dict)


# ---------------------------------------------------------------------------------------------
# typed getters naming the key path
# ---------------------------------------------------------------------------------------------
def _num(table, key, path, *, positive=False, nonneg=False, unit="", allow_inf=False) -> float:
    v = table[key]
    what = "a number" + (" > 0" if positive else " >= 0" if nonneg else "")
    what += f" ({unit})" if unit else ""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise DesignError(f"{path}.{key}", v, what)
    v = float(v)
    if math.isnan(v) or (math.isinf(v) and not allow_inf):
        raise DesignError(f"{path}.{key}", v, what)
    if (positive and v <= 0) or (nonneg and v < 0):
        raise DesignError(f"{path}.{key}", v, what)
    return v


def _table(value, path) -> dict:
    if not isinstance(value, dict):
        raise DesignError(path, value, "a table")
    return value


def _unknown(table: dict, allowed, path: str) -> None:
    for k in table:
        if k not in allowed:
            raise DesignError(
                f"{path}.{k}", table[k], "no such key; allowed: " + ", ".join(sorted(allowed))
            )


def _stations(value, path: str, n: int) -> tuple[int, ...]:
    if not isinstance(value, list) or not value:
        raise DesignError(path, value, "a non-empty list of station numbers (1-based)")
    out = []
    for j, s in enumerate(value):
        if isinstance(s, bool) or not isinstance(s, int) or not 1 <= s <= n:
            raise DesignError(f"{path}[{j}]", s, f"a station number from 1 to {n}")
        out.append(s)
    if len(set(out)) != len(out):
        raise DesignError(path, value, "each station listed once")
    return tuple(sorted(out))


def _bool(table, key, path) -> bool:
    v = table[key]
    if not isinstance(v, bool):
        raise DesignError(f"{path}.{key}", v, "true or false")
    return v


# ---------------------------------------------------------------------------------------------
# [active]
# ---------------------------------------------------------------------------------------------
def parse_active_section(table, keypath: str, base_dir, vehicle) -> ActuatorSpec:
    """Parse ``[active]`` into an :class:`ActuatorSpec` (see the module docstring)."""
    table = _table(table, keypath)
    _unknown(table, {"stations", "force_limit", "bandwidth_hz", "replaces_damper"}, keypath)
    n = vehicle.n_stations
    stations = (
        _stations(table["stations"], f"{keypath}.stations", n)
        if "stations" in table
        else tuple(range(1, n + 1))
    )
    if "force_limit" not in table:
        raise DesignError(f"{keypath}.force_limit", None, "a force limit in N (missing key)")
    force = _num(table, "force_limit", keypath, positive=True, unit="N")
    bw = (
        _num(table, "bandwidth_hz", keypath, positive=True, unit="Hz", allow_inf=True)
        if "bandwidth_hz" in table
        else math.inf
    )
    rep = _bool(table, "replaces_damper", keypath) if "replaces_damper" in table else False
    return ActuatorSpec(stations, force, bw, rep)


#: Default actuator force limit as a multiple of the largest static station load (per side).
DEFAULT_FORCE_FACTOR = 1.3


def default_actuator(vehicle) -> ActuatorSpec:
    """The actuators used when a design has no ``[active]`` section (assumption).

    An actuator at every station, a force limit of :data:`DEFAULT_FORCE_FACTOR` times the
    largest static station load per side (the linear static equilibrium: 10.3 kN for the M113,
    28.0 kN for the 25 t Marder; a fixed limit sized for one vehicle saturates a heavier one
    at every step), a 10 Hz first-order lag, replacing the passive dampers.
    """
    loads = linear_model(vehicle).static_equilibrium().force
    force = DEFAULT_FORCE_FACTOR * float(np.max(loads))
    return ActuatorSpec(tuple(range(1, vehicle.n_stations + 1)), force, 10.0, True)


def _split(design) -> tuple:
    """``(vehicle, actuators, controller specs)`` of a Design, or of a bare Vehicle.

    Duck-typed on :class:`tracksusp.design.Design` (``vehicle``, ``actuators``,
    ``controllers``): the design loader imports this module, so it cannot import the loader.
    """
    vehicle = getattr(design, "vehicle", design)
    return vehicle, getattr(design, "actuators", None), getattr(design, "controllers", None)


def actuator_for(design) -> ActuatorSpec:
    """The design's ``[active]`` actuators, or :func:`default_actuator` (for a bare Vehicle too).

    Parameters
    ----------
    design : Design or Vehicle
    """
    vehicle, act, _ = _split(design)
    return act if isinstance(act, ActuatorSpec) else default_actuator(vehicle)


def default_wheels(vehicle) -> str:
    """``"unsprung"`` when every station has a wheel mass and contact stiffness, else rigid."""
    ok = all(s.unsprung_mass > 0 and s.contact_stiffness > 0 for s in vehicle.stations)
    return "unsprung" if ok else "rigid"


# ---------------------------------------------------------------------------------------------
# [controllers]
# ---------------------------------------------------------------------------------------------
def _weights(table: dict, path: str) -> CostWeights:
    rel, allowed = {}, {}
    if "weights" in table:
        w = _table(table["weights"], f"{path}.weights")
        _unknown(w, TERMS, f"{path}.weights")
        for k in w:
            rel[k] = _num(w, k, f"{path}.weights", nonneg=True)
        if rel.get("force", 1.0) <= 0.0:
            raise DesignError(f"{path}.weights.force", rel["force"], "a weight > 0")
    if "allowed" in table:
        a = _table(table["allowed"], f"{path}.allowed")
        _unknown(a, TERMS, f"{path}.allowed")
        for k in a:
            allowed[k] = _num(a, k, f"{path}.allowed", positive=True, unit=TERMS[k])
    return CostWeights(rel, allowed)


def _preview(value, path: str):
    if isinstance(value, str):
        if value not in ("none", "wheelbase"):
            raise DesignError(path, value, "'none', 'wheelbase' or a look-ahead distance (m)")
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value >= 0:
        raise DesignError(path, value, "'none', 'wheelbase' or a look-ahead distance >= 0 (m)")
    return float(value)


def _parse_one(name: str, table: dict, path: str, vehicle) -> ControllerSpec:
    kind = table.get("type", name)
    if kind not in CONTROLLER_TYPES:
        raise DesignError(
            f"{path}.type", kind, "one of " + ", ".join(CONTROLLER_TYPES) + " (or a table named so)"
        )
    _unknown(table, _KEYS[kind], path)
    o: dict[str, Any] = {}
    if "dt" in table:
        o["dt"] = _num(table, "dt", path, positive=True, unit="s")
    if "wheels" in table:
        if table["wheels"] not in ("rigid", "unsprung"):
            raise DesignError(f"{path}.wheels", table["wheels"], "'rigid' or 'unsprung'")
        o["wheels"] = table["wheels"]
    if kind == "skyhook":
        for k in ("c_sky", "c_min", "c_max"):
            if k in table:
                o[k] = _num(table, k, path, nonneg=True, unit="N·s/m")
        if o.get("c_max", 1.0) <= 0:
            raise DesignError(f"{path}.c_max", o["c_max"], "a number > 0 (N·s/m)")
        if "c_min" in o and "c_max" in o and o["c_min"] > o["c_max"]:
            raise DesignError(f"{path}.c_min", o["c_min"], f"at most c_max = {o['c_max']:g}")
        if "stations" in table:
            o["stations"] = _stations(table["stations"], f"{path}.stations", vehicle.n_stations)
        if "force_limit" in table:
            o["force_limit"] = _num(table, "force_limit", path, positive=True, unit="N")
        if "bandwidth_hz" in table:
            o["bandwidth_hz"] = _num(
                table, "bandwidth_hz", path, positive=True, unit="Hz", allow_inf=True
            )
    if kind in ("lqr", "lqg", "mpc"):
        o["weights"] = _weights(table, path)
        if "preview" in table:
            o["preview"] = _preview(table["preview"], f"{path}.preview")
    if kind == "lqg":
        if "noise" in table:
            nz = _table(table["noise"], f"{path}.noise")
            _unknown(nz, _NOISE_KEYS, f"{path}.noise")
            o["noise"] = {k: _num(nz, k, f"{path}.noise", positive=True) for k in nz}
        if "road_class" in table:
            rc = table["road_class"]
            if not isinstance(rc, str) or rc not in tuple("ABCDEFGH"):
                raise DesignError(f"{path}.road_class", rc, "an ISO 8608 class 'A'..'H'")
            o["road_class"] = rc
        if "seed" in table:
            s = table["seed"]
            if isinstance(s, bool) or not isinstance(s, int):
                raise DesignError(f"{path}.seed", s, "an integer")
            o["seed"] = s
        if "process_noise" in table:
            o["process_noise"] = _num(table, "process_noise", path, nonneg=True, unit="m/s²")
    if kind == "mpc":
        if "horizon" in table:
            h = table["horizon"]
            if isinstance(h, bool) or not isinstance(h, int) or h < 1:
                raise DesignError(f"{path}.horizon", h, "an integer >= 1 (samples)")
            o["horizon"] = h
        if "solver" in table:
            if table["solver"] not in SOLVERS:
                raise DesignError(f"{path}.solver", table["solver"], "one of " + ", ".join(SOLVERS))
            o["solver"] = table["solver"]
        if "stroke" in table:
            o["stroke"] = _num(table, "stroke", path, positive=True, unit="m")
        if "solver_options" in table:
            o["solver_options"] = dict(_table(table["solver_options"], f"{path}.solver_options"))
    return ControllerSpec(name, kind, o)


def parse_controllers_section(table, keypath: str, base_dir, vehicle) -> dict:
    """Parse ``[controllers]`` into ``{name: ControllerSpec}`` (see the module docstring)."""
    table = _table(table, keypath)
    out = {}
    for name, sub in table.items():
        path = f"{keypath}.{name}"
        if not isinstance(name, str) or not name.replace("_", "").isalnum():
            raise DesignError(path, name, "a controller name of letters, digits and _")
        out[name] = _parse_one(name, _table(sub, path), path, vehicle)
    return out


def default_controller_specs() -> dict:
    """The comparison's controllers when a design names none.

    ``passive``; ``skyhook`` at the damper stations; ``lqr`` and ``mpc`` with a 3 m
    look-ahead preview (assumption: a look-ahead sensor); ``lqg`` with wheelbase preview
    and the default sensors. All with Bryson's-rule default weights.
    """
    return {
        "passive": ControllerSpec("passive", "passive"),
        "skyhook": ControllerSpec("skyhook", "skyhook"),
        "lqr": ControllerSpec("lqr", "lqr", {"preview": 3.0}),
        "lqg": ControllerSpec("lqg", "lqg"),
        "mpc": ControllerSpec("mpc", "mpc", {"preview": 3.0}),
    }


def build_controller(spec: ControllerSpec, design, actuator: ActuatorSpec | None = None):
    """The :class:`Controller` described by ``spec`` for ``design``.

    Parameters
    ----------
    spec : ControllerSpec
    design : Design or Vehicle
    actuator : ActuatorSpec, optional
        The active controllers' actuators; default :func:`actuator_for` the design.
    """
    vehicle = _split(design)[0]
    o = dict(spec.options)
    if spec.kind == "passive":
        return Passive(o.get("dt", 0.02))
    o.setdefault("wheels", default_wheels(vehicle))
    if spec.kind == "skyhook":
        return Skyhook(vehicle, name=spec.name, **o)
    actuator = actuator or actuator_for(design)
    if spec.kind == "lqr":
        return LQR(vehicle, actuator, name=spec.name, **o)
    if spec.kind == "lqg":
        return LQG(vehicle, actuator, name=spec.name, **o)
    if spec.kind == "mpc":
        return MPC(vehicle, actuator, name=spec.name, **o)
    raise DesignError("controller", spec.kind, "one of " + ", ".join(CONTROLLER_TYPES))


def controllers_for(design, names=None) -> dict[str, Controller]:
    """Controllers of a design (its ``[controllers]``, else the defaults), by name.

    Parameters
    ----------
    design : Design or Vehicle
        A bare Vehicle has the default controllers and actuators.
    names : iterable of str, optional
        Which to build (default all of the design's); ``"passive"`` is always available, and
        so are the semi-active laws :data:`SEMI_ACTIVE_LAWS` (on the design's ``[semi_active]``
        dampers, else :func:`default_semi_active`).
    """
    specs = dict(_split(design)[2] or {})
    if not specs:
        specs = default_controller_specs()
    specs.setdefault("passive", ControllerSpec("passive", "passive"))
    defaults = default_controller_specs()
    if names is None:
        names = list(specs)
    out = {}
    laws = [n for n in names if n in SEMI_ACTIVE_LAWS and n not in specs]
    semi = semi_active_controllers(design, laws=laws) if laws else {}
    for n in names:
        if n in semi:
            out[n] = semi[n]
            continue
        spec = specs.get(n) or defaults.get(n)
        if spec is None:
            known = sorted(set(specs)) + list(SEMI_ACTIVE_LAWS)
            raise DesignError("controllers", n, "one of " + ", ".join(known))
        out[n] = build_controller(spec, design)
    return out


# ---------------------------------------------------------------------------------------------
# [semi_active]
# ---------------------------------------------------------------------------------------------
#: Default semi-active range as multiples of the passive damper's average coefficient μ:
#: valve open (c_min) and closed (c_max) (assumption: CVD/MR dampers span about 0.1-0.2 μ to
#: 3-4 μ), and the valve bandwidth (Hz; CVD and MR valves respond in 5-15 ms).
DEFAULT_SEMI_ACTIVE = {"c_min": 0.2, "c_max": 3.5, "bandwidth_hz": 30.0}


def parse_semi_active_section(table, keypath: str, base_dir, vehicle) -> SemiActiveSpec:
    """Parse ``[semi_active]`` into a :class:`~tracksusp.semi_active_damper.SemiActiveSpec`.

    Keys (see the module docstring): ``stations`` (default the vehicle's damper stations, else
    all), ``c_min`` and ``c_max`` (N·s/m, required, ``0 < c_min ≤ c_max``), ``bandwidth_hz``
    (Hz, default ideal). Every error names ``semi_active.<key>``.
    """
    table = _table(table, keypath)
    _unknown(table, {"stations", "c_min", "c_max", "bandwidth_hz"}, keypath)
    n = vehicle.n_stations
    stations = (
        _stations(table["stations"], f"{keypath}.stations", n)
        if "stations" in table
        else (vehicle.damper_stations or tuple(range(1, n + 1)))
    )
    for key in ("c_min", "c_max"):
        if key not in table:
            raise DesignError(f"{keypath}.{key}", None, "a damping coefficient in N·s/m (missing)")
    c_min = _num(table, "c_min", keypath, positive=True, unit="N·s/m")
    c_max = _num(table, "c_max", keypath, positive=True, unit="N·s/m")
    if c_min > c_max:
        raise DesignError(f"{keypath}.c_min", c_min, f"at most c_max = {c_max:g} N·s/m")
    bw = (
        _num(table, "bandwidth_hz", keypath, positive=True, unit="Hz", allow_inf=True)
        if "bandwidth_hz" in table
        else math.inf
    )
    return semi_active_spec(stations, c_min, c_max, bw)


def default_semi_active(vehicle) -> SemiActiveSpec:
    """The semi-active dampers used when a design has no ``[semi_active]`` (assumption).

    At the vehicle's damper stations (all stations if it has none), with the range
    :data:`DEFAULT_SEMI_ACTIVE` times the mean passive coefficient μ (the average of
    compression and rebound over the damped stations; 15.85 kN·s/m for the M113: 3.2 to
    55.5 kN·s/m, 30 Hz).
    """
    damped = [s.damper for s in vehicle.stations if s.damper is not None]
    if damped:
        mu = float(np.mean([d.average for d in damped]))
    else:  # no damper: 30 % of critical damping of one station's spring on its share of mass
        k = float(np.mean(vehicle.stiffness))
        mu = 0.6 * math.sqrt(k * vehicle.sprung_mass / (2 * vehicle.n_stations))
    d = DEFAULT_SEMI_ACTIVE
    stations = vehicle.damper_stations or tuple(range(1, vehicle.n_stations + 1))
    return semi_active_spec(stations, d["c_min"] * mu, d["c_max"] * mu, d["bandwidth_hz"])


def semi_active_for(design) -> SemiActiveSpec:
    """The design's ``[semi_active]`` dampers, or :func:`default_semi_active` (a bare Vehicle
    too)."""
    vehicle = getattr(design, "vehicle", design)
    spec = getattr(design, "semi_active", None)
    return spec if isinstance(spec, SemiActiveSpec) else default_semi_active(vehicle)


# ---------------------------------------------------------------------------------------------
# the semi-active laws as named controllers
# ---------------------------------------------------------------------------------------------
#: The semi-active laws compared, in table order.
SEMI_ACTIVE_LAWS = ("onoff_skyhook", "skyhook_sa", "groundhook", "clipped_lqr", "mpc_sa")
#: Sample time of the clipped LQR (s): the coefficient is held between samples, so the
#: damper's force follows the LQR's only at the samples; 10 ms keeps it close.
CLIPPED_LQR_DT = 0.01
#: Options of the semi-active MPC over the design's MPC options: a 0.5 s horizon and DAQP. The
#: damper's bounds keep many constraints active, where DAQP beats the dual active-set solver:
#: on the 6-wheel Marder at its pitch resonance (8 s drive) DAQP with N = 25 took 2.8 s, the
#: dual solver 19.7 s (N = 25) and 86.6 s (N = 50), with the same absorbed power (to 1e-5
#: relative: the terminal cost is the LQR's cost-to-go); on the M113 0.8 s against 0.4 s.
SEMI_MPC_OPTIONS = {"horizon": 25, "solver": "daqp"}


def controller_options(design, name: str) -> dict:
    """The options of the design's controller ``name`` (or of the default one), a copy."""
    spec = (_split(design)[2] or {}).get(name) or default_controller_specs()[name]
    return dict(spec.options)


def semi_active_controllers(
    design, spec: SemiActiveSpec | None = None, laws=SEMI_ACTIVE_LAWS, wheels=None
) -> dict[str, Controller]:
    """The semi-active controllers of a design, by name (:data:`SEMI_ACTIVE_LAWS`); also what
    :func:`controllers_for` builds for these names.

    Parameters
    ----------
    design : Design or Vehicle
    spec : SemiActiveSpec, optional
        Default :func:`~tracksusp.active.spec.semi_active_for` the design.
    laws : iterable of str
        Which laws.
    wheels : {"rigid", "unsprung"}, optional
        Design model of the controllers; default the design's plant wheels.
    """
    vehicle = getattr(design, "vehicle", design)
    spec = spec or semi_active_for(design)
    if not isinstance(spec, SemiActiveSpec):
        raise DesignError("spec", spec, "a SemiActiveSpec")
    wheels = wheels or default_wheels(vehicle)
    force_scale = actuator_for(design).force_limit
    out: dict[str, Controller] = {}
    for law in laws:
        if law == "onoff_skyhook":
            out[law] = OnOffSkyhook(vehicle, spec, wheels=wheels)
        elif law == "skyhook_sa":
            out[law] = SkyhookDamper(vehicle, spec, wheels=wheels)
        elif law == "groundhook":
            out[law] = Groundhook(vehicle, spec, wheels=wheels)
        elif law == "clipped_lqr":
            o = controller_options(design, "lqr")
            o.update(dt=CLIPPED_LQR_DT, wheels=wheels)
            lqr = LQR(vehicle, design_actuator(spec, force_scale), name="lqr", **o)
            out[law] = ClippedLQR(lqr, spec, vehicle)
        elif law == "mpc_sa":
            o = controller_options(design, "mpc")
            o.pop("solver_options", None)
            o.update(SEMI_MPC_OPTIONS, wheels=wheels)
            out[law] = SemiActiveMPC(vehicle, spec, design_actuator(spec, force_scale), **o)
        else:
            raise DesignError("laws", law, "one of " + ", ".join(SEMI_ACTIVE_LAWS))
    return out
