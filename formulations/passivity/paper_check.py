"""Positive-real check of the paper's networks and printed admittances at Table 2.

For each Z1..Z9 the verdict is computed twice at the printed Table 2 values: for
the network itself (the preset netlist of :mod:`formulations.paper.presets`) and for the
admittance as printed (:data:`formulations.paper.data.PRINTED_COEFFICIENTS`, A..J with
1/Z = (A s^4 + .. + E)/(F s^4 + .. + J)), which differs from its network where
:func:`formulations.paper.presets.printed_disagreements` says so.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from formulations.model.netlist import Netlist
from formulations.paper import data as paper
from formulations.paper.presets import PRESETS, SYMBOLS, printed, printed_disagreements

from .polynomials import S, exact
from .rational import Admittance
from .sweep import PolynomialEvaluator
from .verdict import Verdict, check_admittance, check_netlist


def printed_polys(name: str, values: dict) -> tuple[sp.Poly, sp.Poly]:
    """The printed numerator and denominator of ``name`` at ``values`` (SI), exactly."""
    subs = {SYMBOLS[k]: exact(v) for k, v in values.items()}
    c = {k: sp.Rational(expr.subs(subs)) for k, expr in printed(name).items()}
    num = sum(c[k] * S ** paper.POWER[k] for k in "ABCDE")
    den = sum(c[k] * S ** paper.POWER[k] for k in "FGHIJ")
    return sp.Poly(num, S, domain=sp.QQ), sp.Poly(den, S, domain=sp.QQ)


def summary(verdict: Verdict) -> dict:
    """The few numbers of a verdict worth a table column (the report's JSON form of a verdict)."""
    return {"positive_real": verdict.positive_real, "strictly": verdict.strictly, "agree": verdict.agree,
            "kyp_status": verdict.kyp.status, "margin": verdict.kyp.margin,
            "min_re": verdict.algebraic.min_even_poly, "at_omega": verdict.algebraic.at_omega,
            "reason": verdict.reason, "reason_code": verdict.reason_code.value}


@dataclass(frozen=True)
class PaperRow:
    """One network of the paper at its Table 2 values: the network's and the printed admittance's verdicts.

    ``printed_disagreements`` is :func:`formulations.paper.presets.printed_disagreements` of the network;
    ``printed_equals_network`` says whether the printed Y equals the network's at these values.
    """

    network: str
    netlist: str
    values: dict
    printed_disagreements: tuple[dict, ...]
    printed_equals_network: bool
    network_verdict: Verdict
    printed_verdict: Verdict

    def to_dict(self) -> dict:
        return {"network": self.network, "netlist": self.netlist, "values": dict(self.values),
                "printed_disagreements": list(self.printed_disagreements),
                "printed_equals_network": self.printed_equals_network,
                "network_verdict": summary(self.network_verdict), "printed_verdict": summary(self.printed_verdict)}


@dataclass(frozen=True)
class PaperReport:
    """The rows of :func:`paper_report` and their markdown table."""

    rows: tuple[PaperRow, ...]

    @property
    def markdown(self) -> str:
        return markdown(self.rows)

    def row(self, network: str) -> PaperRow:
        return next(r for r in self.rows if r.network == network)

    def to_dict(self) -> dict:
        return {"rows": [r.to_dict() for r in self.rows], "markdown": self.markdown}


def paper_report() -> PaperReport:
    """Verdicts for the nine networks and their printed admittances at Table 2."""
    rows = []
    for name in paper.NETWORKS:
        values = paper.TABLE2_SI[name]
        network = check_netlist(PRESETS[name], values)
        num, den = printed_polys(name, values)
        y_printed = Admittance.from_polys(num, den)
        printed_v = check_admittance(y_printed, PolynomialEvaluator(num, den, y_printed.frequency_scale))
        y_net = Admittance.from_netlist(Netlist.parse(PRESETS[name]), values)
        same = (y_net.num * y_printed.den - y_printed.num * y_net.den).is_zero
        rows.append(PaperRow(network=name, netlist=PRESETS[name], values=values,
                             printed_disagreements=tuple(printed_disagreements(name)),
                             printed_equals_network=bool(same), network_verdict=network, printed_verdict=printed_v))
    return PaperReport(tuple(rows))


def markdown(rows) -> str:
    """The markdown table of :class:`PaperRow` s, with a note on each printed admittance that is not PR."""
    def verdict(v: Verdict):
        word = ("yes, strictly" if v.strictly else "yes, not strictly") if v.positive_real else \
            ("NO" if v.agree else "NO (methods disagree)")
        alg = v.algebraic
        margin = "n/a" if v.margin is None else f"{v.margin:.3g}"
        where = "inf" if alg.at_omega is None else f"{alg.at_omega:.4g}"
        low = "n/a" if alg.min_even_poly is None else f"{alg.min_even_poly:.4g} at w = {where}"
        return f"{word} | {margin} | {low}"

    lines = ["Verdicts at the paper's Table 2 values; margin: KYP margin relative to the peak |Y| of the "
             "part left after splitting off imaginary-axis poles; min Re Y in S at w in rad/s (exact test).", "",
             "| network | printed coefficients that differ | printed Y = network Y | network: PR | margin | "
             "min Re Y | printed: PR | margin | min Re Y |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        wrong = ", ".join(d["coefficient"] for d in r.printed_disagreements) or "none"
        lines.append(f"| {r.network} | {wrong} | {'yes' if r.printed_equals_network else 'no'} | "
                     f"{verdict(r.network_verdict)} | {verdict(r.printed_verdict)} |")
    for r in rows:
        v = r.printed_verdict
        if v.positive_real:
            continue
        alg = v.algebraic
        where = "" if alg.at_omega is None else f" at w = {alg.at_omega:.4g} rad/s"
        low = "unbounded" if alg.min_even_poly is None else f"{alg.min_even_poly:.4g} S"
        wrong = "; ".join(f"{d['coefficient']} printed {d['printed']}, derived {d['derived']}"
                          for d in r.printed_disagreements)
        lines.append(f"\n* {r.network} as printed ({wrong}): min Re Y = {low}{where}. {v.reason}")
    return "\n".join(lines)
