"""The model ladder for the bundled M113, with the former lift-off law beside the new one.

A thin front end to :func:`tracksusp.study.fidelity.fidelity_ladder` (the table of the
report's model-fidelity section), with one extra rung: the nonlinear rigid model under the
former clipped lift-off law (``lift_off="clip"``), to show what the hanging-wheel law changes.
Not a test. Run: ``python benchmarks/fidelity_ladder.py``.
"""

from __future__ import annotations

import pandas as pd

from tracksusp.design import m113_design
from tracksusp.study.fidelity import RUNGS, Rung, fidelity_ladder

CLIPPED = Rung(
    "nonlinear rigid, clipped lift-off (old)",
    "the former lift-off law: force max(0, F), the road driving a lifted wheel's damper",
    {"model": "nonlinear", "wheels": "rigid", "lift_off": "clip"},
)


def main() -> None:
    rungs = (RUNGS[0], CLIPPED, *RUNGS[1:])
    table = fidelity_ladder(m113_design(), rungs=rungs, ride_speed=False)
    cols = ["road", "model", "pitch_rms_deg", "acc_driver_rms", "absorbed_power_w",
            "liftoff_fraction"]  # fmt: skip
    with pd.option_context("display.width", 200, "display.max_colwidth", 60):
        print(table[cols].to_string(index=False, float_format=lambda x: f"{x:.4g}"))


if __name__ == "__main__":
    main()
