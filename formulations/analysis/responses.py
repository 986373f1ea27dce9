"""Frequency responses, equivalent damping ratio, batched RMS and common-road simulation.

Physics-level building blocks of the paper's Section 4 analyses (the figures and tables
are composed in :mod:`studies.analyses`).

Frequency response normalisation
--------------------------------
:meth:`formulations.model.quartercar.QuarterCar.state_space` realises the map from the road
white noise ``w`` (E[w(t) w(t+tau)] = q delta(tau)) to (BA, SWS, DTL), with the road
displacement z_r as the last state. Two normalisations are offered:

* ``per="white_noise"``: ``H_w(jw) = C (jw I - A)^-1 B``, per unit of ``w``; then
  RMS_i^2 = q / (2 pi) * integral over all real w of |H_w,i(jw)|^2 dw. It contains the road
  filter b / (jw + a) and so depends on the speed.
* ``per="road_displacement"`` (default): ``H_w / H_zr`` with ``H_zr = e_last (jw I - A)^-1 B
  = b / (jw + a)``: the vehicle's own gain per metre of road displacement,
  BA in (m/s^2)/m, SWS in m/m, DTL in N/m. It does not depend on speed or roughness
  (the road filter cancels), which is what the paper's Fig. 7 compares.

Equivalent damping ratio
------------------------
Eq. (18)-(23) of the paper: a damper c has zeta = c / (2 sqrt(k_s m_s)); the motor
with the network across it exerts F = k_t k_e Y(s) v_rel, so the network's
frequency-dependent counterpart is zeta_e(f) = |k_t k_e Y(j 2 pi f)| / (2 sqrt(k_s m_s)),
with Y = 1/Z_e the network's admittance; behind a motor coil (R_m, L_m) the motor sees
1/(R_m + s L_m + 1/Y) instead. :func:`printed_eq22_check` records where the
paper's printed Eq. (19)-(22) depart from this.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np
import sympy as sp

from formulations.errors import InputError
from formulations.h2 import lyapunov as h2
from formulations.h2.graph import CASADI, rms_function
from formulations.model.quartercar import OUTPUTS, QuarterCar, make_quarter_car
from formulations.model.road import Road
from formulations.model.vehicle import Vehicle
from formulations.operating_point import OperatingPoint
from formulations.paper.presets import SYMBOLS, printed

PER = ("road_displacement", "white_noise")


# ---------------------------------------------------------------------------------------------
# frequency responses
# ---------------------------------------------------------------------------------------------
def resolvent_response(A: np.ndarray, B: np.ndarray, C: np.ndarray, freqs_hz) -> np.ndarray:
    """``C (jw I - A)^-1 B`` at w = 2 pi f for every f; shape (len(f), rows of C), complex."""
    A, B, C = (np.asarray(M, dtype=float) for M in (A, B, C))
    w = 2 * np.pi * np.atleast_1d(np.asarray(freqs_hz, dtype=float))
    n = A.shape[0]
    M = 1j * w[:, None, None] * np.eye(n)[None] - A[None]
    X = np.linalg.solve(M, np.broadcast_to(B.astype(complex), (w.size, *B.shape)))
    return np.einsum("ij,fjk->fi", C, X)


def frequency_response(model: QuarterCar, params: dict, freqs_hz, point: OperatingPoint | None = None,
                       per: str = "road_displacement") -> dict:
    """Complex gains of BA, SWS, DTL (module notes give the two normalisations ``per``).

    ``point`` gives the vehicle and the road (default :meth:`OperatingPoint.at`).
    Returns ``{"BA": array, "SWS": array, "DTL": array}`` over ``freqs_hz``.
    """
    if per not in PER:
        raise InputError(f"per must be one of {', '.join(PER)}, got {per!r}")
    point = point if point is not None else OperatingPoint.at()
    road = point.road
    A, B, C = model.state_space(point.vehicle, params, road.decay_per_s, road.gain)
    n = A.shape[0]
    rows = np.vstack([C, np.eye(n)[-1:]])            # outputs and the road displacement state
    H = resolvent_response(A, B, rows, freqs_hz)
    if per == "road_displacement":
        H = H[:, :-1] / H[:, -1:]
    else:
        H = H[:, :-1]
    return {k: H[:, i] for i, k in enumerate(OUTPUTS)}


# ---------------------------------------------------------------------------------------------
# equivalent damping ratio, Eq. (18)-(23)
# ---------------------------------------------------------------------------------------------
def critical_damping(vehicle: Vehicle = Vehicle()) -> float:
    """2 sqrt(k_s m_s) in N s/m, the denominator of Eq. (18)."""
    return 2.0 * math.sqrt(vehicle.spring_N_per_m * vehicle.sprung_mass_kg)


def damper_damping_ratio(c: float, vehicle: Vehicle = Vehicle()) -> float:
    """Eq. (18): zeta = c / (2 sqrt(k_s m_s))."""
    return float(c) / critical_damping(vehicle)


def equivalent_damping_ratio(netlist, values: dict, freqs_hz, vehicle: Vehicle = Vehicle()) -> np.ndarray:
    """zeta_e(f) = |k_t k_e Y(j 2 pi f)| / (2 sqrt(k_s m_s)), Y = 1/Z_e the network's admittance.

    With a motor coil, Y is the admittance the motor sees, 1/(R_m + s L_m + 1/Y_network).
    """
    s = 2j * np.pi * np.atleast_1d(np.asarray(freqs_hz, dtype=float))
    Y = netlist.admittance(values, s)
    if vehicle.has_coil:
        Y = Y / (1 + (vehicle.coil_resistance_ohm + s * vehicle.coil_inductance_H) * Y)
    return np.abs(vehicle.motor_constant * Y) / critical_damping(vehicle)


def _printed_coefficients(name: str, values: dict) -> dict:
    """The paper's printed A..J of ``name`` (Eq. 9/11/13, Appendix) at the element values."""
    subs = {SYMBOLS[k]: float(v) for k, v in values.items() if k in SYMBOLS}
    return {k: float(e.subs(subs)) for k, e in printed(name).items()}


