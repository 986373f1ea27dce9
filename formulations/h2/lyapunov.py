"""RMS responses as H2 norms: one Lyapunov equation per evaluation (numpy/scipy path)."""
from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy import linalg

from formulations.errors import NotStable
from formulations.model.quartercar import OUTPUTS, QuarterCar
from formulations.model.road import Road
from formulations.model.vehicle import Vehicle

_EPS = np.finfo(float).eps
#: Below Re(lambda) = -TRUSTED_EPS ||A||_1 for every eigenvalue, one solve and one refinement step suffice.
TRUSTED_EPS = 1e4 * _EPS
#: Otherwise the solution is refined (residuals in extended precision) and accepted only if the
#: output variances settle to this relative change: a lightly damped loop whose Lyapunov
#: equation is numerically singular does not settle and is reported as not stable.
SETTLE_RTOL = 1e-7
REFINE_STEPS = 4


@dataclass(frozen=True, eq=False)
class RMS(Mapping):
    """RMS body acceleration (m/s^2), suspension working space (m) and dynamic tyre load (N).

    Also a read-only mapping over :data:`~formulations.model.quartercar.OUTPUTS`, so that code
    looping over the three outputs reads ``rms[k]``; it equals any mapping with the same items.

    Examples
    --------
    >>> r = RMS(1.0, 0.01, 1000.0)
    >>> r["DTL"], list(r), r == {"BA": 1.0, "SWS": 0.01, "DTL": 1000.0}
    (1000.0, ['BA', 'SWS', 'DTL'], True)
    >>> r.ratios(RMS(2.0, 0.02, 500.0)).to_dict()
    {'BA': 0.5, 'SWS': 0.5, 'DTL': 2.0}
    """

    BA: float
    SWS: float
    DTL: float

    def __getitem__(self, output: str) -> float:
        if output not in OUTPUTS:
            raise KeyError(output)
        return getattr(self, output)

    def __iter__(self):
        return iter(OUTPUTS)

    def __len__(self) -> int:
        return len(OUTPUTS)

    def ratios(self, base: "Mapping[str, float]") -> "RMS":
        """Each output over the same output of ``base`` (e.g. the conventional suspension)."""
        return RMS(*(float(self[k] / base[k]) for k in OUTPUTS))

    def to_dict(self) -> dict:
        return {k: float(self[k]) for k in OUTPUTS}

    @classmethod
    def from_dict(cls, d: "Mapping[str, float]") -> "RMS":
        return cls(*(float(d[k]) for k in OUTPUTS))


def spectral_abscissa(A: np.ndarray) -> float:
    """max Re lambda(A), computed with balancing."""
    return float(np.max(linalg.eigvals(A).real))


def in_trusted_band(A: np.ndarray) -> bool:
    """True if every eigenvalue of ``A`` has Re < -TRUSTED_EPS ||A||_1 (one solve is accurate there)."""
    A = np.asarray(A, dtype=float)
    return bool(np.all(np.isfinite(A)) and spectral_abscissa(A) < -TRUSTED_EPS * np.linalg.norm(A, 1))


def _lyap(A, Q):
    with warnings.catch_warnings():
        # scipy warns and perturbs when lambda_i + lambda_j ~ 0; the settling test below judges that
        warnings.simplefilter("ignore", RuntimeWarning)
        return linalg.solve_continuous_lyapunov(A, -Q)


def gramian(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Controllability Gramian P of A P + P A^T + B B^T = 0 (Bartels-Stewart, one solve)."""
    P = _lyap(A, B @ B.T)
    return 0.5 * (P + P.T)


def output_variances(A, B, C) -> np.ndarray:
    """Unit-intensity output variances diag(C P C^T); raises :class:`NotStable` where there are none.

    The Gramian is refined with residuals in extended precision: once where every eigenvalue
    lies well inside the left half-plane for the matrix scale, up to REFINE_STEPS times
    otherwise, and then the variances must settle (relative change <= SETTLE_RTOL); an
    undamped or numerically undamped loop does not settle.
    """
    if not np.all(np.isfinite(A)):
        raise NotStable("the state matrix is not finite")
    abscissa = spectral_abscissa(A)
    scale = np.linalg.norm(A, 1)
    if abscissa > TRUSTED_EPS * scale:
        raise NotStable("the closed loop is unstable")
    Q = B @ B.T
    P = _lyap(A, Q)
    var = np.einsum("ij,jk,ik->i", C, P, C)
    trusted = abscissa < -TRUSTED_EPS * scale
    Al, Ql = A.astype(np.longdouble), Q.astype(np.longdouble)
    change = np.inf
    # one refinement step even in the trusted band: a single solve can be 1e-6 off there
    for _ in range(1 if trusted else REFINE_STEPS):
        Pl = P.astype(np.longdouble)
        P = P + _lyap(A, (Al @ Pl + Pl @ Al.T + Ql).astype(float))
        new = np.einsum("ij,jk,ik->i", C, P, C)
        change = np.max(np.abs(new - var) / np.abs(new))
        var = new
        if change <= 1e-3 * SETTLE_RTOL:
            break
    if not trusted and not change <= SETTLE_RTOL:
        raise NotStable("the loop is undamped or so lightly damped that its RMS cannot be "
                        "resolved in double precision: treated as not stable")
    if np.any(~np.isfinite(var)) or np.any(var <= 0):
        raise NotStable("the Lyapunov solution is not positive: the loop is not stable")
    return var


def rms_from_state_space(A, B, C, noise_intensity: float) -> RMS:
    return RMS(*np.sqrt(noise_intensity * output_variances(A, B, C)))


def is_stable(A: np.ndarray, B: np.ndarray | None = None, C: np.ndarray | None = None) -> bool:
    """True if the loop has finite, resolvable RMS outputs (B and C default to identity)."""
    n = A.shape[0]
    try:
        output_variances(A, np.eye(n) if B is None else B, np.eye(n) if C is None else C)
        return True
    except NotStable:
        return False


def evaluate(model: QuarterCar, params: dict, road: Road = Road(), vehicle: Vehicle = Vehicle()) -> RMS:
    """RMS of (BA, SWS, DTL) for one suspension; raises :class:`NotStable` if there is none.

    Examples
    --------
    >>> from formulations.model.quartercar import OUTPUTS, QuarterCar
    >>> r = evaluate(QuarterCar(None), {"c": 1500.0})
    >>> 0.5 < r.BA < 3
    True
    """
    A, B, C = model.state_space(vehicle, params, road.decay_per_s, road.gain)
    return rms_from_state_space(A, B, C, road.noise_intensity)


__all__ = ["RMS", "NotStable", "evaluate", "gramian", "is_stable", "output_variances", "in_trusted_band"]
