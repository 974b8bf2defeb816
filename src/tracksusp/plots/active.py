"""Figures of the active-suspension comparison: pitch acceleration against the passive vehicle.

Each function takes computed results (:class:`~tracksusp.study.compare.ComparisonRun` lists,
PSD arrays, the comparison table) and returns a :class:`matplotlib.figure.Figure`; nothing is
computed here beyond unit conversion for the labels.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

__all__ = ["plot_pitch_acc_history", "plot_pitch_acc_psd", "plot_reductions", "plot_ride_speeds"]

_STYLE = {
    "passive": {"color": "0.2", "lw": 1.6},
    "skyhook": {"color": "tab:green", "lw": 1.0},
    "lqr": {"color": "tab:blue", "lw": 1.0},
    "lqr_nopreview": {"color": "tab:cyan", "lw": 1.0},
    "lqg": {"color": "tab:purple", "lw": 1.0},
    "mpc": {"color": "tab:red", "lw": 1.0},
}


def _style(name: str) -> dict:
    return _STYLE.get(name, {"lw": 1.0})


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
    for r in runs:
        ax.plot(r.t, r.signals["phi_acc"], label=r.controller, **_style(r.controller))
    if t_window is not None:
        ax.set_xlim(*t_window)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("pitch acceleration (rad/s²)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", ncol=3, fontsize="small")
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
    for name, (f, p) in psds.items():
        keep = (f > 0) & (f <= f_max)
        ax.semilogy(f[keep], p[keep], label=name, **_style(name))
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("pitch acceleration PSD ((rad/s²)²/Hz)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(title)
    return fig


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
    fig = Figure(figsize=(max(7, 1.3 * len(cases)), 4.5), layout="constrained")
    ax = fig.subplots()
    width = 0.8 / max(1, len(names))
    x = np.arange(len(cases))
    for j, n in enumerate(names):
        vals = []
        for rd, sp in cases:
            row = df[(df["road"] == rd) & (df["speed"] == sp) & (df["controller"] == n)]
            vals.append(100.0 * float(row[metric].iloc[0]) if len(row) else np.nan)
        st = _style(n)
        ax.bar(x + (j - (len(names) - 1) / 2) * width, vals, width, label=n, color=st.get("color"))
    ax.set_xticks(x, [f"{rd}\n{3.6 * sp:.0f} km/h" for rd, sp in cases], fontsize="small")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_ylabel(metric.replace("_", " ") + " vs passive (%)")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize="small", ncol=3)
    return fig


def plot_ride_speeds(table) -> Figure:
    """Ride-limited speed (6 W) per ISO 8608 class and controller
    (:func:`tracksusp.study.active_speed.active_ride_speeds`); bars not reaching the limit
    within the searched range are drawn at the range top, hatched."""
    classes = list(dict.fromkeys(table["road_class"]))
    names = list(dict.fromkeys(table["controller"]))
    fig = Figure(figsize=(7, 4.5), layout="constrained")
    ax = fig.subplots()
    width = 0.8 / max(1, len(names))
    finite = table["speed_kmh"][np.isfinite(table["speed_kmh"])]
    top = float(finite.max()) * 1.15 if len(finite) else 100.0
    x = np.arange(len(classes))
    for j, n in enumerate(names):
        for i, c in enumerate(classes):
            row = table[(table["road_class"] == c) & (table["controller"] == n)]
            if not len(row):
                continue
            v = float(row["speed_kmh"].iloc[0])
            hatch = "//" if not np.isfinite(v) else None
            ax.bar(
                x[i] + (j - (len(names) - 1) / 2) * width,
                v if np.isfinite(v) else top,
                width,
                color=_style(n).get("color"),
                hatch=hatch,
                label=n if i == 0 else None,
            )
    ax.set_xticks(x, [f"class {c}" for c in classes])
    ax.set_ylabel("ride-limited speed, 6 W (km/h)")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize="small")
    return fig
