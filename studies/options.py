"""The one CLI grammar of the ``hmdv`` sub-commands: option groups, parsers, output.

Every command that takes a network uses :func:`add_network_args` and :func:`network_from`;
every command that evaluates at an operating point uses :func:`add_operating_point_args`
and :func:`operating_point_from` (the only place CLI options become an
:class:`~formulations.operating_point.OperatingPoint`). Comma lists go through
:func:`parse_list`, element values through :func:`parse_values`, JSON out through
:func:`emit` / :func:`write_json`. Only :class:`UsageError` and the project's own
:class:`~formulations.errors.InputError` become one-line messages (exit 2).
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from formulations.defaults import (DEFAULT_BASELINE_DAMPING_NS_PER_M, DEFAULT_NOISE_INTENSITY,
                                   DEFAULT_SPEED_M_S)
from formulations.errors import InputError
from formulations.operating_point import ElementBox, OperatingPoint
from formulations.paper.data import TABLE2_SI

from .cluster import LOCAL_WORKERS


class UsageError(InputError):
    """Bad input on the command line: reported in one line, exit status 2."""


# -- parsers -------------------------------------------------------------------------------------
def positive_float(text: str) -> float:
    """argparse type: a positive finite number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be positive and finite, got {text}")
    return value


def coil_pair(text: str) -> tuple[float, float]:
    """argparse type of ``--coil``: ``"R_m,L_m"`` (ohm, H), both finite and >= 0.

    >>> coil_pair("1,0.01")
    (1.0, 0.01)
    """
    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) != 2 or not all(parts):
        raise argparse.ArgumentTypeError(f"expected R_m,L_m (ohm, H), got {text!r}")
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not two numbers: {text!r}") from None
    if not all(math.isfinite(v) and v >= 0 for v in values):
        raise argparse.ArgumentTypeError(f"R_m and L_m must be finite and >= 0, got {text}")
    return values


def int_at_least(low: int):
    """argparse type: an integer >= ``low``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"must be >= {low}, got {value}")
        return value
    parse.__name__ = f"integer >= {low}"
    return parse


def parse_list(text: str | None, known=None, what: str = "item") -> list[str]:
    """``"a, b"`` -> ["a", "b"]; an empty list or a name not in ``known`` is a :class:`UsageError`."""
    names = [n.strip() for n in (text or "").split(",") if n.strip()]
    if not names:
        raise UsageError(f"no {what} given")
    if known is not None:
        bad = [n for n in names if n not in known]
        if bad:
            raise UsageError(f"unknown {what} {', '.join(bad)}; known: {', '.join(known)}")
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise UsageError(f"{what} {', '.join(dup)} given twice")
    return names


def parse_values(text: str | None) -> dict[str, float]:
    """``"L1=1e-3,C1=0.2"`` -> {"L1": 0.001, "C1": 0.2}; a repeated name is a :class:`UsageError`."""
    out: dict[str, float] = {}
    for item in (text or "").split(","):
        item = item.strip()
        if not item:
            continue
        name, sep, number = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise UsageError(f"value {item!r} is not NAME=NUMBER")
        if name in out:
            raise UsageError(f"element {name} is given twice")
        try:
            value = float(number)
        except ValueError:
            raise UsageError(f"value of {name} is not a number: {number.strip()!r}") from None
        if not math.isfinite(value) or value <= 0:
            raise UsageError(f"value of {name} must be positive and finite, got {number.strip()}")
        out[name] = value
    return out


# -- option groups -------------------------------------------------------------------------------
def add_network_args(parser, passive: bool = True, required: bool = True, values: bool = False,
                     network_help: str = "preset bridge network Z1..Z9", netlist_help: str | None = None):
    """``--network NAME | --netlist TEXT [| --passive]`` and, with ``values``, ``--values`` / ``--paper-values``."""
    group = parser.add_mutually_exclusive_group(required=required)
    group.add_argument("--network", metavar="NAME", help=network_help)
    group.add_argument("--netlist", metavar="TEXT",
                       help=netlist_help or 'netlist, e.g. "a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2"')
    if passive:
        group.add_argument("--passive", action="store_true", help="conventional spring-damper suspension Z0")
    if values:
        vals = parser.add_mutually_exclusive_group()
        vals.add_argument("--values", metavar="NAME=V,..",
                          help="every element value exactly once, SI (H, F, ohm), e.g. L1=1e-3,C1=0.2,R=1e-3")
        vals.add_argument("--paper-values", action="store_true",
                          help="the paper's Table 2 values of a preset (--network only)")
    return group


def network_from(args):
    """The network the options name: a preset name, a netlist text, or ``None`` for ``--passive``."""
    if getattr(args, "passive", False):
        return None
    return args.network if getattr(args, "network", None) else getattr(args, "netlist", None)


def values_from(args, netlist) -> dict[str, float]:
    """Element values from ``--values`` or ``--paper-values``: every element exactly once."""
    if getattr(args, "paper_values", False):
        if not getattr(args, "network", None) or args.network not in TABLE2_SI:
            raise UsageError("--paper-values needs --network Z1..Z9")
        return dict(TABLE2_SI[args.network])
    if not getattr(args, "values", None):
        raise UsageError(f"give --values with every element ({', '.join(netlist.names)}) or --paper-values")
    return netlist.check_values(parse_values(args.values))


def add_scheduler_arg(parser):
    """``--scheduler ADDR``: where a study's Dask tasks run (:class:`studies.cluster.TaskRunner`)."""
    parser.add_argument("--scheduler", default=None, metavar="ADDR",
                        help="Dask scheduler tcp://HOST:PORT, or 'sync' for no Dask "
                             f"(default: a local cluster of {LOCAL_WORKERS} worker processes)")


