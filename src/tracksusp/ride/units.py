"""Units of the ride metrics, in one place.

Both routes (:mod:`tracksusp.ride.drive` on a trajectory, :mod:`tracksusp.ride.spectral` from a
road PSD) name their metrics alike (``pitch_rms``, ``acc_driver_rms``, ``aw_driver``,
``absorbed_power_driver``, ``stroke_use[3]``...); a metric's unit is that of its stem.
"""

from __future__ import annotations

__all__ = ["METRIC_UNITS"]

#: Units of the metrics both routes produce (per-station and per-crew names share a unit).
METRIC_UNITS: dict[str, str] = {
    "pitch": "rad",
    "pitch_rate": "rad/s",
    "pitch_acc": "rad/s²",
    "bounce": "m",
    "bounce_acc": "m/s²",
    "acc": "m/s²",
    "aw": "m/s²",
    "vdv": "m/s^1.75",
    "mtvv": "m/s²",
    "absorbed_power": "W",
    "defl": "m",
    "stroke_use": "1 (fraction of the travel to the stop)",
    "bumpstop_time": "s",
    "bumpstop_count": "1",
    "liftoff_fraction": "1 (fraction of station-time)",
    "load_factor": "1 (peak station load / static load)",
    "load_factor_rms": "1 (r.m.s. dynamic load / static load)",
    "actuator_force": "N",
    "actuator_power": "W",
}
