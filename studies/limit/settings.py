"""Settings of the limit fronts: defaults, tolerances, the study's budgets."""
from __future__ import annotations

#: defaults of :func:`studies.limit.run_limit` and ``hmdv pareto --limit``: largest degree (``full``: with
#: ``--full``), points of the shared BA grid, random starts per point and branch, per anchor, per branch at
#: the Table 2 eps of a degree without the bound's optimum (the bound's own number of starts), IPOPT's
#: iteration limit, best atlas networks fronted per number of reactive elements and box, seed
DEFAULTS = dict(max_degree=4, full_degree=6, points=30, starts=2, anchor_starts=4, table2_starts=16, max_iter=300,
                per_degree=1, seed=0)
#: the network fronts beside the limit: multi-start solves per point and per anchor, IPOPT iteration limit
NETWORK_SETTINGS = dict(n_starts=2, anchor_starts=8, budget=300)
#: a point is "below" another within this relative tolerance in BA and DTL (the solver's tolerance: IPOPT
#: stops at 1e-8, the constraints keep a 1e-9 margin, a network's design enters the form to ~1e-8)
RTOL = 1e-6
#: the Table 2 point of a front reproduces the bound's J within this (relative)
BOUND_RTOL = 1e-5
#: relative DTL improvement below which a repair solve is not worth it
REPAIR_RTOL = 1e-7
#: refinement rounds per degree (a refined eps is started from the design it must dominate, so one
#: round nearly always suffices)
REFINE_ROUNDS = 2
#: a network "reaches" the limit where its BA is within this of the limit's at equal DTL
REACH_RTOL = 1e-3
#: the study report's budgets (``hmdv study``; quick: at most ~35 s on 2 idle cores): keyword arguments of
#: :func:`studies.limit.run_limit`
STUDY = {"quick": dict(max_degree=2, points=8, starts=1, anchor_starts=2, table2_starts=4, active=False,
                       network_settings={"n_starts": 0, "anchor_starts": 3}),
         "full": dict(max_degree=6, points=30, starts=2, anchor_starts=4, active=True, per_degree=2)}

__all__ = ["BOUND_RTOL", "DEFAULTS", "NETWORK_SETTINGS", "REACH_RTOL", "REFINE_ROUNDS", "REPAIR_RTOL", "RTOL",
           "STUDY"]
