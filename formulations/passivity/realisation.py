"""Minimal, balanced, multi-scale state-space realisation of the part of Y left for KYP.

Input is the exact split Y = b*s + N1/G + d + N2/Dr. Element values across the SI
box put the poles of Dr over 20 decades, far beyond what one frequency scaling or
one balanced realisation in doubles can represent. So the poles are computed in
60-digit arithmetic, grouped into clusters of similar magnitude (a gap of more than
a decade starts a new cluster), N2/Dr is split into one partial fraction
N_k/D_k per cluster, and each cluster is frequency-scaled by its own power of two
w_k and balanced (equal, diagonal Gramians, computed in 60 digits from the
controllable companion form, which is minimal because N2 and Dr are coprime). With
z = s/w_ref and the relative scales v_k = w_k/w_ref,

    R(w_ref z)/gain = D + sum_k C_k (z/v_k - A_k)^-1 B_k,

where every A_k, B_k, C_k has entries of order one and ``gain`` is the peak of
|R(jw)|, so the realisation has unit peak gain. :mod:`.kyp` uses the cluster scales
to write the LMI with coefficients of order one.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import mpmath
import numpy as np

from .polynomials import mp_roots, root_scale, scale_variable, to_mpf
from .rational import Split

DPS = 60
#: consecutive pole magnitudes further apart than this start a new cluster
CLUSTER_GAP = 10.0
#: states with a Hankel singular value below this (relative to the peak gain) are truncated
TRUNCATE = 1e-13


@dataclass(frozen=True)
class Block:
    """One pole cluster, in its own frequency scale: C (z/v - A)^-1 B."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    v: float
    balanced: bool
    hankel: np.ndarray  # Hankel singular values (balanced blocks only)


@dataclass(frozen=True)
class Realisation:
    """R(w_ref z) = gain * (D + sum over blocks); ``residues`` of N1/G at s = j*omega, omega >= 0."""

    blocks: tuple[Block, ...]
    D: float
    w_ref: float
    gain: float
    residues: list = field(default_factory=list)
    truncated: int = 0
    truncation_bound: float = 0.0
    unstable: list = field(default_factory=list)  # poles (rad/s) of the remainder with Re >= 0

    @property
    def order(self) -> int:
        return sum(b.A.shape[0] for b in self.blocks)

    @property
    def balanced(self) -> bool:
        return all(b.balanced for b in self.blocks)

    def stacked(self):
        """(A, B, C, v): block-diagonal A = diag(A_k), stacked B and C, per-state scale v."""
        n = self.order
        A = np.zeros((n, n))
        i = 0
        for b in self.blocks:
            k = b.A.shape[0]
            A[i:i + k, i:i + k] = b.A
            i += k
        B = np.vstack([b.B for b in self.blocks]) if self.blocks else np.zeros((0, 1))
        C = np.hstack([b.C for b in self.blocks]) if self.blocks else np.zeros((1, 0))
        v = np.concatenate([np.full(b.A.shape[0], b.v) for b in self.blocks]) if self.blocks else np.zeros(0)
        return A, B, C, v

    def response(self, omega) -> np.ndarray:
        """R(j omega) in siemens from the realisation (to check it against the exact Y)."""
        z = 1j * np.atleast_1d(np.asarray(omega, dtype=float)) / self.w_ref
        return self.gain * (self.D + _blocks_response(self.blocks, z))


def realise(split: Split) -> Realisation:
    """Multi-scale balanced realisation of ``split``'s remainder plus the imaginary-axis residues."""
    residues = imaginary_axis_residues(split) if split.has_lossless else []
    d = float(split.d)
    den, num = split.rest_den, split.rest_num
    if den.degree() <= 0:
        gain = abs(d) or 1.0
        return Realisation((), d / gain, 1.0, gain, residues)
    w_ref = root_scale(den)
    dz, nz = scale_variable(den, w_ref), scale_variable(num, w_ref)  # R(w_ref z), exactly
    with mpmath.workdps(DPS):
        lc = to_mpf(dz.LC())
        roots = _roots([to_mpf(c) / lc for c in dz.all_coeffs()])
        clusters = _clusters(roots)
        parts = _partial_fractions([to_mpf(c) / lc for c in nz.all_coeffs()],
                                   [_poly_from_roots(c) for c in clusters])
        blocks = []
        # the LMI's slack tau would pass a pole just right of the axis: keep them explicit
        unstable = [complex(r * to_mpf(w_ref)) for r in roots if mpmath.re(r) >= 0]
        for cluster, (nk, dk) in zip(clusters, parts):
            mags = [abs(r) for r in cluster if r != 0]
            v = _power_of_two(mpmath.exp(sum(mpmath.log(m) for m in mags) / len(mags))) if mags else mpmath.mpf(1)
            blocks.append(_block(nk, dk, v, max(mpmath.re(r) for r in cluster) < 0))
    gain = _peak_gain(blocks, d)
    root = np.sqrt(gain)
    blocks = [Block(b.A, b.B / root, b.C / root, b.v, b.balanced, b.hankel / gain) for b in blocks]
    blocks, dropped, bound = _truncate(blocks, [_is_stable(b) for b in blocks])
    return Realisation(tuple(blocks), d / gain, float(w_ref), gain, residues, dropped, bound, unstable)


