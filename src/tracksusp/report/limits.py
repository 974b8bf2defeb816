"""Limits the report applies (avoidance charts, speed bands, the assumptions table)."""

from __future__ import annotations

__all__ = ["PITCH_LIMIT_DEG", "DRIVER_ACC_LIMIT"]

#: Pitch amplitude limit (degrees): the paper gives 3°–5° as the usual maximum.
PITCH_LIMIT_DEG = 3.0
#: Steady-state vertical acceleration amplitude limit at the driver (m/s²): 0.3 g, a report choice.
DRIVER_ACC_LIMIT = 0.3 * 9.80665
