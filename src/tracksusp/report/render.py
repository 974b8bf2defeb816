"""Rendering a report's sections: HTML (``index.html``) and Markdown (``report.md``).

Both take the built :class:`~tracksusp.report.blocks.Section` list, a title and a subtitle, and
return text; figures are referenced as ``figures/<name>.png`` (linking the ``.svg``) and tables
as ``data/<name>.csv``, which :mod:`tracksusp.report.build` writes beside the page.
"""

from __future__ import annotations

import html
import numbers
import re

from tracksusp.report.blocks import FigureBlock, Section, Table, Text

__all__ = ["CSS", "render_html", "render_markdown"]

#: The page's style sheet (inlined in ``index.html``).
CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #444}h2{border-bottom:1px solid #bbb;margin-top:2em}
table{border-collapse:collapse;margin:1em 0;font-size:0.9em}caption{caption-side:top;text-align:left;font-style:italic;padding:0.3em 0}
th,td{border:1px solid #ccc;padding:0.25em 0.6em;text-align:left}th{background:#f0f0f0}td.num{text-align:right}
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:0.9em;color:#444}
code{background:#f4f4f4;padding:0 0.2em}.scroll{overflow-x:auto}.csv{font-size:0.8em;margin-top:-0.8em}nav li{margin:0.1em 0}
"""


def _inline(text: str) -> str:
    """HTML-escape ``text`` and render ``**bold**``, ``*italic*`` and backtick code."""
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


def render_html(sections: list[Section], title: str, subtitle: str) -> str:
    """The report page: title, subtitle, a numbered table of contents, then each section."""
    h = [
        f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        f"<style>{CSS}</style></head><body><h1>{html.escape(title)}</h1>"
    ]
    h.append(f"<p>{_inline(subtitle)}</p><nav><ol>")
    for k, s in enumerate(sections, 1):
        h.append(f"<li><a href='#s{k}'>{html.escape(s.title)}</a></li>")
    h.append("</ol></nav>")
    for k, s in enumerate(sections, 1):
        h.append(f"<h2 id='s{k}'>{k}. {html.escape(s.title)}</h2>")
        for b in s.blocks:
            if isinstance(b, Text):
                h.append(f"<p>{_inline(b.text)}</p>")
            elif isinstance(b, Table):
                h.append(_table_html(b))
            elif isinstance(b, FigureBlock):
                cap = _inline(b.caption)
                h.append(
                    f"<figure><a href='figures/{b.name}.svg'><img src='figures/{b.name}.png' "
                    f"alt='{html.escape(b.caption or b.name)}'></a><figcaption>{cap}</figcaption></figure>"
                )
    h.append(
        "<p><a href='metrics.json'>metrics.json</a> · <a href='report.md'>report.md</a></p></body></html>"
    )
    return "\n".join(h)


def render_markdown(sections: list[Section], title: str, subtitle: str) -> str:
    """The report as Markdown: the same sections, tables as pipe tables."""
    md = [f"# {title}", "", subtitle, ""]
    for k, s in enumerate(sections, 1):
        md += [f"## {k}. {s.title}", ""]
        for b in s.blocks:
            if isinstance(b, Text):
                md += [b.text, ""]
            elif isinstance(b, Table):
                md += [_table_md(b), ""]
            elif isinstance(b, FigureBlock):
                md += [f"![{b.caption or b.name}](figures/{b.name}.png)", "", f"*{b.caption}*", ""]
    return "\n".join(md)
