"""Frequency-response figures: transmissibility, Bode plots and resonance-speed avoidance charts.

Each function takes results from :mod:`tracksusp.frequency` and returns a
``matplotlib.figure.Figure``; km/h and degrees appear only in the labels.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import control
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter

from tracksusp.linear.bands import ResponseMap, SpeedBands
from tracksusp.linear.transmissibility import Transmissibility

__all__ = ["display_unit", "plot_transmissibility", "plot_bode", "plot_avoidance_chart"]

_AXIS_LABEL = {
    "frequency": ("excitation frequency f = V/λ (Hz)", "log"),
    "wavelength": ("wavelength λ (m)", "linear"),
    "spatial_frequency": ("spatial frequency n = 1/λ (cycles/m)", "log"),
    "speed": ("speed (km/h)", "linear"),
}


def display_unit(unit: str) -> tuple[float, str]:
    """Factor and label to show an SI unit to people: rad → deg, a travel fraction → %."""
    if unit.startswith("rad"):
        return 180.0 / math.pi, "deg" + unit[3:]
    if unit == "1":
        return 100.0, "% of travel"
    return 1.0, unit


def _per_metre(unit: str) -> tuple[float, str]:
    base = unit[:-2] if unit.endswith("/m") else unit
    f, lab = display_unit(base)
    return f, (f"{lab} per m of road amplitude" if lab != "% of travel" else "% of travel per m")


def plot_transmissibility(
    curves: Transmissibility | Sequence[Transmissibility], phase: bool = True, title: str = ""
) -> Figure:
    """Magnitude (and phase) of one or more transmissibility curves.

    Parameters
    ----------
    curves : Transmissibility or sequence of them
        All on the same abscissa (``curve.axis``); labelled by their fixed speed or wavelength.
    phase : bool
        Add a phase panel (degrees, relative to the road under the CG).
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    curves = [curves] if isinstance(curves, Transmissibility) else list(curves)
    axis = curves[0].axis
    xlabel, xscale = _AXIS_LABEL[axis]
    fig = Figure(figsize=(8, 6.5 if phase else 4.2), layout="constrained")
    axs = fig.subplots(2 if phase else 1, 1, sharex=True, squeeze=False)[:, 0]
    f, ylab = _per_metre(curves[0].unit)
    for c in curves:
        x = c.abscissa * (3.6 if axis == "speed" else 1.0)
        label = (
            f"V = {3.6 * c.fixed_value:.4g} km/h"
            if c.fixed == "speed"
            else f"λ = {c.fixed_value:.4g} m"
        )
        axs[0].plot(x, f * c.magnitude, label=label)
        if phase:
            axs[1].plot(x, np.degrees(c.phase))
    axs[0].set_ylabel(f"|{curves[0].output}| ({ylab})")
    axs[0].set_yscale("log")
    axs[0].legend(fontsize="small")
    axs[0].grid(True, which="both", alpha=0.3)
    if phase:
        axs[1].set_ylabel("phase (deg)")
        axs[1].grid(True, alpha=0.3)
    axs[-1].set_xlabel(xlabel)
    axs[-1].set_xscale(xscale)
    if xscale == "log":
        axs[-1].xaxis.set_minor_formatter(NullFormatter())
    fig.suptitle(title or f"road transmissibility: {curves[0].output} ({curves[0].model.label})")
    return fig


def plot_bode(
    responses: control.FrequencyResponseData | Sequence[control.FrequencyResponseData],
    labels: Sequence[str] | None = None,
    title: str = "",
) -> Figure:
    """Bode magnitude and phase of python-control frequency responses (SISO).

    Draws with ``control.bode_plot`` into a new Figure (frequency in Hz), so station inputs
    (:func:`~tracksusp.frequency.station_frequency_response`) and the whole vehicle
    (:meth:`~tracksusp.frequency.Transmissibility.frd`) can share one plot.
    """
    resp = [responses] if isinstance(responses, control.FrequencyResponseData) else list(responses)
    fig = Figure(figsize=(8, 6.5), layout="constrained")
    axs = np.array(fig.subplots(2, 1, sharex=True)).reshape(2, 1)
    kw = {} if labels is None else {"label": list(labels)}
    control.bode_plot(resp, ax=axs, Hz=True, dB=False, title=title or "Bode plot", **kw)
    fig.suptitle(title or "Bode plot")
    for ax in axs.ravel():
        ax.xaxis.set_minor_formatter(NullFormatter())
    return fig


