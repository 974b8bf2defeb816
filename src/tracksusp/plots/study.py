"""Figures of the studies: the paper's Figs. 13–16, sweep curves, ride-limited speed charts.

Each function takes computed results (:class:`tracksusp.paper.study.FigureData`, a sweep DataFrame,
a :func:`tracksusp.study.ride_speed_table`) and returns a ``matplotlib.figure.Figure``; degrees
and km/h appear only in the labels.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from tracksusp.plots.legend import legend_below, legend_right

__all__ = ["plot_paper_figure", "plot_sweep", "plot_ride_speed"]

_DEG = 180.0 / math.pi


def _value_label(parameter: str, value: float) -> tuple[str, float]:
    """Legend text and the value in display units."""
    if parameter == "speed":
        return f"V = {3.6 * value:.0f} km/h", 3.6 * value
    if parameter == "damping":
        return f"μ = {value / 1e3:.3g} kN·s/m", value / 1e3
    if parameter == "road_height":
        return f"h = {1e3 * value:.0f} mm", 1e3 * value
    if parameter == "stiffness_scale":
        return f"{value:g} × C", value
    return f"{parameter} = {value:g}", value


_AXIS = {
    "speed": ("speed V (km/h)", 3.6),
    "damping": ("damper coefficient μ (kN·s/m)", 1e-3),
    "road_height": ("road height h (mm)", 1e3),
    "stiffness_scale": ("wheel rate C / C_M113", 1.0),
}


def plot_paper_figure(data) -> Figure:
    """One of the paper's Figs. 13–16: pitch time histories and the steady-state summary.

    Parameters
    ----------
    data : tracksusp.paper.study.FigureData
        From :func:`tracksusp.paper.study.paper_figure`.

    Returns
    -------
    matplotlib.figure.Figure
        Left: pitch (deg) against time from rest for each parameter value (``data.model``);
        right: steady-state pitch amplitude (deg) against the parameter, exact linear response
        (line) and the histories' amplitudes (markers); Fig. 14 adds the resonant amplitude.
    """
    fig = Figure(figsize=(11, 4.2), layout="constrained")
    left, right = fig.subplots(1, 2, width_ratios=[1.5, 1.0])
    for k, (value, g) in enumerate(data.histories.groupby("value", sort=False)):
        text, _ = _value_label(data.parameter, value)
        left.plot(g["t"], g["pitch"] * _DEG, lw=1.1, color=f"C{k}", label=text)
    left.axvline(data.case.settle, color="0.7", lw=0.8, ls=":")
    left.set_xlabel("time (s)")
    left.set_ylabel("pitch φ (deg, nose up)")
    legend_below(fig, left, ncols=min(6, len(data.histories["value"].unique())), fontsize=8)
    c = data.case
    left.set_title(
        f"Fig. {data.figure}: {data.label} — sine road a = {c.wavelength:g} m, "
        f"h = {1e3 * c.height:.0f} mm, V = {3.6 * c.speed:.0f} km/h ({data.model})",
        fontsize=9,
    )
    xlabel, scale = _AXIS.get(data.parameter, (data.label, 1.0))
    s = data.summary
    right.plot(
        s["value"] * scale,
        s["pitch_amp"] * _DEG,
        color="k",
        lw=1.5,
        label="steady state, linear (exact)",
    )
    if "resonant_pitch_amp" in s:
        right.plot(
            s["value"] * scale,
            s["resonant_pitch_amp"] * _DEG,
            color="C3",
            lw=1.2,
            ls="--",
            label="at resonance (max over speed)",
        )
    st = data.steady
    if "pitch_amp" in st:
        right.plot(
            st["value"] * scale,
            st["pitch_amp"] * _DEG,
            "o",
            color="C1",
            label=f"time histories ({data.model})",
        )
    right.set_xlabel(xlabel)
    right.set_ylabel("pitch amplitude (deg)")
    right.set_ylim(bottom=0)
    right.grid(alpha=0.3)
    legend_right(right, fontsize=8)
    return fig


def plot_sweep(
    df: pd.DataFrame, x: str, y: str, hue: str | None = None, *, logy: bool = False
) -> Figure:
    """Metric ``y`` against column ``x`` of a sweep table, one line per ``hue`` value.

    Parameters
    ----------
    df : pandas.DataFrame
        From :func:`tracksusp.study.sweep`.
    x, y : str
        Columns (``speed`` is drawn in km/h, radians in degrees).
    hue : str, optional
        Column whose values get separate lines. Rows should be unique per (hue, x): filter
        the table on the other varying columns first.
    logy : bool
        Logarithmic y axis.
    """
    fig = Figure(figsize=(7, 4.5), layout="constrained")
    ax = fig.subplots()
    xs, xl = (3.6, "speed (km/h)") if x == "speed" else (1.0, x)
    deg = y.startswith("pitch") and not y.startswith("pitch_acc") and not y.startswith("pitch_rate")
    ys, yl = (_DEG, f"{y} (deg)") if deg else (1.0, y)
    groups = [(None, df)] if hue is None else list(df.groupby(hue, sort=False))
    for k, (key, g) in enumerate(groups):
        g = g.sort_values(x)
        ax.plot(
            g[x] * xs,
            g[y] * ys,
            marker="o",
            ms=3,
            color=f"C{k % 10}",
            label=None if key is None else f"{hue} = {key}",
        )
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    if logy:
        ax.set_yscale("log")
    ax.grid(alpha=0.3)
    if hue is not None:
        legend_right(ax, fontsize=8)
    return fig


def plot_ride_speed(table: pd.DataFrame, *, max_speed_kmh: float | None = None) -> Figure:
    """Ride-limited speed (km/h) against road roughness, per design and criterion.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`tracksusp.study.ride_speed_table` (columns ``design``, ``gd_n0``,
        ``criterion``, ``speed_kmh``, ``status``, ``road_class``).
    max_speed_kmh : float, optional
        Upper axis limit; speeds not reached in the search range are drawn there as open
        markers.

    Returns
    -------
    matplotlib.figure.Figure
        Log-x chart of ``G_d(n0)`` (10⁻⁶ m³) with the ISO 8608 classes marked along the top.
    """
    fig = Figure(figsize=(8, 5), layout="constrained")
    ax = fig.subplots()
    finite = table["speed_kmh"][np.isfinite(table["speed_kmh"])]
    top = max_speed_kmh or (1.1 * float(finite.max()) if len(finite) else 100.0)
    styles = ["-", "--", "-.", ":"]
    designs = list(dict.fromkeys(table["design"]))
    criteria = list(dict.fromkeys(table["criterion"]))
    for i, d in enumerate(designs):
        for j, c in enumerate(criteria):
            g = table[(table.design == d) & (table.criterion == c)].sort_values("gd_n0")
            x = g["gd_n0"] * 1e6
            yv = np.where(np.isfinite(g["speed_kmh"]), g["speed_kmh"], np.nan)
            ax.plot(
                x,
                np.minimum(yv, top),
                ls=styles[j % 4],
                color=f"C{i}",
                marker="o",
                ms=3,
                label=f"{d}: {c}",
            )
            status = g["status"].to_numpy() if "status" in g else None
            over = ~np.isfinite(g["speed_kmh"].to_numpy())
            under = np.zeros_like(over)
            if status is not None:  # not reached: at the top; exceeded: at the bottom
                under = over & (status == "exceeded")
                over = over & (status != "exceeded")
            for mask, y, mk in ((over, top, "^"), (under, 0.0, "v")):
                if mask.any():
                    ax.plot(x[mask], np.full(mask.sum(), y), ls="none", marker=mk,
                            mfc="none", color=f"C{i}")  # fmt: skip
    ax.set_xscale("log")
    ax.set_xlabel("road roughness G_d(n0) (10⁻⁶ m³, ISO 8608, n0 = 0.1 cycle/m)")
    ax.set_ylabel("ride-limited speed (km/h)")
    ax.set_ylim(0, top * 1.02)
    ax.grid(alpha=0.3, which="both")
    if "road_class" in table:
        cls = table.dropna(subset=["road_class"]).drop_duplicates("road_class")
        sec = ax.secondary_xaxis("top")
        sec.set_xticks(cls["gd_n0"] * 1e6, cls["road_class"].tolist())
        sec.set_xlabel("ISO 8608 class")
    legend_below(fig, ax, ncols=4, fontsize=7)
    ax.set_title(
        "speed at which the limit is reached (passive designs, linear PSD route)", fontsize=9
    )
    return fig
