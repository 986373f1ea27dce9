"""Positive-real check of the paper's networks and printed admittances at Table 2.

For each Z1..Z9 the verdict is computed twice at the printed Table 2 values: for
the network itself (the preset netlist of :mod:`formulations.paper.presets`) and for the
admittance as printed (:data:`formulations.paper.data.PRINTED_COEFFICIENTS`, A..J with
1/Z = (A s^4 + .. + E)/(F s^4 + .. + J)), which differs from its network where
:func:`formulations.paper.presets.printed_disagreements` says so.
"""
from __future__ import annotations

import sympy as sp

from .polynomials import S, exact
from .rational import Admittance
from .sweep import PolynomialEvaluator
from .verdict import check_admittance, check_netlist


def printed_polys(name: str, values: dict) -> tuple[sp.Poly, sp.Poly]:
    """The printed numerator and denominator of ``name`` at ``values`` (SI), exactly."""
    from formulations.paper import data as paper
    from formulations.paper.presets import SYMBOLS, printed

    subs = {SYMBOLS[k]: exact(v) for k, v in values.items()}
    c = {k: sp.Rational(expr.subs(subs)) for k, expr in printed(name).items()}
    num = sum(c[k] * S ** paper.POWER[k] for k in "ABCDE")
    den = sum(c[k] * S ** paper.POWER[k] for k in "FGHIJ")
    return sp.Poly(num, S, domain=sp.QQ), sp.Poly(den, S, domain=sp.QQ)


def summary(verdict: dict) -> dict:
    """The few numbers of a verdict worth a table column."""
    alg, kyp = verdict["methods"]["algebraic"], verdict["methods"]["kyp"]
    return {"positive_real": verdict["positive_real"], "strictly": verdict["strictly"],
            "agree": verdict["agree"], "kyp_status": kyp["status"], "margin": kyp["margin"],
            "min_re": alg["min_even_poly"], "at_omega": alg["at_omega"], "reason": verdict["reason"]}


def paper_report() -> dict:
    """Verdicts for the nine networks and their printed admittances at Table 2.

    Returns
    -------
    dict
        ``rows`` (one per network: ``network``, ``netlist``, ``values``,
        ``printed_disagreements``, ``printed_equals_network`` at these values,
        ``network_verdict``, ``printed_verdict`` (:func:`summary` of each)) and
        ``markdown``.
    """
    from formulations.paper import data as paper
    from formulations.paper.presets import PRESETS, printed_disagreements

    rows = []
    for name in paper.NETWORKS:
        values = paper.TABLE2_SI[name]
        network = check_netlist(PRESETS[name], values)
        num, den = printed_polys(name, values)
        y_printed = Admittance.from_polys(num, den)
        printed_v = check_admittance(y_printed, PolynomialEvaluator(num, den, y_printed.frequency_scale))
        y_net = Admittance.from_netlist(_netlist(PRESETS[name]), values)
        same = (y_net.num * y_printed.den - y_printed.num * y_net.den).is_zero
        rows.append({"network": name, "netlist": PRESETS[name], "values": values,
                     "printed_disagreements": printed_disagreements(name),
                     "printed_equals_network": bool(same),
                     "network_verdict": summary(network), "printed_verdict": summary(printed_v)})
    return {"rows": rows, "markdown": markdown(rows)}


def _netlist(text):
    from formulations.model.netlist import Netlist

    return Netlist.parse(text)


def markdown(rows) -> str:
    def verdict(v):
        word = ("yes, strictly" if v["strictly"] else "yes, not strictly") if v["positive_real"] else \
            ("NO" if v["agree"] else "NO (methods disagree)")
        margin = "n/a" if v["margin"] is None else f"{v['margin']:.3g}"
        where = "inf" if v["at_omega"] is None else f"{v['at_omega']:.4g}"
        low = "n/a" if v["min_re"] is None else f"{v['min_re']:.4g} at w = {where}"
        return f"{word} | {margin} | {low}"

    lines = ["Verdicts at the paper's Table 2 values; margin: KYP margin relative to the peak |Y| of the "
             "part left after splitting off imaginary-axis poles; min Re Y in S at w in rad/s (exact test).", "",
             "| network | printed coefficients that differ | printed Y = network Y | network: PR | margin | "
             "min Re Y | printed: PR | margin | min Re Y |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        wrong = ", ".join(d["coefficient"] for d in r["printed_disagreements"]) or "none"
        lines.append(f"| {r['network']} | {wrong} | {'yes' if r['printed_equals_network'] else 'no'} | "
                     f"{verdict(r['network_verdict'])} | {verdict(r['printed_verdict'])} |")
    bad = [r for r in rows if not r["printed_verdict"]["positive_real"]]
    for r in bad:
        v = r["printed_verdict"]
        where = "" if v["at_omega"] is None else f" at w = {v['at_omega']:.4g} rad/s"
        low = "unbounded" if v["min_re"] is None else f"{v['min_re']:.4g} S"
        wrong = "; ".join(f"{d['coefficient']} printed {d['printed']}, derived {d['derived']}"
                          for d in r["printed_disagreements"])
        lines.append(f"\n* {r['network']} as printed ({wrong}): min Re Y = {low}{where}. {v['reason']}")
    return "\n".join(lines)
