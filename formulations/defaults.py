"""Every default of an operating point, in one place.

The paper states the speed (Sect. 3.2, 20 m/s) and the element box (Eq. 17, open below:
``0 < x``, closed here at 1e-9 of each unit). It never states the damper of its
conventional suspension nor the noise convention of Eq. (14); those two are fitted
jointly to its nine Z0 numbers (Tables 3-5) and ``hmdv calibrate`` recomputes them.
:class:`formulations.operating_point.OperatingPoint` resolves every ``None`` against
this module and nothing else does.
"""
from __future__ import annotations

#: vehicle speed of the paper's optimisation, m/s (Sect. 3.2)
DEFAULT_SPEED_M_S = 20.0
#: white-noise intensity q of the road, E[w w'] = q delta; fitted (ISO 8608 would be 1/2)
DEFAULT_NOISE_INTENSITY = 0.4764
#: damper c_pas of the conventional suspension Z0, N s/m; fitted, never stated by the paper
DEFAULT_BASELINE_DAMPING_NS_PER_M = 860.6

#: element box of Eq. (17): (lower, upper) per element kind, SI (H, F, ohm)
PAPER_BOX = {"L": (1e-9, 0.8), "C": (1e-9, 0.8), "R": (1e-9, 1000.0)}
#: a wider box, to tell conclusions of the physics from artefacts of the paper's box
WIDE_BOX = {"L": (1e-12, 1e3), "C": (1e-12, 1e3), "R": (1e-12, 1e6)}
#: range of the conventional damper c where it is a decision variable (Z0*, its Pareto front), N s/m
DAMPER_RANGE_NS_PER_M = (10.0, 1e5)
#: q that reproduces the ISO 8608 one-sided displacement PSD G_q n0^2 u / f^2
ISO8608_NOISE_INTENSITY = 0.5