def _is_stable(b: Block) -> bool:
    return b.balanced or bool(np.all(np.linalg.eigvals(b.A).real < 0))


def _truncate(blocks, stable):
    """Drop states that cannot move the margin: balanced states with Hankel value below
    TRUNCATE (error <= 2 sigma in peak gain, by the balanced-truncation bound) and
    stable unbalanced blocks whose own peak gain is below TRUNCATE. Such states only
    make the LMI degenerate: their block of P is then free over many decades. An
    unstable block is always kept, however small: it is not positive real."""
    kept, dropped, bound = [], 0, 0.0
    for b, is_stable in zip(blocks, stable):
        if b.balanced:
            keep = b.hankel > TRUNCATE
            bound += 2 * float(b.hankel[~keep].sum())
            dropped += int((~keep).sum())
            if keep.any():
                kept.append(Block(b.A[np.ix_(keep, keep)], b.B[keep], b.C[:, keep], b.v, True, b.hankel[keep]))
        else:
            peak = _peak_gain([b], 0.0) if b.A.size else 0.0
            if is_stable and peak < TRUNCATE:
                bound += peak
                dropped += b.A.shape[0]
            else:
                kept.append(b)
    return kept, dropped, bound


def imaginary_axis_residues(split: Split) -> list[tuple[float, complex]]:
    """Residues of N1/G at its poles j*omega with omega >= 0, in 60-digit arithmetic."""
    g, n1 = split.lossless_den, split.lossless_num
    dg = g.diff()
    out = []
    with mpmath.workdps(DPS):
        cn = [to_mpf(x) for x in n1.all_coeffs()]
        cd = [to_mpf(x) for x in dg.all_coeffs()]
        for p in _roots([to_mpf(x) for x in g.all_coeffs()]):
            if p.imag < -abs(p) * mpmath.mpf(10) ** (-DPS // 2):
                continue
            r = mpmath.polyval(cn, p) / mpmath.polyval(cd, p)
            out.append((float(abs(p.imag)), complex(r)))
    return sorted(out, key=lambda wr: wr[0])


def _roots(coeffs) -> list:
    """All roots of a polynomial (mp coefficients, highest first), zeros split off exactly."""
    c = list(coeffs)
    zeros = 0
    while len(c) > 1 and c[-1] == 0:
        c.pop()
        zeros += 1
    if len(c) == 1:
        found = []
    elif len(c) == 2:
        found = [mpmath.mpc(-c[1] / c[0])]
    else:
        found = [mpmath.mpc(r) for r in mp_roots(c)]
    return found + [mpmath.mpc(0)] * zeros


def _clusters(roots) -> list[list]:
    order = sorted(roots, key=lambda r: abs(r))
    clusters = [[order[0]]]
    for r in order[1:]:
        if abs(r) > CLUSTER_GAP * abs(clusters[-1][-1]):
            clusters.append([r])
        else:
            clusters[-1].append(r)
    return clusters


def _poly_from_roots(roots) -> list:
    """Real monic polynomial (highest first) with the given (conjugate-closed) roots."""
    c = [mpmath.mpc(1)]
    for r in roots:
        c = [a - r * b for a, b in zip(c + [0], [0] + c)]
    return [mpmath.re(x) for x in c]


def _polymul(a, b):
    out = [mpmath.mpf(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def _partial_fractions(num, dens) -> list[tuple[list, list]]:
    """num / prod(dens) = sum_k N_k/D_k with deg N_k < deg D_k (one linear solve)."""
    if len(dens) == 1:
        return [(num, dens[0])]
    n = sum(len(d) - 1 for d in dens)
    columns = []
    for k, dk in enumerate(dens):
        others = [mpmath.mpf(1)]
        for m, dm in enumerate(dens):
            if m != k:
                others = _polymul(others, dm)
        for power in range(len(dk) - 1):
            col = others + [mpmath.mpf(0)] * power  # s^power * prod_{m != k} D_m
            columns.append([mpmath.mpf(0)] * (n - len(col)) + col)
    M = mpmath.matrix(n, n)
    for j, col in enumerate(columns):
        for i in range(n):
            M[i, j] = col[i]
    rhs = mpmath.matrix([mpmath.mpf(0)] * (n - len(num)) + list(num))
    x = mpmath.lu_solve(M, rhs)
    out, i = [], 0
    for dk in dens:
        m = len(dk) - 1
        out.append(([x[i + p] for p in range(m)][::-1], dk))  # ascending solve order -> highest first
        i += m
    return out


def _power_of_two(x) -> mpmath.mpf:
    return mpmath.mpf(2) ** int(mpmath.nint(mpmath.log(x, 2)))


def _block(nk, dk, wk, stable) -> Block:
    """Balanced realisation of F(x) = N_k(w_k x)/D_k(w_k x), deg N_k < deg D_k = m."""
    m = len(dk) - 1
    scale = [wk ** (m - i) for i in range(m + 1)]
    lc = dk[0] * scale[0]
    a = [dk[i] * scale[i] / lc for i in range(1, m + 1)]  # z^m + a1 z^(m-1) + ...
    pad = [mpmath.mpf(0)] * (m - len(nk))
    nz = pad + list(nk)
    c = [nz[i] * wk ** (m - 1 - i) / lc for i in range(m)][::-1]  # ascending
    A = mpmath.zeros(m, m)
    for i in range(m - 1):
        A[i, i + 1] = 1
    for j in range(m):
        A[m - 1, j] = -a[m - 1 - j]
    B = mpmath.zeros(m, 1)
    B[m - 1, 0] = 1
    C = mpmath.matrix([c])
    balanced = False
    hankel = np.zeros(0)
    if stable:
        try:
            A, B, C, sigma = _balance(A, B, C)
            hankel = np.array([float(x) for x in sigma])
            balanced = True
        except (ZeroDivisionError, ValueError):
            pass  # Gramian not numerically definite: keep the companion form
    Af, Bf, Cf = (np.array(X.tolist(), dtype=float) for X in (A, B, C))
    if not balanced:
        Af, Bf, Cf = _diagonal_balance(Af, Bf, Cf)
    return Block(Af, Bf, Cf, float(wk), balanced, hankel)


def _lyapunov(A, Q):
    """X with A X + X A^T + Q = 0, by the Kronecker form in the current mp precision."""
    n = A.rows
    K = mpmath.zeros(n * n, n * n)
    for i in range(n):
        for j in range(n):
            row = i * n + j
            for k in range(n):
                K[row, k * n + j] += A[i, k]
                K[row, i * n + k] += A[j, k]
    x = mpmath.lu_solve(K, mpmath.matrix([-Q[i, j] for i in range(n) for j in range(n)]))
    X = mpmath.matrix(n, n)
    for i in range(n):
        for j in range(n):
            X[i, j] = (x[i * n + j] + x[j * n + i]) / 2
    return X


def _balance(A, B, C):
    """Square-root balancing: T^-1 A T, T^-1 B, C T with both Gramians diag(sigma)."""
    lc = mpmath.cholesky(_lyapunov(A, B * B.T))
    lo = mpmath.cholesky(_lyapunov(A.T, C.T * C))
    U, sigma, V = mpmath.svd_r(lo.T * lc)
    s_half = mpmath.diag([1 / mpmath.sqrt(x) for x in sigma])
    T = lc * V.T * s_half
    Ti = s_half * U.T * lo.T
    return Ti * A * T, Ti * B, C * T, [sigma[i] for i in range(A.rows)]


def _diagonal_balance(A, B, C):
    """Diagonal similarity (scipy matrix_balance) for an unstable cluster, which has no Gramians."""
    from scipy.linalg import matrix_balance

    _, (scale, _) = matrix_balance(A, permute=False, separate=True)
    return A * (1 / scale)[:, None] * scale[None, :], B / scale[:, None], C * scale[None, :]


def _blocks_response(blocks, z) -> np.ndarray:
    out = np.zeros(z.shape, dtype=complex)
    for b in blocks:
        m = b.A.shape[0]
        x = np.linalg.solve(z[:, None, None] / b.v * np.eye(m) - b.A, np.broadcast_to(b.B, (z.size, m, 1)))
        out += (b.C @ x)[:, 0, 0]
    return out


def _peak_gain(blocks, d) -> float:
    """max(|d|, peak |R(jw)|) on grids spanning every cluster's eigenvalues."""
    grids = []
    for b in blocks:
        lam = np.linalg.eigvals(b.A) * b.v
        mags = np.abs(lam[np.abs(lam) > 0])
        if mags.size:
            grids.append(np.logspace(np.log10(mags.min()) - 1, np.log10(mags.max()) + 1, 60))
            grids.append(np.abs(lam.imag[lam.imag != 0]))
    w = np.unique(np.concatenate(grids)) if grids else np.ones(1)
    with np.errstate(all="ignore"):
        h = np.abs(d + _blocks_response(blocks, 1j * w[w > 0]))
    h = h[np.isfinite(h)]
    peak = max(abs(d), float(h.max()) if h.size else 0.0)
    return peak if peak > 0 else 1.0
