"""Argument helpers shared by the ``hmdv`` sub-commands."""
from __future__ import annotations

import math

from formulations.model.road import DEFAULT_NOISE_INTENSITY, Road


class UsageError(Exception):
    """Bad input from the user: reported in one line, exit status 2."""


def parse_values(text: str | None) -> dict[str, float]:
    """``"L1=1e-3,C1=0.2"`` -> {"L1": 0.001, "C1": 0.2}; raises ValueError with one line."""
    if text is None:
        return {}
    out = {}
    for item in text.split(","):
        item = item.strip()
        if not item:
            continue
        if "=" not in item:
            raise ValueError(f"value {item!r} is not NAME=NUMBER")
        name, _, number = item.partition("=")
        name = name.strip()
        try:
            value = float(number)
        except ValueError:
            raise ValueError(f"value of {name} is not a number: {number.strip()!r}") from None
        if not math.isfinite(value) or value <= 0:
            raise ValueError(f"value of {name} must be positive and finite, got {number.strip()}")
        out[name] = value
    return out


def positive_float(text: str) -> float:
    import argparse

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be positive and finite, got {text}")
    return value


def add_suspension_args(parser, passive: bool = True):
    """--network / --netlist / --passive, mutually exclusive and required."""
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--network", metavar="NAME", help="preset bridge network Z1..Z9")
    group.add_argument("--netlist", metavar="TEXT", help='netlist, e.g. "a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2"')
    if passive:
        group.add_argument("--passive", action="store_true", help="conventional spring-damper suspension Z0")


def add_road_args(parser, speed: bool = True):
    if speed:
        parser.add_argument("--speed", type=positive_float, default=20.0, metavar="M_S",
                            help="vehicle speed in m/s (default 20)")
    parser.add_argument("--noise-intensity", type=positive_float, default=None, metavar="Q",
                        help=f"white-noise intensity q, E[w w'] = q delta (default {DEFAULT_NOISE_INTENSITY})")
    parser.add_argument("--baseline-damping", type=positive_float, default=None, metavar="C",
                        help="damping c_pas of the conventional suspension Z0 in N s/m (default: calibrated)")


def road_from(args) -> Road:
    q = args.noise_intensity if args.noise_intensity is not None else DEFAULT_NOISE_INTENSITY
    return Road(speed_m_s=getattr(args, "speed", 20.0), noise_intensity=q)
