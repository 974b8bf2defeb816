"""``tracksusp report``: the complete design report of a design (default: the bundled M113)."""

from __future__ import annotations

from pathlib import Path

from tracksusp.commands._common import (
    add_command,
    add_design_argument,
    json_document,
    load_design_arg,
    print_json,
)
from tracksusp.errors import DesignError
from tracksusp.fileio import check_output_folder, safe_folder_name
from tracksusp.report import build_report

EXAMPLES = """  tracksusp report                          bundled M113 -> reports/m113/
  tracksusp report designs/m113_soft.toml -o /tmp/soft
  tracksusp report --quick                  coarser grids, shorter runs
"""


def register(sub) -> None:
    p = add_command(
        sub,
        "report",
        "build the design report (HTML, Markdown, figures, metrics.json)",
        EXAMPLES,
        run,
    )
    add_design_argument(p)
    p.add_argument(
        "-o",
        "--output",
        default=None,
        metavar="DIR",
        help="report folder (default: reports/<design name>/); an existing folder is replaced "
        "only if it is a previous tracksusp output (or with --force); a file never",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="replace --output even if it is a non-empty folder that tracksusp did not write",
    )
    p.add_argument("--quick", action="store_true", help="coarser grids and shorter simulations")
    p.add_argument(
        "--json",
        action="store_true",
        help="print {command, design, folder, metrics, rows: the summary box's items} as JSON",
    )


def run(args) -> int:
    design = load_design_arg(args)
    if args.output is not None and not str(args.output).strip():
        raise DesignError("--output", args.output, "a folder name")
    out = Path(args.output) if args.output else Path("reports") / safe_folder_name(design.name)
    check_output_folder(out, force=args.force, field="--output")
    metrics = build_report(design, out, quick=args.quick, force=args.force)
    if args.json:
        items = (metrics.get("summary") or {}).get("items", [])
        print_json(json_document("report", design.name, items, folder=str(out), metrics=metrics))
    else:
        print(f"report written to {out / 'index.html'}")
    return 0
