"""Figures of the active-suspension comparison: pitch acceleration against the passive vehicle.

Each function takes computed results (:class:`~tracksusp.study.compare.ComparisonRun` lists,
PSD arrays, the comparison table) and returns a :class:`matplotlib.figure.Figure`; nothing is
computed here beyond unit conversion for the labels.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from tracksusp.plots.legend import legend_below

__all__ = ["plot_pitch_acc_history", "plot_pitch_acc_psd", "plot_reductions", "plot_ride_speeds"]

#: Line style per controller: colour, dash pattern and marker differ, so controllers whose
#: results coincide (an unsaturated MPC is the LQR) stay visible one over the other.
_STYLE = {
    "passive": {"color": "0.15", "lw": 1.8, "ls": "-", "zorder": 2},
    "skyhook": {"color": "tab:green", "lw": 1.0, "ls": "-", "zorder": 3},
    "lqr": {"color": "tab:blue", "lw": 2.6, "ls": "-", "alpha": 0.55, "zorder": 4},
    "lqr_nopreview": {"color": "tab:cyan", "lw": 1.2, "ls": "-.", "zorder": 5},
    "lqg": {"color": "tab:purple", "lw": 1.2, "ls": "-.", "zorder": 5},
    "mpc": {
        "color": "tab:red",
        "lw": 1.1,
        "ls": "--",
        "marker": "o",
        "ms": 3.5,
        "mfc": "none",
        "zorder": 6,
    },
}
_OTHER = ["-", "--", "-.", ":"]
#: Bar hatches per controller (bars stay apart in grey-scale prints too).
_HATCH = {"skyhook": "..", "lqg": "\\\\", "mpc": "xx"}


def _style(name: str, k: int = 0) -> dict:
    return dict(_STYLE.get(name, {"lw": 1.0, "ls": _OTHER[k % 4], "color": f"C{k % 10}"}))


def _line_style(name: str, k: int, n_points: int) -> dict:
    st = _style(name, k)
    if "marker" in st:
        st["markevery"] = max(1, n_points // 40)
    return st


def plot_pitch_acc_history(runs, title: str = "", t_window: tuple | None = None) -> Figure:
    """Pitch acceleration against time, one line per controller (same road and speed).

    Parameters
    ----------
    runs : list of ComparisonRun
        Runs of one road and speed (``run.t`` in s, ``run.signals["phi_acc"]`` in rad/s²).
    title : str
    t_window : (float, float), optional
        Time range shown (s).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(9, 4), layout="constrained")
    ax = fig.subplots()
    for k, r in enumerate(runs):
        t, y = np.asarray(r.t), np.asarray(r.signals["phi_acc"])
        if t_window is not None:  # only the window's samples: the axes scale to what is shown
            keep = (t >= t_window[0]) & (t <= t_window[1])
            t, y = t[keep], y[keep]
        st = _line_style(r.controller, k, len(t))
        ax.plot(t, y, label=r.controller, **st)
    if t_window is not None:
        ax.set_xlim(*t_window)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("pitch acceleration (rad/s²)")
    ax.grid(True, alpha=0.3)
    legend_below(fig, ax, ncols=6)
    ax.set_title(title or (f"{runs[0].road}, {3.6 * runs[0].speed:.0f} km/h" if runs else ""))
    return fig


