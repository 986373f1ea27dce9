"""Markdown pieces shared by the studies' reports."""
from __future__ import annotations


def table(rows, header) -> list[str]:
    """Lines of a markdown table; a ``|`` inside a cell is escaped.

    Examples
    --------
    >>> table([["R | C", 1]], ["network", "K"])
    ['| network | K |', '|---|---|', '| R \\\\| C | 1 |']
    """
    # a "|" in a cell (a parallel connection) would end the cell, even inside a code span
    cells = lambda r: "| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |"
    return [cells(header), "|" + "---|" * len(header), *(cells(r) for r in rows)]


def cell(x, spec: str) -> str:
    """``x`` formatted by ``spec``, or ``-`` for a missing value.

    Examples
    --------
    >>> cell(0.8960447, ".4f"), cell(None, ".4f")
    ('0.8960', '-')
    """
    return "-" if x is None else format(x, spec)


__all__ = ["cell", "table"]
