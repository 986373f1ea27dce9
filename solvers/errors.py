"""The exceptions :mod:`solvers` raises on purpose: bad input from the caller, never a bug."""
from __future__ import annotations


class SolverInputError(ValueError):
    """An unknown solver or option, or a problem the chosen solver cannot take.

    A ``ValueError``; the ``hmdv`` tool reports it in one line, like
    :class:`formulations.errors.InputError`.

    Examples
    --------
    >>> from solvers import get_solver
    >>> try:
    ...     get_solver("newton")
    ... except SolverInputError as exc:
    ...     print(exc)
    unknown solver 'newton'; known: ['de', 'ipopt', 'multistart', 'nomad', 'pattern', 'pymoo-ps', 'slsqp']
    """


__all__ = ["SolverInputError"]
