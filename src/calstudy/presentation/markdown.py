"""The Markdown of the report: inline text and the project's documents rendered as HTML.

:func:`markdown_inline` renders the text layer's inline Markdown (code, bold, italics, links;
everything else escaped), :func:`markdown_to_html` the documents the report embeds
(``docs/errata.md``, a later stage's summaries): headings, paragraphs, lists, pipe tables, fenced
code. Used by :mod:`calstudy.presentation.report`, which re-exports both.

>>> markdown_to_html("**E1** — `v = 800/60` m/s")
'<p><strong>E1</strong> — <code>v = 800/60</code> m/s</p>'
"""

from __future__ import annotations

import html
import re
from typing import Any

__all__ = ["markdown_inline", "markdown_to_html"]


def _e(text: Any) -> str:
    return html.escape(str(text), quote=True)


_INLINE_CODE = re.compile(r"`([^`]+)`")


def markdown_inline(text: str) -> str:
    """Inline Markdown (code, bold, italics, links) as HTML; everything else escaped.

    >>> markdown_inline("**E1**: `a < b`, see [the table](#claims)")
    '<strong>E1</strong>: <code>a &lt; b</code>, see <a href="#claims">the table</a>'
    """
    codes: list[str] = []

    def keep(m: re.Match[str]) -> str:
        codes.append(f"<code>{_e(m.group(1))}</code>")
        return f"\x00{len(codes) - 1}\x00"

    text = _INLINE_CODE.sub(keep, text)
    text = _e(text)
    text = re.sub(r"\*\*(.+?)\*\*", r"<strong>\1</strong>", text)
    text = re.sub(r"(?<![\w*])\*(?!\s)(.+?)(?<!\s)\*(?![\w*])", r"<em>\1</em>", text)
    text = re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", r'<a href="\2">\1</a>', text)
    return re.sub(r"\x00(\d+)\x00", lambda m: codes[int(m.group(1))], text)


def _table(lines: list[str]) -> str:
    def cells(line: str) -> list[str]:
        return [c.strip() for c in line.strip().strip("|").split("|")]

    head = cells(lines[0])
    body = [cells(x) for x in lines[2:]]
    return (
        "<table><thead><tr>"
        + "".join(f"<th>{markdown_inline(c)}</th>" for c in head)
        + "</tr></thead><tbody>"
        + "".join("<tr>" + "".join(f"<td>{markdown_inline(c)}</td>" for c in row) + "</tr>" for row in body)
        + "</tbody></table>"
    )


def markdown_to_html(markdown: str, *, heading_offset: int = 0) -> str:
    """Render the markdown the project's documents use: headings, paragraphs, lists, tables, code.

    Supported: ``#`` headings (shifted down by ``heading_offset`` levels), paragraphs,
    ``-``/``*``/``1.`` list items with indented continuation lines, pipe tables, fenced
    code blocks, ``---`` rules, and inline code, bold, italics and links. Everything else
    is escaped text.
    """
    lines = markdown.splitlines()
    out: list[str] = []
    i = 0
    para: list[str] = []

    def flush() -> None:
        if para:
            out.append(f"<p>{markdown_inline(' '.join(s.strip() for s in para))}</p>")
            para.clear()

    while i < len(lines):
        line = lines[i]
        stripped = line.strip()
        if stripped.startswith("```"):
            flush()
            j = i + 1
            while j < len(lines) and not lines[j].strip().startswith("```"):
                j += 1
            out.append(f"<pre><code>{_e(chr(10).join(lines[i + 1 : j]))}</code></pre>")
            i = j + 1
            continue
        m = re.match(r"^(#{1,6})\s+(.*)$", stripped)
        if m:
            flush()
            level = min(6, len(m.group(1)) + heading_offset)
            out.append(f"<h{level}>{markdown_inline(m.group(2))}</h{level}>")
            i += 1
            continue
        if re.fullmatch(r"-{3,}|\*{3,}", stripped):
            flush()
            out.append("<hr>")
            i += 1
            continue
        if stripped.startswith("|") and i + 1 < len(lines) and re.fullmatch(r"\|?[\s:|-]+\|?", lines[i + 1].strip()):
            flush()
            j = i
            while j < len(lines) and lines[j].strip().startswith("|"):
                j += 1
            out.append(_table(lines[i:j]))
            i = j
            continue
        item = re.match(r"^(\s*)([-*]|\d+\.)\s+(.*)$", line)
        if item and not para:
            ordered = item.group(2)[0].isdigit()
            tag = "ol" if ordered else "ul"
            items: list[str] = []
            while i < len(lines):
                it = re.match(r"^(\s*)([-*]|\d+\.)\s+(.*)$", lines[i])
                if it and (it.group(2)[0].isdigit()) == ordered:
                    items.append(it.group(3).strip())
                    i += 1
                elif items and lines[i].startswith("  ") and lines[i].strip():
                    items[-1] += " " + lines[i].strip()
                    i += 1
                else:
                    break
            out.append(f"<{tag}>" + "".join(f"<li>{markdown_inline(t)}</li>" for t in items) + f"</{tag}>")
            continue
        if not stripped:
            flush()
        else:
            para.append(line)
        i += 1
    flush()
    return "\n".join(out)
