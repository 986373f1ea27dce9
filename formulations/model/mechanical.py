"""An electrical element across the motor as the mechanical element it is.

Through the motor (F = k_t k_e Y(s) v_rel) an inductor L is a spring k_t k_e / L, a capacitor C
an inerter k_t k_e C and a resistor R a damper k_t k_e / R, between body and stator (the same
rule :mod:`formulations.model.quartercar` builds the loop with).
"""
from __future__ import annotations

#: kind letter -> (mechanical element, unit)
MECHANICAL = {"L": ("spring", "N/m"), "C": ("inerter", "kg"), "R": ("damper", "N s/m")}


def mechanical_element(name: str, value_si: float, motor_constant: float) -> dict:
    """``{"element", "value", "unit"}`` of the element ``name`` (kind = first letter) at ``motor_constant``.

    Examples
    --------
    >>> mechanical_element("C1", 0.8, 0.9801)
    {'element': 'inerter', 'value': 0.78408, 'unit': 'kg'}
    >>> mechanical_element("R", 0.5, 2.0)["value"]
    4.0
    """
    kind = name[0]
    element, unit = MECHANICAL[kind]
    v = motor_constant * value_si if kind == "C" else motor_constant / value_si
    return {"element": element, "value": v, "unit": unit}


__all__ = ["MECHANICAL", "mechanical_element"]
