"""Figure of the semi-active comparison: ride against the power each suspension needs.

Takes the table of :func:`tracksusp.study.semiactive.semiactive_comparison` and returns a
:class:`matplotlib.figure.Figure`; nothing is computed here.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter

__all__ = ["plot_ride_power", "plot_semiactive_reductions"]

_MARKER = {"passive": "s", "semi-active": "o", "active": "^"}


def plot_semiactive_reductions(table, metric: str = "absorbed_power_reduction") -> Figure:
    """Bars of ``metric`` (a reduction against passive, shown in %) per road and controller,
    each controller its own colour; bars beyond −100 % are cut at the axis and labelled.

    Parameters
    ----------
    table : pandas.DataFrame
        ``semiactive_comparison`` table.
    metric : str
        A reduction column (``1 − value/passive``).
    """
    df = table[table["controller"] != "passive"]
    cases = list(dict.fromkeys(zip(df["road"], df["speed_kmh"], strict=True)))
    names = list(dict.fromkeys(df["controller"]))
    fig = Figure(figsize=(max(7, 1.4 * len(cases)), 4.5), layout="constrained")
    ax = fig.subplots()
    width = 0.8 / max(1, len(names))
    x = np.arange(len(cases))
    floor = -100.0
    for j, n in enumerate(names):
        vals = []
        for rd, kmh in cases:
            row = df[(df["road"] == rd) & (df["speed_kmh"] == kmh) & (df["controller"] == n)]
            vals.append(100.0 * float(row[metric].iloc[0]) if len(row) else np.nan)
        vals = np.asarray(vals)
        xs = x + (j - (len(names) - 1) / 2) * width
        ax.bar(xs, np.maximum(vals, floor), width, label=n, color=f"C{j % 10}")
        for xi, v in zip(xs, vals, strict=True):
            if v < floor:
                ax.annotate(
                    f"{v:.0f}",
                    (xi, floor),
                    xytext=(0, 2),
                    textcoords="offset points",
                    ha="center",
                    va="bottom",
                    fontsize="x-small",
                    rotation=90,
                )
    ax.set_xticks(x, [f"{rd}\n{kmh:.0f} km/h" for rd, kmh in cases], fontsize="small")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_ylim(floor * 1.05, 105.0)
    ax.set_ylabel(metric.replace("_", " ") + " vs passive (%)")
    ax.grid(True, axis="y", alpha=0.3)
    fig.legend(loc="outside right center", fontsize="small")
    return fig


def plot_ride_power(table, metric: str = "absorbed_power") -> Figure:
    """The driver's ``metric`` (W) against the suspension's power (W), one point per
    controller and road, one panel per road and speed.

    The power is what each suspension handles: the dampers' dissipated power (passive and
    semi-active, mechanical; the valve's electrical power is not in it) or the actuators'
    mean positive mechanical power (active).

    Parameters
    ----------
    table : pandas.DataFrame
        ``semiactive_comparison`` table (columns ``road``, ``speed_kmh``, ``controller``,
        ``kind``, ``dissipated_power``, ``actuator_positive_power`` and ``metric``).
    metric : str
        Ride column (default the driver's absorbed power, W).
    """
    cases = list(dict.fromkeys(zip(table["road"], table["speed_kmh"], strict=True)))
    n = len(cases)
    cols = min(3, max(1, n))
    rows = int(np.ceil(n / cols))
    fig = Figure(figsize=(4.2 * cols, 3.4 * rows), layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    names = list(dict.fromkeys(table["controller"]))
    colors = {nm: f"C{j % 10}" for j, nm in enumerate(names)}
    for ax, (road, kmh) in zip(axes, cases, strict=False):
        sub = table[(table["road"] == road) & (table["speed_kmh"] == kmh)]
        for _, r in sub.iterrows():
            power = r["actuator_positive_power"] if r["kind"] == "active" else r["dissipated_power"]
            ax.scatter(
                max(float(power), 1e-3),
                max(float(r[metric]), 1e-4),
                marker=_MARKER.get(r["kind"], "o"),
                color=colors[r["controller"]],
                label=r["controller"],
                s=36,
                zorder=3,
            )
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.yaxis.set_minor_formatter(NullFormatter())
        ax.set_title(f"{road}, {kmh:.0f} km/h", fontsize="small")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_xlabel("suspension power (W)")
        ax.set_ylabel(metric.replace("_", " ") + " (W)")
    for ax in axes[n:]:
        ax.set_visible(False)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside right center", fontsize="small")
    return fig
