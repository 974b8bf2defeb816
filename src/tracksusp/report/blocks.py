"""What a report is made of: text, tables and figures in numbered sections, and the context
the section builders share.

Section builders (:mod:`tracksusp.report.sections`) import these; the renderers
(:mod:`tracksusp.report.render`) and the builder (:mod:`tracksusp.report.build`) read them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import pandas as pd
from matplotlib.figure import Figure

from tracksusp.design import Design, as_design
from tracksusp.vehicle import Vehicle

__all__ = ["Text", "WarningBox", "Table", "FigureBlock", "Section", "ReportContext"]


@dataclass
class Text:
    """A paragraph. ``**bold**``, ``*italic*`` and ``code`` (backticks) are rendered in HTML."""

    text: str


@dataclass
class WarningBox:
    """A warning shown in a visible box (a result the reader must not take at face value)."""

    text: str


@dataclass
class Table:
    """A table; saved as ``data/<name>.csv``.

    Attributes
    ----------
    name : str
        File stem of the CSV.
    frame : pandas.DataFrame
        What the page shows: human column headers with units; numbers are formatted by the
        renderer (:func:`tracksusp.report.render.format_cell`).
    caption : str
    floatfmt : str
        ``"{:.Ng}"`` (N significant digits) or ``"{:.Nf}"`` (N decimals).
    data : pandas.DataFrame, optional
        What the CSV holds when it differs from ``frame`` (machine-readable SI columns);
        default ``frame``.
    keys : int
        Leading identifying columns, repeated in each part when the renderer splits a table
        too wide for the page.
    """

    name: str
    frame: pd.DataFrame
    caption: str = ""
    floatfmt: str = "{:.4g}"
    data: pd.DataFrame | None = None
    keys: int = 1


@dataclass
class FigureBlock:
    """A figure; saved as ``figures/<name>.png`` and ``.svg``."""

    name: str
    figure: Figure
    caption: str = ""


@dataclass
class Section:
    """A numbered report section: a title and its blocks in order."""

    title: str
    blocks: list = field(default_factory=list)

    def text(self, text: str) -> None:
        """Append a paragraph."""
        self.blocks.append(Text(text))

    def table(
        self,
        name: str,
        frame: pd.DataFrame,
        caption: str = "",
        floatfmt: str = "{:.4g}",
        *,
        data: pd.DataFrame | None = None,
        keys: int = 1,
    ) -> None:
        """Append a table (written to ``data/<name>.csv``; ``data`` instead of ``frame`` if given)."""
        self.blocks.append(Table(name, frame, caption, floatfmt, data, keys))

    def warning(self, text: str) -> None:
        """Append a warning box."""
        self.blocks.append(WarningBox(text))

    def figure(self, name: str, figure: Figure, caption: str = "") -> None:
        """Append a figure (written to ``figures/<name>.png`` and ``.svg``)."""
        self.blocks.append(FigureBlock(name, figure, caption))


@dataclass
class ReportContext:
    """What section builders share: the design, the mode, the metrics collected, progress.

    Attributes
    ----------
    design : Design
        The design (its vehicle is :attr:`vehicle`); a bare Vehicle is wrapped in a Design.
    quick : bool
        Coarser grids and shorter simulations.
    metrics : dict
        Filled by the sections with the numbers they show (written to ``metrics.json``).
    progress : callable
        Called with a message at each long step.
    """

    design: Design
    quick: bool = False
    metrics: dict[str, Any] = field(default_factory=dict)
    progress: Callable[[str], None] = lambda msg: None

    def __post_init__(self) -> None:
        self.design = as_design(self.design)

    @property
    def vehicle(self) -> Vehicle:
        """The design's vehicle."""
        return self.design.vehicle
