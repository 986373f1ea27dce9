"""KYP (positive-real lemma) test with cvxpy and Clarabel.

For the remainder R of a minimal realisation (see :mod:`.realisation`; poles at
infinity and on the imaginary axis are split off first and checked here: b >= 0,
residues real and positive), R is positive real iff some P = P^T > 0 has

    [[A^T P + P A, P B - C^T], [B^T P - C, -(D + D^T)]] <= 0.

Clarabel maximises the slack nu on the feedthrough block,

    maximise nu  s.t.  [[A^T P + P A - tau W, P B - C^T], [B^T P - C, 2 nu - 2 D]] <= 0,  P >= 0,

on the unit-peak-gain realisation, so ``margin`` = nu* is the largest nu with
R/gain - nu positive real, i.e. min over w in [0, inf] of Re R(jw)/gain:
dimensionless and independent of the realisation; > 0 strictly passive, 0 on the
boundary (lossless, or Re Y -> 0 at some w, 0 or inf), < 0 not PR. (An eps*I slack
on the whole matrix would be useless: it is <= 0 for every strictly proper R.)

tau = 1e-7 is a slack on the state block, scaled per pole cluster (W = diag of the
cluster frequencies): the test decides positive-realness up to a relative pole
shift of tau. Without it, a nearly lossless mode (damping 1e-11 happens across the
SI box) leaves a feasible set thinner than Clarabel's tolerance and the solve fails.
``feasible`` needs a solve Clarabel reports as solved (never "inaccurate"), margin
>= -1e-6, the LMI re-evaluated at the returned P below 1e-7, and P definite
(``p_min`` = lambda_min/lambda_max of P; every solution for a minimal realisation
is definite, so a tiny value flags a degenerate solve).
"""
from __future__ import annotations

import warnings

import numpy as np

from .realisation import Realisation
from .rational import Split

#: slack on the (scaled) state block: the relative pole shift the test tolerates
TAU = 1e-7
#: margin >= -MARGIN_TOL counts as feasible (Clarabel tolerances ~1e-8, plus the TAU slack)
MARGIN_TOL = 1e-6
#: smallest acceptable lambda_min(P)/lambda_max(P)
P_TOL = 1e-12
#: largest acceptable eigenvalue of the (order-one scaled) LMI at the solution
RESIDUAL_TOL = 1e-7
#: lower bound on nu: only an unstable remainder can reach it
NU_FLOOR = 2.0
#: a residue's imaginary part must be below this fraction of its modulus
IMAG_TOL = 1e-8


def test(split: Split, real: Realisation | None) -> dict:
    """KYP verdict; keys ``status``, ``feasible``, ``margin``, ``p_min``, ``reason`` and more.

    ``real`` is None when no realisation was built (structurally not PR, or mpmath failed).
    """
    problems = []
    if split.improper_degree > 1:
        problems.append(f"polynomial part of degree {split.improper_degree}")
    elif split.b < 0:
        problems.append("pole at infinity with negative residue")
    if split.repeated:
        problems.append("repeated pole on the imaginary axis")
    if real is None:
        problems = problems or ["no realisation could be built"]
        return {"status": "not attempted", "feasible": False, "margin": None,
                "p_min": None, "residual": None, "order": None, "b": float(split.b),
                "reason": "; ".join(problems)}
    if real.unstable:
        p = max(real.unstable, key=lambda z: z.real)
        problems.append(f"pole in the closed right half-plane at s = {p:.4g} (remainder realisation)")
    for omega, r in real.residues:
        if not (r.real > 0 and abs(r.imag) <= IMAG_TOL * abs(r)):
            problems.append(f"residue {r:.3g} at the imaginary-axis pole w = {omega:.4g} rad/s")
    out = {"order": real.order, "clusters": len(real.blocks), "frequency_scale": real.w_ref,
           "gain_scale": real.gain, "balanced": real.balanced, "truncated_states": real.truncated,
           "truncation_bound": real.truncation_bound,
           "residues": [[w, r.real, r.imag] for w, r in real.residues], "b": float(split.b)}
    if real.order == 0:
        nu, p_min, status, residual = real.D, 1.0, "no states", 0.0
    else:
        solved = solve_lmi(real)
        nu, p_min, status, residual = solved["margin"], solved["p_min"], solved["status"], solved["residual"]
        out["attempts"] = solved["attempts"]
    lmi_ok = status in ("no states", "optimal") and nu is not None and nu >= -MARGIN_TOL \
        and p_min >= P_TOL and residual <= RESIDUAL_TOL
    if not lmi_ok:
        if status not in ("no states", "optimal"):
            problems.append(f"solver status {status}")
        elif nu is not None and nu < -MARGIN_TOL:
            problems.append(f"LMI infeasible: margin {nu:.3g} < 0")
        elif p_min < P_TOL:
            problems.append(f"P is singular (lambda_min/lambda_max = {p_min:.2g})")
        else:
            problems.append(f"LMI residual {residual:.2g} at the solution")
    out.update(status=status, feasible=not problems, margin=None if nu is None else float(nu), p_min=p_min,
               residual=residual,
               reason="; ".join(problems) if problems else "LMI feasible")
    return out


