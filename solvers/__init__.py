"""Optimisers behind one small problem interface; they know nothing about suspensions.

Every solver is ``solve(problem, x0=None, budget=None, seed=0, **options) ->
Result`` in its own module; :data:`SOLVERS` maps names to them and imports a
solver's module (and its library) only when it is looked up, so ``import solvers``
stays cheap. The public API is ``__all__``: the registry (:data:`SOLVERS`,
:func:`get_solver`), the problem interface (:class:`Problem`, :class:`BaseProblem`,
:class:`FunctionProblem`, :class:`Evaluation`, :class:`EvalCounter`,
:func:`solver_cache`), the typed :class:`Result` and :class:`SolverInputError`.

Examples
--------
>>> from solvers import FunctionProblem, get_solver
>>> problem = FunctionProblem(lambda x: float((x[0] - 1) ** 2), [-4.0], [4.0])
>>> res = get_solver("pattern")(problem, budget=500)
>>> round(float(res.x[0]), 3), res.feasible
(1.0, True)
"""

from __future__ import annotations

from collections.abc import Mapping
from importlib import import_module

from .problem import BaseProblem, EvalCounter, Evaluation, FunctionProblem, Problem, solver_cache
from .errors import SolverInputError
from .result import Result

__all__ = ["SOLVERS", "get_solver", "Problem", "BaseProblem", "FunctionProblem",
           "Evaluation", "EvalCounter", "Result", "solver_cache", "SolverInputError"]

_MODULES = {
    "pattern": "pattern",
    "ipopt": "ipopt",
    "multistart": "multistart",
    "nomad": "nomad",
    "pymoo-ps": "pymoo_ps",
    "de": "de",
    "slsqp": "slsqp",
}


class _LazySolvers(Mapping):
    """Read-only ``name -> solve`` mapping that imports a solver's module on first access.

    :data:`SOLVERS` is its one instance. An unknown name is a ``KeyError`` (a mapping's
    contract); :func:`get_solver` turns it into a :class:`SolverInputError`.

    Examples
    --------
    >>> from solvers import SOLVERS
    >>> sorted(SOLVERS)
    ['de', 'ipopt', 'multistart', 'nomad', 'pattern', 'pymoo-ps', 'slsqp']
    >>> SOLVERS["pattern"].__module__
    'solvers.pattern'
    """

    def __getitem__(self, name):
        return import_module(f".{_MODULES[name]}", __name__).solve

    def __iter__(self):
        return iter(_MODULES)

    def __len__(self):
        return len(_MODULES)

    def __repr__(self):
        return f"SOLVERS({', '.join(_MODULES)})"


SOLVERS: Mapping = _LazySolvers()


def get_solver(name: str):
    """The ``solve`` function of one solver, by name.

    Parameters
    ----------
    name : str
        One of :data:`SOLVERS`: ``"ipopt"``, ``"multistart"`` (IPOPT from Sobol starts on
        Dask), ``"nomad"``, ``"pattern"`` (the paper's Hooke-Jeeves), ``"pymoo-ps"``, ``"de"``,
        ``"slsqp"`` (scipy's SQP with CasADi gradients).

    Returns
    -------
    callable
        ``solve(problem, x0=None, budget=None, seed=0, **options) -> Result``.

    Raises
    ------
    SolverInputError
        For an unknown name; the message lists the known ones.

    Examples
    --------
    >>> get_solver("pattern").__name__
    'solve'
    >>> get_solver("simplex")
    Traceback (most recent call last):
    ...
    solvers.errors.SolverInputError: unknown solver 'simplex'; known: ['de', 'ipopt', 'multistart', 'nomad', 'pattern', 'pymoo-ps', 'slsqp']
    """
    if name not in _MODULES:
        raise SolverInputError(f"unknown solver {name!r}; known: {sorted(_MODULES)}")
    return SOLVERS[name]
