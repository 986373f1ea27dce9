"""RMS responses as H2 norms: one Lyapunov equation per evaluation (numpy/scipy path)."""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from scipy import linalg

from .quartercar import OUTPUTS, QuarterCar
from .road import Road
from .vehicle import Vehicle

_EPS = np.finfo(float).eps
#: Every eigenvalue must satisfy Re(lambda) < -MARGINAL_RTOL |lambda|: closer to the imaginary
#: axis than that, a mode cannot be told from an undamped one in double precision.
MARGINAL_RTOL = 1e3 * _EPS
#: Below Re(lambda) = -TRUSTED_EPS ||A||_1 the Lyapunov solution is well resolved; between the
#: two bounds the RMS is accepted only if the controllability and observability Gramians agree.
TRUSTED_EPS = 1e4 * _EPS
#: relative agreement demanded of the two Gramian routes in the doubtful band
CROSS_CHECK_RTOL = 1e-9


class NotStable(ArithmeticError):
    """The closed loop is unstable or marginally stable: it has no finite RMS."""


@dataclass(frozen=True)
class RMS:
    """RMS body acceleration (m/s^2), suspension working space (m) and dynamic tyre load (N)."""

    BA: float
    SWS: float
    DTL: float

    def as_dict(self) -> dict:
        return {"BA": self.BA, "SWS": self.SWS, "DTL": self.DTL}


def spectral_abscissa(A: np.ndarray) -> float:
    """max Re lambda(A), computed with balancing."""
    return float(np.max(linalg.eigvals(A).real))


def stability_class(A: np.ndarray) -> str:
    """``"stable"``, ``"doubtful"`` (stable, but close to the axis for the matrix scale) or ``"not stable"``."""
    if not np.all(np.isfinite(A)):
        return "not stable"
    lam = linalg.eigvals(A)
    if np.any(lam.real >= -MARGINAL_RTOL * np.abs(lam)):
        return "not stable"
    return "stable" if lam.real.max() < -TRUSTED_EPS * np.linalg.norm(A, 1) else "doubtful"


def is_stable(A: np.ndarray) -> bool:
    """Asymptotic stability with a margin resolvable in double precision."""
    return stability_class(A) != "not stable"


def gramian(A: np.ndarray, B: np.ndarray, refine: int = 2) -> np.ndarray:
    """Controllability Gramian P of A P + P A^T + B B^T = 0 (Bartels-Stewart).

    A few steps of iterative refinement with residuals in extended precision
    recover the accuracy that stiff, widely graded loops lose in one solve.
    """
    Q = B @ B.T
    with warnings.catch_warnings():
        # scipy warns and perturbs when lambda_i + lambda_j ~ 0; is_stable() has excluded that
        warnings.simplefilter("ignore", RuntimeWarning)
        P = linalg.solve_continuous_lyapunov(A, -Q)
    if refine:
        Al, Ql = A.astype(np.longdouble), Q.astype(np.longdouble)
        for _ in range(refine):
            Pl = P.astype(np.longdouble)
            resid = (Al @ Pl + Pl @ Al.T + Ql).astype(float)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                dP = linalg.solve_continuous_lyapunov(A, -resid)
            P = P + dP
    return 0.5 * (P + P.T)


def output_variances(A, B, C) -> np.ndarray:
    """Unit-intensity output variances diag(C P C^T), cross-checked where the loop is doubtful."""
    verdict = stability_class(A)
    if verdict == "not stable":
        raise NotStable("the closed loop is not asymptotically stable")
    var = np.einsum("ij,jk,ik->i", C, gramian(A, B), C)
    if verdict == "doubtful":
        dual = np.array([(B.T @ gramian(A.T, c[:, None]) @ B).item() for c in C])
        if not np.allclose(var, dual, rtol=CROSS_CHECK_RTOL, atol=0):
            raise NotStable("the loop is so lightly damped that its RMS cannot be resolved "
                            "in double precision: treated as not stable")
    return var


def rms_from_state_space(A, B, C, noise_intensity: float) -> RMS:
    var = noise_intensity * output_variances(A, B, C)
    if np.any(~np.isfinite(var)) or np.any(var < 0):
        raise NotStable("the Lyapunov solution is not finite and positive: the loop is not stable")
    return RMS(*np.sqrt(var))


def evaluate(model: QuarterCar, params: dict, road: Road = Road(), vehicle: Vehicle = Vehicle()) -> RMS:
    """RMS of (BA, SWS, DTL) for one suspension; raises :class:`NotStable` if there is none.

    Examples
    --------
    >>> from formulations.quartercar import QuarterCar
    >>> r = evaluate(QuarterCar(None), {"c": 1500.0})
    >>> 0.5 < r.BA < 3
    True
    """
    A, B, C = model.state_space(vehicle, params, road.decay_per_s, road.gain)
    return rms_from_state_space(A, B, C, road.noise_intensity)


__all__ = ["RMS", "NotStable", "evaluate", "gramian", "is_stable", "OUTPUTS"]
