"""``hmdv passivity``: is a network, netlist or rational admittance positive real?

Three independent methods must agree: the KYP LMI (cvxpy + Clarabel), an exact
algebraic test and a dense frequency sweep; see :mod:`formulations.passivity`.
"""
from __future__ import annotations

import json
import time

from studies.options import UsageError, emit


def register(sub):
    p = sub.add_parser(
        "passivity", help="positive-real verdict (KYP LMI, exact test, sweep) for a network or admittance",
        description="Decide whether an admittance is positive real, i.e. realisable with passive parts. "
                    "It is, only if the KYP LMI (cvxpy + Clarabel), an exact algebraic test and a dense "
                    "frequency sweep all say so.")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--network", metavar="NAME", help="preset bridge network Z1..Z9 (needs --values)")
    src.add_argument("--netlist", metavar="TEXT", help='netlist, e.g. "a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2" '
                                                        "(needs --values)")
    src.add_argument("--coeffs", metavar="SPEC", help='Y = num/den from coefficients, highest power first: '
                                                       '"num=a4,a3,a2,a1,a0;den=b4,b3,b2,b1,b0"')
    src.add_argument("--result", metavar="FILE", help='JSON result with "network" (preset or netlist) and '
                                                       '"values" (SI), as written by hmdv optimize --json')
    src.add_argument("--paper", action="store_true", help="the paper's networks and printed admittances at "
                                                          "its Table 2 values")
    p.add_argument("--values", metavar="NAME=V,..", help='element values in SI, e.g. "L1=1e-3,L2=1e-3,C1=0.2,'
                                                         'C2=0.6,R=600"')
    p.add_argument("--time", type=int, default=0, metavar="N",
                   help="also time N repeated verdicts (after one warm-up call) and report the median")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def parse_coeffs(spec: str) -> tuple[list[str], list[str]]:
    """``"num=1,2;den=3,4"`` -> (["1", "2"], ["3", "4"]); one-line ValueError on bad input."""
    from formulations.passivity.polynomials import exact

    parts = {}
    for item in (spec or "").split(";"):
        item = item.strip()
        if not item:
            continue
        key, sep, rest = item.partition("=")
        key = key.strip().lower()
        if not sep or key not in ("num", "den"):
            raise ValueError(f"--coeffs part {item!r} is not num=... or den=...")
        if key in parts:
            raise ValueError(f"--coeffs gives {key} twice")
        coeffs = [c.strip() for c in rest.split(",")]
        if not rest.strip() or any(not c for c in coeffs):
            raise ValueError(f"--coeffs {key} has an empty coefficient list or an empty entry")
        for c in coeffs:
            exact(c)  # raises ValueError naming a non-numeric coefficient
        parts[key] = coeffs
    missing = [k for k in ("num", "den") if k not in parts]
    if missing:
        raise ValueError(f"--coeffs needs {' and '.join(missing)}, e.g. \"num=1,2;den=1,3\"")
    return parts["num"], parts["den"]


def _read_result(path: str) -> tuple[str, dict]:
    try:
        with open(path) as fh:
            data = json.load(fh)
    except OSError as exc:
        raise ValueError(f"cannot read {path}: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path} is not JSON: {exc.msg} (line {exc.lineno})") from None
    if not isinstance(data, dict) or "network" not in data or "values" not in data:
        raise ValueError(f'{path} must hold a JSON object with "network" and "values"')
    if not isinstance(data["values"], dict) or not data["values"]:
        raise ValueError(f'{path}: "values" must be a non-empty object of SI element values')
    return str(data["network"]), data["values"]


def _verdict_function(args):
    """A no-argument callable computing the verdict, so that --time can repeat it."""
    from formulations.passivity import check_coefficients, check_netlist
    from studies.options import parse_values

    if args.coeffs is not None:
        num, den = parse_coeffs(args.coeffs)
        return lambda: check_coefficients(num, den)
    if args.result is not None:
        network, values = _read_result(args.result)
    else:
        if not args.values:
            raise UsageError("--network and --netlist need --values NAME=V,.. (SI units)")
        network, values = (args.network if args.network is not None else args.netlist), parse_values(args.values)
        if not values:
            raise UsageError("--values is empty")
    from formulations.paper.presets import resolve

    netlist = resolve(network)
    netlist.check_values(values)  # one-line error before any work
    return lambda: check_netlist(netlist, values)


def run(args) -> int:
    if args.values is not None and args.network is None and args.netlist is None:
        raise UsageError("--values goes with --network or --netlist")
    if args.paper:
        from formulations.passivity import paper_report

        report = paper_report()
        emit(args, report, report["markdown"])
        return 0
    if args.time < 0:
        raise UsageError("--time must be >= 0")
    compute = _verdict_function(args)
    t0 = time.perf_counter()
    verdict = compute()
    first = time.perf_counter() - t0
    if args.time:
        times = []
        for _ in range(args.time):
            t0 = time.perf_counter()
            compute()
            times.append(time.perf_counter() - t0)
        times.sort()
        verdict["timing"] = {"first_s": first, "median_s": times[len(times) // 2], "max_s": times[-1],
                             "repeats": args.time}
    emit(args, verdict, text(verdict))
    return 0


def _num(x, fmt=".4g") -> str:
    return "n/a" if x is None else format(x, fmt)


def text(v: dict) -> str:
    """Human-readable verdict."""
    m = v["methods"]
    k, a, s = m["kyp"], m["algebraic"], m["sweep"]
    word = ("yes, strictly" if v["strictly"] else "yes, not strictly") if v["positive_real"] else "NO"
    lines = []
    if "network" in v:
        lines.append(f"network: {v['network']}")
    lines += [f"Y(s) = num/den, highest power first (common factors cancelled, den monic):",
              f"  num: {', '.join(f'{c:.6g}' for c in v['admittance']['num'])}",
              f"  den: {', '.join(f'{c:.6g}' for c in v['admittance']['den'])}",
              f"positive real: {word}",
              f"  {v['reason']}",
              f"  KYP (cvxpy + Clarabel): {'feasible' if k['feasible'] else 'NOT feasible'}, status {k['status']}, "
              f"margin {_num(k['margin'], '.3g')} (relative), p_min {_num(k.get('p_min'), '.2g')}; {k['reason']}",
              f"  algebraic (exact):      {'ok' if a['ok'] else 'FAILS'}, min Re Y = {_num(a['min_even_poly'])} S "
              f"at w = {'inf' if a['at_omega'] is None else _num(a['at_omega'])} rad/s; {a['reason']}",
              f"  sweep ({s['points']} points):  {'ok' if s['ok'] else 'FAILS'}, min Re Y = {s['min_re']:.4g} S "
              f"at w = {s['at_omega']:.4g} rad/s; {s['reason']}"]
    if "timing" in v:
        t = v["timing"]
        lines.append(f"timing: first call {t['first_s'] * 1e3:.1f} ms, median of {t['repeats']} "
                     f"{t['median_s'] * 1e3:.1f} ms (max {t['max_s'] * 1e3:.1f} ms)")
    return "\n".join(lines)
