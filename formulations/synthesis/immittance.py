"""A positive-real immittance in working precision: F = N/D as the impedance or the admittance of a network.

Synthesis divides out poles and zeros whose positions are irrational (a pole at j w, the root k of
the Bott-Duffin equation), so it cannot stay in rationals; it works in :data:`DPS`-digit mpmath
floats on a frequency- and impedance-scaled function (:mod:`.check`), where every coefficient is
of order one. A division that the theory makes exact (a factor s^2 + w^2 that a Foster step or
the Bott-Duffin construction creates) drops a remainder of the order of the working precision;
:data:`ZERO` is what counts as zero relative to the polynomial's size. Every function must be
called inside :func:`working_precision`.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import wraps

import mpmath

from formulations.passivity.polynomials import mp_roots

#: working precision, decimal digits
DPS = 60
#: relative size below which a coefficient, residue or remainder is taken as zero
ZERO = mpmath.mpf(10) ** -25
#: the other kind: an impedance's reciprocal is an admittance
DUAL = {"Z": "Y", "Y": "Z"}


def working_precision(func):
    """Run ``func`` at :data:`DPS` digits, or more where the caller works at more (mpmath's precision is a
    global context; :func:`.pipeline.synthesise_all` raises it for a function that loses 60 digits)."""
    @wraps(func)
    def wrapper(*args, **kwargs):
        with mpmath.workdps(max(DPS, mpmath.mp.dps)):
            return func(*args, **kwargs)
    return wrapper


class SynthesisError(ArithmeticError):
    """A step the theory says is exact left a remainder far above the working precision."""


# -- polynomials: lists of mpf, highest power first ------------------------------------------
def trim(p) -> list:
    """``p`` without leading zeros, exact or rounding (:data:`ZERO` relative; the zero polynomial is ``[0]``).

    A scaled function's roots lie within a few decades of one (:data:`.check.MAX_SPREAD_DECADES`),
    so a leading coefficient that small is a cancellation, not a root near infinity.
    """
    p = list(p)
    size = norm(p)
    while len(p) > 1 and abs(p[0]) <= ZERO * size:
        p.pop(0)
    return p


def norm(p) -> mpmath.mpf:
    return max((abs(c) for c in p), default=mpmath.mpf(0))


def add(p, q) -> list:
    n = max(len(p), len(q))
    p = [mpmath.mpf(0)] * (n - len(p)) + list(p)
    q = [mpmath.mpf(0)] * (n - len(q)) + list(q)
    return [a + b for a, b in zip(p, q)]


def scale(p, c) -> list:
    return [c * a for a in p]


def mul(p, q) -> list:
    out = [mpmath.mpf(0)] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] += a * b
    return out


def shift(p, k: int = 1) -> list:
    """p(s) s^k."""
    return list(p) + [mpmath.mpf(0)] * k


def divide(p, q, what: str = "division") -> list:
    """p / q where the theory makes the division exact; the remainder must be zero to :data:`ZERO`."""
    p, q = [mpmath.mpf(c) for c in p], [mpmath.mpf(c) for c in q]
    if len(p) < len(q):
        if norm(p) <= ZERO * norm(q):
            return [mpmath.mpf(0)]
        raise SynthesisError(f"{what}: the dividend has lower degree")
    out = []
    rem = list(p)
    for _ in range(len(p) - len(q) + 1):
        c = rem[0] / q[0]
        out.append(c)
        rem = [a - c * b for a, b in zip(rem, q + [0] * (len(rem) - len(q)))][1:]
    if norm(rem) > ZERO * max(norm(p), norm(out) * norm(q)):
        raise SynthesisError(f"{what}: remainder {mpmath.nstr(norm(rem) / norm(p), 3)} relative")
    return out


def value(p, s):
    return mpmath.polyval(list(p), s)


def derivative(p) -> list:
    n = len(p) - 1
    return [c * (n - i) for i, c in enumerate(p[:-1])] or [mpmath.mpf(0)]


def mirror(p) -> list:
    """p(-s)."""
    n = len(p) - 1
    return [c if (n - i) % 2 == 0 else -c for i, c in enumerate(p)]


def even_in_x(p) -> list:
    """E(x) with E(w^2) = Re p(jw): s^(2k) -> (-1)^k x^k (highest power first)."""
    n = len(p) - 1
    terms = {(n - i) // 2: c * (-1) ** ((n - i) // 2) for i, c in enumerate(p) if (n - i) % 2 == 0}
    top = max(terms)
    return [terms.get(top - i, mpmath.mpf(0)) for i in range(top + 1)]


def roots(p) -> list:
    """All roots, each polished by Newton steps at extra precision (a root of a cluster converges slowly)."""
    p = trim(p)
    if len(p) < 2:
        return []
    out = []
    dp = derivative(p)
    with mpmath.extradps(20):
        for z in mp_roots(p):
            for _ in range(3):
                d = value(dp, z)
                if d == 0:
                    break
                z = z - value(p, z) / d
            out.append(z)
    return [+z for z in out]


def _cleaned(p, reference) -> list:
    """``p``, or the zero polynomial where what is left of ``reference`` is rounding (a lossless rest)."""
    return [mpmath.mpf(0)] if norm(p) <= ZERO * norm(reference) else list(p)


# -- the immittance --------------------------------------------------------------------------
@dataclass(frozen=True)
class Immittance:
    """F(s) = num/den, the impedance (``kind="Z"``) or the admittance (``"Y"``) of the network to build.

    Coefficients are mpf, highest power first, in the scaled variable of :mod:`.check`.
    """

    num: tuple
    den: tuple
    kind: str

    @classmethod
    def of(cls, num, den, kind: str) -> "Immittance":
        num, den = trim(num), trim(den)
        lead = den[0]
        return cls(tuple(c / lead for c in num), tuple(c / lead for c in den), kind)

    @property
    def degree(self) -> int:
        return max(len(self.num), len(self.den)) - 1

    @property
    def is_zero(self) -> bool:
        return norm(self.num) == 0

    def at(self, s):
        return value(self.num, s) / value(self.den, s)

    @working_precision
    def reduced(self) -> "Immittance":
        """F with the factors common to N and D (to :data:`ZERO`) cancelled: a step may create them."""
        if self.is_zero or len(self.num) < 2 or len(self.den) < 2:
            return self
        zs, ps = roots(self.num), roots(self.den)
        common = []
        for z in zs:
            for p in ps:
                if abs(z - p) <= ZERO ** 0.5 * max(1, abs(p)):
                    common.append(p)
                    ps.remove(p)
                    break
        if not common:
            return self
        num, den = list(self.num), list(self.den)
        for p in common:
            if abs(p.imag) <= ZERO ** 0.5 * max(1, abs(p)):
                factor = [mpmath.mpf(1), -p.real]
            elif p.imag > 0:
                factor = [mpmath.mpf(1), -2 * p.real, abs(p) ** 2]
            else:
                continue
            try:
                num, den = divide(num, factor, "common factor"), divide(den, factor, "common factor")
            except SynthesisError:
                continue        # two roots that are close, not equal: nothing to cancel
        return Immittance.of(num, den, self.kind)

    def dual(self) -> "Immittance":
        """The same network seen from the other kind: 1/F."""
        return Immittance.of(self.den, self.num, DUAL[self.kind])

    def minus_constant(self, c, at: str) -> "Immittance":
        """F - c where F - c vanishes at ``at`` (``"0"`` or ``"inf"``): that coefficient is set to zero."""
        num = add(self.num, scale(self.den, -c))
        if at == "inf":
            num = num[1:] if len(num) == len(self.den) else num
        # at == "none": a minimum function, F - c vanishes nowhere on the axis
        elif at == "0":
            num[-1] = mpmath.mpf(0)
        return Immittance.of(_cleaned(num, self.num), self.den, self.kind)

    # -- poles on the imaginary axis, at 0 and at infinity ------------------------------------
    def pole_at_infinity(self):
        """The residue b of F ~ b s as s -> inf, or None."""
        return self.num[0] / self.den[0] if len(self.num) == len(self.den) + 1 else None

    def without_pole_at_infinity(self, b) -> "Immittance":
        num = add(self.num, scale(shift(self.den), -b))[1:]
        return Immittance.of(_cleaned(num, self.num), self.den, self.kind)

    def pole_at_zero(self):
        """The residue a of F ~ a/s as s -> 0, or None."""
        if len(self.den) < 2 or abs(self.den[-1]) > ZERO * norm(self.den):
            return None
        d1 = self.den[:-1]
        return self.num[-1] / d1[-1]

    def without_pole_at_zero(self, a) -> "Immittance":
        d1 = list(self.den[:-1])
        num = add(self.num, scale(d1, -a))[:-1] or [mpmath.mpf(0)]
        return Immittance.of(_cleaned(num, self.num), d1, self.kind)

    @working_precision
    def axis_poles(self) -> list:
        """``[(w, r)]``: the poles at +-j w (w > 0) with F ~ r s / (s^2 + w^2) there (r = 2 x residue)."""
        out = []
        for z in roots(self.den):
            # a pole the theory puts on the axis is computed there to the working precision; a lightly
            # damped one (Re/|p| ~ 1e-14 with element values far apart) is not on the axis
            if z.imag > 0 and abs(z.real) <= ZERO * abs(z):
                w = z.imag
                try:
                    d1 = divide(self.den, [1, 0, w * w], "axis pole")
                except SynthesisError:
                    continue    # Re p is tiny but D is not divisible by s^2 + w^2: a pole off the axis
                r = value(self.num, 1j * w) / (1j * w * value(d1, 1j * w))
                if abs(r.imag) > ZERO ** 0.5 * abs(r):
                    raise SynthesisError("a pole on the imaginary axis with a residue that is not real")
                out.append((w, r.real))
        return out

    def without_axis_pole(self, w, r) -> "Immittance":
        quad = [mpmath.mpf(1), mpmath.mpf(0), w * w]
        d1 = divide(self.den, quad, "axis pole")
        rest = _cleaned(add(self.num, scale(shift(d1), -r)), self.num)
        return Immittance.of(divide(rest, quad, "Foster removal at j w"), d1, self.kind)

    def has_axis_zero(self) -> bool:
        """A zero at 0, at infinity or at +-j w: a pole of 1/F there."""
        d = self.dual()
        return d.pole_at_infinity() is not None or d.pole_at_zero() is not None or bool(d.axis_poles())

    # -- the real part on the axis ------------------------------------------------------------
    @working_precision
    def real_part_minimum(self):
        """``(m, w)``: min over w in [0, inf] of Re F(jw) and where (``w`` None means w -> inf).

        Re F = E(x)/Q(x) with x = w^2, E = Re N(jw) D(-jw), Q = |D(jw)|^2; the candidates are
        x = 0, x -> inf and the real positive roots of E' Q - E Q'.
        """
        e = even_in_x(mul(self.num, mirror(self.den)))
        q = even_in_x(mul(self.den, mirror(self.den)))
        cands = [(value(e, 0) / value(q, 0), mpmath.mpf(0))]
        e, q = trim(e), trim(q)
        if len(e) == len(q):
            cands.append((e[0] / q[0], None))
        elif len(e) < len(q):
            cands.append((mpmath.mpf(0), None))
        crit = add(mul(derivative(e), q), scale(mul(e, derivative(q)), -1))
        for x in roots(crit):
            if x.real > 0 and abs(x.imag) <= ZERO ** 0.5 * abs(x):
                x = x.real
                cands.append((value(e, x) / value(q, x), mpmath.sqrt(x)))
        m, w = min(cands, key=lambda c: c[0])
        # an end point that ties with an interior minimum (a constant real part) is the regular case; the tie
        # is to the working precision of the real part itself, which may be tiny against |F|
        tie = ZERO * max(abs(c[0]) for c in cands)
        for c in cands:
            if (c[1] is None or c[1] == 0) and c[0] <= m + tie:
                return c
        return m, w


__all__ = ["DPS", "DUAL", "ZERO", "Immittance", "SynthesisError", "working_precision"]
