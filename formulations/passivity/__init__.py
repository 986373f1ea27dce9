"""Positive-real (passive realisability) verdicts for admittances Y(s) = N(s)/D(s).

Modules, one concept each:

* :mod:`.polynomials` exact polynomial helpers (Routh, Sturm, even part, scaling)
* :mod:`.rational`    exact Y (QQ coefficients), cancellation, pole split
* :mod:`.realisation` minimal, balanced, frequency- and gain-scaled state space
* :mod:`.kyp`         positive-real lemma LMI, cvxpy + Clarabel
* :mod:`.algebraic`   exact even-polynomial / Sturm / Routh test
* :mod:`.sweep`       dense frequency sweep of Re Y(jw)
* :mod:`.verdict`     the combined verdict (all three must agree)
* :mod:`.paper_check` the paper's networks and printed admittances at Table 2

Examples
--------
>>> from formulations.passivity import check_coefficients
>>> check_coefficients([1, 1], [1, 2])["positive_real"]
True
"""
from .rational import Admittance
from .verdict import check_admittance, check_coefficients, check_netlist, verdict_for_values


def paper_report() -> dict:
    """See :func:`.paper_check.paper_report` (imported lazily: it needs formulations.paper.presets)."""
    from .paper_check import paper_report as report

    return report()


__all__ = ["Admittance", "check_admittance", "check_coefficients", "check_netlist", "paper_report",
           "verdict_for_values"]
