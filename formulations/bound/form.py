r"""Free parameterisations of the positive-real (passive) and of the stable (active) immittances.

Scaling
-------
Every search runs on a scaled immittance ``Yhat(p) = Chat (pI - Ahat)^-1 Bhat + Dhat + bhat p``,
``Y(s) = Y0 Yhat(s / w0)``, with ``w0`` = :data:`~formulations.bound.spec.FREQUENCY_SCALE_RAD_S`
and ``Y0`` = baseline damping / (k_t k_e) (the admittance of the paper's conventional damper),
so that a sensible suspension has parameters of order one. The SI realisation is
``A = w0 Ahat, B = w0 Bhat, C = Y0 Chat, D = Y0 Dhat, b = Y0 bhat / w0``. With a motor coil the
same form describes the network's impedance Z = 1/Y with ``Z0 = 1/Y0`` (see :mod:`.loop`).

Passive form (port-Hamiltonian, KYP solution normalised to the identity)
-----------------------------------------------------------------------
``Ahat = J - R``, ``Bhat = G - P``, ``Chat = (G + P)^T``, ``Dhat = S``, ``bhat = beta^2``, with J
skew and ``[[R, P], [P^T, S]] >= 0``.

*Every point is positive real.* The positive-real (KYP) lemma asks for X = X^T > 0 with
``[[A^T X + X A, X B - C^T], [B^T X - C, -(D + D^T)]] <= 0``. At X = I this matrix is
``[[-2R, -2P], [-2P^T, -2S]]``, negative semidefinite by construction; ``beta^2 p`` (a capacitor)
is positive real, and so is the sum.

*Every positive-real function of degree <= n is reached.* Split off the pole at infinity
``b s`` (b >= 0, the improper branch) and take a minimal realisation (A, B, C, D) of the proper
rest, which is positive real of McMillan degree n_states. For a minimal realisation of a positive-real
function the KYP lemma has a solution X > 0. In the coordinates ``x -> X^(1/2) x`` the
realisation becomes ``(X^1/2 A X^-1/2, X^1/2 B, C X^-1/2, D)`` and its KYP solution is I; there
the KYP matrix is ``-2 [[R, P], [P^T, S]]`` with ``R = -(A + A^T)/2``, ``P = (C^T - B)/2``,
``S = (D + D^T)/2``, and ``J = (A - A^T)/2``, ``G = (B + C^T)/2`` recover the form. Functions of
lower degree are reached with decoupled extra states (:func:`pad`), poles on the imaginary axis
with ``R`` singular. (Strictly, X > 0 exists for positive-real functions whose imaginary-axis
poles are simple with positive residues, which positive realness requires.)

*Redundancy.* An orthogonal change of state ``x -> Q x`` keeps the KYP solution I and Y; it is
used to make ``R`` diagonal (its eigendecomposition). Every PSD matrix with diagonal R is

    [[diag(r)^2, diag(r) l], [l^T diag(r), l^T l + s^2]] = L L^T,  L = [[diag(r), 0], [l^T, s]],

(Schur complement: where r_i = 0 the i-th row of P must vanish, which it does). The free
parameters are r, l (n each), s, G (n), the strictly lower part of J (n(n-1)/2) and beta for
the improper branch: ``n(n-1)/2 + 3n + 1 (+1)``. What is left of the orthogonal group is
discrete (permutations of the states and sign flips of a state, x_i -> -x_i, which flips g_i,
l_i and row and column i of J), plus rotations among states with equal r_i, a set of measure
zero; r, s and beta enter squared and are bounded below by 0 (:mod:`.problem`), which removes
their sign flips. IPOPT lands in one of the equivalent copies; measured multi-starts that end
at different J are different local optima, not copies.

Active form (the price of passivity)
------------------------------------
Every Hurwitz matrix is similar to one with ``A + A^T <= 0`` (take a Lyapunov solution X of
``A X + X A^T < 0`` and change coordinates with X^1/2), and then orthogonally to
``J - diag(r)^2``; B, C and D are free. So ``Ahat = J - diag(r)^2``, ``Chat = c^T``,
``Dhat = d``, ``bhat = beta^2`` and ``Bhat = (1, b_2, ..., b_n)`` reach every stable
immittance of degree n (and marginal ones, which the closed-loop stability test rejects).

*Redundancy.* The form ``A = J - diag(r)^2`` is kept by the signed permutations and, unlike the
passive form (whose scale the KYP solution X = I fixes), by a uniform scaling ``x -> alpha x``,
which maps (B, C) to (alpha B, C / alpha) and leaves Y unchanged: a continuous redundancy, a
flat valley for IPOPT. It is removed by the chart ``b_1 = 1``: a realisation with some
``B_k != 0`` is brought there by a permutation (k to 1) and alpha = 1/B_k; one with B = 0 is a
constant Y = D, which is also ``B = e_1, C = 0``. So ``b_1`` is not a parameter. Every passive
point is an active point (:func:`to_active` does that chart change, with k the largest |B_k|, so
|b_i| <= 1; the active box holds the image of the passive one,
:func:`formulations.bound.problem.parameter_bounds`), so the active optimum can only be lower.

The realisations are computed from plain Python scalars, so the same code serves floats
(numpy) and CasADi ``SX`` symbols.
"""
from __future__ import annotations

