"""The exact references of the tests, checked against methods that share nothing with them."""
from fractions import Fraction

import numpy as np
import pytest
from scipy.integrate import quad

from formulations.h2.exact import _gcd, _mul, _quo, h2_squared, hurwitz


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_h2_squared_equals_the_integral_of_the_squared_magnitude(seed):
    rng = np.random.default_rng(seed)
    roots = -rng.uniform(0.2, 3.0, 4)                      # a Hurwitz denominator from its roots
    den = [Fraction(1)]
    for r in roots:
        den = _mul(den, [Fraction(-r), Fraction(1)])
    num = [Fraction(float(c)) for c in rng.normal(size=3)]
    g = lambda w: abs(np.polyval([float(c) for c in num[::-1]], 1j * w)        # noqa: E731
                      / np.polyval([float(c) for c in den[::-1]], 1j * w)) ** 2
    integral = 2 * quad(g, 0, np.inf, epsabs=0, epsrel=1e-12, limit=400)[0] / (2 * np.pi)
    assert float(h2_squared(num, den)) == pytest.approx(integral, rel=1e-9)


def test_polynomial_gcd_and_exact_division():
    a, b, c = [Fraction(1), Fraction(1)], [Fraction(-2), Fraction(1)], [Fraction(3), Fraction(0), Fraction(1)]
    p, q = _mul(a, b), _mul(a, c)                          # (s + 1)(s - 2) and (s + 1)(s^2 + 3)
    assert _gcd(p, q) == a
    assert _quo(p, a) == b


@pytest.mark.parametrize("coeffs, stable", [
    ([6, 11, 6, 1], True),             # (s + 1)(s + 2)(s + 3), lowest power first
    ([1, 0, 1], False),                # s^2 + 1: on the axis
    ([-6, 1, 4, 1], False),            # (s - 1)(s + 2)(s + 3)
    ([1, 1, 1, 1, 1], False),          # all positive coefficients, yet two roots on the right
])
def test_routh(coeffs, stable):
    assert hurwitz([Fraction(c) for c in coeffs]) is stable
