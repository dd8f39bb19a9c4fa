"""Tables of designs, scenarios and results as HTML, for ``_repr_html_`` in notebooks: every
cell escaped, so that a user's name holding ``<`` or ``&`` is shown as written."""

from __future__ import annotations

import html
from collections.abc import Sequence

__all__ = ["table"]


def table(title: str, header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """An HTML table with a bold title above it.

    Parameters
    ----------
    title : str
        Shown above the table.
    header : sequence of str
        Column names.
    rows : sequence of sequence of str
        The cells, as text (escaped here).

    Returns
    -------
    str
    """
    esc = html.escape
    head = "".join(f"<th style='text-align:left'>{esc(h)}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f"<td style='text-align:left'>{esc(c)}</td>" for c in r) + "</tr>"
        for r in rows
    )
    return (
        f"<div><strong>{esc(title)}</strong>"
        f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></div>"
    )
