"""The topology atlas: every network of one resistor and up to four reactive elements, each optimised
by multi-start IPOPT, verified (numpy re-evaluation, positive-real verdict), reduced and ranked.

* :mod:`.solve`    one network (one Dask task): starts, IPOPT, re-evaluation, verdict
* :mod:`.reduce`   what an optimum reduces to (elements at a bound as shorts and opens)
* :mod:`.families` networks that reach the same reduced optimum
* :mod:`.record`, :mod:`.result` typed results; :mod:`.store` the JSONL checkpoint
* :mod:`.engine`   :func:`run_atlas` on Dask; :mod:`.output` atlas.md, .csv, .json, .png
"""
from .engine import run_atlas
from .families import Family, families
from .record import NetworkResult, Passivity, Reduction
from .result import AtlasResult
from .solve import solve_network

__all__ = ["AtlasResult", "Family", "NetworkResult", "Passivity", "Reduction", "families", "run_atlas",
           "solve_network"]
