"""The exceptions :mod:`solvers` raises on purpose: bad input from the caller, never a bug."""
from __future__ import annotations


class SolverInputError(ValueError):
    """An unknown solver or option, or a problem the chosen solver cannot take."""


__all__ = ["SolverInputError"]
