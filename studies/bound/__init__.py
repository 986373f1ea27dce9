"""The immittance bound (issue 11): the best positive-real admittance of each McMillan degree, the
best active (stable) one, and how close the atlas's networks come.

* :mod:`.problem` the bound problem behind the solvers' interface
* :mod:`.solve`   one start (one Dask task): IPOPT, re-evaluation
* :mod:`.record`, :mod:`.result` typed results; :mod:`.store` the JSONL checkpoint
* :mod:`.compare` the atlas comparison and the admittances' computed structure
* :mod:`.engine`  :func:`run_bound`; :mod:`.output` bound.md, .json, .png, bound_response.png
"""
from .compare import Comparison, Structure
from .engine import run_bound
from .record import StartResult
from .result import BoundResult, DegreeBound
from .solve import solve_start

__all__ = ["BoundResult", "Comparison", "DegreeBound", "StartResult", "Structure", "run_bound", "solve_start"]
