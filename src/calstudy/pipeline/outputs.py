"""How a step writes: one writer per kind of output, each atomic and each carrying its provenance.

A step writes only through these (``tests/pipeline/test_steps.py`` checks the step modules for
any other write): a result appears complete or not at all (:mod:`calstudy.data.atomic`), and
every output names the command that reproduces it —

- a **dataset** (NetCDF): global attributes ``config_sha256`` and ``history`` (time stamp, rule,
  command), :func:`write_dataset`;
- a **summary** (Markdown): a last line ``Regenerate: `command```, :func:`write_summary`;
- a **figure** (PNG or SVG): the command in the file's metadata (PNG text ``calstudy-command``
  and ``Description``, SVG ``Description``), no time stamp and fixed SVG ids, so the same figure
  gives the same bytes, :func:`write_figure`;
- a **page** (HTML, the report): the command in a closing comment, :func:`write_page`;
- a **table** (CSV): no line of its own (the header comes first, for every CSV reader); it is
  always written with a dataset of the same rows, whose history names the command,
  :func:`write_table`.

:func:`figure_command` and :func:`output_command` read the command back from any of them.
"""

from __future__ import annotations

import io
import os
import re
from pathlib import Path
from typing import Any

from calstudy.data.atomic import atomic_write
from calstudy.pipeline.provenance import Provenance

__all__ = [
    "figure_command",
    "output_command",
    "write_dataset",
    "write_figure",
    "write_page",
    "write_summary",
    "write_table",
]

#: The PNG text key that holds the command.
PNG_COMMAND_KEY = "calstudy-command"
_REGENERATE = "Regenerate: "


def write_dataset(ds: Any, path: str | os.PathLike[str], provenance: Provenance, *, config_sha256: str | None = None) -> Path:
    """Check, stamp and write the dataset ``ds`` (:func:`calstudy.data.netcdf.write_dataset`).

    ``config_sha256`` overrides the provenance's (a step that reads no configuration passes on
    the one of the dataset it was made from).
    """
    from calstudy.data.netcdf import write_dataset as write_netcdf

    sha = provenance.config_sha256 if config_sha256 is None else config_sha256
    return write_netcdf(ds, path, config_hash=sha, history=provenance.history())


def write_summary(path: str | os.PathLike[str], text: str, provenance: Provenance) -> Path:
    """Write the Markdown ``text`` with its last line ``Regenerate: `command```."""
    from calstudy.text.report import regenerate_line

    return atomic_write(path, f"{text.rstrip()}\n\n{regenerate_line(provenance.command)}\n")


def write_page(path: str | os.PathLike[str], html: str, provenance: Provenance) -> Path:
    """Write the HTML page ``html`` with the command in a closing comment."""
    return atomic_write(path, f"{html.rstrip()}\n<!-- {_REGENERATE}{provenance.command} -->\n")


def write_table(path: str | os.PathLike[str], csv_text: str) -> Path:
    """Write a CSV table (its command is in the history of the dataset written beside it)."""
    return atomic_write(path, csv_text)


def write_figure(
    path: str | os.PathLike[str], fig: Any, provenance: Provenance, *, source: str = "", fmt: str = "png", dpi: int = 150
) -> Path:
    """Save the matplotlib figure ``fig`` as ``fmt`` (png or svg), the command and ``source`` in its metadata."""
    from calstudy import __version__

    description = "; ".join(filter(None, [source, f"{_REGENERATE}{provenance.command}"]))
    if fmt == "svg":
        # no Date: the same figure, the same bytes
        metadata = {"Creator": f"calstudy {__version__}", "Description": description, "Date": None}
    else:
        metadata = {"Software": f"calstudy {__version__}", "Description": description, PNG_COMMAND_KEY: provenance.command}
        if source:
            metadata["Source"] = source
    import matplotlib

    buf = io.BytesIO()
    # a fixed salt for the SVG's element ids (matplotlib draws a random one per run otherwise)
    with matplotlib.rc_context({"svg.hashsalt": "calstudy"}):
        fig.savefig(buf, format=fmt, dpi=dpi, metadata=metadata)
    return atomic_write(path, buf.getvalue())


def figure_command(data: bytes) -> str | None:
    """The command stored by :func:`write_figure` in a PNG's or an SVG's bytes (None if there is none)."""
    if data.startswith(b"\x89PNG"):
        from PIL import Image  # matplotlib's own dependency

        return Image.open(io.BytesIO(data)).text.get(PNG_COMMAND_KEY)
    match = re.search(rb"<dc:description>(.*?)</dc:description>", data, re.S)
    if not match:
        return None
    import html

    text = html.unescape(match.group(1).decode())
    return text.split(_REGENERATE, 1)[1] if _REGENERATE in text else None


def output_command(path: str | os.PathLike[str]) -> str | None:
    """The command that reproduces the output ``path``, read from the output itself (None if it names none)."""
    p = Path(path)
    if p.suffix == ".nc":
        import netCDF4

        with netCDF4.Dataset(p) as nc:  # the one attribute, not the data
            history = str(getattr(nc, "history", ""))
        at = history.find("calstudy run ")
        return history[at:] if at >= 0 else None
    data = p.read_bytes()
    if p.suffix in (".png", ".svg"):
        return figure_command(data)
    text = data.decode()
    if p.suffix == ".html":
        match = re.search(r"<!-- Regenerate: (.*?) -->\s*$", text)
        return match.group(1) if match else None
    match = re.search(r"Regenerate: `([^`]*)`\s*$", text)
    return match.group(1) if match else None
