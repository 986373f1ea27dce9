"""The :class:`Result` every solver returns."""

from __future__ import annotations

from dataclasses import dataclass, field, fields
import math
from typing import Any

import numpy as np

__all__ = ["Result", "jsonable"]


def jsonable(obj: Any) -> Any:
    """Convert ``obj`` to plain JSON types; non-finite floats become None."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None  # strict JSON has no inf/nan
    if obj is None or isinstance(obj, str):
        return obj
    return repr(obj)


@dataclass
class Result:
    """Outcome of one solver run.

    Attributes
    ----------
    x : numpy.ndarray
        Returned point (search space of the problem).
    f : float
        Objective ``J`` at ``x`` as re-evaluated by the problem.
    g : numpy.ndarray
        Constraint values at ``x``.
    feasible : bool
        The problem's verdict at ``x`` (ok and all ``g <= 0``).
    n_evals, n_grad_evals : int
        Function (f and g together) and gradient evaluations spent.
    wall_s : float
        Wall-clock seconds.
    status : str
        Solver-specific stop reason.
    history : list of tuple
        ``(n_evals, best feasible f)`` whenever the best improves, or solver
        iterates (see each solver's docstring).
    options : dict
        Solver options actually used.
    solver : str
    seed : int
    info : dict
        Extra solver-specific data (timings, raw statistics).

    Examples
    --------
    >>> import numpy as np
    >>> r = Result(x=np.array([1.0]), f=0.5, g=np.array([np.inf]), feasible=False, n_evals=3, solver="pattern")
    >>> r.to_dict()["g"], Result.from_dict(r.to_dict()).g.tolist()
    ([None], [inf])
    """

    x: np.ndarray
    f: float
    g: np.ndarray
    feasible: bool
    n_evals: int
    n_grad_evals: int = 0
    wall_s: float = 0.0
    status: str = ""
    history: list = field(default_factory=list)
    options: dict = field(default_factory=dict)
    solver: str = ""
    seed: int | None = None
    info: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """Plain, strictly JSON-able dict (non-finite floats become None)."""
        return {f.name: jsonable(getattr(self, f.name)) for f in fields(self)}

    @classmethod
    def from_dict(cls, d: dict) -> "Result":
        """Inverse of :meth:`to_dict` (None in ``f``/``g`` read back as ``inf``)."""
        d = dict(d)
        inf = lambda v: np.inf if v is None else float(v)  # noqa: E731
        d["x"] = np.asarray([np.nan if v is None else v for v in d["x"]], dtype=float)
        d["f"] = inf(d["f"])
        d["g"] = np.asarray([inf(v) for v in d["g"]], dtype=float)
        d["history"] = [tuple(h) if isinstance(h, list) else h for h in d.get("history", [])]
        return cls(**d)

    def __repr__(self) -> str:
        return (f"Result({self.solver}: f={self.f:.6g}, feasible={self.feasible}, "
                f"n_evals={self.n_evals}, status={self.status!r}, wall_s={self.wall_s:.3g})")
