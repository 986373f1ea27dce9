r"""The Bott-Duffin construction: a minimum function as a transformerless network of two smaller ones.

Let F (an impedance, say) be a minimum function: no pole or zero on the imaginary axis and
Re F(j w0) = 0 at some w0 > 0, F(j w0) = j w0 l. If l > 0, take the k > 0 with F(k) = k l (one
exists: F(k)/k falls from +inf at k = 0 to 0 at infinity); by Richards' theorem

    R(s) = (k F(s) - s F(k)) / (k F(k) - s F(s))

is positive real, and

    F = [F(k) R  ||  C1] + [F(k) / R  ||  L2],   C1 = 1 / (k F(k)),  L2 = F(k) / k

(check: the two brackets add up to F(k) (k R + s) / (k + s R) = F). Both numerator and denominator
of R vanish at s = k, so that factor cancels and R has the degree n of F; its numerator vanishes
at +-j w0, so F(k) R has a zero and F(k) / R a pole there, and a Foster step takes each down to
degree n - 2. In the admittance kind the same identity holds with series and parallel, L and C
exchanged; for l < 0 the construction runs on 1/F (whose value at j w0 is then j w0 l' with
l' > 0) in the other kind. Each step costs 6 reactive elements besides the two sub-networks.
"""
from __future__ import annotations

import mpmath

from .immittance import DUAL, ZERO, Immittance, SynthesisError, add, divide, roots, scale, shift, working_precision
from .network import Network, over_s, times_s, total


def richards_points(f: Immittance, ell) -> list:
    """The k > 0 with F(k) = k l, ascending."""
    eq = add(list(f.num), scale(shift(list(f.den)), -ell))
    return sorted(z.real for z in roots(eq) if z.real > 0 and abs(z.imag) <= ZERO ** 0.5 * abs(z))


@working_precision
def split(f: Immittance, w0) -> list[tuple]:
    """The Bott-Duffin steps at ``w0``: ``[(kind, k, F(k), F(k) R, F(k) / R)]``, one per Richards point."""
    x = f.at(1j * w0).imag
    if x < 0:
        return split(f.dual(), w0)
    if not x > 0:
        raise SynthesisError("a zero on the imaginary axis is the preamble's, not Bott-Duffin's")
    ell = x / w0
    out = []
    for k in richards_points(f, ell):
        fk = k * ell
        n, d = list(f.num), list(f.den)
        top = add(scale(n, k), scale(shift(d), -fk))        # k N - s F(k) D
        bottom = add(scale(d, k * fk), scale(shift(n), -1))  # k F(k) D - s N
        top = divide(top, [mpmath.mpf(1), -k], "Richards factor (s - k)")
        bottom = divide(bottom, [mpmath.mpf(1), -k], "Richards factor (s - k)")
        out.append((f.kind, k, fk, Immittance.of(scale(top, fk), bottom, f.kind),
                    Immittance.of(scale(bottom, fk), top, f.kind)))
    if not out:
        raise SynthesisError("no k > 0 with F(k) = k l: not a minimum function")
    return out


def assemble(kind: str, k, fk, first: Network, second: Network) -> Network:
    """The Bott-Duffin network from the networks of F(k) R (``first``) and F(k) / R (``second``)."""
    other = DUAL[kind]
    return total(kind, [total(other, [first, times_s(other, 1 / (k * fk))]),
                        total(other, [second, over_s(other, k / fk)])])


__all__ = ["assemble", "richards_points", "split"]
