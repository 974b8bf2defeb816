"""Figures of the robustness study: how far each controller's ride gets from its nominal.

Each function takes a table computed by :mod:`tracksusp.study.robustness`
(:func:`~tracksusp.study.robustness.axis_effects`, :func:`~tracksusp.study.robustness.worst_case`)
and returns a :class:`matplotlib.figure.Figure`; nothing is computed here.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from tracksusp.plots.active import _style

__all__ = ["plot_axis_effects", "plot_worst_case", "AXIS_LABELS"]

#: Axis names as people read them.
AXIS_LABELS = {
    "load_case": "load case",
    "bandwidth_hz": "actuator bandwidth (Hz; nan = as designed)",
    "sensor_noise": "sensor noise (× reference)",
    "sensor_bias": "sensor bias (× reference)",
    "preview_height_noise": "preview height noise (m)",
    "preview_distance_error": "preview distance error (m)",
    "failure": "failed actuator",
}

_MARKERS = "osD^v<>px*"


def plot_axis_effects(effects, ylabel: str = "pitch acc. r.m.s. / nominal") -> Figure:
    """The ratio to nominal at each level of each axis, one colour per controller: the level
    alone (every other axis nominal; solid) and its worst over the other axes (dotted).

    Parameters
    ----------
    effects : pandas.DataFrame
        :func:`~tracksusp.study.robustness.axis_effects` (columns ``axis``, ``level``,
        ``controller``, ``alone``, ``worst``).
    ylabel : str

    Returns
    -------
    matplotlib.figure.Figure
        One panel per axis (levels in table order), a shared legend below the panels.
    """
    axes_names = list(dict.fromkeys(effects["axis"]))
    n = max(1, len(axes_names))
    cols = min(3, n)
    rows = math.ceil(n / cols)
    fig = Figure(figsize=(4.0 * cols, 3.0 * rows + 0.8), layout="constrained")
    panels = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    controllers = list(dict.fromkeys(effects["controller"]))
    for ax, name in zip(panels, axes_names, strict=False):
        sub = effects[effects["axis"] == name]
        levels = list(dict.fromkeys(sub["level"]))
        pos = {lv: i for i, lv in enumerate(levels)}
        for k, c in enumerate(controllers):
            g = sub[sub["controller"] == c]
            style = {"color": _style(c).get("color")} if _style(c).get("color") else {}
            xs = [pos[lv] for lv in g["level"]]
            (line,) = ax.plot(
                xs, g["alone"], marker=_MARKERS[k % len(_MARKERS)], lw=1.2, label=c, **style
            )
            ax.plot(xs, g["worst"], ls=":", lw=1.0, color=line.get_color(),
                    marker=_MARKERS[k % len(_MARKERS)], mfc="none", alpha=0.7)  # fmt: skip
        ax.set_xticks(range(len(levels)), levels, fontsize="small")
        ax.set_xlim(-0.3, len(levels) - 0.7)
        ax.axhline(1.0, color="0.5", lw=0.8, ls=":")
        ax.set_title(AXIS_LABELS.get(name, name), fontsize="medium")
        ax.set_ylabel(ylabel, fontsize="small")
        ax.grid(True, alpha=0.3)
    for ax in panels[len(axes_names) :]:
        ax.set_visible(False)
    handles, labels = panels[0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncol=min(6, len(labels)))
        fig.suptitle(
            "solid: this level alone (other axes nominal); dotted: worst over the other axes",
            fontsize="small",
        )
    return fig


def plot_worst_case(worst, xlabel: str = "worst pitch acc. r.m.s. / nominal") -> Figure:
    """Each controller's worst ratio to its nominal run, a bar per controller.

    Parameters
    ----------
    worst : pandas.DataFrame
        :func:`~tracksusp.study.robustness.worst_case` (columns ``controller``, ``worst`` and
        the axes of the worst run).
    xlabel : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(8, 0.5 * len(worst) + 1.4), layout="constrained")
    ax = fig.subplots()
    y = np.arange(len(worst))
    vals = worst["worst"].to_numpy(dtype=float)
    colors = [_style(c).get("color", "tab:gray") for c in worst["controller"]]
    ax.barh(y, np.nan_to_num(vals), color=colors)
    ax.set_yticks(y, list(worst["controller"]))
    ax.invert_yaxis()
    ax.axvline(1.0, color="0.4", lw=0.8, ls=":")
    top = float(np.nanmax(vals)) if np.isfinite(vals).any() else 1.0
    ax.set_xlim(0, 1.9 * max(top, 1.0))
    for yi, (_, r) in zip(y, worst.iterrows(), strict=True):
        parts = [str(r["load_case"])] if r.get("load_case") not in (None, "nominal") else []
        if r.get("failure") not in (None, "none"):
            parts.append(f"failed {r['failure']}")
        for col, lab in (("sensor_noise", "noise"), ("sensor_bias", "bias")):
            if isinstance(r.get(col), float) and r[col] != 0.0:
                parts.append(f"{lab} ×{r[col]:g}")
        if isinstance(r.get("preview_distance_error"), float) and r["preview_distance_error"]:
            parts.append(f"preview {r['preview_distance_error']:+g} m")
        if isinstance(r.get("preview_height_noise"), float) and r["preview_height_noise"]:
            parts.append(f"preview noise {r['preview_height_noise']:g} m")
        bw = r.get("bandwidth_hz")
        if isinstance(bw, float) and not math.isnan(bw):
            parts.append(f"{bw:g} Hz")
        v = vals[yi]
        text = (
            "no finished run"
            if not math.isfinite(v)
            else f"{v:.2f}  " + (", ".join(parts) or "nominal")
        )
        ax.text(np.nan_to_num(v) + 0.02 * top, yi, text, va="center", fontsize="small")
    ax.set_xlabel(xlabel)
    ax.grid(True, axis="x", alpha=0.3)
    return fig
