"""Legends that never cover data: below the figure's axes, or to the right of one axis."""

from __future__ import annotations

from matplotlib.figure import Figure

__all__ = ["legend_below", "legend_right"]


def legend_below(fig: Figure, ax, ncols: int | None = None, **kw) -> None:
    """The legend of ``ax`` centred below all axes of ``fig`` (constrained layout makes room)."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        fig.legend(
            handles,
            labels,
            loc="outside lower center",
            ncols=ncols or min(4, len(labels)),
            fontsize=kw.pop("fontsize", "small"),
            frameon=False,
            **kw,
        )


def legend_right(ax, **kw) -> None:
    """The legend of ``ax`` outside its right edge, top aligned."""
    handles, _ = ax.get_legend_handles_labels()
    if handles:
        ax.legend(
            loc="upper left",
            bbox_to_anchor=(1.01, 1.0),
            borderaxespad=0.0,
            fontsize=kw.pop("fontsize", "small"),
            frameon=False,
            **kw,
        )