import math

import numpy as np

from formulations.bound.spec import BoundSpec
from formulations.errors import InputError


def coupling_names(n: int) -> list[str]:
    """Names of the strictly lower entries of J, ``j21, j31, j32, ...`` (row, column, 1-based)."""
    return [f"j{i + 1}{k + 1}" for i in range(n) for k in range(i)]


def parameter_names(spec: BoundSpec) -> tuple[str, ...]:
    """Parameter names of a spec, in the order of the decision vector.

    Examples
    --------
    >>> parameter_names(BoundSpec(2, "improper"))
    ('r1', 'l1', 'g1', 's', 'beta')
    >>> parameter_names(BoundSpec(2, active=True))
    ('r1', 'c1', 'r2', 'b2', 'c2', 'j21', 'd')
    """
    n = spec.n_states
    per_state = ("r", "b", "c") if spec.active else ("r", "l", "g")
    # b1 = 1 is the active form's chart (see the module notes)
    names = [f"{k}{i + 1}" for i in range(n) for k in per_state if not (spec.active and k == "b" and i == 0)]
    names += coupling_names(n)
    names.append("d" if spec.active else "s")
    if spec.improper:
        names.append("beta")
    return tuple(names)


def scaled_realisation(spec: BoundSpec, theta):
    """``(A, B, C, D, bhat)`` of the scaled immittance as nested lists of scalars.

    ``theta`` is any sequence of floats or CasADi ``SX`` scalars in :func:`parameter_names`
    order; A is n x n (list of rows), B and C are length-n lists (column and row), D and bhat
    scalars.

    Examples
    --------
    >>> A, B, C, D, b = scaled_realisation(BoundSpec(1), [2.0, 0.5, 1.0, 1.0])
    >>> A, B, C, D, b
    ([[-4.0]], [0.0], [2.0], 1.25, 0.0)
    """
    n = spec.n_states
    names = parameter_names(spec)
    if len(theta) != len(names):
        raise InputError(f"{spec} has {len(names)} parameters, got {len(theta)}")
    v = dict(zip(names, (theta[i] for i in range(len(names)))))
    r = [v[f"r{i + 1}"] for i in range(n)]
    A = [[0.0] * n for _ in range(n)]
    for i in range(n):
        A[i][i] = -r[i] * r[i]
        for k in range(i):
            j = v[f"j{i + 1}{k + 1}"]
            A[i][k] = j
            A[k][i] = -j
    if spec.active:
        B = [1.0 if i == 0 else v[f"b{i + 1}"] for i in range(n)]
        C = [v[f"c{i + 1}"] for i in range(n)]
        D = v["d"]
    else:
        P = [r[i] * v[f"l{i + 1}"] for i in range(n)]
        G = [v[f"g{i + 1}"] for i in range(n)]
        B = [G[i] - P[i] for i in range(n)]
        C = [G[i] + P[i] for i in range(n)]
        D = v["s"] * v["s"]
        for i in range(n):
            D = D + v[f"l{i + 1}"] * v[f"l{i + 1}"]
    bhat = v["beta"] * v["beta"] if spec.improper else 0.0
    return A, B, C, D, bhat


def to_active(spec: BoundSpec, x) -> np.ndarray:
    """The active-form parameters of a passive point: the same immittance, in the chart b_1 = 1.

    Examples
    --------
    >>> to_active(BoundSpec(1), [1.0, 0.5, 1.5, 0.0]).tolist()     # B = 1, C = 2, D = 0.25
    [1.0, 2.0, 0.25]
    """
    if spec.active:
        return np.asarray(x, dtype=float).copy()
    n = spec.n_states
    x = [float(v) for v in np.asarray(x, dtype=float)]
    A, B, C, D, _ = scaled_realisation(spec, x)
    A, B, C = np.array(A, dtype=float).reshape(n, n), np.array(B, dtype=float), np.array(C, dtype=float)
    if n:
        k = int(np.argmax(np.abs(B)))
        if B[k] == 0.0:
            B, C = np.eye(n)[0], np.zeros(n)          # Y = D: any B with C = 0
        else:
            order = list(range(n))
            order[0], order[k] = k, 0                  # a permutation keeps J skew and R diagonal
            A, B, C = A[np.ix_(order, order)], B[order], C[order]
            alpha = 1.0 / B[0]
            B, C = alpha * B, C / alpha
    out = {}
    for i in range(n):
        out[f"r{i + 1}"] = float(np.sqrt(max(-A[i, i], 0.0)))
        out[f"b{i + 1}"] = float(B[i])
        out[f"c{i + 1}"] = float(C[i])
        for j in range(i):
            out[f"j{i + 1}{j + 1}"] = float(A[i, j])
    out["d"] = float(D)
    if spec.improper:
        out["beta"] = x[parameter_names(spec).index("beta")]
    target = BoundSpec(spec.degree, spec.branch, True)
    return np.array([out[k] for k in parameter_names(target)])


