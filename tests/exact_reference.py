"""Exact H2 reference in rational arithmetic (sympy), independent of the state-space code.

The closed loop is written straight from Eq. (5)-(7) in the Laplace domain, with the
network admittance Y(s) from sympy nodal analysis and every parameter a Rational.
For a strictly proper G = n/d with d Hurwitz, H2^2 = x_{m-1}/d_m where x solves
n(s) n(-s) = d(s) x(-s) + d(-s) x(s) (deg x < m = deg d).

The motor coil of the vehicle (R_m, L_m) enters as the series impedance it is: the motor
sees 1/(R_m + s L_m + 1/Y) = num / (den + (R_m + s L_m) num) for Y = num/den.
"""
from __future__ import annotations

import mpmath
import sympy as sp

mpmath.mp.dps = 40

S = sp.Symbol("s")


def rational(x) -> sp.Rational:
    """The decimal value of ``x`` as an exact Rational (0.1 -> 1/10)."""
    return x if isinstance(x, sp.Rational) else sp.Rational(repr(float(x)))


def hurwitz(d: sp.Poly) -> bool:
    """Exact Routh test: all roots of d in the open left half-plane."""
    c = d.all_coeffs()
    if c[0] < 0:
        c = [-x for x in c]
    if any(x <= 0 for x in c):
        return False
    rows = [c[0::2], c[1::2]]
    while len(rows[-1]) and any(rows[-1]):
        a, b = rows[-2], rows[-1]
        if b[0] <= 0:
            return False
        new = [(b[0] * (a[i + 1] if i + 1 < len(a) else 0) - a[0] * (b[i + 1] if i + 1 < len(b) else 0)) / b[0]
               for i in range(max(len(a), len(b)) - 1)]
        while new and new[-1] == 0:
            new.pop()
        if not new:
            break
        rows.append(new)
    firsts = [r[0] for r in rows if r]
    return len(firsts) == d.degree() + 1 and all(x > 0 for x in firsts)


def h2_squared(num: sp.Poly, den: sp.Poly) -> sp.Rational:
    """(1/2pi) int |num/den (j w)|^2 dw for Hurwitz den and deg num < deg den."""
    m = den.degree()
    assert num.degree() < m
    xs = sp.symbols(f"x0:{m}")
    x = sp.Poly(sum(xs[k] * S**k for k in range(m)), S)
    minus = lambda p: sp.Poly(p.as_expr().subs(S, -S), S)
    lhs = num * minus(num)
    rhs = den * minus(x) + minus(den) * x
    eqs = sp.Poly(rhs.as_expr() - lhs.as_expr(), S).all_coeffs()
    sol = sp.solve(eqs, xs, dict=True)[0]
    return sp.Rational(sol[xs[m - 1]] / den.LC())


def exact_rms(netlist, values, *, damping=None, vehicle=None, speed=20, q=sp.Rational(1, 2), with_damping=False,
              admittance=None):
    """Exact (BA, SWS, DTL) RMS (floats from exact variances), or None if not stable.

    With ``with_damping`` the result also has ``min_damping_ratio``, the smallest
    -Re(p)/|p| over the exact closed-loop poles p. ``admittance=(num, den)`` (sympy Polys in
    :data:`S`, the network's electrical admittance) takes the place of ``netlist`` and ``values``
    (ideal motor).
    """
    from formulations.model.vehicle import Vehicle

    v = vehicle or Vehicle()
    R = rational
    ms, mus, mur = R(v.sprung_mass_kg), R(v.stator_mass_kg), R(v.rotor_tyre_mass_kg)
    ks, km, kt = R(v.spring_N_per_m), R(v.stator_rotor_stiffness_N_per_m), R(v.tyre_stiffness_N_per_m)
    kk = R(v.thrust_N_per_A) * R(v.emf_V_s_per_m)
    if admittance is not None:
        yn, yd = sp.Poly(kk * admittance[0].as_expr(), S), sp.Poly(admittance[1].as_expr(), S)
    elif netlist is None:
        yn, yd = sp.Poly(R(damping), S), sp.Poly(1, S)
    else:
        num, den, s, syms = netlist.symbolic_admittance()
        sub = {syms[k]: R(values[k]) for k in syms}
        yn = sp.Poly(sp.expand(kk * num.subs(sub)).subs(s, S), S)
        yd = sp.Poly(sp.expand(den.subs(sub)).subs(s, S), S)
        # the coil in series: 1/(R_m + s L_m + den/num) = num / (den + (R_m + s L_m) num)
        coil = R(v.coil_resistance_ohm) + R(v.coil_inductance_H) * S
        yd = yd + sp.Poly(sp.expand(coil * num.subs(sub).subs(s, S)), S)
    n00, n0, gq = sp.Rational(11, 1000), sp.Rational(1, 10), sp.Rational(256, 10**6)
    u = R(speed)
    a = 2 * sp.pi * n00 * u
    # keep pi symbolic-free: a and the gain enter rationally except pi; substitute a rational pi-free form
    # by scaling time? No: evaluate with pi as a high-precision rational.
    pi = sp.Rational(sp.N(sp.pi, 60))
    a = 2 * pi * n00 * u
    g2 = (2 * pi * n0) ** 2 * gq * u  # gain squared
    P = lambda e: sp.Poly(e, S, domain="QQ")
    # kk Y s (Zs - Zus) = (yn s / yd)(Zs - Zus): multiply the first two rows by yd
    f = yn * P(S)
    M = [
        [(P(ms * S**2) + P(ks)) * yd + f, -(P(ks) * yd + f), P(0)],
        [-(P(ks) * yd + f), (P(mus * S**2) + P(ks + km)) * yd + f, P(-km) * yd],
        [P(0), P(-km), P(mur * S**2 + km + kt)],
    ]
    rhs = [P(0), P(0), P(kt)]  # times Zr

    def det3(m):
        return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))

    det = det3(M)
    sol = []
    for col in range(3):
        Mc = [[rhs[r] if c == col else M[r][c] for c in range(3)] for r in range(3)]
        sol.append(det3(Mc))
    zs, zus, zur = sol  # each divided by det, times Zr
    road_den = P(S + a)
    outs = {"BA": zs * P(S**2), "SWS": zs - zus, "DTL": P(kt) * (zur - det)}
    common = det
    for numk in outs.values():
        common = sp.gcd(common, numk)
    char = sp.quo(det, common)
    if not hurwitz(char):
        return None
    result = {}
    for k, numk in outs.items():
        g = sp.gcd(numk, det)
        nk, dk = sp.quo(numk, g), sp.quo(det, g) * road_den
        var = R(q) * g2 * h2_squared(nk, dk)
        # sqrt in 40-digit floating point: sympy's exact sqrt would try to factor the rational
        result[k] = float(mpmath.sqrt(mpmath.mpf(var.p) / var.q))
    if with_damping:
        roots = mpmath.polyroots([mpmath.mpf(c.p) / c.q for c in char.all_coeffs()], maxsteps=400, extraprec=400)
        result["min_damping_ratio"] = float(min(-mpmath.re(r) / abs(r) for r in roots))
    return result