def printed_T_modulus(name: str, values: dict, freqs_hz, motor_constant: float, form: str = "eq21") -> np.ndarray:
    """|T_i(j w)| as the paper prints it, from the printed coefficients of preset ``name``.

    ``form="eq21"``: the modulus of Eq. (20)/(21), k (F..J)/(A..E) at s = j w (that ratio is
    Z_e, not 1/Z_e: see :func:`printed_eq22_check`); ``form="eq22"``: Eq. (22)'s printed
    expansion of that modulus, with its slips; ``form="admittance"``: k |(A..E)/(F..J)|, i.e.
    k |Y| from the printed coefficients (the physically meant quantity).
    """
    c = _printed_coefficients(name, values)
    w = 2 * np.pi * np.atleast_1d(np.asarray(freqs_hz, dtype=float))
    A, B, C, D, E, F, G, H, I, J = (c[k] for k in "ABCDEFGHIJ")
    num = (F * w**4 - H * w**2 + J) + 1j * (I * w - G * w**3)
    den = (A * w**4 - C * w**2 + E) + 1j * (D * w - B * w**3)
    if form == "eq21":
        return motor_constant * np.abs(num / den)
    if form == "admittance":
        return motor_constant * np.abs(den / num)
    if form == "eq22":
        n2 = F**2 * w**8 + (G**2 - 2 * F * H) * w**6 + (H**2 + 2 * F * I - 2 * I * G) * w**4 \
            + (I**2 - 2 * H * J) * w**2 + J**2
        d2 = A**2 * w**8 + (B**2 - 2 * A * C) * w**6 + (C**2 + 2 * A * D - 2 * B * E) * w**4 \
            + (D**2 - 2 * C * E) * w**2 + E**2
        with np.errstate(invalid="ignore", divide="ignore"):
            return motor_constant * np.sqrt(n2 / d2)
    raise InputError(f"form must be eq21, eq22 or admittance, got {form!r}")


