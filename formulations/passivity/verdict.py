"""One positive-real verdict from three independent methods.

``positive_real`` is True only when the KYP LMI, the exact algebraic test and the
frequency sweep all say yes; any disagreement is reported with each method's
evidence. ``strictly`` (input-strict passivity: inf Re Y(jw) > 0 over
w in [0, inf], i.e. Y - delta is PR for some delta > 0) comes from the exact test;
a lossless LC network, or any Y whose real part tends to 0 somewhere, is
"positive real, not strictly".
"""
from __future__ import annotations

import mpmath

from . import algebraic, kyp
from .polynomials import poly
from .rational import Admittance
from .realisation import realise
from .sweep import NetlistEvaluator, PolynomialEvaluator, sweep


def check_admittance(y: Admittance, evaluate=None) -> dict:
    """Positive-real verdict for an exact admittance.

    Parameters
    ----------
    y : Admittance
        Exact Y = num/den (common factors already cancelled).
    evaluate : PolynomialEvaluator or NetlistEvaluator, optional
        Independent evaluation of Y(jw) for the sweep; default: the cancelled num/den.

    Returns
    -------
    dict
        ``positive_real`` (all three methods say yes), ``strictly`` (input-strictly
        passive, from the exact test), ``agree``, ``margin`` (the KYP margin: min Re Y
        of the remainder over its peak |Y|, see :mod:`.kyp`), ``reason`` (one line),
        ``methods`` with ``kyp`` (``status``, ``feasible``, ``margin``, ``p_min``, ...),
        ``algebraic`` (``ok``, ``strict``, ``min_even_poly`` = min Re Y in S,
        ``at_omega``; None means w -> inf) and ``sweep`` (``ok``, ``min_re`` in S,
        ``at_omega`` in rad/s, ...), and ``admittance`` (cancelled float coefficients,
        highest power first, den monic).
    """
    if evaluate is None:
        evaluate = PolynomialEvaluator(y.num, y.den, y.frequency_scale)
    alg = algebraic.test(y)
    k = kyp.test(y.split, _realise(y.split))
    sw = sweep(evaluate, y)
    votes = {"kyp": bool(k["feasible"]), "algebraic": bool(alg["ok"]), "sweep": bool(sw["ok"])}
    positive_real = all(votes.values())
    agree = len(set(votes.values())) == 1
    strictly = positive_real and alg["strict"]
    num, den = y.coefficients()
    return {
        "positive_real": positive_real,
        "strictly": bool(strictly),
        "agree": agree,
        "margin": k["margin"],
        "reason": _reason(positive_real, strictly, agree, votes, k, alg, sw),
        "methods": {"kyp": k, "algebraic": alg, "sweep": sw},
        "admittance": {"num": num, "den": den},
    }


def _realise(split):
    """The KYP realisation, or None where the split already rules KYP out or mpmath fails."""
    if split.repeated or split.improper_degree > 1:
        return None
    try:
        return realise(split)
    except (ZeroDivisionError, ValueError, mpmath.libmp.NoConvergence):
        return None


def check_coefficients(num, den) -> dict:
    """Verdict for Y = num/den, coefficients from the highest power down (numbers or numeric text).

    The sweep evaluates the coefficients as given, before any cancellation.
    """
    y = Admittance.from_coefficients(num, den)
    return check_admittance(y, PolynomialEvaluator(poly(num), poly(den), y.frequency_scale))


def check_netlist(netlist, values) -> dict:
    """Verdict for a netlist at SI element values; the sweep uses the numeric nodal analysis."""
    netlist = _netlist(netlist)
    values = netlist.check_values(values)
    part = _connected_part(netlist)
    values_part = {k: values[k] for k in part.names}
    y = Admittance.from_netlist(part, values_part)
    out = check_admittance(y, NetlistEvaluator(part, values_part))
    out["network"] = netlist.text()
    return out


def verdict_for_values(netlist, values) -> dict:
    """Verdict and KYP margin for ``hmdv table2``: :func:`check_netlist` (``netlist`` may be text or a preset name)."""
    return check_netlist(netlist, values)


def _netlist(netlist):
    if not isinstance(netlist, str):
        return netlist
    try:
        from formulations.paper.presets import resolve
    except ImportError:
        from formulations.model.netlist import Netlist

        return Netlist.parse(netlist)
    return resolve(netlist)


def _connected_part(netlist):
    """The elements reachable from the terminals: a floating sub-network carries no current
    but would make the nodal matrix singular."""
    from formulations.model.netlist import Netlist

    reach, grown = {"a", "b"}, True
    while grown:
        grown = False
        for el in netlist.elements:
            if (el.node_p in reach) != (el.node_n in reach):
                reach |= {el.node_p, el.node_n}
                grown = True
    kept = tuple(el for el in netlist.elements if el.node_p in reach)
    return netlist if len(kept) == len(netlist.elements) else Netlist(kept)


def _reason(positive_real, strictly, agree, votes, k, alg, sw) -> str:
    if positive_real:
        where = " as w -> inf" if alg["at_omega"] is None else f" at w = {alg['at_omega']:.4g} rad/s"
        if strictly:
            return (f"positive real, strictly: min Re Y = {alg['min_even_poly']:.4g} S{where}; "
                    f"all three methods agree (KYP margin {k['margin']:.3g})")
        limit = "w -> inf" if alg["at_omega"] is None else f"w = {alg['at_omega']:.4g} rad/s"
        return (f"positive real but not strictly: inf Re Y(jw) = 0 ({'lossless' if _lossless(alg) else limit}); "
                f"all three methods agree (KYP margin {k['margin']:.2g})")
    if agree:
        return f"not positive real: {alg['reason']}"
    evidence = [
        f"kyp {'yes' if votes['kyp'] else 'no'} ({k['reason']}, status {k['status']}, margin {_fmt(k['margin'])})",
        f"algebraic {'yes' if votes['algebraic'] else 'no'} ({alg['reason']}, min Re Y {_fmt(alg['min_even_poly'])})",
        f"sweep {'yes' if votes['sweep'] else 'no'} ({sw['reason']}; min Re Y {sw['min_re']:.3g} at "
        f"w = {sw['at_omega']:.4g}, min Re Y/|Y| {sw['min_rel']:.3g})",
    ]
    text = "methods disagree, so not confirmed positive real: " + "; ".join(evidence)
    only_re = not votes["algebraic"] and alg["reason"].startswith("Re Y(jw) < 0") and ";" not in alg["reason"]
    if votes["kyp"] and only_re and sw["min_rel"] > -1e-6 and (sw["ok"] or sw["reason"].startswith("Re Y < 0")
                                                               and ";" not in sw["reason"]):
        text += (f". A violation this small (Re Y/|Y| >= {sw['min_rel']:.2g}) is what rounding the coefficients "
                 "of a function whose Re Y touches 0 produces; the exact test judges the coefficients as given")
    return text


def _lossless(alg) -> bool:
    return not any(alg["even_poly"])


def _fmt(x) -> str:
    return "n/a" if x is None else f"{x:.3g}"
