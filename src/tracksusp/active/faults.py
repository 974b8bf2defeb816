"""Imperfect sensors, preview and actuators, as a wrapper around any controller.

:class:`Perturbed` wraps a :class:`~tracksusp.controller.Controller` and changes what it sees
and what its actuators do, without touching the controller itself:

* **sensor error** (:class:`SensorError`): white noise (a fresh draw every controller sample)
  and a constant bias added to the fields of the :class:`~tracksusp.controller.Measurement`
  (``x``, ``defl``, ``defl_dot``, ``hull_acc``, ``force``, ``w``, ``wdot``), or to single
  states of ``x`` by name (``"phi"``, ``"phi_dot"``...). A controller with its own sensor
  model (LQG) keeps its own noise too: the error here is what its sensors get wrong beyond it.
* **preview error** (:class:`PreviewError`): white noise on the road heights the look-ahead
  sensor reports, and a distance error ``δ`` (m): the sensor reports the road ``δ`` further
  ahead than where it says (``preview(τ)`` returns the road at ``τ + δ/V``; ``δ > 0`` shows
  every bump ``δ`` early). Look-ahead times are held at 0 from below: a negative error cannot
  show the road behind a station, which reports the road under it now.
* **a failed actuator** (:class:`ActuatorFailure`) from a time on: ``"zero"`` (its command is
  0, so it delivers no force) or ``"stuck"`` (it holds the command of the sample at which it
  fails). In the bounce–pitch controller model an actuator stands for the pair at a station
  (both sides); a failure there takes out both (the symmetric case; one side alone needs
  the roll model). A failure at a station the controller does not drive changes nothing.
* **actuator bandwidth** (``bandwidth_hz``): the plant's actuators get this first-order lag
  (:class:`~tracksusp.controller.ActuatorSpec`) while the controller keeps the one it was
  designed for (a slower actuator than designed).

Random draws are reproducible: each error has its own seed, and the generators restart on
:meth:`Perturbed.reset` (the simulator calls it before every run). With no error given the
wrapper passes the measurement and the command through unchanged: the run is the nominal run,
bit for bit.

Reference error levels (:data:`REFERENCE_NOISE`, :data:`REFERENCE_BIAS`) scale with one number
each in the robustness study (:func:`sensor_error`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from tracksusp.controller import Controller, Measurement
from tracksusp.errors import DesignError, check_nonnegative, check_positive
from tracksusp.geometry import hull_geometry
from tracksusp.linear import linear_model
from tracksusp.signals import unit
from tracksusp.vehicle import Vehicle

__all__ = [
    "MEASURED_FIELDS",
    "REFERENCE_NOISE",
    "REFERENCE_BIAS",
    "SensorError",
    "PreviewError",
    "ActuatorFailure",
    "Perturbed",
    "sensor_error",
]

#: Measurement fields a sensor error may act on, in the order noise is drawn.
MEASURED_FIELDS = ("x", "defl", "defl_dot", "hull_acc", "force", "w", "wdot")

#: Reference sensor noise (standard deviation per controller sample), by field and unit
#: (assumptions: MEMS gyro 0.002 rad/s and accelerometer 0.05 m/s² as the LQG's defaults;
#: hull height and attitude from an inertial estimate 1 mm, 1 mrad; velocities 0.01 m/s;
#: deflection potentiometers 0.5 mm, their rate 0.01 m/s; load cells 20 N).
REFERENCE_NOISE: dict = {
    "x": {"m": 1e-3, "rad": 1e-3, "m/s": 0.01, "rad/s": 0.002},
    "defl": 0.5e-3,
    "defl_dot": 0.01,
    "hull_acc": {"m/s²": 0.05, "rad/s²": 0.02},
    "force": 20.0,
}

#: Reference sensor bias (assumptions: an attitude reference mounted 0.01 rad = 0.57° off, a
#: gyro offset of 0.002 rad/s, deflection potentiometers zeroed 2 mm off).
REFERENCE_BIAS: dict = {
    "x": {"rad": 0.01, "rad/s": 0.002},
    "defl": 2e-3,
}


def _scaled(table: dict, k: float) -> dict:
    return {
        key: ({u: k * v for u, v in val.items()} if isinstance(val, dict) else k * val)
        for key, val in table.items()
    }


@dataclass(frozen=True)
class SensorError:
    """Noise and bias on the measurement (see the module docstring).

    Parameters
    ----------
    noise, bias : mapping
        Key: a field of :data:`MEASURED_FIELDS` or a state name of ``Measurement.x``
        (``"phi"``). Value: a number (every element, SI), a sequence (one per element), or a
        mapping from unit to number (``{"rad": 0.01}``: the elements in radians).
        ``noise`` holds standard deviations per controller sample.
    seed : int
        Seed of the noise generator.
    """

    noise: Mapping = field(default_factory=dict)
    bias: Mapping = field(default_factory=dict)
    seed: int = 0

    def __post_init__(self):
        for what in ("noise", "bias"):
            table = getattr(self, what)
            if not isinstance(table, Mapping):
                raise DesignError(f"sensor.{what}", table, "a mapping of field or state to value")
            object.__setattr__(self, what, dict(table))

    @property
    def is_zero(self) -> bool:
        """True when neither noise nor bias has a non-zero entry."""
        return not any(_any_nonzero(v) for t in (self.noise, self.bias) for v in t.values())


def _any_nonzero(v) -> bool:
    if isinstance(v, Mapping):
        return any(_any_nonzero(x) for x in v.values())
    return bool(np.any(np.asarray(v, dtype=float) != 0.0))


def sensor_error(noise_level: float = 0.0, bias_level: float = 0.0, seed: int = 0) -> SensorError:
    """The reference sensor error scaled: ``noise_level``·:data:`REFERENCE_NOISE` and
    ``bias_level``·:data:`REFERENCE_BIAS` (dimensionless levels; 0 = perfect sensors)."""
    n = check_nonnegative("sensor_noise", noise_level)
    b = float(bias_level)
    if not math.isfinite(b):
        raise DesignError("sensor_bias", bias_level, "a finite level")
    return SensorError(
        _scaled(REFERENCE_NOISE, n) if n else {}, _scaled(REFERENCE_BIAS, b) if b else {}, seed
    )


@dataclass(frozen=True)
class PreviewError:
    """Errors of the look-ahead sensor (see the module docstring).

    Parameters
    ----------
    height_noise : float
        Standard deviation of white noise on every previewed road height (m).
    distance_error : float
        The sensor reports the road this far further ahead than it says (m).
    seed : int
        Seed of the noise generator.
    """

    height_noise: float = 0.0
    distance_error: float = 0.0
    seed: int = 0

    def __post_init__(self):
        check_nonnegative("preview.height_noise", self.height_noise, "m")
        if not math.isfinite(self.distance_error):
            raise DesignError(
                "preview.distance_error", self.distance_error, "a finite distance (m)"
            )

    @property
    def is_zero(self) -> bool:
        return self.height_noise == 0.0 and self.distance_error == 0.0


#: Failure modes of :class:`ActuatorFailure`.
FAILURE_MODES = ("zero", "stuck")


@dataclass(frozen=True)
class ActuatorFailure:
    """One failed actuator (the pair at ``station`` in the bounce–pitch model).

    Parameters
    ----------
    station : int
        1-based station.
    mode : {"zero", "stuck"}
        No force from ``time`` on, or the command of the sample at ``time`` held for ever.
    time : float
        When it fails (s, ≥ 0).
    """

    station: int
    mode: str = "zero"
    time: float = 0.0

    def __post_init__(self):
        if isinstance(self.station, bool) or not isinstance(self.station, int) or self.station < 1:
            raise DesignError("failure.station", self.station, "a station number (1-based)")
        if self.mode not in FAILURE_MODES:
            raise DesignError("failure.mode", self.mode, "one of " + ", ".join(FAILURE_MODES))
        check_nonnegative("failure.time", self.time, "s")

    @property
    def label(self) -> str:
        """``"zero@3"`` or ``"stuck@3"`` (mode at station)."""
        return f"{self.mode}@{self.station}"


class Perturbed(Controller):
    """A controller seen through imperfect sensors and preview, driving imperfect actuators.

    Parameters
    ----------
    controller : Controller
        The controller as designed (not modified).
    vehicle : Vehicle
        The simulated vehicle (for the names of the states and corners of ``controller``'s
        model; a load case moves the stations, not their order).
    sensor : SensorError, optional
    preview : PreviewError, optional
    failure : ActuatorFailure, optional
    bandwidth_hz : float, optional
        The plant's actuator bandwidth (Hz, ``inf`` ideal); default the controller's.
    name : str, optional
        Name in tables; default the controller's.

    Attributes
    ----------
    inner : Controller
        The wrapped controller.
    failed : tuple of int
        Indices of the failed actuators in the controller's force vector (empty if none).
    """

    def __init__(
        self,
        controller: Controller,
        vehicle: Vehicle,
        *,
        sensor: SensorError | None = None,
        preview: PreviewError | None = None,
        failure: ActuatorFailure | None = None,
        bandwidth_hz: float | None = None,
        name: str | None = None,
    ):
        if not isinstance(controller, Controller):
            raise DesignError("controller", controller, "a tracksusp Controller")
        for what, value, kind in (
            ("sensor", sensor, SensorError),
            ("preview", preview, PreviewError),
            ("failure", failure, ActuatorFailure),
        ):
            if value is not None and not isinstance(value, kind):
                raise DesignError(what, value, f"a {kind.__name__} or None")
        self.inner = controller
        self.name = name or controller.name
        self.dt = controller.dt
        self.dofs = tuple(controller.dofs)
        self.wheels = controller.wheels
        act = controller.actuator
        if act is not None and bandwidth_hz is not None:
            bw = float(bandwidth_hz)
            if bw != math.inf:
                check_positive("bandwidth_hz", bw, "Hz")
            act = dataclasses.replace(act, bandwidth_hz=bw)
        self.actuator = act
        self.sensor = None if sensor is None or sensor.is_zero else sensor
        self.preview_error = None if preview is None or preview.is_zero else preview
        self.failure = failure
        self.failed: tuple[int, ...] = ()
        self._states: tuple[str, ...] = ()
        self._coords: tuple[str, ...] = ()
        if act is not None:
            geo = hull_geometry(vehicle, self.dofs)
            if failure is not None and not 1 <= failure.station <= vehicle.n_stations:
                raise DesignError(
                    "failure.station", failure.station, f"a station from 1 to {vehicle.n_stations}"
                )
            ctrl_act = [c for c in range(geo.n_corners) if geo.station[c] + 1 in act.stations]
            if failure is not None:
                self.failed = tuple(
                    j for j, c in enumerate(ctrl_act) if geo.station[c] + 1 == failure.station
                )
            if self.sensor is not None:
                model = linear_model(vehicle, self.dofs, self.wheels, act.stations)
                self._states = tuple(model.system.state_labels)
                self._coords = geo.coords
        self._resolved: dict | None = None
        self.reset()

    # ---- the wrapper ------------------------------------------------------------------------
    def reset(self) -> None:
        self.inner.reset()
        self._rng = np.random.default_rng(self.sensor.seed if self.sensor else 0)
        self._prng = np.random.default_rng(self.preview_error.seed if self.preview_error else 0)
        self._stuck: np.ndarray | None = None

    def stats(self) -> dict:
        return self.inner.stats()

    def force(self, m: Measurement) -> np.ndarray:
        f = np.array(self.inner.step(self.perturb(m)), dtype=float)
        fail = self.failure
        if self.failed and m.t >= fail.time - 1e-9 * max(self.dt, 1.0):
            idx = list(self.failed)
            if fail.mode == "zero":
                f[idx] = 0.0
            else:
                if self._stuck is None:
                    self._stuck = f[idx].copy()
                f[idx] = self._stuck
        return f

    def perturb(self, m: Measurement) -> Measurement:
        """The measurement as the wrapped controller sees it (``m`` itself without errors)."""
        if self.sensor is None and self.preview_error is None:
            return m
        changes = {}
        if self.sensor is not None:
            if self._resolved is None:
                self._resolved = self._resolve(m)
            for name in MEASURED_FIELDS:
                if name not in self._resolved:
                    continue
                std, bias = self._resolved[name]
                value = np.asarray(getattr(m, name), dtype=float) + bias
                if np.any(std):
                    value = value + std * self._rng.standard_normal(std.shape)
                changes[name] = value
        if self.preview_error is not None:
            changes["preview"] = self._preview(m)
        return dataclasses.replace(m, **changes)

    def _preview(self, m: Measurement):
        true_preview, pe, rng = m.preview, self.preview_error, self._prng
        shift = pe.distance_error / m.speed

        def preview(tau):
            tau = np.atleast_1d(np.asarray(tau, dtype=float))
            w, wd = true_preview(tau + shift)
            if pe.height_noise > 0.0:
                w = np.asarray(w, dtype=float)
                w = w + pe.height_noise * rng.standard_normal(w.shape)
            return w, wd

        return preview

    def _element_names(self, name: str, n: int) -> list[str]:
        if name == "x":
            return list(self._states)
        if name == "hull_acc":
            return [f"{c}_acc" for c in self._coords][:n]
        base = "u" if name == "force" else name
        return [f"{base}[{i + 1}]" for i in range(n)]

    def _resolve(self, m: Measurement) -> dict:
        """Per field, the arrays (std, bias) of its length, from the SensorError's keys."""
        out: dict = {}
        s = self.sensor
        for what, table in (("noise", s.noise), ("bias", s.bias)):
            for key, val in table.items():
                if key in MEASURED_FIELDS:
                    fieldname, rows = key, None
                elif key in self._states:
                    fieldname, rows = "x", [self._states.index(key)]
                else:
                    raise DesignError(
                        f"sensor.{what}.{key}",
                        val,
                        "a measurement field ("
                        + ", ".join(MEASURED_FIELDS)
                        + ") or a state of the controller's model ("
                        + ", ".join(self._states)
                        + ")",
                    )
                n = np.asarray(getattr(m, fieldname)).size
                std, bias = out.get(fieldname, (np.zeros(n), np.zeros(n)))
                arr = std if what == "noise" else bias
                idx = list(range(n)) if rows is None else rows
                arr[idx] += self._values(val, fieldname, idx, n, f"sensor.{what}.{key}")
                out[fieldname] = (std, bias)
        for fieldname, (std, _) in out.items():
            if np.any(std < 0):
                raise DesignError(f"sensor.noise.{fieldname}", std.tolist(), "values >= 0")
        return out

    def _values(self, val, fieldname: str, idx: list[int], n: int, path: str) -> np.ndarray:
        if isinstance(val, Mapping):
            names = self._element_names(fieldname, n)
            out = np.zeros(len(idx))
            for j, i in enumerate(idx):
                u = unit(names[i]) if i < len(names) else ""
                out[j] = float(val.get(u, 0.0))
            return out
        arr = np.asarray(val, dtype=float)
        if arr.ndim == 0:
            return np.full(len(idx), float(arr))
        if arr.shape != (len(idx),):
            raise DesignError(path, list(np.ravel(arr)), f"a number or {len(idx)} numbers")
        return arr
