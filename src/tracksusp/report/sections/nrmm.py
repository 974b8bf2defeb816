"""Report section: the NRMM ride (6 W) and shock (2.5 g) limited speeds on measured terrain."""

from __future__ import annotations

import pandas as pd

from tracksusp.errors import DesignError
from tracksusp.plots.nrmm import plot_nrmm
from tracksusp.report.blocks import ReportContext, Section
from tracksusp.study.nrmm import RIDE_LIMIT_W, SHOCK_FILTER_HZ, SHOCK_LIMIT_G, nrmm

__all__ = ["nrmm_section", "QUICK_TOL_KMH"]

#: Speed tolerance of the searches in a quick report (km/h); the full report uses 0.25 km/h.
QUICK_TOL_KMH = 2.0


def _speed_text(status: str, speed: float, lo: float, hi: float) -> str:
    if status == "found":
        return f"{speed:.1f}"
    return f"not reached up to {hi:g}" if status == "not_reached" else f"exceeded at {lo:g}"


def _shown(df: pd.DataFrame, size: str, label: str, value: str, value_label: str):
    return pd.DataFrame(
        {
            "course": df["course"],
            f"{label} (in)": df[f"{size}_in"],
            f"{label} (mm)": df[f"{size}_mm"],
            "limiting speed (km/h)": [
                _speed_text(st, sp, lo, hi)
                for st, sp, lo, hi in zip(
                    df["status"],
                    df["speed_kmh"],
                    df["speed_min_kmh"],
                    df["speed_max_kmh"],
                    strict=True,
                )  # fmt: skip
            ],
            value_label: df[value],
            "drives": df["evaluations"],
        }
    )


def nrmm_section(ctx: ReportContext) -> Section:
    """The NRMM tests: ride-limited speed on the KRC RMS courses, shock-limited speed over the
    half-rounds (charts, tables, ``ctx.metrics["nrmm"]``)."""
    v = ctx.vehicle
    s = Section("NRMM ride and shock tests on measured terrain")
    tol = QUICK_TOL_KMH if ctx.quick else 0.25
    ctx.progress(f"  nrmm: 3 ride courses and 6 half-rounds, searches to {tol:g} km/h")
    try:
        r = nrmm(v, tol_kmh=tol)
    except DesignError as exc:
        s.text(f"The NRMM courses were not found ({exc}); section skipped.")
        ctx.metrics["nrmm"] = None
        return s
    lo, hi = r.speed_range_kmh
    s.text(
        "The two classic tracked-vehicle tests of the NATO Reference Mobility Model on the "
        "OpenCRG courses shipped with tracksusp (Project Chrono, BSD-3-Clause): the **ride-"
        f"limited speed**, the lowest speed at which the driver's absorbed power over the "
        f"304.8 m undulated section of a Keweenaw Research Center RMS course reaches "
        f"{RIDE_LIMIT_W:g} W, and the **shock-limited speed**, the lowest speed at which the "
        f"driver's peak vertical acceleration ({SHOCK_FILTER_HZ:g} Hz low-pass) over a "
        f"half-round obstacle reaches {SHOCK_LIMIT_G:g} g. Model: *{r.model}*. Speeds searched "
        f"{lo:g}–{hi:g} km/h to {r.tol_kmh:g} km/h (one definition: "
        "`tracksusp.study.limits.first_crossing`)."
    )
    s.figure(
        "nrmm",
        plot_nrmm(r),
        f"NRMM tests ({r.model}): left, the {RIDE_LIMIT_W:g} W ride-limited speed against "
        f"the RMS roughness of each course; right, the {SHOCK_LIMIT_G:g} g shock-limited speed "
        "against the half-round height. Filled: found; open up-triangle: not reached within "
        f"{hi:g} km/h; open down-triangle: exceeded at {lo:g} km/h.",
    )
    s.table(
        "nrmm_ride",
        _shown(r.ride, "rms", "RMS roughness", "power_w", "absorbed power (W)"),
        f"Ride-limited speed ({RIDE_LIMIT_W:g} W absorbed power at the driver), {r.model}. "
        "Absorbed power: the limit when found, the largest seen when not reached.",
        floatfmt="{:.3g}",
        data=r.ride,
    )
    s.table(
        "nrmm_shock",
        _shown(r.shock, "height", "obstacle height", "peak_g", "peak acceleration (g)"),
        f"Shock-limited speed ({SHOCK_LIMIT_G:g} g peak driver acceleration), {r.model}.",
        floatfmt="{:.3g}",
        data=r.shock,
    )
    ctx.metrics["nrmm"] = r.to_dict()
    return s