def _mode_lines(ax, rmap: ResponseMap, vmax_kmh: float) -> None:
    colours = {"pitch": "tab:red", "bounce": "tab:blue", "roll": "tab:green"}
    lam = rmap.wavelengths
    seen = set()
    for r in rmap.resonances:
        v = 3.6 * np.asarray(r.speed)
        if np.min(v) > vmax_kmh:
            continue
        name = r.mode
        label = f"{name} f_n = {r.natural_frequency_hz:.3g} Hz" if name not in seen else None
        seen.add(name)
        ax.plot(lam, v, color=colours.get(name, "0.3"), lw=1.4, ls="-", label=label)
        if r.damped_frequency_hz > 0:
            ax.plot(
                lam,
                3.6 * np.asarray(r.damped_speed),
                color=colours.get(name, "0.3"),
                lw=0.9,
                ls=":",
            )


def plot_avoidance_chart(
    maps: ResponseMap | Sequence[ResponseMap],
    bands: Sequence[Sequence[SpeedBands]] | None = None,
    title: str = "",
) -> Figure:
    """Resonance-speed avoidance chart: speed (km/h) against wavelength (m).

    One panel per map, coloured by the amplitude (degrees for angles), with the resonance lines
    ``V = f_n·λ`` (solid; dotted: ``f_d·λ``) and the limit contour. Optionally the computed
    forbidden bands are drawn as vertical bars at their wavelengths.

    Parameters
    ----------
    maps : ResponseMap or sequence of them
    bands : sequence (one per map) of sequences of SpeedBands, optional
    title : str
    """
    maps = [maps] if isinstance(maps, ResponseMap) else list(maps)
    fig = Figure(figsize=(6.5 * len(maps), 5.5), layout="constrained")
    axs = fig.subplots(1, len(maps), squeeze=False)[0]
    for j, (ax, m) in enumerate(zip(axs, maps, strict=True)):
        f, unit = display_unit(m.unit)
        vk = m.speeds_kmh
        z = f * m.amplitude
        finite = z[np.isfinite(z)]
        vmax = np.percentile(finite, 99.5) if finite.size else 1.0
        mesh = ax.pcolormesh(
            m.wavelengths,
            vk,
            z,
            shading="auto",
            cmap="viridis",
            vmin=0,
            vmax=vmax,
            rasterized=True,  # a raster inside SVG/PDF: the vector mesh would be ~10 MB
        )
        fig.colorbar(mesh, ax=ax, label=f"{m.output} amplitude ({unit})")
        _mode_lines(ax, m, vk.max())
        if m.limit is not None and np.nanmax(m.amplitude) > m.limit > np.nanmin(m.amplitude):
            cs = ax.contour(
                m.wavelengths, vk, m.amplitude, levels=[m.limit], colors="white", linewidths=1.8
            )
            ax.clabel(cs, fmt={m.limit: f"{f * m.limit:.3g} {unit}"}, fontsize="small")
        if bands is not None and j < len(bands):
            for b in bands[j]:
                for lo, hi in b.forbidden:
                    ax.plot(
                        [b.wavelength] * 2,
                        [3.6 * lo, 3.6 * hi],
                        color="tab:orange",
                        lw=3,
                        solid_capstyle="butt",
                    )
        ax.set_xlim(m.wavelengths.min(), m.wavelengths.max())
        ax.set_ylim(vk.min(), vk.max())
        ax.set_xlabel("wavelength λ (m)")
        ax.set_ylabel("speed (km/h)")
        lim = "" if m.limit is None else f", limit {f * m.limit:.3g} {unit}"
        ax.set_title(f"{m.output}, road h = {m.height:g} m{lim}", fontsize="medium")
        ax.legend(fontsize="x-small", loc="upper left")
    fig.suptitle(
        title or f"{maps[0].vehicle_name}: resonance-speed avoidance chart ({maps[0].model.label})"
    )
    return fig
