"""Seeded time-domain simulation of the closed loop under the white-noise road.

The linear system is discretised exactly (zero-order hold of the state, Van Loan's
method for the noise covariance), so the simulated outputs are samples of the same
stationary process whose variance the H2 norm gives, with no integration error.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import linalg

from .h2 import NotStable, gramian, is_stable
from .quartercar import OUTPUTS, QuarterCar
from .road import Road
from .vehicle import Vehicle


@dataclass(frozen=True)
class Simulation:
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
            mean_sq = ms.mean()
            out[k] = float(ms.std(ddof=1) / np.sqrt(batches) / (2 * np.sqrt(mean_sq)))
        return out


def discretise(A, B, q: float, dt: float):
    """(Phi, Qd): x_{k+1} = Phi x_k + e_k, e_k ~ N(0, Qd), exact for E[w w'] = q delta."""
    n = A.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n] = -A
    M[:n, n:] = q * B @ B.T
    M[n:, n:] = A.T
    E = linalg.expm(M * dt)
    phi = E[n:, n:].T
    qd = phi @ E[:n, n:]
    return phi, 0.5 * (qd + qd.T)


def _psd_sqrt(M: np.ndarray) -> np.ndarray:
    """A square root S S^T = M of a covariance that is singular along uncontrollable modes."""
    w, V = np.linalg.eigh(0.5 * (M + M.T))
    return V * np.sqrt(np.clip(w, 0.0, None))


def simulate(model: QuarterCar, params: dict, road: Road = Road(), vehicle: Vehicle = Vehicle(),
             duration_s: float = 100.0, dt_s: float = 1e-3, seed: int = 0) -> Simulation:
    """Simulate from the stationary distribution, so no start-up transient biases the RMS."""
    A, B, C = model.state_space(vehicle, params, road.decay_per_s, road.gain)
    if not is_stable(A, B, C):
        raise NotStable("the closed loop is not asymptotically stable")
    phi, qd = discretise(A, B, road.noise_intensity, dt_s)
    rng = np.random.default_rng(seed)
    steps = int(round(duration_s / dt_s))
    chol = _psd_sqrt(qd)
    x = _psd_sqrt(road.noise_intensity * gramian(A, B)) @ rng.standard_normal(len(A))
    noise = rng.standard_normal((steps, len(A))) @ chol.T
    states = np.empty((steps, len(A)))
    for k in range(steps):
        states[k] = x
        x = phi @ x + noise[k]
    y = states @ C.T
    return Simulation(np.arange(steps) * dt_s, states[:, -1], dict(zip(OUTPUTS, y.T)))
