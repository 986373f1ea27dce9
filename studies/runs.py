"""One optimisation run on the Table 2 problem, recorded with everything that produced it."""
from __future__ import annotations

from formulations.operating_point import OperatingPoint
from solvers import get_solver
from solvers.problem import Evaluation
from solvers.result import jsonable

from .problems import table2_problem


def run(network: str, solver: str, seed: int = 0, budget: int | None = None,
        point: OperatingPoint | None = None, **options) -> dict:
    """Solve the Table 2 problem for ``network`` at ``point`` and return a JSON-able record."""
    problem = table2_problem(network, point)
    solve = get_solver(solver)
    result = solve(problem, budget=budget, seed=seed, **options)
    return record(problem, result)


def record(problem, result) -> dict:
    """Result of ``solve`` on a SuspensionProblem, in SI, with provenance."""
    values = problem.table2.values(result.x) if result.x is not None else None
    rms = problem.table2.rms(result.x) if result.x is not None else None
    return jsonable({
        **problem.provenance(),
        "solver": result.solver, "seed": result.seed,
        "values": values, "rms": rms, "baseline_rms": problem.table2.baseline(),
        "J": result.f if rms is not None else None,
        "g": result.g, "feasible": bool(result.feasible and rms is not None),
        # jsonable turns the infinite violation of an undefined point into null
        "violation": None if result.g is None else Evaluation(result.f, result.g).violation,
        "n_evals": result.n_evals, "n_grad_evals": result.n_grad_evals,
        "wall_s": result.wall_s, "status": result.status,
        "history": result.history, "options": result.options,
    })
