"""Immittance bound (issue 11): the best positive-real admittance of each McMillan degree.

Every passive network of n reactive elements (any number of resistors, even transformers) has
a positive-real admittance of McMillan degree at most n, so the best positive-real Y of degree n
in the Table 2 problem bounds every such network. Modules, one concept each:

* :mod:`.spec`        :class:`BoundSpec` (degree, branch, passive or active), the frequency scale
* :mod:`.form`        the free parameterisations (port-Hamiltonian passive form, stable active form),
                      why they are complete, padding and starts
* :mod:`.loop`        the closed loop: quarter car with a force port, motor, coil, network
* :mod:`.admittance`  :class:`OptimalAdmittance`: coefficients, poles, zeros, PR verdict
* :mod:`.problem`     :class:`BoundProblem`: the Table 2 objective and constraints, CasADi and numpy

Examples
--------
>>> from formulations.bound import BoundSpec, bound_problem
>>> p = bound_problem(BoundSpec(2, "improper"))
>>> p.names
('r1', 'l1', 'g1', 's', 'beta')
"""
from formulations.bound.admittance import OptimalAdmittance
from formulations.bound.problem import THETA_BOUND, BoundProblem, bound_problem
from formulations.bound.spec import BRANCHES, FREQUENCY_SCALE_RAD_S, BoundSpec, branches

__all__ = ["BRANCHES", "FREQUENCY_SCALE_RAD_S", "THETA_BOUND", "BoundProblem", "BoundSpec", "OptimalAdmittance",
           "bound_problem", "branches"]
