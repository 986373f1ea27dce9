"""Settings of the Pareto study: defaults, tolerances, the hypervolume reference, the printed points."""
from __future__ import annotations

from formulations.paper import data as paper
from formulations.paper.presets import PRESETS

#: Hypervolume reference in (BA / BA_pas, DTL / DTL_pas): 30 % worse than Z0 in comfort, 10 %
#: worse in tyre load. Shared by every front, network or conventional, at any speed.
REFERENCE_POINT = (1.3, 1.1)
#: grid points of the exact 1-D conventional front
PASSIVE_GRID = 401
DEFAULTS = dict(points=30, n_starts=2, anchor_starts=8, budget=300, seed=0)
#: IPOPT options of every solve: constraints met with this margin (ratio units) so that the
#: numpy re-evaluation agrees with CasADi's feasibility
IPOPT_OPTIONS = dict(g_margin=1e-9)
#: a network point dominates the conventional front only by more than this fraction of DTL_conv
#: (a network that reduces to a damper must not "dominate" by rounding)
DOMINANCE_RTOL = 1e-6
#: relative tolerance below which a repair solve is not worth it
REPAIR_RTOL = 1e-7
#: printed RMS per speed: the paper's points on the plots
PRINTED = paper.TABLES_BY_SPEED_M_S
NETWORKS = tuple(PRESETS)
