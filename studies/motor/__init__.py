"""The motor study (``hmdv motor``): what a real motor -- its constant k_t k_e and its coil R_m, L_m --
does to the best suspension networks (:func:`run_motor`; the grid and typed rows in :mod:`.records`,
the verdicts and files in :mod:`.output`)."""
from .records import CANDIDATES, Candidate, GridPoint, MotorRow, grid, practical
from .run import DEFAULT_OUT, QUICK_STARTS, bound_candidate, run_motor

__all__ = ["CANDIDATES", "Candidate", "DEFAULT_OUT", "GridPoint", "MotorRow", "QUICK_STARTS", "bound_candidate",
           "grid", "practical", "run_motor"]
