"""Time-domain plots: trajectories and the paper's Figs. 7, 10 and 12.

Every function takes computed results (:class:`~tracksusp.trajectory.Trajectory`,
:class:`~tracksusp.paper.figures.PitchComparison`,
:class:`~tracksusp.paper.figures.CharacteristicsEffect`) and returns a
:class:`matplotlib.figure.Figure`; angles are shown in degrees.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from tracksusp.plots.legend import legend_below, legend_right

__all__ = ["plot_trajectory", "plot_pitch_comparison", "plot_characteristics_effect"]

_UNITS = {
    "z": ("bounce z", "mm", 1e3),
    "phi": ("pitch φ", "deg", 180 / math.pi),
    "psi": ("roll ψ", "deg", 180 / math.pi),
    "z_dot": ("bounce rate", "m/s", 1.0),
    "phi_dot": ("pitch rate", "deg/s", 180 / math.pi),
    "z_acc": ("bounce acceleration", "m/s²", 1.0),
    "phi_acc": ("pitch acceleration", "rad/s²", 1.0),
}
_ALIASES = {"bounce": "z", "pitch": "phi", "roll": "psi"}


def _label(name: str) -> tuple[str, str, float]:
    key = _ALIASES.get(name, name)
    if key in _UNITS:
        return _UNITS[key]
    if key.startswith("acc_"):
        return (f"vertical acceleration at {key[4:]}", "m/s²", 1.0)
    if key.startswith(("defl_dot", "wdot", "y_dot")):
        return (key, "m/s", 1.0)
    if key.startswith(("defl", "w", "y")):
        return (key, "mm", 1e3)
    if key.startswith(("force", "spring_force", "damper_force", "stop_force", "contact", "u")):
        return (key, "kN", 1e-3)
    return (key, "", 1.0)


def plot_trajectory(traj, signals=("pitch", "bounce", "acc_driver"), title: str | None = None):
    """Stacked time histories of ``signals`` of a trajectory.

    Parameters
    ----------
    traj : Trajectory
    signals : sequence of str
        Signal names; a base name such as ``"defl"`` plots every corner's signal on one axis.
    title : str, optional
        Figure title (default: model, speed and road from ``traj.meta``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    signals = list(signals)
    fig = Figure(figsize=(8, 2.2 * len(signals) + 0.6), layout="constrained")
    axes = fig.subplots(len(signals), 1, sharex=True, squeeze=False)[:, 0]
    for ax, name in zip(axes, signals, strict=True):
        names = [name] if name in traj else list(traj.names_like(name))
        if not names:
            ax.text(0.5, 0.5, f"no signal {name!r}", ha="center", transform=ax.transAxes)
            continue
        label, unit, scale = _label(names[0] if len(names) == 1 else name)
        for n in names:
            ax.plot(
                traj.t, scale * np.asarray(traj[n]), lw=1.0, label=n if len(names) > 1 else None
            )
        ax.set_ylabel(f"{label} ({unit})" if unit else label)
        ax.grid(True, alpha=0.3)
        if len(names) > 1:
            legend_right(ax)
    axes[-1].set_xlabel("time (s)")
    if title is None:
        m = traj.meta
        title = (
            f"{m.get('model', '')} model, {m.get('speed_kmh', float('nan')):.1f} km/h, "
            f"{m.get('road', '')}"
        )
    fig.suptitle(title, fontsize="medium")
    return fig


def plot_pitch_comparison(data, title: str | None = None):
    """The paper's Fig. 7 / 10 / 12: analytic pitch against the simulated ones, and the
    differences.

    Parameters
    ----------
    data : PitchComparison
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    deg = 180 / math.pi
    fig = Figure(figsize=(8, 6), layout="constrained")
    ax, ax2 = fig.subplots(2, 1, sharex=True, height_ratios=(3, 1.4))
    ax.plot(data.t, deg * data.analytic, "k-", lw=2.0, label="analytic (paper)")
    styles = ["-", "--", "-.", ":", (0, (5, 1))]
    for k, (label, y) in enumerate(data.simulated.items()):
        ls = styles[k % len(styles)]
        ax.plot(data.t, deg * y, ls=ls, lw=1.2, label=label)
        ax2.plot(data.t, deg * (y - data.analytic), ls=ls, lw=1.0, label=label)
    ax.set_ylabel("pitch φ (deg)")
    ax2.set_ylabel("simulated − analytic (deg)")
    ax2.set_xlabel("time (s)")
    for a in (ax, ax2):
        a.grid(True, alpha=0.3)
    legend_below(fig, ax, ncols=3)
    if title is None:
        p = data.params
        what = {
            "7": f"Fig. 7: damped free pitch from φ0 = {deg * p.get('phi0', 0.0):.1f}°",
            "10": "Fig. 10: forced damped pitch",
            "12": "Fig. 12: real characteristics against the analytic solution",
        }.get(data.figure, f"Fig. {data.figure}")
        if "speed_kmh" in p:
            what += (
                f" — {p['speed_kmh']:.0f} km/h, sine road h = {p['height']:g} m, "
                f"a = {p['wavelength']:g} m"
            )
        title = f"{what} ({p.get('design', '')})"
    fig.suptitle(title, fontsize="medium")
    return fig


def plot_characteristics_effect(effects, title: str | None = None):
    """Steady-state amplitude ratio (simulated/analytic) and r.m.s. difference per model
    variant and speed (the Fig. 12 question).

    Parameters
    ----------
    effects : list of CharacteristicsEffect
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    effects = list(effects)
    labels = list(effects[0].rows) if effects else []
    speeds = [e.speed_kmh for e in effects]
    fig = Figure(figsize=(8, 5.5), layout="constrained")
    ax, ax2 = fig.subplots(2, 1, sharex=True)
    x = np.arange(len(speeds))
    width = 0.8 / max(1, len(labels))
    for j, lab in enumerate(labels):
        ratio = [e.rows[lab]["amplitude_ratio"] for e in effects]
        rms = [100 * e.rows[lab]["steady_rms_difference_rel"] for e in effects]
        ax.bar(x + (j - (len(labels) - 1) / 2) * width, ratio, width, label=lab)
        ax2.bar(x + (j - (len(labels) - 1) / 2) * width, rms, width, label=lab)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_ylabel("amplitude / analytic")
    ax2.set_ylabel("steady r.m.s. difference\n(% of analytic amplitude)")
    ax2.set_xticks(x, [f"{s:g} km/h" for s in speeds])
    for a in (ax, ax2):
        a.grid(True, axis="y", alpha=0.3)
    legend_below(fig, ax, ncols=3)
    fig.suptitle(title or "How far the model moves the pitch response from the paper's solution")
    return fig
