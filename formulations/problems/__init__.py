"""Optimisation problems over a suspension: Table 2 (Eq. 15-17), the Pareto problem and the retuned damper Z0*."""
