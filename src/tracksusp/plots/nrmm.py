"""Charts of the NRMM tests: ride-limited speed against RMS roughness, shock-limited speed
against obstacle height (:func:`tracksusp.study.nrmm.nrmm`).

Plots only draw: they take a :class:`~tracksusp.study.nrmm.NrmmResult` and return a
``matplotlib.figure.Figure``. A search that found its limiting speed is a filled circle; one
whose limit was not reached within the searched range is an open up-triangle at the top of
the range (the speed is above it); one already exceeded at the lowest searched speed is an
open down-triangle at the bottom of the range. Nothing is drawn outside the searched range.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

__all__ = ["plot_nrmm", "plot_nrmm_panel"]

_MARKERS = {
    "found": {"marker": "o", "mfc": None},
    "not_reached": {"marker": "^", "mfc": "none"},
    "exceeded": {"marker": "v", "mfc": "none"},
}
_LABELS = {
    "found": "found",
    "not_reached": "not reached (speed above the range)",
    "exceeded": "exceeded at the lowest speed (speed below the range)",
}


def _range(table: pd.DataFrame) -> tuple[float, float]:
    return float(table["speed_min_kmh"].iloc[0]), float(table["speed_max_kmh"].iloc[0])


def plot_nrmm_panel(ax, table: pd.DataFrame, x: str, xlabel: str, ylabel: str, color="C0"):
    """One panel: ``speed_kmh`` against column ``x`` of a ride or shock table, by status."""
    if table.empty:
        ax.text(0.5, 0.5, "no courses", ha="center", va="center", transform=ax.transAxes)
        return
    lo, hi = _range(table)
    xs = table[x].to_numpy(dtype=float)
    order = np.argsort(xs)
    status = table["status"].to_numpy()[order]
    xs = xs[order]
    speed = table["speed_kmh"].to_numpy(dtype=float)[order]
    y = np.where(status == "found", speed, np.where(status == "not_reached", hi, lo))
    found = status == "found"
    ax.plot(xs[found], y[found], "-", color=color, lw=1.2)
    for st, style in _MARKERS.items():
        sel = status == st
        if sel.any():
            ax.plot(xs[sel], y[sel], ls="none", color=color, ms=7, label=_LABELS[st],
                    marker=style["marker"], mfc=style["mfc"] or color)  # fmt: skip
    ax.axhspan(lo, hi, color="0.9", zorder=-1, lw=0)
    pad = 0.05 * (hi - lo)
    ax.set_ylim(max(0.0, lo - pad), hi + pad)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    handles, _ = ax.get_legend_handles_labels()
    if handles:  # below the panel, never over the points
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.18), frameon=False)


def plot_nrmm(result, *, title: str | None = None) -> Figure:
    """The two NRMM charts side by side.

    Parameters
    ----------
    result : NrmmResult
        From :func:`tracksusp.study.nrmm.nrmm`.
    title : str, optional
        Default the vehicle name and the model.

    Returns
    -------
    matplotlib.figure.Figure
        Left: 6 W ride-limited speed (km/h) against the RMS roughness of each course (in, with
        mm on a secondary axis). Right: 2.5 g shock-limited speed (km/h) against the half-round
        height (in, mm on a secondary axis). The shaded band is the searched speed range.
    """
    fig = Figure(figsize=(11, 4.5), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    plot_nrmm_panel(ax1, result.ride, "rms_in", "RMS roughness (in)",
                    "6 W ride-limited speed (km/h)", "C0")  # fmt: skip
    plot_nrmm_panel(ax2, result.shock, "height_in", "obstacle height (in)",
                    "2.5 g shock-limited speed (km/h)", "C3")  # fmt: skip
    for ax in (ax1, ax2):
        sec = ax.secondary_xaxis("top", functions=(lambda v: 25.4 * v, lambda v: v / 25.4))
        sec.set_xlabel("mm")
    fig.suptitle(title or f"{result.vehicle}: NRMM ride and shock tests ({result.model})",
                 fontsize=10)  # fmt: skip
    return fig
