"""Exact polynomial helpers over QQ (sympy), and mpmath conversions.

Element values span 1e-9..1e3 in SI, so the coefficients of Y span 1e-45..1e3 and
a floating-point gcd or sign test would be decided by rounding: everything here is
exact. Floats are read by their shortest repr (0.1 -> 1/10), so a user's decimal
input is taken at face value.
"""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from formulations.errors import InputError

S = sp.Symbol("s")
QQ = sp.QQ


def exact(x) -> sp.Rational:
    """A finite real number (int, float, numeric or "p/q" string, Rational) as an exact Rational.

    Raises
    ------
    InputError
        One line naming the bad input, for text that is not a finite number.
    """
    if isinstance(x, sp.Rational):
        return x
    if isinstance(x, (bool, np.bool_)):
        raise InputError(f"not a number: {x!r}")
    if isinstance(x, (int, np.integer)):
        return sp.Integer(int(x))
    text = x.strip() if isinstance(x, str) else None
    if text and "/" in text:  # an exact fraction p/q
        p, _, q = text.partition("/")
        p, q = exact(p), exact(q)
        if q == 0:
            raise InputError(f"division by zero in {x!r}")
        return p / q
    try:
        value = float(text if text is not None else x)
    except (TypeError, ValueError):
        raise InputError(f"not a number: {x!r}") from None
    if not math.isfinite(value):
        raise InputError(f"not a finite number: {x!r}")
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