#: Clarabel settings tried in turn until one gives a verified optimal solution. The
#: data are already scaled to order one, so Clarabel's own equilibration is off at
#: first; near-degenerate problems (nearly lossless modes) sometimes need the other
#: regularisations. Each entry: (solver options, upper bound on P or None).
ATTEMPTS = (
    ({"equilibrate_enable": False}, None),
    ({"equilibrate_enable": False, "static_regularization_constant": 1e-6}, None),
    ({"equilibrate_enable": False}, 1e2),
    ({}, None),
)


def solve_lmi(real: Realisation) -> dict:
    """Maximise the margin for a realisation; keys ``margin``, ``p_min``, ``status``, ``residual``, ``attempts``.

    With the block-diagonal A = diag(v_k A_k), B_k, C_k scaled by sqrt(v_k), the LMI
    is taken through the congruence T = diag(v^-1/2, 1) and P = F o Q with
    F_ij = sqrt(min(v_i, v_j)/max(v_i, v_j)) (o: elementwise). Then, with
    G_ij = min(1, v_i/v_j), every coefficient in Q is of order one:

        [[(A^T Q) o G + (Q A) o G^T - tau I, (Q o G^T) B - C^T], [., 2 nu - 2 D]] <= 0,

    which is the original LMI with a slack tau*v_i on the state block: the test
    decides positive-realness to a relative pole shift of tau. A solve counts only
    if Clarabel reports it solved (not "inaccurate") and the LMI, re-evaluated at
    the returned P in doubles, has no eigenvalue above ``RESIDUAL_TOL``.
    """
    A, B, C, v = real.stacked()
    G = np.minimum(1.0, v[:, None] / v[None, :])
    F = np.sqrt(np.minimum(v[:, None], v[None, :]) / np.maximum(v[:, None], v[None, :]))
    statuses = []
    for options, p_max in ATTEMPTS:
        result = _solve_once(A, B, C, real.D, G, F, options, p_max)
        statuses.append(result["status"])
        result["attempts"] = statuses
        if result["status"] == "infeasible" or (result["status"] == "optimal"
                                                and result["residual"] <= RESIDUAL_TOL):
            return result
    return result


def _solve_once(A, B, C, D, G, F, options, p_max) -> dict:
    import cvxpy as cp

    n = A.shape[0]
    Q = cp.Variable((n, n), symmetric=True)
    nu = cp.Variable()
    state = cp.multiply(A.T @ Q, G) + cp.multiply(Q @ A, G.T) - TAU * np.eye(n)
    off = cp.multiply(Q, G.T) @ B - C.T
    corner = cp.reshape(2 * nu - 2 * D, (1, 1), order="C")
    M = cp.bmat([[state, off], [off.T, corner]])
    P = cp.multiply(F, Q)
    # nu >= -NU_FLOOR keeps the problem strongly infeasible when no P exists (for a
    # stable R of unit peak gain nu* >= -1, so the bound never binds otherwise)
    constraints = [(M + M.T) / 2 << 0, (P + P.T) / 2 >> 0, nu >= -NU_FLOOR]
    if p_max is not None:
        constraints.append((P + P.T) / 2 << p_max * np.eye(n))
    problem = cp.Problem(cp.Maximize(nu), constraints)
    failed = {"margin": None, "p_min": 0.0, "residual": float("inf")}
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "inaccurate" is reported through the status instead
            problem.solve(solver=cp.CLARABEL, **options)
    except cp.error.SolverError:
        return {**failed, "status": "solver_error"}
    if Q.value is None or nu.value is None:
        return {**failed, "status": problem.status}
    q = (Q.value + Q.value.T) / 2
    lam = np.linalg.eigvalsh(F * q)
    value = float(nu.value)
    off_v = (q * G.T) @ B - C.T
    m = np.block([[(A.T @ q) * G + (q @ A) * G.T - TAU * np.eye(n), off_v],
                  [off_v.T, np.array([[2 * min(value, 0.0) - 2 * D]])]])
    return {"status": problem.status, "margin": value,
            "p_min": float(lam[0] / lam[-1]) if lam[-1] > 0 else 0.0,
            "residual": float(max(np.linalg.eigvalsh((m + m.T) / 2)[-1], 0.0))}
