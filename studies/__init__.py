"""Studies: compositions of :mod:`formulations` and :mod:`solvers` into tables, figures and reports.

The public API is the names of ``__all__``, loaded on first use (``import studies`` imports
nothing heavy; the ``hmdv`` tool starts fast):

* one optimisation: :func:`optimize` (any solver by name) -> :class:`RunRecord`; the problems
  behind the solver interface, to call a solver yourself: :class:`SuspensionProblem` (the Table 2
  problem of :func:`formulations.table2_problem`) and :class:`ScalarisedProblem` (a scalarised
  :func:`formulations.pareto_problem`, e.g. ``.epsilon(eps_BA)``);
* Pareto fronts: :func:`run_fronts` -> :class:`FrontSet`, and :func:`plot_fronts` to draw them;
* the topology atlas on Dask: :func:`run_atlas` -> :class:`AtlasResult`;
* the immittance bound on Dask: :func:`run_bound` -> :class:`BoundResult`;
* the limit fronts (comfort against tyre load of the best positive-real admittance of each degree,
  the networks' fronts beside them) on Dask: :func:`run_limit` -> :class:`LimitResult`.

Every result is a frozen dataclass with ``to_dict()``. Bad input raises the project's own
errors: :class:`formulations.InputError` (and its :class:`~formulations.NetlistError`), and
:class:`solvers.SolverInputError` for solvers and their options.

Examples
--------
>>> import formulations, solvers, studies
>>> problem = studies.SuspensionProblem("Z7", formulations.table2_problem("Z7"))
>>> result = solvers.get_solver("ipopt")(problem)
>>> result.feasible, result.f < 1
(True, True)
"""
from __future__ import annotations

from importlib import import_module

#: True for type checkers only (mypy and pyright know the name); importing typing would cost more
#: than this whole module
TYPE_CHECKING = False

# The lazy loading below (_EXPORTS, __getattr__, __dir__) repeats formulations/__init__.py on purpose: a
# shared helper would have to live in formulations, the physics layer, and `import studies` would
# then depend on a formulations module for a concern that is not physics.
#: public name -> module that defines it (imported on first access, PEP 562)
_EXPORTS = {
    "optimize": "studies.api",
    "RunRecord": "studies.records",
    "SuspensionProblem": "studies.problems",
    "ScalarisedProblem": "studies.pareto.adapter",
    "run_fronts": "studies.pareto.run",
    "FrontSet": "studies.pareto.results",
    "plot_fronts": "studies.api",
    "run_atlas": "studies.atlas.engine",
    "AtlasResult": "studies.atlas.result",
    "run_bound": "studies.bound.engine",
    "BoundResult": "studies.bound.result",
    "run_limit": "studies.limit.engine",
    "LimitResult": "studies.limit.result",
}

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(import_module(module), name)
    globals()[name] = value     # later lookups skip this function
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))


if TYPE_CHECKING:   # for type checkers and IDEs; at run time the names load lazily
    from studies.api import optimize, plot_fronts
    from studies.atlas.engine import run_atlas
    from studies.atlas.result import AtlasResult
    from studies.bound.engine import run_bound
    from studies.bound.result import BoundResult
    from studies.limit.engine import run_limit
    from studies.limit.result import LimitResult
    from studies.pareto.adapter import ScalarisedProblem
    from studies.pareto.results import FrontSet
    from studies.pareto.run import run_fronts
    from studies.problems import SuspensionProblem
    from studies.records import RunRecord
