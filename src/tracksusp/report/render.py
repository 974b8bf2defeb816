"""Rendering a report's sections: HTML (``index.html``) and Markdown (``report.md``).

Both take the built :class:`~tracksusp.report.blocks.Section` list, a title, a subtitle, the
summary box and the footer, and return text; figures are referenced as ``figures/<name>.png``
(linking the ``.svg``) and tables as ``data/<name>.csv``, which :mod:`tracksusp.report.build`
writes beside the page.

Numbers in tables are written for people (:func:`format_cell`): a fixed number of significant
digits, no exponent notation between 10⁻³ and 10⁶ (beyond it an engineering exponent, a
multiple of 3: ``12.3×10⁶``), thousands grouped with a thin space, no ``-0.000``, NaN as ``–``.
A table wider than the page is split into parts that each repeat its identifying columns
(:func:`split_wide`; the width is estimated from the text, :func:`estimated_width_px`).
"""

from __future__ import annotations

import html
import math
import numbers
import re
from collections.abc import Sequence

import pandas as pd

from tracksusp.report.blocks import FigureBlock, Section, Table, Text, WarningBox

__all__ = [
    "CSS",
    "PAGE_WIDTH_PX",
    "format_number",
    "format_cell",
    "estimated_width_px",
    "split_wide",
    "render_html",
    "render_markdown",
]

#: Width of the page's text column (px): the body's ``max-width`` (a 1280 px screen with margins).
PAGE_WIDTH_PX = 1100

