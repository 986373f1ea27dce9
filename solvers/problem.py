"""The small problem interface every solver in :mod:`solvers` works against.

A problem is ``min f(x)`` subject to ``g(x) <= 0`` and ``lower <= x <= upper``.
``x`` lives in whatever search space the problem chooses (e.g. log10 of
element values); solvers never interpret it.

Contract (see :class:`Problem`):

* ``evaluate(x) -> Evaluation`` is the arbiter of feasibility. ``ok=False``
  means the model is undefined at ``x`` (e.g. an unstable loop); such points
  are infeasible and never returned as an optimum.
* ``gradient(x) -> (df, dg) | None`` with ``df.shape == (dim,)`` and
  ``dg.shape == (n_constraints, dim)``.
* ``casadi_nlp() -> (x_sym, f_expr, g_expr) | None``; ``x_sym`` is a
  ``(dim, 1)`` CasADi symbol, ``g_expr`` has ``n_constraints`` rows (``g <= 0``).
* ``counter`` counts evaluations; solvers that evaluate elsewhere (IPOPT inside
  CasADi, Dask workers) add their counts with ``counter.record``.
* Problems travel to Dask workers by pickling. CasADi objects are built lazily
  and dropped by ``__getstate__`` (see :class:`BaseProblem`).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, Callable, Protocol, runtime_checkable
import weakref

import numpy as np

from .errors import SolverInputError

__all__ = [
    "Evaluation",
    "EvalCounter",
    "Problem",
    "BaseProblem",
    "FunctionProblem",
    "solver_cache",
]


@dataclass(frozen=True)
class Evaluation:
    """Outcome of one model evaluation.

    Parameters
    ----------
    f : float
        Objective value (``inf`` when ``ok`` is False).
    g : numpy.ndarray
        Constraint values; feasible iff all ``g <= 0``.
    ok : bool
        False when the model is undefined at ``x``.

    Examples
    --------
    >>> ev = Evaluation(2.0, np.array([0.5, -1.0]))
    >>> ev.feasible, ev.violation
    (False, 0.5)
    >>> Evaluation.undefined(2).violation
    inf
    """

    f: float
    g: np.ndarray = field(default_factory=lambda: np.zeros(0))
    ok: bool = True

    @classmethod
    def undefined(cls, n_constraints: int) -> "Evaluation":
        """An evaluation at a point where the model is undefined."""
        return cls(np.inf, np.full(n_constraints, np.inf), False)

    @property
    def feasible(self) -> bool:
        """True iff ok, all values finite and all ``g <= 0``."""
        g = np.asarray(self.g, dtype=float)
        return bool(self.ok and np.isfinite(self.f) and np.all(np.isfinite(g)) and np.all(g <= 0.0))

    @property
    def violation(self) -> float:
        """Sum of positive constraint parts; ``inf`` when not ok or non-finite."""
        if not self.ok or not np.isfinite(self.f):
            return np.inf
        g = np.asarray(self.g, dtype=float)
        if not np.all(np.isfinite(g)):
            return np.inf
        return float(np.sum(np.maximum(g, 0.0)))


class EvalCounter:
    """Counts of function (f and g together) and gradient evaluations.

    Examples
    --------
    >>> c = EvalCounter()
    >>> c.record(n_evals=5, n_grad_evals=2)
    >>> c.snapshot()
    (5, 2)
    """

    def __init__(self) -> None:
        self.n_evals = 0
        self.n_grad_evals = 0

    def record(self, n_evals: int = 0, n_grad_evals: int = 0) -> None:
        """Add evaluations done outside ``evaluate`` (CasADi, workers)."""
        self.n_evals += int(n_evals)
        self.n_grad_evals += int(n_grad_evals)

    def snapshot(self) -> tuple[int, int]:
        """``(n_evals, n_grad_evals)`` now; subtract two snapshots for a delta."""
        return self.n_evals, self.n_grad_evals

    def reset(self) -> None:
        self.n_evals = 0
        self.n_grad_evals = 0

    def __repr__(self) -> str:
        return f"EvalCounter(n_evals={self.n_evals}, n_grad_evals={self.n_grad_evals})"


@runtime_checkable
class Problem(Protocol):
    """What a solver may rely on. :class:`BaseProblem` implements it.

    Attributes
    ----------
    name : str
    dim : int
        Number of variables.
    lower, upper : numpy.ndarray
        Box bounds.
    n_constraints : int
        Number of constraints ``g <= 0``.
    counter : EvalCounter

    Examples
    --------
    >>> isinstance(FunctionProblem(lambda x: float(x[0] ** 2), [-1.0], [1.0]), Problem)
    True
    """

    name: str
    dim: int
    lower: np.ndarray
    upper: np.ndarray
    n_constraints: int
    counter: EvalCounter

    def evaluate(self, x: np.ndarray) -> Evaluation: ...

    def gradient(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None: ...

    def casadi_nlp(self) -> tuple[Any, Any, Any] | None: ...


class BaseProblem(ABC):
    """Helper base: bounds, counting, lazy CasADi, pickling without CasADi.

    Subclasses implement :meth:`_evaluate` and optionally :meth:`_build_casadi`
    (returning ``(x_sym, f_expr, g_expr)``) and :meth:`_gradient`. When only
    ``_build_casadi`` is given, :meth:`gradient` uses CasADi AD.

    ``self.transient`` is a dict for process-local objects (CasADi expressions,
    compiled solvers); it is emptied on pickling.

    Parameters
    ----------
    name : str
        Shown in results.
    lower, upper : array_like
        Box bounds, ``lower < upper`` elementwise.
    n_constraints : int, default 0
        Number of constraints ``g <= 0``.

    Examples
    --------
    >>> class Shifted(BaseProblem):
    ...     def _evaluate(self, x):
    ...         return Evaluation(float(x[0] - 1.0), np.array([-x[0]]))
    >>> p = Shifted("shifted", [0.0], [2.0], n_constraints=1)
    >>> p.evaluate([0.5]).f, p.counter.n_evals
    (-0.5, 1)
    """

    def __init__(self, name: str, lower, upper, n_constraints: int = 0) -> None:
        self.name = str(name)
        self.lower = np.asarray(lower, dtype=float).ravel().copy()
        self.upper = np.asarray(upper, dtype=float).ravel().copy()
        if self.lower.shape != self.upper.shape or np.any(self.lower >= self.upper):
            raise SolverInputError("need lower < upper, same shapes")
        self.n_constraints = int(n_constraints)
        self.counter = EvalCounter()
        self.transient: dict = {}

    @property
    def dim(self) -> int:
        return self.lower.size

    # -- evaluation -----------------------------------------------------------
    def evaluate(self, x) -> Evaluation:
        """Evaluate f and g at ``x`` (counted)."""
        x = np.asarray(x, dtype=float).ravel()
        self.counter.n_evals += 1
        ev = self._evaluate(x)
        if not ev.ok:
            return Evaluation.undefined(self.n_constraints)
        g = np.asarray(ev.g, dtype=float).ravel()
        if g.size != self.n_constraints:
            raise ValueError(f"{self.name}: got {g.size} constraints, declared {self.n_constraints}")
        return Evaluation(float(ev.f), g, True)

    @abstractmethod
    def _evaluate(self, x: np.ndarray) -> Evaluation: ...

    def gradient(self, x):
        """Exact ``(df, dg)`` at ``x`` or None if unavailable (counted if not None)."""
        x = np.asarray(x, dtype=float).ravel()
        out = self._gradient(x)
        if out is None:
            return None
        self.counter.n_grad_evals += 1
        df, dg = out
        return (np.asarray(df, dtype=float).reshape(self.dim),
                np.asarray(dg, dtype=float).reshape(self.n_constraints, self.dim))

    def _gradient(self, x):
        fn = self.transient.get("ad_gradient")
        if fn is None:
            nlp = self.casadi_nlp()
            if nlp is None:
                return None
            import casadi as ca

            xs, f, g = nlp
            g = xs[0:0] if g is None else g  # empty column of the same symbol type
            fn = ca.Function("ad_gradient", [xs], [ca.gradient(f, xs), ca.jacobian(g, xs)])
            self.transient["ad_gradient"] = fn
        df, dg = fn(x)
        return np.asarray(df).ravel(), np.asarray(dg)

    # -- CasADi ---------------------------------------------------------------
    def casadi_nlp(self):
        """``(x_sym, f_expr, g_expr)`` built once per process, or None."""
        if "nlp" not in self.transient:
            self.transient["nlp"] = self._build_casadi()
        return self.transient["nlp"]

    def _build_casadi(self):
        return None

    # -- pickling: CasADi objects stay in the process that built them ---------
    def __getstate__(self):
        state = self.__dict__.copy()
        state["transient"] = {}
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, dim={self.dim}, n_constraints={self.n_constraints})"


class FunctionProblem(BaseProblem):
    """A problem from plain callables (tests, quick studies).

    Parameters
    ----------
    fun : callable
        ``fun(x) -> float``.
    lower, upper : array_like
        Box bounds.
    constraints : callable, optional
        ``constraints(x) -> array`` of length ``n_constraints`` (``<= 0`` feasible).
    n_constraints : int
        Number of constraints.
    defined : callable, optional
        ``defined(x) -> bool``; where False, ``fun``/``constraints`` are not
        called and the evaluation is undefined (``ok=False``).
    gradient : callable, optional
        ``gradient(x) -> (df, dg)``; else CasADi AD if ``casadi`` is given.
    casadi : callable, optional
        ``casadi() -> (x_sym, f_expr, g_expr)``; called lazily in each process.
    name : str

    Notes
    -----
    For Dask, the callables must be picklable (module-level functions).

    Examples
    --------
    >>> p = FunctionProblem(lambda x: float(x @ x), [-1.0, -1.0], [1.0, 1.0],
    ...                     constraints=lambda x: [0.5 - x[0]], n_constraints=1)
    >>> p.evaluate([0.5, 0.0]).feasible, p.evaluate([0.0, 0.0]).feasible
    (True, False)
    """

    def __init__(self, fun: Callable, lower, upper, constraints: Callable | None = None,
                 n_constraints: int = 0, defined: Callable | None = None,
                 gradient: Callable | None = None, casadi: Callable | None = None,
                 name: str = "function") -> None:
        super().__init__(name, lower, upper, n_constraints)
        if (constraints is None) != (self.n_constraints == 0):
            raise SolverInputError("give constraints iff n_constraints > 0")
        self.fun, self.constraints, self.defined = fun, constraints, defined
        self.grad_fun, self.casadi_builder = gradient, casadi

    def _evaluate(self, x):
        if self.defined is not None and not self.defined(x):
            return Evaluation.undefined(self.n_constraints)
        g = self.constraints(x) if self.constraints is not None else np.zeros(0)
        return Evaluation(float(self.fun(x)), np.asarray(g, dtype=float).ravel(), True)

    def _gradient(self, x):
        if self.grad_fun is not None:
            return self.grad_fun(x)
        return super()._gradient(x)

    def _build_casadi(self):
        return self.casadi_builder() if self.casadi_builder is not None else None


_FALLBACK_CACHE: "weakref.WeakKeyDictionary[Any, dict]" = weakref.WeakKeyDictionary()


def solver_cache(problem) -> dict:
    """A per-process dict for solver objects tied to ``problem`` (never pickled).

    Uses ``problem.transient`` when present (:class:`BaseProblem`), else a
    weak-keyed side table; returns a throw-away dict if neither works.

    Parameters
    ----------
    problem : Problem
        The problem the cached objects belong to.

    Returns
    -------
    dict

    Examples
    --------
    >>> p = FunctionProblem(lambda x: 0.0, [0.0], [1.0])
    >>> solver_cache(p)["compiled"] = "something costly"
    >>> solver_cache(p) is p.transient
    True
    """
    cache = getattr(problem, "transient", None)
    if isinstance(cache, dict):
        return cache
    try:
        return _FALLBACK_CACHE.setdefault(problem, {})
    except TypeError:
        return {}
