"""The paper's Section 3.3 and 4 analyses, each a short composition returning plain JSON-able dicts.

Every function takes its inputs, an :class:`~formulations.operating_point.OperatingPoint`
``point`` (default :meth:`OperatingPoint.at`) and an ``out_dir``, writes its PNG(s) and CSV
there and returns ``{..numbers.., "files": {...paths...}, "provenance": {...}}``, the
provenance holding the flat fields of the point and the whole ``operating_point``;
non-finite numbers become None (strict JSON). Inside, rows are typed (:class:`SweepRow`,
:class:`SimulationCheck`, :class:`Optimum`) and become dicts only there.
Physics lives in :mod:`formulations` (``retuned`` for Z0*, ``responses`` for frequency
responses, equivalent damping ratio and batched RMS, ``simulate`` for common-road
simulation); this package only composes and plots (matplotlib's
object-oriented ``Figure``, Agg canvas, no global pyplot state).

=========================  ==============================================================
function                   paper counterpart
=========================  ==============================================================
:func:`speed_sweep`        Tables 3-5 (Z0, Z0*, networks fixed at the reference speed and re-optimised)
:func:`frequency_responses`  Fig. 7
:func:`equivalent_damping_ratio`  Eq. (18)-(23), Fig. 8
:func:`sensitivity_maps`   Table 6, Figs. 9-12
:func:`time_domain`        Figs. 5-6, Tables 4-5 (simulated RMS beside the H2 RMS)
=========================  ==============================================================

Budgets
-------
:data:`BUDGETS` holds the keyword arguments of each function for ``quick`` and ``full``.

Optimisations go through an injectable ``solver(problem, x0=None, seed=0) -> Result``;
the default, :func:`default_solver`, is IPOPT multistart (``solvers.SOLVERS["multistart"]``,
in-process ``scheduler="sync"``, the warm start as the first start).

Modules
-------
:mod:`.common` (budgets, shared constants, helpers), :mod:`.speed`, :mod:`.frequency`,
:mod:`.damping`, :mod:`.sensitivity` and :mod:`.timedomain`, one analysis each (the motor
constant and the coil are :mod:`studies.motor`'s);
their public names are re-exported here.
"""
from __future__ import annotations

from .common import (BUDGETS, PAPER_BY_SPEED, PAPER_SPEEDS_M_S, UNITS, Optimum, Start, build_models,
                     default_solver, optimise)
from .damping import FIG8_CLAIMS, equivalent_damping_ratio
from .frequency import frequency_responses
from .sensitivity import DEFAULT_PAIRS, PAIR_FIGURE, sensitivity_maps
from .speed import SweepRow, speed_sweep
from .timedomain import AGREEMENT_SE, SimulationCheck, time_domain

__all__ = ["BUDGETS", "PAPER_BY_SPEED", "PAPER_SPEEDS_M_S", "UNITS", "FIG8_CLAIMS", "DEFAULT_PAIRS", "PAIR_FIGURE",
           "AGREEMENT_SE", "speed_sweep", "frequency_responses", "equivalent_damping_ratio", "sensitivity_maps",
           "time_domain", "build_models", "default_solver", "optimise", "Optimum", "Start", "SweepRow",
           "SimulationCheck"]