def add_operating_point_args(parser, speed: bool = True, box: bool = False):
    """``--speed``, ``--noise-intensity``, ``--baseline-damping``, ``--motor-constant``, ``--coil`` [and ``--box``]."""
    g = parser.add_argument_group("operating point")
    if speed:
        g.add_argument("--speed", type=positive_float, default=None, metavar="M_S",
                       help=f"vehicle speed in m/s (default {DEFAULT_SPEED_M_S:g})")
    g.add_argument("--noise-intensity", type=positive_float, default=None, metavar="Q",
                   help=f"road white-noise intensity q, E[w w'] = q delta (default {DEFAULT_NOISE_INTENSITY:g}, "
                        "calibrated)")
    g.add_argument("--baseline-damping", type=positive_float, default=None, metavar="C",
                   help=f"damper c_pas of the conventional suspension Z0, N s/m "
                        f"(default {DEFAULT_BASELINE_DAMPING_NS_PER_M:g}, calibrated)")
    g.add_argument("--motor-constant", type=positive_float, default=None, metavar="KK",
                   help="motor constant k_t k_e, N/A * V s/m (default 0.9801, Table 1)")
    g.add_argument("--coil", type=coil_pair, default=None, metavar="R_M,L_M",
                   help="motor coil resistance (ohm) and inductance (H) in series with the network, "
                        "e.g. 1,0.01 (default 0,0: the paper's ideal motor; the damper Z0 has none)")
    if box:
        g.add_argument("--box", default="paper", metavar="NAME",
                       help="element box: paper ([1e-9, 0.8] H and F, [1e-9, 1000] ohm) or wide "
                            "([1e-12, 1e3] H and F, [1e-12, 1e6] ohm); default paper")
    return g


def operating_point_from(args) -> OperatingPoint:
    """The operating point of the parsed options (unset ones take :mod:`formulations.defaults`)."""
    box = getattr(args, "box", None)
    return OperatingPoint.at(speed_m_s=getattr(args, "speed", None), noise_intensity=args.noise_intensity,
                             baseline_damping_Ns_per_m=args.baseline_damping,
                             motor_constant=getattr(args, "motor_constant", None),
                             coil=getattr(args, "coil", None),
                             box=ElementBox.named(box) if isinstance(box, str) else box)


# -- output --------------------------------------------------------------------------------------
def jsonable(x):
    """JSON-able copy: numpy scalars and arrays become Python, inf and NaN become null, typed results
    their ``to_dict()``."""
    if hasattr(x, "to_dict") and not isinstance(x, type):
        return jsonable(x.to_dict())
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, np.generic):
        return jsonable(x.item())
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, Path):
        return str(x)
    return x


def dumps(payload, indent: int | None = 2) -> str:
    """The one JSON encoder of the project: inf and NaN are ``null`` everywhere, output is strict JSON."""
    return json.dumps(jsonable(payload), indent=indent, allow_nan=False)


def read_json(path):
    """The JSON in ``path``; a missing file or bad JSON is a one-line :class:`UsageError`."""
    try:
        with open(path) as fh:
            return json.load(fh)
    except OSError as exc:
        raise UsageError(f"cannot read {path}: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise UsageError(f"{path} is not JSON: {exc.msg} (line {exc.lineno})") from None


def write_json(path, payload) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dumps(payload) + "\n")
    return path


def emit(args, payload, text: str):
    """Print ``payload`` as JSON with ``--json``, else the human-readable ``text``."""
    print(dumps(payload) if getattr(args, "json", False) else text)
