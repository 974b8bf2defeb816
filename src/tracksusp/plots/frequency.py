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
from matplotlib.ticker import MultipleLocator, NullFormatter

from tracksusp.linear.bands import ResponseMap, SpeedBands
from tracksusp.linear.transmissibility import Transmissibility
from tracksusp.plots.legend import legend_below

__all__ = [
    "display_unit",
    "phase_from_low_end",
    "plot_transmissibility",
    "plot_bode",
    "plot_avoidance_chart",
]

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


def phase_from_low_end(response: np.ndarray, frequency: np.ndarray | None = None) -> np.ndarray:
    """Phase (deg) of a complex frequency response, unwrapped from its lowest frequency.

    The phase at the lowest frequency is taken in (−180°, 180°] and every other point is
    continued from it, so a response that leads by 90° at low frequency reads +90° (not +450°
    or −270°, as unwrapping anchored elsewhere can give).

    Parameters
    ----------
    response : ndarray, complex, shape (n,)
    frequency : ndarray, shape (n,), optional
        Its frequencies, in any order (default: ascending already).

    Returns
    -------
    ndarray, shape (n,)
        Phase in degrees, in the order of ``response``.
    """
    h = np.asarray(response, dtype=complex)
    order = np.argsort(frequency) if frequency is not None else np.arange(h.size)
    ph = np.unwrap(np.angle(h[order]))
    if ph.size:
        first = np.angle(h[order][0])  # in [−π, π]
        if first <= -np.pi:
            first += 2 * np.pi  # −180° is +180°: the interval is (−180°, 180°]
        ph += first - ph[0]
    out = np.empty_like(ph)
    out[order] = ph
    return np.degrees(out)


def _per_metre(unit: str) -> tuple[float, str]:
    base = unit[:-2] if unit.endswith("/m") else unit
    f, lab = display_unit(base)
    if lab == "% of travel":
        return f, "% of travel per m of road amplitude"
    lab = f"({lab})" if "/" in lab else lab
    return f, f"{lab}/m of road amplitude"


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
        (line,) = axs[0].plot(x, f * c.magnitude, label=label)
        if phase:
            axs[1].plot(x, phase_from_low_end(c.response, c.frequency), color=line.get_color())
    axs[0].set_ylabel(f"|{curves[0].output}| ({ylab})")
    axs[0].set_yscale("log")
    legend_below(fig, axs[0])
    axs[0].grid(True, which="both", alpha=0.3)
    if phase:
        axs[1].set_ylabel("phase (deg, from the lowest frequency)")
        axs[1].yaxis.set_major_locator(MultipleLocator(180))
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
    unit: str = "",
) -> Figure:
    """Bode magnitude and phase of python-control frequency responses (SISO).

    Station inputs (:func:`~tracksusp.frequency.station_frequency_response`) and the whole
    vehicle (:meth:`~tracksusp.frequency.Transmissibility.frd`) can share one plot. Frequency
    in Hz; magnitude in display units (``unit="rad/m"`` is drawn in deg/m, as every pitch
    figure of the report); phase in degrees unwrapped from the lowest frequency
    (:func:`phase_from_low_end`). The legend sits below the axes.

    Parameters
    ----------
    responses : FrequencyResponseData or sequence of them
    labels : sequence of str, optional
    title : str
    unit : str
        SI unit of the responses' magnitude (``"rad/m"``, ``"m/m"``...); empty: unitless.
    """
    resp = [responses] if isinstance(responses, control.FrequencyResponseData) else list(responses)
    labels = list(labels) if labels is not None else [None] * len(resp)
    fig = Figure(figsize=(8, 6.8), layout="constrained")
    mag_ax, ph_ax = fig.subplots(2, 1, sharex=True)
    scale, shown = display_unit(unit) if unit else (1.0, "")
    styles = ["-", "--", "-.", ":"]
    for k, (r, lab) in enumerate(zip(resp, labels, strict=True)):
        h = np.asarray(r.frdata)[0, 0, :]
        f_hz = np.asarray(r.omega) / (2 * np.pi)
        ls = styles[k % len(styles)]
        mag_ax.plot(f_hz, scale * np.abs(h), ls=ls, color=f"C{k}", label=lab)
        ph_ax.plot(f_hz, phase_from_low_end(h, f_hz), ls=ls, color=f"C{k}")
    mag_ax.set_xscale("log")
    mag_ax.set_yscale("log")
    mag_ax.set_ylabel(f"magnitude ({shown})" if shown else "magnitude")
    ph_ax.set_ylabel("phase (deg)")
    ph_ax.set_xlabel("frequency (Hz)")
    ph_ax.yaxis.set_major_locator(MultipleLocator(90))
    for ax in (mag_ax, ph_ax):
        ax.grid(True, which="both", alpha=0.3)
        ax.xaxis.set_minor_formatter(NullFormatter())
    if any(lab is not None for lab in labels):
        legend_below(fig, mag_ax, ncols=1 if len(resp) > 2 else len(resp))
    fig.suptitle((title or "Bode plot") + (f" ({shown})" if shown else ""))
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
    legend_below(fig, axs[0])
    fig.suptitle(
        title or f"{maps[0].vehicle_name}: resonance-speed avoidance chart ({maps[0].model.label})"
    )
    return fig
