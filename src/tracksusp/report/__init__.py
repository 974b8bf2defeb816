"""``tracksusp report``: one command from a design file to a complete design report.

The report is a list of numbered sections of text, tables and figures
(:mod:`tracksusp.report.blocks`), produced by one builder per section
(:mod:`tracksusp.report.sections`, in the order of :data:`~tracksusp.report.sections.SECTIONS`),
rendered as ``index.html`` and ``report.md`` (:mod:`tracksusp.report.render`) and written into
a folder atomically by :func:`~tracksusp.report.build.build_report`. Each section records the
numbers it shows in ``metrics.json``.

Data flows one way: sections import the blocks; the builder imports the blocks, the renderers
and the section registry; only callers import the builder.
"""

from tracksusp.report.blocks import FigureBlock, ReportContext, Section, Table, Text
from tracksusp.report.build import build_report

__all__ = ["Section", "Text", "Table", "FigureBlock", "ReportContext", "build_report"]