@lru_cache(maxsize=1)
def printed_eq22_check() -> dict:
    """Symbolic check of the paper's Eq. (19)-(22) (sympy, cached).

    Returns a JSON-able dict: the expansion of |P(jw)|^2 for P = F s^4 + G s^3 + H s^2 + I s + J
    (and for A..E) derived here beside Eq. (22)'s printed one, coefficient by coefficient, and
    the verdicts on Eq. (19)-(21).
    """
    w = sp.Symbol("omega", positive=True)

    def expansion(c4, c3, c2, c1, c0):
        re, im = c4 * w**4 - c2 * w**2 + c0, c1 * w - c3 * w**3
        s = sp.Symbol("s")
        direct = sp.expand((c4 * s**4 + c3 * s**3 + c2 * s**2 + c1 * s + c0).subs(s, sp.I * w))
        eq21_ok = sp.simplify(direct - (re + sp.I * im)) == 0
        poly = sp.Poly(sp.expand(re**2 + im**2), w)
        return {p: poly.coeff_monomial(w**p) for p in (8, 6, 4, 2, 0)}, eq21_ok

    A, B, C, D, E, F, G, H, I, J = sp.symbols("A B C D E F G H I J")
    printed_num = {8: F**2, 6: G**2 - 2 * F * H, 4: H**2 + 2 * F * I - 2 * I * G, 2: I**2 - 2 * H * J, 0: J**2}
    printed_den = {8: A**2, 6: B**2 - 2 * A * C, 4: C**2 + 2 * A * D - 2 * B * E, 2: D**2 - 2 * C * E, 0: E**2}
    num, num21 = expansion(F, G, H, I, J)
    den, den21 = expansion(A, B, C, D, E)

    def table(derived, printed):
        return [{"power_of_omega": p, "derived": str(derived[p]), "printed": str(printed[p]),
                 "agrees": sp.expand(derived[p] - printed[p]) == 0} for p in (8, 6, 4, 2, 0)]

    num_t, den_t = table(num, printed_num), table(den, printed_den)
    return {
        "eq21_real_imaginary_split_correct": bool(num21 and den21),
        "eq22_numerator": num_t, "eq22_denominator": den_t,
        "eq22_correct": all(r["agrees"] for r in num_t + den_t),
        "findings": [
            "Eq. (19)-(20): k_t k_t is printed where the force law F = k_t k_e Y v (Eq. 7) needs k_t k_e "
            "(numerically 0.99*0.99 either way for Table 1, so it changes no number).",
            "Eq. (19) divides by Z_e, i.e. multiplies by the admittance 1/Z_e, which is right; but Eq. (20)-(22) "
            "then write T = k (F s^4+...+J)/(A s^4+...+E), and by the paper's own Eq. (8)-(13) "
            "1/Z = (A s^4+...+E)/(F s^4+...+J), so that ratio is Z_e, not 1/Z_e: Eq. (20)-(22) use the "
            "impedance where the admittance 1/Z_e belongs (k Z_e is not even a damping: its unit is "
            "N s ohm^2/m).",
            "Eq. (21): the real/imaginary split of each polynomial at s = j w is right.",
            "Eq. (22): omega^8, omega^6, omega^2, omega^0 terms are right; the omega^4 terms are wrong: "
            "numerator printed H^2 + 2FI - 2IG, correct H^2 + 2FJ - 2GI; denominator printed "
            "C^2 + 2AD - 2BE, correct C^2 + 2AE - 2BD (J and I, E and D swapped).",
        ],
    }


# ---------------------------------------------------------------------------------------------
# batched RMS
# ---------------------------------------------------------------------------------------------
@lru_cache(maxsize=32)
def _state_matrix_function(key, vehicle: Vehicle, road: Road):
    model = make_quarter_car(key)
    p = ca.SX.sym("p", len(model.parameter_names))
    A, _, _ = model.state_space(vehicle, {n: p[i] for i, n in enumerate(model.parameter_names)},
                                road.decay_per_s, road.gain, CASADI)
    return ca.Function("state_matrix", [p], [ca.densify(ca.SX(A))], ["p"], ["A"])


def _key(model: QuarterCar):
    return None if model.network is None else model.network.text()


