"""The two wrappers of the public API (:mod:`studies`) where the existing call was awkward from a script.

:func:`optimize` is :func:`studies.runs.run` with the defaults a script wants (IPOPT, the default
operating point) and a :class:`~formulations.model.netlist.Netlist` accepted as well as its text;
:func:`plot_fronts` is :func:`studies.pareto.output.plot` for a whole
:class:`~studies.pareto.results.FrontSet`.
"""
from __future__ import annotations

from pathlib import Path

from formulations.model.netlist import Netlist
from formulations.operating_point import OperatingPoint

from .pareto.output import plot
from .pareto.results import FrontSet
from .records import RunRecord
from .runs import run


def optimize(network: "str | Netlist | None", solver: str = "ipopt", point: OperatingPoint | None = None,
             seed: int = 0, budget: int | None = None, **options) -> RunRecord:
    """Solve the paper's problem (Eq. 15-17) for one suspension with one solver.

    ``min DTL/DTL_pas`` subject to BA, SWS and DTL no worse than the conventional suspension Z0,
    over the element box of ``point``, in log10 element values.

    Parameters
    ----------
    network : str, Netlist or None
        A preset name ``"Z1"``..``"Z9"``, a netlist text or :class:`Netlist`, or ``None`` for the
        damper c of Z0.
    solver : str, default "ipopt"
        A name of :data:`solvers.SOLVERS`.
    point : OperatingPoint, optional
        Vehicle, road, baseline damper and element box; default :meth:`OperatingPoint.at`.
    seed : int, default 0
        Random seed of the solver.
    budget : int, optional
        Evaluation budget (IPOPT and multistart: iteration limit per solve); default the solver's.
    **options
        Passed to the solver (e.g. ``n_starts=8`` for ``"multistart"``).

    Returns
    -------
    RunRecord
        Values, RMS, J, constraints, feasibility and counts in SI; ``to_dict()`` for JSON.
        :func:`formulations.recheck` judges the optimum again.

    Raises
    ------
    NetlistError
        (an :class:`~formulations.errors.InputError`) for an unknown preset or a malformed netlist.
    SolverInputError
        For an unknown solver or an option the solver does not take.

    Examples
    --------
    >>> rec = optimize("Z7", solver="ipopt")
    >>> rec.feasible, rec.J < 1, sorted(rec.values)
    (True, True, ['C1', 'C2', 'L1', 'L2', 'R'])
    """
    if isinstance(network, Netlist):
        network = network.text()
    return run(network, solver, seed=seed, budget=budget, point=point, **options)


def plot_fronts(path, fronts: FrontSet, title: str | None = None) -> Path:
    """Draw Pareto fronts (RMS BA against RMS DTL) and save the figure.

    Left: every front with the conventional one, Z0, the paper's printed Table 3 points and
    the Table 2 point of each front; right (when the set has the conventional front): each
    network's DTL reduction against it at equal BA.

    Parameters
    ----------
    path : str or pathlib.Path
        The image file; its suffix says the format (``.png``, ``.pdf``, ``.svg``); missing parent
        folders are created.
    fronts : FrontSet
        What :func:`studies.run_fronts` returns.
    title : str, optional
        Figure title; default names the speed and the constraint.

    Returns
    -------
    pathlib.Path
        ``path``.

    Examples
    --------
    >>> import tempfile
    >>> from studies import run_fronts
    >>> fronts = run_fronts([], points=4, progress=False)   # the conventional front alone, no Dask
    >>> with tempfile.TemporaryDirectory() as d:
    ...     plot_fronts(f"{d}/front.png", fronts).stat().st_size > 0
    True
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return plot(path, fronts.fronts, fronts.speed_m_s, title)


__all__ = ["optimize", "plot_fronts"]
