"""The station layout drawn to scale: hull, road wheels, dampers, CG and crew points."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle

from tracksusp.vehicle import Vehicle

__all__ = ["plot_layout"]


def plot_layout(vehicle: Vehicle, wheel_radius: float = 0.305) -> Figure:
    """Side and top views of the suspension layout, to scale (metres, equal axes).

    Parameters
    ----------
    vehicle : Vehicle
    wheel_radius : float
        Road-wheel radius drawn (m); the M113's is 0.305 m (Project Chrono).

    Returns
    -------
    matplotlib.figure.Figure
    """
    x = vehicle.x
    front = max(x.max(), max((c.x for c in vehicle.crew), default=0.0)) + 0.6
    rear = x.min() - 0.6
    half = vehicle.track_width / 2
    fig = Figure(figsize=(9, 6.2), layout="constrained")
    side, top = fig.subplots(2, 1, sharex=True, height_ratios=[1.0, 1.15])
    z_axle = -vehicle.static_deflection - 0.45  # axle height below the CG, for drawing only
    side.add_patch(
        Rectangle(
            (rear, z_axle + 0.15), front - rear, 1.45, fill=False, lw=1.5, label="hull (schematic)"
        )
    )
    for i, s in enumerate(vehicle.stations, start=1):
        damped = s.damper is not None
        side.add_patch(
            Circle((s.x, z_axle), wheel_radius, fill=False, lw=1.4, color="C3" if damped else "C0")
        )
        side.annotate(f"{i}", (s.x, z_axle), ha="center", va="center", fontsize=9)
        side.plot([s.x, s.x], [z_axle + wheel_radius, z_axle + 0.45], color="0.4", lw=1)
        for sign in (1, -1):
            top.add_patch(
                Rectangle(
                    (s.x - wheel_radius, sign * half - 0.12),
                    2 * wheel_radius,
                    0.24,
                    fill=damped,
                    alpha=0.35 if damped else 1,
                    lw=1.2,
                    color="C3" if damped else "C0",
                )
            )
    side.plot([rear, front], [z_axle - wheel_radius] * 2, color="0.3", lw=2, label="track")
    for ax in (side, top):
        ax.plot(0, 0, marker="+", ms=14, mew=2, color="k", ls="none", label="CG")
        ax.axvline(0, color="0.8", lw=0.8, zorder=0)
    for c in vehicle.crew:
        side.plot(c.x, c.z, "s", color="C2", ms=8)
        side.annotate(c.name, (c.x, c.z), xytext=(5, 5), textcoords="offset points", fontsize=9)
        top.plot(c.x, c.y, "s", color="C2", ms=8)
    top.add_patch(Rectangle((rear, -half - 0.25), front - rear, 2 * half + 0.5, fill=False, lw=1.5))
    top.plot([rear, front], [half, half], color="0.6", lw=0.8, ls="--")
    top.plot([rear, front], [-half, -half], color="0.6", lw=0.8, ls="--")
    side.plot([], [], "o", mfc="none", color="C3", label="station with damper")
    side.plot([], [], "o", mfc="none", color="C0", label="station without damper")
    side.plot([], [], "s", color="C2", label="crew point")
    side.set_aspect("equal")
    top.set_aspect("equal")
    side.set_ylabel("z (m)")
    top.set_ylabel("y (m), left +")
    top.set_xlabel("x from the CG (m), forward +")
    side.set_title(f"{vehicle.name}: station layout to scale (side and top views)")
    side.legend(loc="upper left", fontsize=8, ncols=3, bbox_to_anchor=(0, -0.02), frameon=False)
    side.set_ylim(z_axle - 0.5, 2.0)
    side.set_xlim(rear - 0.2, front + 0.2)
    top.set_ylim(-half - 0.5, half + 0.5)
    side.set_xticks(np.round(x, 2), minor=True)
    return fig
