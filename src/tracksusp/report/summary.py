"""The summary box at the top of a report: the few numbers a reader wants first.

Made from the numbers the sections already recorded in ``ctx.metrics`` (nothing is computed
here): the natural frequencies of the coupled model, the forbidden speeds on the paper's sine
road, the 6 W ride-limited speeds, the controller with the largest reduction, the best
semi-active damper law, each controller's robustness (worst ratio to nominal, disk margin), and the first of
the sections' warnings (``ctx.metrics[section]["warnings"]``). A section that was not built
leaves its line out.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["summary_items", "BEST_METRIC"]

#: The reduction the best controller is chosen by (mean over the comparison's road cases).
BEST_METRIC = "absorbed_power_reduction"


def _bands(bands) -> str:
    return ", ".join(f"{a:.1f}–{b:.1f}" for a, b in bands) + " km/h" if bands else "none"


def _speed(value, status: str | None, top: float | None) -> str:
    if value is not None and not (isinstance(value, float) and math.isnan(value)):
        if math.isfinite(value):
            return f"{value:.1f} km/h"
    if status == "exceeded":
        return "exceeded at the lowest speed"
    return f"not reached up to {top:.0f} km/h" if top else "not reached"


def _frequencies(m: dict, out: list, record: dict) -> None:
    modes = (m.get("paper") or {}).get("coupled_modes")
    if not modes:
        return
    record["natural_frequencies_hz"] = {k: v["f_n_hz"] for k, v in modes.items()}
    record["damping_ratios"] = {k: v["zeta"] for k, v in modes.items()}
    text = "; ".join(
        f"{name} {v['f_n_hz']:.3g} Hz (ζ = {v['zeta']:.2f}, damped {v['f_d_hz']:.3g} Hz)"
        for name, v in modes.items()
    )
    out.append(("Natural frequencies", text + " — coupled linear model, rigid wheels."))


def _forbidden(m: dict, out: list, record: dict) -> None:
    f = m.get("frequency") or {}
    road = f.get("paper_road")
    if not road:
        return
    record["paper_road_forbidden_kmh"] = road["forbidden_kmh"]
    text = (
        f"pitch above {f['pitch_limit_deg']:g}°: {_bands(road['forbidden_kmh'])} (peak "
        f"{road['peak_pitch_deg']:.2f}° at {road['peak_speed_kmh']:.1f} km/h); driver "
        f"acceleration above {f['driver_acc_limit']:.2f} m/s²: "
        f"{_bands(road['driver_acc_forbidden_kmh'])}; searched 0–{road['max_speed_kmh']:.0f} km/h."
    )
    out.append(
        (
            f"Forbidden speeds on the paper's road (sine, h = {road['height']:g} m, "
            f"a = {road['wavelength']:g} m)",
            text,
        )
    )


def _ride_speeds(m: dict, out: list, record: dict) -> None:
    parts = []
    ride = m.get("ride") or {}
    speeds = ride.get("ride_limited_speed_kmh") or {}
    status = ride.get("ride_limited_speed_status") or {}
    top = ride.get("speed_range_kmh", [None, None])[1]
    passive = {k.split("|")[0]: v for k, v in speeds.items() if k.endswith("|6 W")}
    shown = [c for c in "CDE" if c in passive]
    if shown:
        record["passive_6w_kmh"] = {c: passive[c] for c in shown}
        parts.append(
            "passive, linear frequency-domain route: "
            + ", ".join(
                f"class {c} {_speed(passive[c], status.get(f'{c}|6 W'), top)}" for c in shown
            )
        )
    nr = m.get("nrmm") or {}
    if nr.get("ride"):
        hi = (nr.get("speed_range_kmh") or [None, None])[1]
        parts.append(
            f"NRMM courses ({nr.get('model', '')}): "
            + ", ".join(
                f"{r['rms_in']:.1f} in RMS {_speed(r['speed_kmh'], r['status'], hi)}"
                for r in nr["ride"]
            )
        )
    active = (m.get("active") or {}).get("ride_speed") or []
    a_top = (m.get("active") or {}).get("ride_speed_range_kmh", [None, None])[1]
    by_class: dict[str, list] = {}
    for r in active:
        by_class.setdefault(r["road_class"], []).append(r)
    for cls, rows in by_class.items():
        parts.append(
            f"class {cls}, nonlinear time route: "
            + ", ".join(
                f"{r['controller']} {_speed(r['speed_kmh'], r['status'], a_top)}" for r in rows
            )
        )
    if parts:
        out.append(
            ("6 W ride-limited speed (absorbed power at the driver)", "; ".join(parts) + ".")
        )


def _best(m: dict, out: list, record: dict) -> None:
    rows = (m.get("active") or {}).get("comparison") or []
    means: dict[str, list[float]] = {}
    pitch: dict[str, list[float]] = {}
    for r in rows:
        if r["controller"] == "passive":
            continue
        v, p = r.get(BEST_METRIC), r.get("pitch_acc_reduction")
        if v is not None and math.isfinite(v):
            means.setdefault(r["controller"], []).append(v)
        if p is not None and math.isfinite(p):
            pitch.setdefault(r["controller"], []).append(p)
    if not means:
        return
    mean = {k: sum(v) / len(v) for k, v in means.items()}
    best = max(mean, key=lambda k: mean[k])
    ties = [k for k in mean if k != best and mean[best] - mean[k] < 0.005]
    n = len(means[best])
    pm = sum(pitch.get(best, [math.nan])) / max(1, len(pitch.get(best, [])))
    record["best_controller"] = best
    record["best_reduction"] = mean[best]
    record["best_pitch_acc_reduction"] = pm
    text = (
        f"**{best}**: absorbed power at the driver {100 * mean[best]:.0f} % lower than passive, "
        f"pitch acceleration r.m.s. {100 * pm:.0f} % lower (means over the {n} road cases of the "
        "active-suspension section)"
        + (f"; {', '.join(ties)} within half a percentage point" if ties else "")
        + "."
    )
    out.append(("Best controller", text))


def _semi_active(m: dict, out: list, record: dict) -> None:
    rows = [
        r
        for r in (m.get("semiactive") or {}).get("comparison") or []
        if r.get("kind") == "semi-active"
    ]
    means: dict[str, list[float]] = {}
    power: dict[str, list[float]] = {}
    for r in rows:
        v = r.get(BEST_METRIC)
        if v is not None and math.isfinite(v):
            means.setdefault(r["controller"], []).append(v)
            p = r.get("dissipated_power")
            if p is not None and math.isfinite(p):
                power.setdefault(r["controller"], []).append(p)
    if not means:
        return
    mean = {k: sum(v) / len(v) for k, v in means.items()}
    best = max(mean, key=lambda k: mean[k])
    record["best_semi_active"] = best
    record["best_semi_active_reduction"] = mean[best]
    dissipated = power.get(best) or [math.nan]
    out.append(
        (
            "Best semi-active damper law",
            f"**{best}**: absorbed power at the driver {100 * mean[best]:.0f} % lower than "
            f"passive (mean over {len(means[best])} road cases), the dampers dissipating "
            f"{min(dissipated) / 1e3:.1f}–{max(dissipated) / 1e3:.1f} kW (no actuator power).",
        )
    )


def _robustness(m: dict, out: list, record: dict) -> None:
    r = m.get("robustness") or {}
    worst = r.get("worst_pitch_acc_ratio") or {}
    worst = {
        k: v for k, v in worst.items() if k != "passive" and v is not None and math.isfinite(v)
    }
    if not worst:
        return
    most = max(worst, key=lambda k: worst[k])
    least = min(worst, key=lambda k: worst[k])
    dm = r.get("min_disk_margin") or {}
    text = (
        f"worst pitch acceleration against its own nominal run: **{most}** ×{worst[most]:.2f} "
        f"(least robust), **{least}** ×{worst[least]:.2f} (most robust); "
        f"{r.get('unstable_loops', 0)} unstable linear loops, {r.get('failed_runs', 0)} failed runs"
    )
    if dm:
        k = min(dm, key=lambda k: dm[k])
        text += f"; smallest disk margin α = {dm[k]:.2f} ({k.replace('/', ', ')})"
    out.append(("Robustness", text + "."))


def _warnings(m: dict, out: list, record: dict) -> None:
    warnings = [w for sec in m.values() if isinstance(sec, dict) for w in sec.get("warnings") or []]
    if warnings:
        record["warnings"] = warnings
        more = f" (and {len(warnings) - 1} more)" if len(warnings) > 1 else ""
        out.append(("Warnings", f"{warnings[0]}{more}: see the boxes in the sections."))


def summary_items(metrics: dict[str, Any]) -> tuple[list[tuple[str, str]], dict[str, Any]]:
    """The summary box of a report built with ``metrics``.

    Parameters
    ----------
    metrics : dict
        ``ctx.metrics`` after the sections ran.

    Returns
    -------
    items : list of (str, str)
        (label, text) lines of the box, in order.
    record : dict
        The numbers shown (for ``metrics.json``).
    """
    out: list[tuple[str, str]] = []
    record: dict[str, Any] = {}
    for part in (
        _frequencies,
        _forbidden,
        _ride_speeds,
        _best,
        _semi_active,
        _robustness,
        _warnings,
    ):
        part(metrics, out, record)
    record["items"] = [{"label": k, "text": v} for k, v in out]
    return out, record
