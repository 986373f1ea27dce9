"""The limit fronts (issue 19): comfort against tyre load for the best positive-real admittance of each
McMillan degree, and how far the networks' fronts lie from them.

Every passive network of K reactive elements has a positive-real admittance of McMillan degree at
most K, so the front of RMS body acceleration against RMS dynamic tyre load (SWS <= SWS_pas) over
the positive-real admittances of degree K (the immittance bound's form, :mod:`formulations.bound`)
is a line no such network crosses. The fronts are the network fronts' epsilon-constraint IPOPT
(:mod:`studies.pareto`) over the bound's form, both branches (with and without a capacitor across
the terminals), warm-started along the front, from the front of degree K-1 and from the networks'
designs, each point from several starts, every point re-evaluated by the numpy path and its
admittance judged by the project's positive-real verdict.

Modules: :mod:`.settings`, :mod:`.record` and :mod:`.store` (checkpoints), :mod:`.solve` (one start,
one Dask task), :mod:`.seeds` (the bound's optima as starts of the Table 2 points), :mod:`.chain` (the
fronts of one chain, degree by degree), :mod:`.networks` (which
networks, their fronts), :mod:`.gaps` (gaps and checks), :mod:`.result`, :mod:`.engine`
(:func:`run_limit`), :mod:`.output` (table, CSV, JSON, figures), :mod:`.data` (the shipped best
atlas networks).
"""
from .engine import DEFAULT_OUT, run_limit
from .output import FILES, markdown, write_outputs
from .result import LimitFront, LimitPoint, LimitResult, NetworkGap
from .settings import DEFAULTS, RTOL, STUDY

__all__ = ["DEFAULTS", "DEFAULT_OUT", "FILES", "LimitFront", "LimitPoint", "LimitResult", "NetworkGap", "RTOL", "STUDY",
           "markdown", "run_limit", "write_outputs"]
