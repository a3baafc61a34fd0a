"""One document model for the report pages, rendered to Markdown and to self-contained HTML.

A page is a list of blocks (tuples): ``("h", level, text)``, ``("p", text)``,
``("ul", [text])``, ``("table", header, rows)`` or ``("table", header, rows, opts)`` with
``opts`` a dict of ``id`` (HTML id) and ``caption``, ``("img", path, alt)``,
``("links", [(text, md_href, html_href)])`` (one line of links: the Markdown page links .md
pages, the HTML page .html ones), ``("open", summary, expanded)`` ... ``("close",)`` around
a collapsible section. Texts may hold `code` spans; everything else is literal. In HTML the
images are embedded as base64 data URIs, so report.html is one file.
"""

from __future__ import annotations

import base64
import html
import re
from pathlib import Path

from npmdm_cli.study.records import atomic_write_text

__all__ = ["CSS", "parse_md_table", "render_html", "render_md", "write_pages"]

REPORT_PAGES: tuple[str, ...] = ("report.md", "report.html")
"""The pages written beside runs.csv (and in a results root)."""

CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;max-width:1250px;margin:1.5em auto;
padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #ddd;padding-bottom:.2em}h2{margin-top:1.6em;border-bottom:1px solid #eee}
table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.88em}
caption{caption-side:top;text-align:left;color:#555;font-size:.92em;padding:.2em 0}
th,td{border:1px solid #ccc;padding:.2em .55em;text-align:right;font-variant-numeric:tabular-nums}
th{background:#f2f2f2}td:first-child,th:first-child{text-align:left}
tr:nth-child(even) td{background:#fafafa}
td.holds{background:#e3f4e1!important}td.fails{background:#fbe3e1!important}
td.notrun{color:#777}#claims td{text-align:left}
figure{margin:.8em 0}img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{color:#555;font-size:.9em}code{background:#f3f3f3;padding:0 .25em;border-radius:3px}
details{margin:.6em 0}summary{cursor:pointer;font-weight:600;font-size:1.05em}
ul{padding-left:1.4em}
"""
_VERDICT_CLASS = {
    "holds": "holds",
    "does not hold": "fails",
    "not run": "notrun",
    "not judged": "notrun",
}


def parse_md_table(text: str) -> tuple[list[str], list[list[str]]]:
    """Header and body of a Markdown table."""
    lines = [ln.strip() for ln in text.strip().splitlines() if ln.strip().startswith("|")]
    cells = [[c.strip() for c in ln.strip("|").split("|")] for ln in lines]
    body = [c for c in cells[1:] if not all(set(x) <= set("-: ") for x in c)]
    return cells[0], body


def _md_cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def _md_table(header: list[str], rows: list[list[str]], caption: str = "") -> str:
    out = [f"*{caption}*", ""] if caption else []
    out.append("| " + " | ".join(_md_cell(h) for h in header) + " |")
    out.append("|" + "|".join("---" for _ in header) + "|")
    out += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def _html_text(text: str) -> str:
    return re.sub(r"`([^`]+)`", r"<code>\1</code>", html.escape(str(text)))


def _rel(path: Path, base: Path) -> str:
    return path.resolve().relative_to(base.resolve()).as_posix()


def render_md(blocks: list[tuple], base: Path) -> str:
    """The page as Markdown; images linked relative to ``base``."""
    out: list[str] = []
    for b in blocks:
        kind = b[0]
        if kind == "h":
            out.append(f"{'#' * b[1]} {b[2]}")
        elif kind == "p":
            out.append(b[1])
        elif kind == "ul":
            out.append("\n".join(f"- {item}" for item in b[1]))
        elif kind == "table":
            opts = b[3] if len(b) > 3 else {}
            out.append(_md_table(b[1], b[2], opts.get("caption", "")))
        elif kind == "img":
            out.append(f"![{b[2]}]({_rel(b[1], base)})")
        elif kind == "links":
            out.append(" · ".join(f"[{text}]({href})" for text, href, _ in b[1]))
        elif kind == "open":
            out.append(f"### {b[1]}")
    return "\n\n".join(out) + "\n"


def _html_table(header: list[str], rows: list[list[str]], opts: dict) -> str:
    ident = f' id="{html.escape(opts["id"])}"' if opts.get("id") else ""
    caption = f"<caption>{_html_text(opts['caption'])}</caption>" if opts.get("caption") else ""
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = []
    for row in rows:
        cells = []
        for c in row:
            cls = _VERDICT_CLASS.get(str(c))
            attr = f' class="{cls}"' if cls else ""
            cells.append(f"<td{attr}>{html.escape(str(c))}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return (
        f"<table{ident}>{caption}<thead><tr>{head}</tr></thead>"
        f"<tbody>{''.join(body)}</tbody></table>"
    )


def render_html(blocks: list[tuple], title: str) -> str:
    """The page as one self-contained HTML document (images as data URIs)."""
    out = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{html.escape(title)}</title><style>{CSS}</style></head><body>",
    ]
    for b in blocks:
        kind = b[0]
        if kind == "h":
            out.append(f"<h{b[1]}>{_html_text(b[2])}</h{b[1]}>")
        elif kind == "p":
            out.append(f"<p>{_html_text(b[1])}</p>")
        elif kind == "ul":
            out.append("<ul>" + "".join(f"<li>{_html_text(i)}</li>" for i in b[1]) + "</ul>")
        elif kind == "table":
            out.append(_html_table(b[1], b[2], b[3] if len(b) > 3 else {}))
        elif kind == "img":
            data = base64.b64encode(Path(b[1]).read_bytes()).decode("ascii")
            alt = html.escape(b[2])
            out.append(
                f'<figure><img alt="{alt}" src="data:image/png;base64,{data}">'
                f"<figcaption>{alt}</figcaption></figure>"
            )
        elif kind == "links":
            links = " · ".join(
                f'<a href="{html.escape(href)}">{_html_text(text)}</a>' for text, _, href in b[1]
            )
            out.append(f"<p>{links}</p>")
        elif kind == "open":
            out.append(f"<details{' open' if b[2] else ''}><summary>{_html_text(b[1])}</summary>")
        elif kind == "close":
            out.append("</details>")
    out.append("</body></html>")
    return "\n".join(out) + "\n"


def write_pages(directory: Path, page: tuple[str, list[tuple]]) -> list[Path]:
    """Write ``report.md`` and ``report.html`` of ``page = (title, blocks)`` in ``directory``."""
    title, blocks = page
    md_path, html_path = (directory / name for name in REPORT_PAGES)
    atomic_write_text(md_path, render_md(blocks, directory), False)
    atomic_write_text(html_path, render_html(blocks, title), False)
    return [md_path, html_path]
