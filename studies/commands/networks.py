"""``hmdv networks``: the preset bridge networks Z1-Z9 and where the paper's print differs."""
from __future__ import annotations

from formulations.paper.presets import PRESETS, degrees, derived_coefficients, expression_text, printed_disagreements
from studies.options import emit


def register(sub):
    p = sub.add_parser("networks", help="list the preset bridge networks Z1..Z9 with their admittances",
                       description="Netlists of Z1..Z9, their derived admittance coefficients A..J "
                                   "(1/Z = (A s^4+..+E)/(F s^4+..+J)) and the coefficients the paper "
                                   "prints differently.")
    p.add_argument("--json", action="store_true", help="print a JSON list, one object per network")
    p.set_defaults(func=run)


def describe(name: str) -> dict:
    """One network as the JSON object of ``hmdv networks --json``."""
    coefficients = derived_coefficients(name)
    return {
        "name": name,
        "netlist": PRESETS[name],
        "coefficients": {k: expression_text(v) for k, v in coefficients.items()},
        "printed_disagreements": printed_disagreements(name),
    }


def _text(payload: list[dict]) -> str:
    lines = [f"{'name':<5} {'netlist':<36} {'deg num/den':<12} printed coefficients that differ"]
    for item in payload:
        num, den = degrees(derived_coefficients(item["name"]))
        wrong = item["printed_disagreements"]
        lines.append(f"{item['name']:<5} {item['netlist']:<36} {f'{num}/{den}':<12} {len(wrong)}")
        for d in wrong:
            lines.append(f"      {d['coefficient']}: printed {d['printed']}, derived {d['derived']}")
    return "\n".join(lines)


def run(args) -> int:
    payload = [describe(name) for name in PRESETS]
    emit(args, payload, "" if getattr(args, "json", False) else _text(payload))
    return 0
