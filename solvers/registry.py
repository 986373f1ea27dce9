"""Which solvers a bench can run: built-in names, installed plug-ins, and anyone's ``module:function``.

A solver spec is one of

* a built-in name (:data:`BUILTIN`, e.g. ``"ipopt"``, ``"cma-es"``);
* a name registered by an installed package under the entry-point group :data:`ENTRY_POINT_GROUP`
  (``[project.entry-points."hmdv.solvers"] mysolver = "mypkg.mymod:solve"``);
* ``"module:function"``: any importable function (the current directory is importable), with the
  contract ``solve(problem, x0=None, budget=None, seed=0, **options) -> Result``;
* ``"plain:module:function"``: a function that knows nothing of this project, scipy style
  (:func:`solvers.adapters.plain`);
* ``"optiprofiler:module:function"``: an OptiProfiler solver (:func:`solvers.adapters.optiprofiler`).

:func:`resolve` turns a spec into a ``solve`` function or raises :class:`SolverInputError` in one
line (a module that does not import, a name that is not callable, a wrong signature, a library
that is not installed); :func:`list_solvers` lists what it can see with library versions.

Examples
--------
>>> resolve("pattern").__module__
'solvers.pattern'
>>> resolve("no_such_module:solve")
Traceback (most recent call last):
...
solvers.errors.SolverInputError: solver 'no_such_module:solve': module 'no_such_module' does not import (ModuleNotFoundError: No module named 'no_such_module')
"""
from __future__ import annotations

import functools
import inspect
import os
import sys
from importlib import import_module, metadata, util

from .errors import SolverInputError

#: built-in name -> module in :mod:`solvers`
BUILTIN = {
    "pattern": "pattern", "ipopt": "ipopt", "multistart": "multistart", "nomad": "nomad",
    "pymoo-ps": "pymoo_ps", "de": "de", "slsqp": "scipy_slsqp", "trust-constr": "scipy_trust_constr",
    "cobyqa": "scipy_cobyqa", "cobyla": "scipy_cobyla", "cma-es": "cma_es", "nlopt-cobyla": "nlopt_cobyla",
    "nlopt-isres": "nlopt_isres", "ngopt": "nevergrad_ngopt", "optuna-tpe": "optuna_tpe",
}
ENTRY_POINT_GROUP = "hmdv.solvers"
ADAPTERS = ("plain", "optiprofiler")
EXTRA_HINT = "pip install 'hmdv-bridge[contestants]'"


def _library(module_name: str) -> tuple[str | None, str | None]:
    """(distribution, import name) of a built-in solver's library (``LIBRARY`` in its module)."""
    mod = import_module(f"solvers.{module_name}")
    return getattr(mod, "LIBRARY", (None, None))


@functools.lru_cache(maxsize=None)
def library_status(dist: str | None, imp: str | None) -> tuple[bool, str | None]:
    """(importable, version) of a library; (True, None) for none. Cached: reading a distribution's
    metadata takes about 6 ms, and every solve resolves its solver (10 % of a six-element atlas network)."""
    if imp is None:
        return True, None
    ok = util.find_spec(imp) is not None
    try:
        version = metadata.version(dist) if dist else None
    except metadata.PackageNotFoundError:
        version = None
    return ok, version


def entry_points() -> dict:
    """Installed solvers: name -> entry point of group :data:`ENTRY_POINT_GROUP`."""
    return {ep.name: ep for ep in metadata.entry_points(group=ENTRY_POINT_GROUP)}