@dataclass(frozen=True)
class BatchRMS:
    """RMS of many parameter columns (:func:`batch_rms`).

    Attributes
    ----------
    rms
        N x 3 array of (BA, SWS, DTL), NaN where the loop is not stable.
    stable
        Bool array of length N.
    n_trusted, n_fallback, n_unstable
        Columns kept from CasADi, sent to the numpy evaluator, and without an RMS.
    casadi_s, eig_s, fallback_s, total_s
        Wall times of the mapped RMS call, the eigenvalue test, the fallback and all.
    """

    rms: np.ndarray
    stable: np.ndarray
    n_trusted: int
    n_fallback: int
    n_unstable: int
    casadi_s: float
    eig_s: float
    fallback_s: float
    total_s: float

    def to_dict(self) -> dict:
        return {"rms": self.rms.tolist(), "stable": self.stable.tolist(), "n_trusted": self.n_trusted,
                "n_fallback": self.n_fallback, "n_unstable": self.n_unstable, "casadi_s": self.casadi_s,
                "eig_s": self.eig_s, "fallback_s": self.fallback_s, "total_s": self.total_s}


def batch_rms(model: QuarterCar, P, point: OperatingPoint | None = None,
              parallelization: str = "serial") -> BatchRMS:
    """RMS (BA, SWS, DTL) at every column of ``P`` (SI values in ``model.parameter_names`` order).

    The RMS of all columns comes from one mapped CasADi call (``Function.map``), the state
    matrices of all columns from another; stability is decided from batched numpy eigenvalues
    exactly as :func:`formulations.h2.graph.evaluate_casadi` does point by point: columns whose
    eigenvalues all lie in the trusted band keep the CasADi value, clearly unstable ones get NaN,
    and the few in between go to :func:`formulations.h2.lyapunov.evaluate` (NaN where it finds no RMS).
    ``point`` gives the vehicle and the road (default :meth:`OperatingPoint.at`).
    """
    point = point if point is not None else OperatingPoint.at()
    road, vehicle = point.road, point.vehicle
    P = np.asarray(P, dtype=float)
    if P.ndim == 1:
        P = P[:, None]
    n_par, N = P.shape
    if n_par != len(model.parameter_names):
        raise InputError(f"P must have {len(model.parameter_names)} rows ({', '.join(model.parameter_names)})")
    t0 = time.perf_counter()
    rms = np.array(rms_function(model, vehicle, road).map(N, parallelization)(P)).T.reshape(N, 3)
    t1 = time.perf_counter()
    Af = _state_matrix_function(_key(model), vehicle, road)
    raw = np.array(Af.map(N, parallelization)(P))
    n = raw.shape[0]
    As = raw.reshape(n, N, n).transpose(1, 0, 2)
    finite = np.all(np.isfinite(As), axis=(1, 2))
    abscissa = np.full(N, np.inf)
    if finite.any():
        abscissa[finite] = np.max(np.linalg.eigvals(As[finite]).real, axis=1)
    scale = np.abs(As).sum(axis=1).max(axis=1)
    t2 = time.perf_counter()
    trusted = finite & (abscissa < -h2.TRUSTED_EPS * scale)
    unstable = ~finite | (abscissa > h2.TRUSTED_EPS * scale)
    middle = ~trusted & ~unstable
    out = np.where(trusted[:, None], rms, np.nan)
    out[trusted & ~np.all(np.isfinite(rms) & (rms > 0), axis=1)] = np.nan
    names = model.parameter_names
    for j in np.flatnonzero(middle):
        try:
            out[j] = list(h2.evaluate(model, dict(zip(names, P[:, j])), road, vehicle).to_dict().values())
        except h2.NotStable:
            out[j] = np.nan
    t3 = time.perf_counter()
    stable = np.all(np.isfinite(out), axis=1)
    return BatchRMS(out, stable, int(trusted.sum()), int(middle.sum()), int((~stable).sum()),
                    t1 - t0, t2 - t1, t3 - t2, t3 - t0)


__all__ = ["resolvent_response", "frequency_response", "critical_damping", "damper_damping_ratio",
           "equivalent_damping_ratio", "printed_T_modulus", "printed_eq22_check", "batch_rms",
           "BatchRMS", "PER"]
