"""Optimisers behind one small problem interface; they know nothing about suspensions.

Every solver is ``solve(problem, x0=None, budget=None, seed=0, **options) ->
Result`` in its own module; :data:`SOLVERS` maps names to them and imports a
solver's module (and its library) only when it is looked up.

>>> from solvers import SOLVERS, FunctionProblem
>>> res = SOLVERS["pattern"](problem, budget=500)      # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Mapping
from importlib import import_module

from .problem import BaseProblem, EvalCounter, Evaluation, FunctionProblem, Problem, solver_cache
from .errors import SolverInputError
from .result import Result

__all__ = ["SOLVERS", "get_solver", "Problem", "BaseProblem", "FunctionProblem",
           "Evaluation", "EvalCounter", "Result", "solver_cache"]

_MODULES = {
    "pattern": "pattern",
    "ipopt": "ipopt",
    "multistart": "multistart",
    "nomad": "nomad",
    "pymoo-ps": "pymoo_ps",
    "de": "de",
}


class _LazySolvers(Mapping):
    """Read-only ``name -> solve`` mapping that imports on first access."""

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
    """``solve`` function of solver ``name`` (a SolverInputError lists the known names)."""
    if name not in _MODULES:
        raise SolverInputError(f"unknown solver {name!r}; known: {sorted(_MODULES)}")
    return SOLVERS[name]