def check_signature(fn, spec: str, kind: str = "native"):
    """A :class:`SolverInputError` unless ``fn`` can be called the way ``kind`` calls it."""
    if not callable(fn):
        raise SolverInputError(f"solver {spec!r}: {type(fn).__name__} object is not callable")
    try:
        sig = inspect.signature(fn)
    except (TypeError, ValueError):
        return  # a builtin without a signature: trust it
    try:
        if kind == "native":
            sig.bind(object(), x0=None, budget=None, seed=0)
        elif kind == "plain":
            sig.bind(object(), None, bounds=None)
        else:
            sig.bind(*[None] * 10)
    except TypeError as exc:
        want = {"native": "solve(problem, x0=None, budget=None, seed=0, **options)",
                "plain": "fun_solver(fun, x0, bounds, ...)",
                "optiprofiler": "solver(fun, x0, xl, xu, aub, bub, aeq, beq, cub, ceq)"}[kind]
        raise SolverInputError(f"solver {spec!r}: wrong signature {sig} ({exc}); need {want}") from None


def _import_function(target: str, spec: str):
    module_name, _, attr = target.partition(":")
    if not module_name or not attr:
        raise SolverInputError(f"solver {spec!r}: expected module:function")
    if os.getcwd() not in sys.path and "" not in sys.path:
        sys.path.insert(0, os.getcwd())  # the current directory is importable, as with python -m
    try:
        obj = import_module(module_name)
    except Exception as exc:
        raise SolverInputError(f"solver {spec!r}: module {module_name!r} does not import "
                               f"({type(exc).__name__}: {exc})") from None
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise SolverInputError(f"solver {spec!r}: module {module_name!r} has no {attr!r}")
        obj = getattr(obj, part)
    return obj


def resolve(spec: str):
    """The ``solve`` function of a solver spec (module docstring); a bad spec is a
    :class:`SolverInputError` with a one-line message."""
    spec = str(spec).strip()
    if spec in BUILTIN:
        dist, imp = _library(BUILTIN[spec])
        ok, _ = library_status(dist, imp)
        if not ok:
            raise SolverInputError(f"solver {spec!r} is unavailable: library {dist} is not installed ({EXTRA_HINT})")
        return import_module(f"solvers.{BUILTIN[spec]}").solve
    head, _, rest = spec.partition(":")
    if head in ADAPTERS and ":" in rest:
        from . import adapters

        fn = _import_function(rest, spec)
        check_signature(fn, spec, head)
        return getattr(adapters, head)(fn, name=spec)
    if ":" in spec:
        fn = _import_function(spec, spec)
        check_signature(fn, spec)
        return fn
    eps = entry_points()
    if spec in eps:
        try:
            fn = eps[spec].load()
        except Exception as exc:
            raise SolverInputError(f"solver {spec!r}: entry point {eps[spec].value!r} does not load "
                                   f"({type(exc).__name__}: {exc})") from None
        check_signature(fn, spec)
        return fn
    known = sorted(BUILTIN) + sorted(eps)
    raise SolverInputError(f"unknown solver {spec!r}; known: {', '.join(known)}, or module:function")


def list_solvers() -> list[dict]:
    """Every solver this process can see: ``{"name", "kind", "library", "version", "available",
    "target"}``, the built-in ones first."""
    out = []
    for name, module in BUILTIN.items():
        dist, imp = _library(module)
        ok, version = library_status(dist, imp)
        out.append({"name": name, "kind": "built-in", "library": dist, "version": version, "available": ok,
                    "target": f"solvers.{module}:solve"})
    for name, ep in sorted(entry_points().items()):
        dist = ep.dist.name if getattr(ep, "dist", None) is not None else None
        ok, version = library_status(dist, ep.module)
        out.append({"name": name, "kind": "entry point", "library": dist, "version": version, "available": ok,
                    "target": ep.value})
    return out


def available_builtins() -> list[str]:
    """The built-in solvers whose library is installed, in :data:`BUILTIN` order."""
    return [s["name"] for s in list_solvers() if s["kind"] == "built-in" and s["available"]]


__all__ = ["ADAPTERS", "BUILTIN", "ENTRY_POINT_GROUP", "available_builtins", "check_signature", "entry_points",
           "library_status", "list_solvers", "resolve"]
