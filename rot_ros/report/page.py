"""The report page: sections of figures, tables and paragraphs as one HTML file.

Plain string templating with :func:`html.escape` on every text; no script, no external
resource other than the figure files next to the page.
"""

from __future__ import annotations

import html
from dataclasses import dataclass, field
from pathlib import Path

from rot_ros.report.figures.common import Picture
from rot_ros.report.tables import Table

_STYLE = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1250px; color: #222;
       padding: 0 1em; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: 0.2em;
       margin-top: 2em; } h3 { font-size: 1.05em; }
nav ul { columns: 2; } figure { margin: 1em 0; } figure img { max-width: 100%;
       border: 1px solid #ddd; } figcaption { font-size: 0.9em; color: #555; }
.gallery { display: flex; flex-wrap: wrap; gap: 1em; } .gallery figure { flex: 1 1 45%;
       margin: 0.5em 0; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.88em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; }
th { background: #f2f2f2; } tr.marked td { background: #fde3e1; font-weight: bold; }
.note { font-size: 0.9em; color: #555; } .scroll { overflow-x: auto; }
"""


@dataclass(frozen=True)
class Gallery:
    """Pictures shown side by side (e.g. nominal and optimum)."""

    pictures: list[Picture]


@dataclass(frozen=True)
class Paragraph:
    """A paragraph of plain text."""

    text: str


Block = Picture | Table | Gallery | Paragraph


@dataclass
class Section:
    """A titled part of the page.

    Attributes:
        anchor: HTML id (for the table of contents).
        title: Heading.
        blocks: Content, in order.
    """

    anchor: str
    title: str
    blocks: list[Block] = field(default_factory=list)


def write_page(path: Path, title: str, subtitle: str, sections: list[Section]) -> Path:
    """Write the report page.

    Args:
        path: ``index.html``; figure paths are written relative to its folder.
        title: Page title.
        subtitle: One line under the title.
        sections: The sections, in order.

    Returns:
        ``path``.
    """
    base = path.parent
    toc = "".join(f'<li><a href="#{_e(s.anchor)}">{_e(s.title)}</a></li>' for s in sections)
    body = "\n".join(_section(section, base) for section in sections)
    text = (f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
            f"<title>{_e(title)}</title>\n<style>{_STYLE}</style>\n</head>\n<body>\n"
            f"<h1>{_e(title)}</h1>\n<p class=\"note\">{_e(subtitle)}</p>\n"
            f"<nav><ul>{toc}</ul></nav>\n{body}\n</body>\n</html>\n")
    path.write_text(text, encoding="utf-8")
    return path


def _e(text: str) -> str:
    return html.escape(text, quote=True)


def _section(section: Section, base: Path) -> str:
    blocks = "\n".join(_block(block, base) for block in section.blocks)
    return f'<section id="{_e(section.anchor)}">\n<h2>{_e(section.title)}</h2>\n{blocks}\n' \
           f"</section>"


def _block(block: Block, base: Path) -> str:
    if isinstance(block, Picture):
        return _figure(block, base)
    if isinstance(block, Gallery):
        return '<div class="gallery">' + "".join(_figure(p, base) for p in block.pictures) \
            + "</div>"
    if isinstance(block, Paragraph):
        return f"<p>{_e(block.text)}</p>"
    return _table(block)


def _figure(picture: Picture, base: Path) -> str:
    source = picture.path.relative_to(base).as_posix()
    return (f'<figure><h3>{_e(picture.title)}</h3><img src="{_e(source)}" '
            f'alt="{_e(picture.title)}"><figcaption>{_e(picture.caption)}</figcaption>'
            f"</figure>")


def _table(table: Table) -> str:
    head = "".join(f"<th>{_e(h)}</th>" for h in table.headers)
    thead = f"<thead><tr>{head}</tr></thead>" if any(table.headers) else ""
    rows = "".join(
        ('<tr class="marked">' if number in table.marked else "<tr>")
        + "".join(f"<td>{_e(cell)}</td>" for cell in row) + "</tr>"
        for number, row in enumerate(table.rows))
    note = f'<p class="note">{_e(table.note)}</p>' if table.note else ""
    return (f"<h3>{_e(table.title)}</h3><div class=\"scroll\"><table>{thead}"
            f"<tbody>{rows}</tbody></table></div>{note}")
