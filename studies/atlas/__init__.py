"""The topology atlas: every network of 1..3 resistors, up to five reactive elements and up to six elements,
each optimised by a multi-start (SLSQP explores, IPOPT polishes), verified (numpy re-evaluation,
positive-real verdict), reduced and ranked, and the smallest network of each bound degree.

* :mod:`.solve`    one network (one Dask task): starts, the explorer, the polish, re-evaluation, verdict
* :mod:`.reduce`   what an optimum reduces to (elements at a bound as shorts and opens)
* :mod:`.families` networks that reach the same reduced optimum
* :mod:`.smallest` the smallest network attaining the bound of each degree
* :mod:`.record`, :mod:`.result` typed results; :mod:`.store` the JSONL checkpoint
* :mod:`.engine`   :func:`run_atlas` and :func:`solve_networks` on Dask; :mod:`.output` atlas.md, .csv, .json,
  .png
"""
from .engine import run_atlas, solve_networks
from .families import Family, families
from .record import NetworkResult, Passivity, Reduction
from .result import AtlasResult
from .smallest import Smallest, smallest_networks
from .solve import solve_network

__all__ = ["AtlasResult", "Family", "NetworkResult", "Passivity", "Reduction", "Smallest", "families", "run_atlas",
           "smallest_networks", "solve_network", "solve_networks"]