#: The page's style sheet (inlined in ``index.html``).
CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #444}h2{border-bottom:1px solid #bbb;margin-top:2em}
table{border-collapse:collapse;margin:1em 0;font-size:0.9em}caption{caption-side:top;text-align:left;font-style:italic;padding:0.3em 0}
th,td{border:1px solid #ccc;padding:0.25em 0.6em;text-align:left}th{background:#f0f0f0;vertical-align:bottom}td.num{text-align:right;white-space:nowrap}
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:0.9em;color:#444}
code{background:#f4f4f4;padding:0 0.2em}.scroll{overflow-x:auto}.csv{font-size:0.8em;margin-top:-0.8em}nav li{margin:0.1em 0}
.summary{border:2px solid #456;background:#f3f6fa;padding:0.6em 1.2em;margin:1em 0}.summary h2{margin-top:0.2em;border:none}
.summary dt{font-weight:bold;margin-top:0.4em}.summary dd{margin-left:1.2em}
.warning{border:2px solid #c60;background:#fff4e5;padding:0.5em 1em;margin:1em 0}
footer{margin-top:3em;border-top:1px solid #bbb;font-size:0.85em;color:#555}footer td,footer th{border:none;padding:0.1em 0.8em 0.1em 0}
"""

#: Estimated width of one character of table text (px; 0.9 em of a 16 px sans-serif font).
_CHAR_PX = 8.0
#: Cell padding and border per column (px).
_CELL_PX = 22.0

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
_FMT = re.compile(r"\{:[,_]?\.(\d+)([gfe%])\}")
_THIN = "\u202f"  # narrow no-break space: thousands separator


def _group(digits: str) -> str:
    """``"27300.5"`` → ``"27 300.5"`` (thin-space groups of three in the integer part)."""
    sign = "-" if digits.startswith("-") else ""
    body = digits.lstrip("-")
    whole, dot, frac = body.partition(".")
    if len(whole) <= 4:
        return digits
    groups = []
    while whole:
        groups.insert(0, whole[-3:])
        whole = whole[:-3]
    return sign + _THIN.join(groups) + dot + frac


def _no_negative_zero(text: str) -> str:
    return text[1:] if re.fullmatch(r"-0(\.0*)?", text) else text


def format_number(x: float, sig: int = 4, decimals: int | None = None) -> str:
    """A real number for a person to read.

    Parameters
    ----------
    x : float
    sig : int
        Significant digits (when ``decimals`` is None).
    decimals : int, optional
        Fixed decimals instead (the ``"{:.Nf}"`` formats); values beyond 10⁶ still get an
        engineering exponent.

    Returns
    -------
    str
        ``"–"`` for NaN, ``"∞"``/``"−∞"`` for infinities (sections say what an infinity means:
        "ideal", "none", "not reached", before it reaches a table), no ``-0.000``, no ``e+``.

    Examples
    --------
    >>> format_number(2729.0, 2), format_number(-0.0001, decimals=3), format_number(1.5e-5, 3)
    ('2700', '0.000', '15×10⁻⁶')
    >>> format_number(999999.0, 3), format_number(0.5), format_number(float("inf"))
    ('1×10⁶', '0.5', '∞')
    """
    x = float(x)
    if math.isnan(x):
        return "–"
    if math.isinf(x):
        return "∞" if x > 0 else "−∞"
    if x == 0:
        return "0" if decimals is None else f"{0.0:.{decimals}f}"
    e = math.floor(math.log10(abs(x)))
    if decimals is not None and e < 6:
        return _group(_no_negative_zero(f"{x:.{decimals}f}"))
    sig = max(1, int(sig))
    mant, _, exp = f"{x:.{sig - 1}e}".partition("e")  # rounded to ``sig`` digits: 9.996 → 1.00e+01
    e = int(exp)
    if -3 <= e < 6:
        text = f"{float(mant + 'e' + exp):.{max(0, sig - 1 - e)}f}"
        if "." in text:  # like "{:g}": no trailing zeros
            text = text.rstrip("0").rstrip(".")
        return _group(_no_negative_zero(text))
    e3 = 3 * math.floor(e / 3)
    text = f"{float(mant) * 10 ** (e - e3):.{max(0, sig - 1 - (e - e3))}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return f"{text}×10{str(e3).translate(_SUPERSCRIPT)}"


def format_cell(value, floatfmt: str = "{:.4g}") -> str:
    """A table cell: numbers by :func:`format_number` (``floatfmt`` gives the digits:
    ``"{:.Ng}"`` N significant, ``"{:.Nf}"`` N decimals), booleans as yes/no, None and NaN as
    ``–``, anything else as its text."""
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, numbers.Integral):
        return _group(str(int(value)))
    if isinstance(value, numbers.Real):
        m = _FMT.fullmatch(floatfmt)
        if m is None:
            return format_number(float(value))
        n, kind = int(m.group(1)), m.group(2)
        if kind == "f":
            return format_number(float(value), decimals=n)
        return format_number(float(value), sig=max(1, n + (1 if kind == "e" else 0)))
    return str(value)


def _is_number(value) -> bool:
    return isinstance(value, numbers.Number) and not isinstance(value, bool)


def _longest_word(text: str) -> int:
    return max((len(w) for w in str(text).split()), default=0)


def _column_px(header: str, cells: Sequence[str]) -> float:
    """A column's width: its widest cell (numbers do not wrap; text wraps at spaces only
    beyond ~40 characters) or the longest word of its header."""
    widest = 0
    for c in cells:
        n = len(c) if len(c) <= 40 else max(40, _longest_word(c))
        widest = max(widest, n)
    return _CHAR_PX * max(widest, _longest_word(header)) + _CELL_PX


def estimated_width_px(frame: pd.DataFrame, floatfmt: str = "{:.4g}") -> float:
    """Estimated rendered width (px) of a table: the sum of its column widths."""
    return sum(
        _column_px(str(col), [format_cell(v, floatfmt) for v in frame.iloc[:, j]])
        for j, col in enumerate(frame.columns)
    )


def split_wide(table: Table, max_px: float = PAGE_WIDTH_PX) -> list[Table]:
    """``table`` as one or more tables each narrower than ``max_px``, each repeating the first
    ``table.keys`` columns (the identification of a row)."""
    frame = table.frame
    if estimated_width_px(frame, table.floatfmt) <= max_px or frame.shape[1] <= table.keys + 1:
        return [table]
    keys = list(frame.columns[: table.keys])
    key_px = estimated_width_px(frame[keys], table.floatfmt)
    parts: list[list] = [[]]
    width = key_px
    for col in frame.columns[table.keys :]:
        w = estimated_width_px(frame[[col]], table.floatfmt)
        if parts[-1] and width + w > max_px:
            parts.append([])
            width = key_px
        parts[-1].append(col)
        width += w
    n = len(parts)
    return [
        Table(
            table.name,
            frame[keys + cols],
            f"{table.caption} (part {k} of {n})" if table.caption else f"part {k} of {n}",
            table.floatfmt,
            table.data,
            table.keys,
        )
        for k, cols in enumerate(parts, 1)
    ]


def _inline(text: str) -> str:
    """HTML-escape ``text`` and render ``**bold**``, ``*italic*`` and backtick code."""
    out = html.escape(text)
    out = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", out)
    out = re.sub(r"(?<![\w*])\*(?!\s)(.+?)(?<!\s)\*(?![\w*])", r"<i>\1</i>", out)
    out = re.sub(r"`(.+?)`", r"<code>\1</code>", out)
    return out


def _td(value, floatfmt: str) -> str:
    cls = " class='num'" if _is_number(value) else ""
    return f"<td{cls}>{html.escape(format_cell(value, floatfmt))}</td>"


def _table_html(t: Table, last: bool = True) -> str:
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in t.frame.columns)
    rows = "".join(
        "<tr>" + "".join(_td(v, t.floatfmt) for v in row) + "</tr>"
        for row in t.frame.itertuples(index=False)
    )
    cap = f"<caption>{_inline(t.caption)}</caption>" if t.caption else ""
    out = f'<div class="scroll"><table>{cap}<thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table></div>'
    if last:
        out += f'\n<p class="csv"><a href="data/{t.name}.csv">{t.name}.csv</a></p>'
    return out


def _table_md(t: Table, last: bool = True) -> str:
    cols = [str(c) for c in t.frame.columns]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for row in t.frame.itertuples(index=False):
        cells = (format_cell(v, t.floatfmt).replace("|", "\\|") for v in row)
        lines.append("| " + " | ".join(cells) + " |")
    cap = f"*{t.caption}*\n\n" if t.caption else ""
    link = f"\n\n[{t.name}.csv](data/{t.name}.csv)" if last else ""
    return cap + "\n".join(lines) + link


def _summary_html(summary: Sequence[tuple[str, str]]) -> str:
    if not summary:
        return ""
    items = "".join(f"<dt>{_inline(k)}</dt><dd>{_inline(v)}</dd>" for k, v in summary)
    return f"<div class='summary'><h2>Summary</h2><dl>{items}</dl></div>"


def _footer_html(footer: Sequence[tuple[str, str]]) -> str:
    if not footer:
        return ""
    rows = "".join(
        f"<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>" for k, v in footer
    )
    return f"<footer><table>{rows}</table></footer>"


def render_html(
    sections: list[Section],
    title: str,
    subtitle: str,
    summary: Sequence[tuple[str, str]] = (),
    footer: Sequence[tuple[str, str]] = (),
) -> str:
    """The report page: title, subtitle, the summary box, a numbered table of contents, each
    section, then the footer (date, version, commit, design hash, elapsed time)."""
    h = [
        f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        f"<style>{CSS}</style></head><body><h1>{html.escape(title)}</h1>"
    ]
    h.append(f"<p>{_inline(subtitle)}</p>")
    h.append(_summary_html(summary))
    h.append("<nav><ol>")
    for k, s in enumerate(sections, 1):
        h.append(f"<li><a href='#s{k}'>{html.escape(s.title)}</a></li>")
    h.append("</ol></nav>")
    for k, s in enumerate(sections, 1):
        h.append(f"<h2 id='s{k}'>{k}. {html.escape(s.title)}</h2>")
        for b in s.blocks:
            if isinstance(b, Text):
                h.append(f"<p>{_inline(b.text)}</p>")
            elif isinstance(b, WarningBox):
                h.append(f"<div class='warning'><b>Warning:</b> {_inline(b.text)}</div>")
            elif isinstance(b, Table):
                parts = split_wide(b)
                h += [_table_html(p, j == len(parts) - 1) for j, p in enumerate(parts)]
            elif isinstance(b, FigureBlock):
                cap = _inline(b.caption)
                h.append(
                    f"<figure><a href='figures/{b.name}.svg'><img src='figures/{b.name}.png' "
                    f"alt='{html.escape(b.caption or b.name)}'></a><figcaption>{cap}</figcaption></figure>"
                )
    h.append("<p><a href='metrics.json'>metrics.json</a> · <a href='report.md'>report.md</a></p>")
    h.append(_footer_html(footer))
    h.append("</body></html>")
    return "\n".join(h)


def render_markdown(
    sections: list[Section],
    title: str,
    subtitle: str,
    summary: Sequence[tuple[str, str]] = (),
    footer: Sequence[tuple[str, str]] = (),
) -> str:
    """The report as Markdown: the same summary, sections and footer, tables as pipe tables."""
    md = [f"# {title}", "", subtitle, ""]
    if summary:
        md += ["> **Summary**", ">"]
        md += [f"> - **{k}**: {v}" for k, v in summary]
        md += [""]
    for k, s in enumerate(sections, 1):
        md += [f"## {k}. {s.title}", ""]
        for b in s.blocks:
            if isinstance(b, Text):
                md += [b.text, ""]
            elif isinstance(b, WarningBox):
                md += [f"> **Warning:** {b.text}", ""]
            elif isinstance(b, Table):
                parts = split_wide(b)
                for j, p in enumerate(parts):
                    md += [_table_md(p, j == len(parts) - 1), ""]
            elif isinstance(b, FigureBlock):
                md += [f"![{b.caption or b.name}](figures/{b.name}.png)", "", f"*{b.caption}*", ""]
    if footer:
        md += ["---", ""] + [f"{k}: {v}  " for k, v in footer]
    return "\n".join(md)
