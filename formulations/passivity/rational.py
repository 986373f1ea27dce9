"""Exact rational admittances Y(s) = N(s)/D(s) and their pole split.

Everything here is exact (sympy polynomials over QQ): element values span
1e-9..1e3 in SI, so the coefficients of Y span 1e-45..1e3 and a floating-point gcd
or sign test would be decided by rounding. Floats are read by their shortest repr
(0.1 -> 1/10), so a user's decimal input is taken at face value.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp
from sympy.polys.matrices import DomainMatrix

S = sp.Symbol("s")
QQ = sp.QQ


def exact(x) -> sp.Rational:
    """A finite real number (int, float, numeric or "p/q" string, Rational) as an exact Rational.

    Raises
    ------
    ValueError
        One line naming the bad input, for text that is not a finite number.
    """
    if isinstance(x, sp.Rational):
        return x
    if isinstance(x, (bool, np.bool_)):
        raise ValueError(f"not a number: {x!r}")
    if isinstance(x, (int, np.integer)):
        return sp.Integer(int(x))
    text = x.strip() if isinstance(x, str) else None
    if text and "/" in text:  # an exact fraction p/q
        p, _, q = text.partition("/")
        p, q = exact(p), exact(q)
        if q == 0:
            raise ValueError(f"division by zero in {x!r}")
        return p / q
    try:
        value = float(text if text is not None else x)
    except (TypeError, ValueError):
        raise ValueError(f"not a number: {x!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"not a finite number: {x!r}")
    return sp.Rational(text if text is not None else repr(value))


def poly(coefficients) -> sp.Poly:
    """Polynomial in ``s`` from coefficients listed from the highest power down."""
    return sp.Poly([exact(c) for c in coefficients], S, domain=QQ)


def mirror(p: sp.Poly) -> sp.Poly:
    """p(-s)."""
    c = p.all_coeffs()
    n = len(c) - 1
    return sp.Poly([x if (n - k) % 2 == 0 else -x for k, x in enumerate(c)], S, domain=QQ)


def scale_variable(p: sp.Poly, w0) -> sp.Poly:
    """p(w0 * s), exact."""
    c = p.all_coeffs()
    n = len(c) - 1
    return sp.Poly([x * w0 ** (n - k) for k, x in enumerate(c)], S, domain=QQ)


def even_part_in_x(p: sp.Poly) -> sp.Poly:
    """E(x) with E(w^2) = Re p(jw): keep even powers s^(2k) -> (-1)^k x^k."""
    terms = {}
    for (k,), c in p.terms():
        if k % 2 == 0:
            terms[k // 2] = c * (-1) ** (k // 2)
    if not terms:
        return sp.Poly(0, S, domain=QQ)
    top = max(terms)
    return sp.Poly([terms.get(top - i, 0) for i in range(top + 1)], S, domain=QQ)


def is_hurwitz(p: sp.Poly) -> bool:
    """Exact Routh test: every root of ``p`` strictly in the open left half-plane.

    A zero in the first column means a root on or right of the imaginary axis, so it
    answers False without the epsilon continuation.
    """
    c = p.all_coeffs()
    if len(c) == 1:
        return c[0] != 0
    if c[0] < 0:
        c = [-x for x in c]
    if any(x <= 0 for x in c):
        return False
    rows = [c[0::2], c[1::2]]
    for _ in range(len(c) - 2):
        a, b = rows[-2], rows[-1]
        if not b or b[0] <= 0:
            return False
        a = a + [0] * (len(b) + 1 - len(a))
        b = b + [0] * (len(a) - len(b))
        rows.append([(b[0] * a[i + 1] - a[0] * b[i + 1]) / b[0] for i in range(len(a) - 1)])
        while rows[-1] and rows[-1][-1] == 0 and len(rows[-1]) > 1:
            rows[-1].pop()
    return all(r and r[0] > 0 for r in rows)


def roots_in_open_interval(p: sp.Poly, lo, hi) -> int:
    """Distinct real roots of ``p`` in (lo, hi) by Sturm sequences (sympy count_roots)."""
    if p.is_zero:
        raise ValueError("zero polynomial has infinitely many roots")
    n = p.count_roots(lo, hi)
    for end in (lo, hi):
        if end is not None and p.eval(end) == 0:
            n -= 1
    return n


@dataclass(frozen=True)
class Admittance:
    """Y(s) = num/den with exact QQ coefficients, common factors cancelled, den monic."""

    num: sp.Poly
    den: sp.Poly

    @classmethod
    def from_polys(cls, num: sp.Poly, den: sp.Poly) -> "Admittance":
        if den.is_zero:
            raise ValueError("the denominator is zero")
        if num.is_zero:
            raise ValueError("the numerator is zero (Y = 0 describes no network)")
        g = sp.gcd(num, den)
        num, den = num.exquo(g), den.exquo(g)
        lc = den.LC()
        return cls(num.quo_ground(lc), den.quo_ground(lc))

    @classmethod
    def from_coefficients(cls, num, den) -> "Admittance":
        """From coefficient lists (highest power first); rejects empty or all-zero lists."""
        for label, c in (("numerator", num), ("denominator", den)):
            if len(c) == 0:
                raise ValueError(f"the {label} has no coefficients")
        n, d = poly(num), poly(den)
        if n.is_zero:
            raise ValueError("all numerator coefficients are zero")
        if d.is_zero:
            raise ValueError("all denominator coefficients are zero")
        return cls.from_polys(n, d)

    @classmethod
    def from_netlist(cls, netlist, values) -> "Admittance":
        """Exact nodal analysis at exact element values.

        With M(s) = s * (nodal admittance matrix), every entry is a polynomial
        (R: s/R, L: 1/L, C: C s^2) and Y = det M / (s det M_internal) by the Schur
        complement, so no rational function is ever simplified symbolically.
        """
        values = netlist.check_values(values)
        ring = QQ[S]
        unknown = ["a", *netlist.internal_nodes]
        index = {n: i for i, n in enumerate(unknown)}
        m = [[ring.zero] * len(unknown) for _ in unknown]
        for e in netlist.elements:
            v = exact(values[e.name])
            y = ring.from_sympy({"R": S / v, "L": 1 / v, "C": v * S**2}[e.kind])
            for p, q in ((e.node_p, e.node_n), (e.node_n, e.node_p)):
                if p in index:
                    m[index[p]][index[p]] += y
                    if q in index:
                        m[index[p]][index[q]] -= y
        k = len(unknown)
        dm = DomainMatrix(m, (k, k), ring)
        num = ring.to_sympy(dm.det())
        den = S * (ring.to_sympy(dm[1:, 1:].det()) if k > 1 else 1)
        return cls.from_polys(sp.Poly(num, S, domain=QQ), sp.Poly(den, S, domain=QQ))

    def coefficients(self) -> tuple[list[float], list[float]]:
        """Float coefficients, highest power first (den monic)."""
        return [float(c) for c in self.num.all_coeffs()], [float(c) for c in self.den.all_coeffs()]

    @cached_property
    def split(self) -> "Split":
        return Split.of(self)

    @cached_property
    def frequency_scale(self) -> sp.Rational:
        """A power of two near the geometric mean of the finite nonzero pole and zero magnitudes."""
        return root_scale(self.num, self.den)


def root_scale(*polys: sp.Poly) -> sp.Rational:
    """2**k nearest the geometric mean of the nonzero root magnitudes of ``polys``.

    The product of the nonzero roots' magnitudes is |c_low / c_high| (lowest and
    highest nonzero coefficients), so no roots are computed.
    """
    total_log, count = 0.0, 0
    for p in polys:
        c = [abs(x) for x in p.all_coeffs()]
        nz = [i for i, x in enumerate(c) if x != 0]
        hi, lo = nz[0], nz[-1]
        if lo > hi:
            total_log += _log2(c[lo]) - _log2(c[hi])
            count += lo - hi
    if not count:
        return sp.Integer(1)
    return sp.Integer(2) ** round(total_log / count)


def to_mpf(c):
    """An exact Rational as an mpmath number at the working precision."""
    import mpmath

    c = sp.Rational(c)
    return mpmath.mpf(int(c.p)) / int(c.q)


def mp_roots(coeffs) -> list:
    """All roots of a polynomial with mpmath coefficients (highest first), at the working precision.

    Durand-Kerner needs extra precision only for clustered roots, so it is tried
    cheaply first and with more guard digits if it does not converge.
    """
    import mpmath

    for extra in (20, 120, 600):
        try:
            return list(mpmath.polyroots(coeffs, maxsteps=100 + extra, extraprec=extra))
        except mpmath.libmp.NoConvergence:
            continue
    raise ValueError("polynomial roots did not converge")


def _log2(x: sp.Rational) -> float:
    x = sp.Rational(x)
    return math.log2(int(x.p)) - math.log2(int(x.q))


@dataclass(frozen=True)
class Split:
    """Y = poly_part(s) + lossless_num/lossless_den + rest_num/rest_den, exactly.

    ``poly_part`` is b*s + d for a PR candidate (``improper_degree`` > 1 otherwise);
    ``lossless_den`` is the squarefree product of the irreducible factors of D whose
    roots all lie on the imaginary axis (s = 0 included), taken once each;
    ``rest_den = D / lossless_den``. When an imaginary-axis factor is repeated in D
    (``repeated`` non-empty) nothing is split off and ``rest`` is all of Y's
    strictly proper part. ``off_axis_den`` is D with every imaginary-axis factor
    removed at its full multiplicity: it must be strictly Hurwitz.
    """

    poly_part: sp.Poly
    lossless_num: sp.Poly
    lossless_den: sp.Poly
    rest_num: sp.Poly
    rest_den: sp.Poly
    repeated: tuple[sp.Poly, ...]
    off_axis_den: sp.Poly

    @property
    def improper_degree(self) -> int:
        return max(self.poly_part.degree(), 0)

    @property
    def b(self) -> sp.Rational:
        return self.poly_part.nth(1)

    @property
    def d(self) -> sp.Rational:
        return self.poly_part.nth(0)

    @property
    def has_lossless(self) -> bool:
        return self.lossless_den.degree() > 0

    @classmethod
    def of(cls, y: Admittance) -> "Split":
        q, r = sp.div(y.num, y.den)
        one = sp.Poly(1, S, domain=QQ)
        factors = imaginary_axis_factors(y.den)
        off_axis = y.den
        for f, k in factors:
            off_axis = off_axis.exquo(f**k)
        repeated = tuple(f for f, k in factors if k > 1)
        if repeated or not factors:
            return cls(q, sp.Poly(0, S, domain=QQ), one, r, y.den, repeated, off_axis)
        g = one
        for f, _ in factors:
            g = g * f
        u, _, h = sp.gcdex(off_axis, g)  # u*D_r + v*G = h = 1: the axis factors are simple
        if h.degree() > 0:
            raise ValueError("imaginary-axis factor not coprime with the rest")  # cannot happen
        n1 = (r * u).rem(g)
        n2 = (r - n1 * off_axis).exquo(g)
        return cls(q, n1, g, n2, off_axis, (), off_axis)


def imaginary_axis_factors(den: sp.Poly) -> list[tuple[sp.Poly, int]]:
    """Irreducible factors of ``den`` with all roots on the imaginary axis, with multiplicity.

    A root on the axis is a root of gcd(D(s), D(-s)); an irreducible factor with
    one root jw also has -jw, so it is even, f(s) = h(s^2), and all its roots are
    imaginary exactly when h has all its roots in x < 0 (Sturm count).
    """
    g = sp.gcd(den, mirror(den))
    if g.degree() <= 0:
        return []
    out = []
    for f, _ in sp.factor_list(g)[1]:
        f = sp.Poly(f, S, domain=QQ).monic()
        if not _all_roots_imaginary(f):
            continue
        k, rest = 0, den
        while True:
            quo, rem = sp.div(rest, f)
            if not rem.is_zero:
                break
            k, rest = k + 1, quo
        out.append((f, k))
    return out


def _all_roots_imaginary(f: sp.Poly) -> bool:
    if f.degree() == 1:
        return f.nth(0) == 0
    c = f.all_coeffs()
    if any(c[k] != 0 for k in range(1, len(c), 2)):
        return False
    h = sp.Poly(c[0::2], S, domain=QQ)
    return roots_in_open_interval(h, None, 0) == h.degree() and h.eval(0) != 0
