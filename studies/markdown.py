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


__all__ = ["table"]
