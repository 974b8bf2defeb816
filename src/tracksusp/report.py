"""``tracksusp report``: one command from a design file to a complete design report.

The report is assembled from :class:`Section` objects (text, tables and figures), produced by the
section builders in :mod:`tracksusp.report_sections`, and rendered twice: ``index.html`` (figures
beside it in ``figures/``, PNG and SVG) and ``report.md``. The numbers behind it go to
``metrics.json`` and the tables to ``data/*.csv``. The folder is written under a temporary name
and swapped into place at the end (:func:`tracksusp.fileio.atomic_directory`), so an
interrupted build leaves the last good report intact.
"""

from __future__ import annotations

import html
import json
import numbers
import re
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from tracksusp import __version__  # noqa: E402
from tracksusp.commands._common import to_jsonable  # noqa: E402
from tracksusp.fileio import atomic_directory, check_output_folder  # noqa: E402
from tracksusp.vehicle import Vehicle  # noqa: E402

__all__ = ["Section", "Text", "Table", "FigureBlock", "ReportContext", "build_report"]


@dataclass
class Text:
    """A paragraph. ``**bold**``, ``*italic*`` and ``code`` (backticks) are rendered in HTML."""

    text: str


@dataclass
class Table:
    """A table; saved as ``data/<name>.csv``."""

    name: str
    frame: pd.DataFrame
    caption: str = ""
    floatfmt: str = "{:.4g}"


@dataclass
class FigureBlock:
    """A figure; saved as ``figures/<name>.png`` and ``.svg``."""

    name: str
    figure: Figure
    caption: str = ""


@dataclass
class Section:
    """A numbered report section."""

    title: str
    blocks: list = field(default_factory=list)

    def text(self, text: str) -> None:
        self.blocks.append(Text(text))

    def table(
        self, name: str, frame: pd.DataFrame, caption: str = "", floatfmt: str = "{:.4g}"
    ) -> None:
        self.blocks.append(Table(name, frame, caption, floatfmt))

    def figure(self, name: str, figure: Figure, caption: str = "") -> None:
        self.blocks.append(FigureBlock(name, figure, caption))


@dataclass
class ReportContext:
    """What section builders share: the vehicle, the mode, the metrics collected, progress."""

    vehicle: Vehicle
    quick: bool = False
    metrics: dict[str, Any] = field(default_factory=dict)
    progress: Callable[[str], None] = lambda msg: None


def _inline(text: str) -> str:
    out = html.escape(text)
    out = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", out)
    out = re.sub(r"(?<![\w*])\*(?!\s)(.+?)(?<!\s)\*(?![\w*])", r"<i>\1</i>", out)
    out = re.sub(r"`(.+?)`", r"<code>\1</code>", out)
    return out


def _fmt(value, floatfmt: str) -> str:
    if isinstance(value, float):
        return "–" if value != value else floatfmt.format(value)  # NaN: no value
    return str(value)


def _td(value, floatfmt: str) -> str:
    numeric = isinstance(value, numbers.Number) and not isinstance(value, bool)
    cls = " class='num'" if numeric else ""
    return f"<td{cls}>{html.escape(_fmt(value, floatfmt))}</td>"


def _table_html(t: Table) -> str:
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in t.frame.columns)
    rows = "".join(
        "<tr>" + "".join(_td(v, t.floatfmt) for v in row) + "</tr>"
        for row in t.frame.itertuples(index=False)
    )
    cap = f"<caption>{_inline(t.caption)}</caption>" if t.caption else ""
    return f'<div class="scroll"><table>{cap}<thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table></div>\n<p class="csv"><a href="data/{t.name}.csv">{t.name}.csv</a></p>'


def _table_md(t: Table) -> str:
    cols = [str(c) for c in t.frame.columns]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for row in t.frame.itertuples(index=False):
        lines.append("| " + " | ".join(_fmt(v, t.floatfmt).replace("|", "\\|") for v in row) + " |")
    cap = f"*{t.caption}*\n\n" if t.caption else ""
    return cap + "\n".join(lines) + f"\n\n[{t.name}.csv](data/{t.name}.csv)"


_CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #444}h2{border-bottom:1px solid #bbb;margin-top:2em}
table{border-collapse:collapse;margin:1em 0;font-size:0.9em}caption{caption-side:top;text-align:left;font-style:italic;padding:0.3em 0}
th,td{border:1px solid #ccc;padding:0.25em 0.6em;text-align:left}th{background:#f0f0f0}td.num{text-align:right}
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:0.9em;color:#444}
code{background:#f4f4f4;padding:0 0.2em}.scroll{overflow-x:auto}.csv{font-size:0.8em;margin-top:-0.8em}nav li{margin:0.1em 0}
"""


def _render(sections: list[Section], vehicle: Vehicle, meta: dict) -> tuple[str, str]:
    title = f"tracksusp design report: {vehicle.name}"
    h = [
        f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        f"<style>{_CSS}</style></head><body><h1>{html.escape(title)}</h1>"
    ]
    desc = vehicle.extras.get("description", "")
    sub = f"{desc} — generated by tracksusp {__version__} in {meta['elapsed_s']:.0f} s" + (
        " (quick mode)" if meta["quick"] else ""
    )
    h.append(f"<p>{_inline(sub)}</p><nav><ol>")
    md = [f"# {title}", "", sub, ""]
    for k, s in enumerate(sections, 1):
        h.append(f"<li><a href='#s{k}'>{html.escape(s.title)}</a></li>")
    h.append("</ol></nav>")
    for k, s in enumerate(sections, 1):
        h.append(f"<h2 id='s{k}'>{k}. {html.escape(s.title)}</h2>")
        md += [f"## {k}. {s.title}", ""]
        for b in s.blocks:
            if isinstance(b, Text):
                h.append(f"<p>{_inline(b.text)}</p>")
                md += [b.text, ""]
            elif isinstance(b, Table):
                h.append(_table_html(b))
                md += [_table_md(b), ""]
            elif isinstance(b, FigureBlock):
                cap = _inline(b.caption)
                h.append(
                    f"<figure><a href='figures/{b.name}.svg'><img src='figures/{b.name}.png' "
                    f"alt='{html.escape(b.caption or b.name)}'></a><figcaption>{cap}</figcaption></figure>"
                )
                md += [f"![{b.caption or b.name}](figures/{b.name}.png)", "", f"*{b.caption}*", ""]
    h.append(
        "<p><a href='metrics.json'>metrics.json</a> · <a href='report.md'>report.md</a></p></body></html>"
    )
    return "\n".join(h), "\n".join(md)


def _default_progress(msg: str) -> None:
    sys.stderr.write(f"[report] {msg}\n")
    sys.stderr.flush()


def build_report(
    vehicle: Vehicle,
    out_dir: str | Path,
    quick: bool = False,
    progress: Callable[[str], None] | None = _default_progress,
    sections: list[str] | None = None,
    force: bool = False,
) -> dict:
    """Build the design report of ``vehicle`` into ``out_dir``.

    Parameters
    ----------
    vehicle : Vehicle
    out_dir : str or pathlib.Path
        Report folder (replaced atomically).
    quick : bool
        Coarser grids and shorter simulations (for tests and previews).
    progress : callable, optional
        Called with a message at each long step (default: stderr). None for silence.
    sections : list of str, optional
        Names of the section builders to run (default: all, see
        :data:`tracksusp.report_sections.SECTIONS`).
    force : bool
        Replace ``out_dir`` even when it is a non-empty folder that is not a tracksusp output.
        A file is never replaced. Checked before anything is computed.

    Returns
    -------
    dict
        The metrics written to ``metrics.json``.
    """
    from tracksusp.report_sections import SECTIONS

    out_dir = check_output_folder(out_dir, force=force, field="output")
    t0 = time.perf_counter()
    ctx = ReportContext(vehicle, quick=quick, progress=progress or (lambda m: None))
    names = list(SECTIONS) if sections is None else sections
    built: list[Section] = []
    for name in names:
        ctx.progress(f"section {name} ...")
        ts = time.perf_counter()
        built.append(SECTIONS[name](ctx))
        ctx.progress(f"section {name} done in {time.perf_counter() - ts:.1f} s")
    out_dir = Path(out_dir)
    with atomic_directory(out_dir, force=force) as tmp:
        (tmp / "figures").mkdir()
        (tmp / "data").mkdir()
        n_fig = 0
        for s in built:
            for b in s.blocks:
                if isinstance(b, FigureBlock):
                    b.figure.savefig(tmp / "figures" / f"{b.name}.png", dpi=110)
                    b.figure.savefig(tmp / "figures" / f"{b.name}.svg")
                    n_fig += 1
                elif isinstance(b, Table):
                    b.frame.to_csv(tmp / "data" / f"{b.name}.csv", index=False)
        meta = {
            "design": vehicle.name,
            "tracksusp_version": __version__,
            "quick": quick,
            "elapsed_s": time.perf_counter() - t0,
            "figures": n_fig,
        }
        ctx.metrics["report"] = meta
        page, md = _render(built, vehicle, meta)
        (tmp / "index.html").write_text(page, encoding="utf-8")
        (tmp / "report.md").write_text(md, encoding="utf-8")
        (tmp / "metrics.json").write_text(
            json.dumps(to_jsonable(ctx.metrics), indent=2), encoding="utf-8"
        )
    ctx.progress(f"wrote {out_dir} ({n_fig} figures) in {time.perf_counter() - t0:.1f} s")
    return ctx.metrics
