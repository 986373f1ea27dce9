"""Seeded time-domain simulation of closed loops under the white-noise road.

The linear system is discretised exactly (zero-order hold of the state; noise
covariance Qd = P - Phi P Phi^T from the stationary covariance P, which needs only
e^{A dt} and so stays finite for the stiff loops that elements at the box bounds
give) and started from its stationary distribution. The simulated outputs are
samples of the same stationary process whose variance the H2 norm gives, with no
integration error and no start-up transient.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import linalg
from scipy.linalg import block_diag

from formulations.h2.lyapunov import NotStable, gramian, is_stable
from formulations.model.quartercar import OUTPUTS, QuarterCar
from formulations.operating_point import OperatingPoint


@dataclass(frozen=True)
class Simulation:
    """One simulated loop: time, road displacement and the three outputs, sampled every ``dt_s``."""

    time_s: np.ndarray
    road_m: np.ndarray
    outputs: dict  # "BA" (m/s^2), "SWS" (m), "DTL" (N) -> array

    def rms(self) -> dict:
        return {k: float(np.sqrt(np.mean(v ** 2))) for k, v in self.outputs.items()}

    def rms_standard_error(self, batches: int = 20) -> dict:
        """Standard error of the RMS by batch means (batches long against the correlation time)."""
        out = {}
        for k, v in self.outputs.items():
            ms = np.array([np.mean(b ** 2) for b in np.array_split(v, batches)])
            out[k] = float(ms.std(ddof=1) / np.sqrt(batches) / (2 * np.sqrt(ms.mean())))
        return out


def discretise(A, B, q: float, dt: float):
    """(Phi, Qd, P): x_{k+1} = Phi x_k + e_k, e_k ~ N(0, Qd), exact for stable A and E[w w'] = q delta.

    P is the stationary covariance (A P + P A^T + q B B^T = 0) and Qd = P - Phi P Phi^T,
    the integral of e^{As} q B B^T e^{A^T s} over [0, dt].
    """
    P = q * gramian(A, B)
    phi = linalg.expm(A * dt)
    qd = P - phi @ P @ phi.T
    return phi, 0.5 * (qd + qd.T), P


def _psd_sqrt(M: np.ndarray) -> np.ndarray:
    """A square root S S^T = M of a covariance that is singular along uncontrollable modes."""
    w, V = np.linalg.eigh(0.5 * (M + M.T))
    return V * np.sqrt(np.clip(w, 0.0, None))


def simulate_many(models, point: OperatingPoint | None = None, duration_s: float = 100.0,
                  dt_s: float = 1e-3, seed: int = 0) -> list[Simulation]:
    """Simulate several ``(QuarterCar, params)`` loops driven by the *same* road realisation.

    ``point`` gives the vehicle and the road (default :meth:`OperatingPoint.at`). The loops are
    stacked block-diagonally and driven by one white noise, so every block's road state is the
    same sample path.
    """
    point = point if point is not None else OperatingPoint.at()
    road = point.road
    blocks = [m.state_space(point.vehicle, p, road.decay_per_s, road.gain) for m, p in models]
    for (A, B, C), (m, _) in zip(blocks, models):
        if not is_stable(A, B, C):
            raise NotStable(f"the closed loop with {', '.join(m.parameter_names)} is not asymptotically stable")
    A = block_diag(*[b[0] for b in blocks])
    B = np.vstack([b[1] for b in blocks])
    C = block_diag(*[b[2] for b in blocks])
    ends = np.cumsum([b[0].shape[0] for b in blocks])
    phi, qd, P = discretise(A, B, road.noise_intensity, dt_s)
    rng = np.random.default_rng(seed)
    steps = int(round(duration_s / dt_s))
    x = _psd_sqrt(P) @ rng.standard_normal(len(A))
    noise = rng.standard_normal((steps, len(A))) @ _psd_sqrt(qd).T
    states = np.empty((steps, len(A)))
    for k in range(steps):
        states[k] = x
        x = phi @ x + noise[k]
    y = states @ C.T
    t = np.arange(steps) * dt_s
    return [Simulation(t, states[:, ends[i] - 1], dict(zip(OUTPUTS, y[:, 3 * i:3 * i + 3].T)))
            for i in range(len(models))]


def simulate(model: QuarterCar, params: dict, point: OperatingPoint | None = None,
             duration_s: float = 100.0, dt_s: float = 1e-3, seed: int = 0) -> Simulation:
    """Simulate one loop from its stationary distribution (``point`` as in :func:`simulate_many`)."""
    return simulate_many([(model, params)], point, duration_s, dt_s, seed)[0]


__all__ = ["Simulation", "discretise", "simulate", "simulate_many"]