def plot_pitch_acc_psd(psds: dict, title: str = "", f_max: float = 20.0) -> Figure:
    """PSD of the pitch acceleration per controller (log scale).

    Parameters
    ----------
    psds : dict of str to (ndarray, ndarray)
        Controller name → ``(f, psd)`` in Hz and (rad/s²)²/Hz
        (:func:`tracksusp.study.compare.pitch_acc_psd`).
    title : str
    f_max : float
        Upper frequency shown (Hz).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(7, 4.5), layout="constrained")
    ax = fig.subplots()
    for k, (name, (f, p)) in enumerate(psds.items()):
        keep = (f > 0) & (f <= f_max)
        ax.semilogy(f[keep], p[keep], label=name, **_line_style(name, k, int(keep.sum())))
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("pitch acceleration PSD ((rad/s²)²/Hz)")
    ax.grid(True, which="both", alpha=0.3)
    legend_below(fig, ax, ncols=6)
    ax.set_title(title)
    return fig


_METRIC_LABEL = {
    "pitch_acc_reduction": "reduction of pitch-acceleration r.m.s.",
    "absorbed_power_reduction": "reduction of absorbed power at the driver",
}


def plot_reductions(table, metric: str = "pitch_acc_reduction") -> Figure:
    """Bar chart of the reduction against passive (``1 − value/passive``) per road and controller.

    Parameters
    ----------
    table : pandas.DataFrame
        The comparison table (:func:`tracksusp.compare`).
    metric : str
        ``"pitch_acc_reduction"`` or ``"absorbed_power_reduction"``.
    """
    df = table[table["controller"] != "passive"]
    cases = list(dict.fromkeys(zip(df["road"], df["speed"], strict=True)))
    names = list(dict.fromkeys(df["controller"]))
    fig = Figure(figsize=(max(7, 1.3 * len(cases)), 4.8), layout="constrained")
    ax = fig.subplots()
    width = 0.8 / max(1, len(names))
    x = np.arange(len(cases))
    for j, n in enumerate(names):
        vals = []
        for rd, sp in cases:
            row = df[(df["road"] == rd) & (df["speed"] == sp) & (df["controller"] == n)]
            vals.append(100.0 * float(row[metric].iloc[0]) if len(row) else np.nan)
        st = _style(n, j)
        ax.bar(
            x + (j - (len(names) - 1) / 2) * width,
            vals,
            width,
            label=n,
            color=st.get("color"),
            hatch=_HATCH.get(n),
            edgecolor="white",
            lw=0.5,
        )
    ax.set_xticks(
        x,
        [f"{rd.replace('@', chr(10) + 'at ')}\n{3.6 * sp:.0f} km/h" for rd, sp in cases],
        fontsize="small",
    )
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_ylabel(_METRIC_LABEL.get(metric, metric.replace("_", " ")) + "\nagainst passive (%)")
    ax.grid(True, axis="y", alpha=0.3)
    legend_below(fig, ax, ncols=6)
    return fig


def plot_ride_speeds(table, speed_range_kmh: tuple[float, float] | None = None) -> Figure:
    """Ride-limited speed (6 W) per ISO 8608 class and controller
    (:func:`tracksusp.study.active_speed.active_ride_speeds`).

    Parameters
    ----------
    table : pandas.DataFrame
        Columns ``road_class``, ``controller``, ``speed_kmh`` and ``status``
        (``found``/``not_reached``/``exceeded``).
    speed_range_kmh : (float, float), optional
        The searched range (km/h). A search that did not reach the limit is drawn as a hatched
        bar up to the top of the range, labelled "not reached"; one exceeded already at the
        lowest speed as a hatched bar up to the bottom, labelled "exceeded". Nothing is drawn
        above the range. Default: the range is unknown and the largest speed found stands for
        its top.
    """
    classes = list(dict.fromkeys(table["road_class"]))
    names = list(dict.fromkeys(table["controller"]))
    fig = Figure(figsize=(7, 4.8), layout="constrained")
    ax = fig.subplots()
    width = 0.8 / max(1, len(names))
    speeds = np.asarray(table["speed_kmh"], dtype=float)
    finite = speeds[np.isfinite(speeds)]
    if speed_range_kmh is not None:
        lo, top = (float(v) for v in speed_range_kmh)
    else:
        lo, top = 0.0, float(finite.max()) if finite.size else 100.0
    status = table["status"] if "status" in table else ["found"] * len(table)
    x = np.arange(len(classes))
    for j, n in enumerate(names):
        st = _style(n, j)
        for i, c in enumerate(classes):
            sel = [
                k
                for k, (rc, cn) in enumerate(
                    zip(table["road_class"], table["controller"], strict=True)
                )
                if rc == c and cn == n
            ]
            if not sel:
                continue
            k = sel[0]
            v, state = speeds[k], list(status)[k]
            xc = x[i] + (j - (len(names) - 1) / 2) * width
            found = state == "found" and np.isfinite(v)
            height = v if found else (lo if state == "exceeded" else top)
            ax.bar(
                xc,
                height,
                width,
                color=st.get("color"),
                alpha=1.0 if found else 0.35,
                hatch=None if found else "//",
                edgecolor=st.get("color"),
            )
            text = f"{v:.0f}" if found else ("exceeded" if state == "exceeded" else "not\nreached")
            ax.text(xc, height, text, ha="center", va="bottom", fontsize="x-small")
    ax.axhline(top, color="0.4", lw=0.8, ls=":")
    ax.text(
        (x[-1] if len(x) else 0.0) + 0.45,
        top,
        f"top of the searched range, {top:.0f} km/h" if speed_range_kmh else "largest speed found",
        ha="right",
        va="top",
        fontsize="x-small",
        color="0.3",
    )
    ax.set_ylim(0, 1.12 * top)
    ax.set_xticks(x, [f"class {c}" for c in classes])
    ax.set_ylabel("ride-limited speed, 6 W (km/h)")
    ax.grid(True, axis="y", alpha=0.3)
    handles = [Patch(color=_style(n, j).get("color"), label=n) for j, n in enumerate(names)]
    handles.append(Patch(facecolor="white", edgecolor="0.4", hatch="//", label="not reached"))
    fig.legend(
        handles=handles,
        loc="outside lower center",
        ncols=len(handles),
        fontsize="small",
        frameon=False,
    )
    return fig
