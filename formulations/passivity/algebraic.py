"""Exact algebraic positive-real test.

Y = N/D (coprime) is positive real iff
  * the polynomial part is b*s + d with b >= 0 (no higher powers),
  * D has no root in the open right half-plane (exact Routh test on D with its
    imaginary-axis factors removed),
  * poles on the imaginary axis (s = 0 included) are simple with real positive
    residues: the lossless part F = N1/G is a reactance function, i.e. N1 and G
    have opposite parity and N1 + G is strictly Hurwitz (Foster / Hurwitz theorem);
  * Re Y(jw) >= 0: the even polynomial E(x) = Re[N(jw) D(-jw)], x = w^2, is
    non-negative on x >= 0, i.e. its roots of odd multiplicity avoid x > 0 (Sturm
    counts) and its leading coefficient is positive.
Every decision is made in exact rational arithmetic; only the reported minimum is a
floating-point number.

*Strict* here means input-strictly passive: inf over w in [0, inf] of Re Y(jw) > 0,
so Y - delta is positive real for some delta > 0 (a lossless LC function is not).
"""
from __future__ import annotations

import mpmath
import sympy as sp

from .rational import (QQ, S, Admittance, even_part_in_x, is_hurwitz, mirror, mp_roots, roots_in_open_interval,
                       scale_variable, to_mpf)


def test(y: Admittance) -> dict:
    """Exact verdict with the evidence; keys ``ok``, ``strict``, ``min_even_poly``, ``at_omega``, ``reason``."""
    sp_ = y.split
    failures = []
    if sp_.improper_degree > 1:
        failures.append(f"polynomial part of degree {sp_.improper_degree} (at most b*s allowed)")
    elif sp_.b < 0:
        failures.append(f"pole at infinity with negative residue b = {float(sp_.b):.3g}")
    if sp_.repeated:
        failures.append("repeated pole on the imaginary axis")
    if not is_hurwitz(sp_.rest_den):
        failures.append("pole in the open right half-plane" if not sp_.repeated else
                        "denominator not Hurwitz after removing imaginary-axis poles")
    if sp_.has_lossless and not _is_reactance(sp_.lossless_num, sp_.lossless_den):
        failures.append("imaginary-axis pole with a residue that is not real and positive")

    e = even_part_in_x(y.num * mirror(y.den))
    q = even_part_in_x(y.den * mirror(y.den))
    nonneg, strict_sign = _nonnegative(e)
    if not nonneg:
        failures.append("Re Y(jw) < 0 in some band (even polynomial changes sign on x > 0)")
    minimum, at_x = _minimum_ratio(e, q, y.frequency_scale)
    if nonneg and minimum is not None and minimum < 0:
        minimum = 0.0  # rounding at a double root of E: the exact test proved E >= 0
    strict = not failures and strict_sign and _positive_at_infinity(e, q)
    return {
        "ok": not failures,
        "strict": bool(strict),
        "min_even_poly": minimum,
        "at_omega": None if at_x is None else float(mpmath.sqrt(at_x)),
        "even_poly": [float(c) for c in e.all_coeffs()],
        "reason": "; ".join(failures) if failures else ("strictly positive real" if strict else
                                                        "positive real, not strictly"),
    }


def _is_reactance(n1: sp.Poly, g: sp.Poly) -> bool:
    """F = n1/g (deg n1 < deg g, coprime) is lossless PR iff odd and n1 + g is strictly Hurwitz."""
    parity = g.degree() % 2
    if any((k % 2) == parity for (k,), _ in n1.terms()):
        return False  # F(-s) != -F(s): a residue is not real
    return is_hurwitz(g + n1)


def _nonnegative(e: sp.Poly) -> tuple[bool, bool]:
    """(E >= 0 on x > 0, E > 0 on x >= 0), exactly."""
    if e.is_zero:
        return True, False
    _, factors = e.sqf_list()
    odd = sp.Poly(1, S, domain=QQ)
    for f, k in factors:
        if k % 2:
            odd = odd * f
    sign_changes = odd.degree() > 0 and roots_in_open_interval(odd, 0, None) > 0
    nonneg = e.LC() > 0 and not sign_changes
    strict = nonneg and e.eval(0) > 0 and roots_in_open_interval(e, 0, None) == 0
    return nonneg, strict


def _positive_at_infinity(e: sp.Poly, q: sp.Poly) -> bool:
    """lim Re Y(jw), w -> inf, is > 0: E and |D|^2 of equal degree (after cancelling)."""
    if e.is_zero:
        return False
    g = sp.gcd(e, q)
    e, q = e.exquo(g), q.exquo(g)
    return e.degree() == q.degree() and e.LC() * q.LC() > 0


def _minimum_ratio(e: sp.Poly, q: sp.Poly, w0) -> tuple[float | None, object]:
    """min over x >= 0 of E(x)/|D(j sqrt x)|^2 = min Re Y(jw), at the real critical points.

    Evaluated in the scaled variable x = w0^2 t so that mpmath's root finder sees
    coefficients of moderate size; returns (value, x), with x None when the infimum is
    the limit w -> inf, or (None, None) if Re Y is unbounded below.
    """
    if e.is_zero:
        return 0.0, None
    g = sp.gcd(e, q)
    e, q = e.exquo(g), q.exquo(g)
    if e.degree() > q.degree() and e.LC() < 0:
        return None, None  # Re Y -> -inf: a polynomial part of degree >= 2
    return _min_ratio_points(e, q, w0)


def _min_ratio_points(e: sp.Poly, q: sp.Poly, w0):
    x0 = w0**2
    es, qs = scale_variable(e, x0), scale_variable(q, x0)
    top = max(abs(c) for c in qs.all_coeffs())
    es, qs = es.quo_ground(top), qs.quo_ground(top)
    crit = es.diff() * qs - es * qs.diff()
    with mpmath.workdps(40):
        ce = [to_mpf(c) for c in es.all_coeffs()]
        cq = [to_mpf(c) for c in qs.all_coeffs()]
        if qs.eval(0) == 0:  # pole at s = 0 left in Re Y: Re Y -> sign(E(0)) * inf as w -> 0
            if es.eval(0) < 0:
                return None, None
            candidates = []
        else:
            candidates = [mpmath.mpf(0)]
        if crit.degree() > 0:
            cc = [to_mpf(c) for c in crit.all_coeffs()]
            while cc and cc[0] == 0:
                cc.pop(0)
            try:
                roots = mp_roots(cc) if len(cc) > 1 else []
            except ValueError:
                roots = []  # only the reported minimum suffers, not the verdict
            for r in roots:
                r = mpmath.mpc(r)
                if r.real > 0 and abs(r.imag) <= 1e-20 * abs(r):
                    candidates.append(r.real)
        values = []
        for t in candidates:
            qt = mpmath.polyval(cq, t)
            if qt != 0:
                values.append((mpmath.polyval(ce, t) / qt, t))
            elif mpmath.polyval(ce, t) < 0:
                return None, None
            # else: a (near-)pole of Re Y, a maximum, not the minimum
        if es.degree() == qs.degree():
            values.append((to_mpf(es.LC() / qs.LC()), None))
        elif es.degree() < qs.degree():
            values.append((mpmath.mpf(0), None))
        value, t = min(values, key=lambda vt: vt[0])
        return float(value), (None if t is None else t * to_mpf(x0))
