"""The best atlas networks of each number of reactive elements K at 20 m/s (ideal motor), shipped so
that ``hmdv pareto --limit`` fronts them without an atlas run.

Provenance: placeholder (replaced by the atlas run below).
"""
from __future__ import annotations

#: the operating point of the atlas runs these come from (``OperatingPoint.at().to_dict()``)
OPERATING_POINT = None
#: box -> rows {name, netlist, K, J, values (SI)}, the best few of each K, from ``atlas.json``
BEST: dict = {}
