"""Building a report folder: run the sections, write figures, tables, pages and metrics atomically.

The folder holds ``index.html`` and ``report.md`` (:mod:`tracksusp.report.render`), the figures
in ``figures/`` (PNG and SVG), the tables in ``data/*.csv`` and the numbers behind the text in
``metrics.json``. It is written under a temporary name and swapped into place at the end
(:func:`tracksusp.fileio.atomic_directory`), so an interrupted build leaves the last good report
intact; the output folder is checked (:func:`tracksusp.fileio.check_output_folder`) before
anything is computed.

Figures are reproducible: SVG element ids come from a fixed hash salt and neither the SVG nor
the PNG carries a date, so regenerating a report does not rewrite a figure whose content did not
change. The only text that changes between two builds of the same design at the same commit is
the footer's date and elapsed time (and their copy in ``metrics.json``).

The page opens with a summary box (:func:`tracksusp.report.summary.summary_items`, from the
sections' metrics) and ends with a footer: date, tracksusp version, git commit
(:func:`tracksusp.report.provenance.git_commit`), SHA-256 of the design file
(:func:`tracksusp.report.provenance.design_hash`) and the elapsed time. Progress messages carry
the seconds elapsed since the build started.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path

import matplotlib
from matplotlib.figure import Figure

from tracksusp import __version__
from tracksusp.design import Design, as_design
from tracksusp.fileio import atomic_directory, check_output_folder
from tracksusp.jsonable import to_jsonable
from tracksusp.report.blocks import FigureBlock, ReportContext, Section, Table
from tracksusp.report.provenance import design_hash, git_commit
from tracksusp.report.render import render_html, render_markdown
from tracksusp.report.sections import SECTIONS
from tracksusp.report.summary import summary_items
from tracksusp.vehicle import Vehicle

__all__ = ["build_report", "save_figure"]

#: Salt of the SVG element ids (matplotlib's ``svg.hashsalt``; random per process by default).
SVG_HASH_SALT = "tracksusp"
#: Resolution of the PNG figures (dots per inch).
PNG_DPI = 110


def save_figure(figure: Figure, stem: Path) -> None:
    """Write ``figure`` as ``<stem>.png`` and ``<stem>.svg``, byte-reproducibly.

    The SVG ids use :data:`SVG_HASH_SALT` and the SVG has no ``Date``; matplotlib writes no
    date into a PNG (its only default PNG metadata is ``Software``).
    """
    with matplotlib.rc_context({"svg.hashsalt": SVG_HASH_SALT}):
        figure.savefig(f"{stem}.png", dpi=PNG_DPI)
        figure.savefig(f"{stem}.svg", metadata={"Date": None})


def _default_progress(msg: str) -> None:
    sys.stderr.write(f"[report] {msg}\n")
    sys.stderr.flush()


def _timed(progress: Callable[[str], None], t0: float) -> Callable[[str], None]:
    """``progress`` with each message prefixed by the seconds since ``t0``."""

    def report(msg: str) -> None:
        progress(f"{time.perf_counter() - t0:6.1f} s  {msg}")

    return report


def build_report(
    design: Design | Vehicle,
    out_dir: str | Path,
    quick: bool = False,
    progress: Callable[[str], None] | None = _default_progress,
    sections: list[str] | None = None,
    force: bool = False,
) -> dict:
    """Build the design report of ``design`` into ``out_dir``.

    Parameters
    ----------
    design : Design or Vehicle
        The design (a bare Vehicle: no road cases, the default controllers).
    out_dir : str or pathlib.Path
        Report folder (replaced atomically).
    quick : bool
        Coarser grids and shorter simulations (for tests and previews).
    progress : callable, optional
        Called with a message at each long step (default: stderr). None for silence.
    sections : list of str, optional
        Names of the section builders to run (default: all, see
        :data:`tracksusp.report.sections.SECTIONS`).
    force : bool
        Replace ``out_dir`` even when it is a non-empty folder that is not a tracksusp output.
        A file is never replaced. Checked before anything is computed.

    Returns
    -------
    dict
        The metrics written to ``metrics.json``.
    """
    out_dir = check_output_folder(out_dir, force=force, field="output")
    t0 = time.perf_counter()
    design = as_design(design)
    vehicle = design.vehicle
    say = _timed(progress, t0) if progress is not None else (lambda m: None)
    ctx = ReportContext(design, quick=quick, progress=say)
    names = list(SECTIONS) if sections is None else sections
    built: list[Section] = []
    for name in names:
        say(f"section {name} ...")
        ts = time.perf_counter()
        built.append(SECTIONS[name](ctx))
        say(f"section {name} done in {time.perf_counter() - ts:.1f} s")
    summary, record = summary_items(ctx.metrics)
    ctx.metrics["summary"] = record
    digest, hashed = design_hash(design)
    out_dir = Path(out_dir)
    n_figures = sum(isinstance(b, FigureBlock) for s in built for b in s.blocks)
    say(f"writing {n_figures} figures (PNG and SVG), tables and pages ...")
    with atomic_directory(out_dir, force=force) as tmp:
        (tmp / "figures").mkdir()
        (tmp / "data").mkdir()
        n_fig = 0
        for s in built:
            for b in s.blocks:
                if isinstance(b, FigureBlock):
                    save_figure(b.figure, tmp / "figures" / b.name)
                    n_fig += 1
                elif isinstance(b, Table):
                    csv = b.frame if b.data is None else b.data
                    csv.to_csv(tmp / "data" / f"{b.name}.csv", index=False)
        elapsed = time.perf_counter() - t0
        date = datetime.now(UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
        meta = {
            "design": vehicle.name,
            "date": date,
            "git_commit": git_commit(),
            "design_sha256": digest,
            "design_hashed": hashed,
            "quick": quick,
            "elapsed_s": elapsed,
            "figures": n_fig,
            "tracksusp_version": __version__,
        }
        ctx.metrics["report"] = meta
        footer = [
            ("date", date),
            ("tracksusp version", __version__),
            ("git commit", meta["git_commit"]),
            (f"design SHA-256 ({hashed})", digest),
            ("elapsed", f"{elapsed:.0f} s" + (" (quick mode)" if quick else "")),
        ]
        title = f"tracksusp design report: {vehicle.name}"
        subtitle = design.description + (
            " (quick mode: coarser grids, shorter runs)" if quick else ""
        )
        (tmp / "index.html").write_text(
            render_html(built, title, subtitle, summary, footer), encoding="utf-8"
        )
        (tmp / "report.md").write_text(
            render_markdown(built, title, subtitle, summary, footer), encoding="utf-8"
        )
        (tmp / "metrics.json").write_text(
            json.dumps(to_jsonable(ctx.metrics), indent=2), encoding="utf-8"
        )
    say(f"wrote {out_dir} ({n_fig} figures)")
    return ctx.metrics
