"""The model ladder for the bundled M113: what each modelled element changes (not a test).

For three roads -- the paper's sine road (h = 0.1 m, a = 8 m) at the pitch resonance speed,
ISO 8608 class D (the design's ``class_d`` road, 60 s) at 30 km/h and the design's half-round
bump at 20 km/h -- and each rung of the ladder:

1. linear, rigid wheels (the paper's model);
2. nonlinear, rigid wheels, the former lift-off law (``lift_off="clip"``: force max(0, F) at
   the road's deflection, the road driving a lifted wheel's damper);
3. nonlinear, rigid wheels, hanging wheels (the light-wheel limit, the default);
4. nonlinear, unsprung wheels with contact stiffness and damping (the design's values);
5. + the wheel envelope (``envelope=True``);
6. + the track (``track=True``: belt tension at the end stations, shoe bridging);

it prints pitch r.m.s. (deg), the driver's vertical acceleration r.m.s. (m/s²) and absorbed
power at the driver (W), with the first second left out on the random road and 4 s on the
sine road (start transient). On the bump the design's road is already the wheel-centre path
(``HalfRound(wheel_radius=0.305)``); rungs 5-6 drive the bare obstacle through the envelope
instead (which should land near rung 4). Rung 3 is also shown at a 0.25 ms step on the bump
(a check of the default 1 ms step through the touchdowns of hanging wheels).

Run: ``python benchmarks/fidelity_ladder.py``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

import tracksusp
from tracksusp.design import m113_design
from tracksusp.linear.phasor import road_phasors
from tracksusp.ride.drive import ride_metrics
from tracksusp.road import SineRoad


def resonance_speed(v, wavelength: float) -> float:
    """Speed (m/s) of the largest linear pitch response on a sine road of ``wavelength``."""
    sp = np.linspace(3.0, 15.0, 1201)
    H = road_phasors(v, ["pitch"], sp, wavelength)["pitch"]
    return float(sp[np.argmax(np.abs(H))])


RUNGS = [
    ("linear rigid", dict(model="linear")),
    ("nonlinear rigid, clipped lift-off (old)", dict(model="nonlinear", lift_off="clip")),
    ("nonlinear rigid, hanging wheels", dict(model="nonlinear")),
    ("nonlinear unsprung + contact damping", dict(model="nonlinear", wheels="unsprung")),
    ("  + envelope", dict(model="nonlinear", wheels="unsprung", envelope=True)),
    ("  + track", dict(model="nonlinear", wheels="unsprung", envelope=True, track=True)),
]


def main() -> None:
    design = m113_design()
    v = design.vehicle
    roads = design.roads
    v_res = resonance_speed(v, 8.0)
    bump = roads["bump"].road
    cases = [
        (f"sine h=0.1 a=8 at {v_res * 3.6:.1f} km/h", SineRoad(0.1, 8.0), v_res, 12.0, 4.0, None),
        ("ISO class D at 30 km/h (60 s)", roads["class_d"].road, 30 / 3.6, 60.0, 1.0, None),
        ("bump r=0.15 m at 20 km/h", bump, 20 / 3.6, 8.0, 0.0, dataclasses.replace(bump, wheel_radius=0.0)),
    ]  # fmt: skip
    print(f"{'road':40s} {'model':42s} {'pitch rms':>10s} {'acc rms':>9s} {'AP':>8s} {'lift':>6s}")
    print(f"{'':40s} {'':42s} {'(deg)':>10s} {'(m/s²)':>9s} {'(W)':>8s} {'(%)':>6s}")
    for name, road, V, T, settle, bare in cases:
        rows = list(RUNGS)
        if bare is not None:
            rows.insert(3, ("nonlinear rigid, hanging, 0.25 ms step", dict(model="nonlinear", step=2.5e-4)))  # fmt: skip
        for label, opts in rows:
            r = bare if (bare is not None and opts.get("envelope")) else road
            tr = tracksusp.simulate(v, r, V, T, **opts)
            m = ride_metrics(tr, v, settle=settle)
            print(
                f"{name:40s} {label:42s} {np.degrees(m['pitch_rms']):10.4f} "
                f"{m['acc_driver_rms']:9.4f} {m['absorbed_power_driver']:8.3f} "
                f"{100 * m['liftoff_fraction']:6.2f}"
            )
        print()


if __name__ == "__main__":
    main()