#: r of a padded (decoupled) state: a pole at -w0, far from nothing in particular
PAD_RATE = 1.0


def pad(spec_to: BoundSpec, x_from, spec_from: BoundSpec) -> np.ndarray:
    """Embed a point of ``spec_from`` in ``spec_to`` with the same immittance.

    New states are decoupled (zero J couplings) and invisible: r = :data:`PAD_RATE`, and
    l = g = 0 (passive) or b = c = 0 (active; a first state gets the chart's b_1 = 1 with c_1 = 0);
    a proper point gets beta = 0 in the improper branch.
    Passive points may go to the active form, not back; improper points stay improper.

    Examples
    --------
    >>> pad(BoundSpec(1, "improper"), [0.5], BoundSpec(0)).tolist()
    [0.5, 0.0]
    >>> pad(BoundSpec(1), [0.5], BoundSpec(0)).tolist()
    [1.0, 0.0, 0.0, 0.5]
    """
    x_from = np.asarray(x_from, dtype=float)
    if len(x_from) != len(parameter_names(spec_from)):
        raise InputError(f"the point has {len(x_from)} values, {spec_from} has {len(parameter_names(spec_from))}")
    if spec_from.active and not spec_to.active:
        raise InputError("an active point has no passive counterpart in general: pad active -> active only")
    if spec_from.improper and not spec_to.improper:
        raise InputError("an improper point (b*s) cannot be padded into the proper branch")
    if spec_to.n_states < spec_from.n_states:
        raise InputError(f"cannot pad {spec_from.n_states} states into {spec_to.n_states}")
    if spec_to.active and not spec_from.active:
        x_from = to_active(spec_from, x_from)
        spec_from = BoundSpec(spec_from.degree, spec_from.branch, True)
    v = dict(zip(parameter_names(spec_from), x_from))
    n0, n = spec_from.n_states, spec_to.n_states
    per_state = ("b", "c") if spec_to.active else ("l", "g")
    for i in range(n0 + 1, n + 1):
        v[f"r{i}"] = PAD_RATE
        for k in per_state:
            v[f"{k}{i}"] = 0.0
    for name in coupling_names(n):
        v.setdefault(name, 0.0)
    v.setdefault("beta", 0.0)
    return np.array([v[k] for k in parameter_names(spec_to)])


def new_parameters(spec_to: BoundSpec, spec_from: BoundSpec) -> list[str]:
    """Names of ``spec_to`` that :func:`pad` sets to zero for an invisible extra state (the directions a
    warm start must be kicked along: at the padded point the objective is stationary in them)."""
    n0, n = spec_from.n_states, spec_to.n_states
    per_state = ("b", "c") if spec_to.active else ("l", "g")
    out = [f"{k}{i}" for i in range(n0 + 1, n + 1) for k in per_state]
    old = set(coupling_names(n0))
    out += [c for c in coupling_names(n) if c not in old]
    if spec_to.improper and not spec_from.improper:
        out.append("beta")
    names = parameter_names(spec_to)
    return [k for k in out if k in names]


def constant_point(spec: BoundSpec, value: float) -> np.ndarray:
    """The point of ``spec`` whose scaled immittance is the constant ``value`` >= 0 (padded states)."""
    if not (math.isfinite(value) and value >= 0):
        raise InputError(f"a constant immittance must be finite and >= 0, got {value!r}")
    base = BoundSpec(0, "proper", False)
    return pad(spec, [math.sqrt(value)], base)


def random_point(spec: BoundSpec, rng: np.random.Generator) -> np.ndarray:
    """A random passive point (active specs: the same, in the active form), parameters of order one.

    r is log-uniform in [0.3, 3] (scaled poles 0.1 .. 9, i.e. 1 .. 90 rad/s), J, G ~ N(0, 1),
    l ~ N(0, 0.5), s in [0.5, 1.5] (Dhat ~ the baseline damper), beta in [0.1, 0.7] (inerter k_t k_e b up to ~40 kg). A passive
    start makes the loop stable, so an active search starts from a stable loop too.
    """
    n = spec.n_states
    passive = BoundSpec(spec.degree, spec.branch, False)
    v = {}
    for i in range(1, n + 1):
        v[f"r{i}"] = float(np.exp(rng.uniform(np.log(0.3), np.log(3.0))))
        v[f"l{i}"] = float(rng.normal(0.0, 0.5))
        v[f"g{i}"] = float(rng.normal(0.0, 1.0))
    for name in coupling_names(n):
        v[name] = float(rng.normal(0.0, 1.0))
    v["s"] = float(rng.uniform(0.5, 1.5))
    v["beta"] = float(rng.uniform(0.1, 0.7))
    x = np.array([v[k] for k in parameter_names(passive)])
    return to_active(passive, x) if spec.active else x


__all__ = ["PAD_RATE", "constant_point", "coupling_names", "new_parameters", "pad", "parameter_names", "random_point",
           "scaled_realisation", "to_active"]
