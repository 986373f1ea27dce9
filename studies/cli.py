"""The ``hmdv`` command-line tool.

Each sub-command lives in its own module under :mod:`studies.commands` and exposes
``register(subparsers)``. Errors a user can cause end in one line on stderr and exit
status 2; nothing is printed as a traceback.
"""
from __future__ import annotations

import argparse
import importlib
import json
import sys

#: sub-command modules, in the order ``hmdv --help`` lists them
COMMANDS = (
    "evaluate", "networks", "bench_eval", "calibrate", "optimize", "table2", "bench",
    "passivity", "pareto", "study",
)


from studies.options import UsageError  # defined there so `python -m studies.cli` sees one class

def _user_errors():
    from formulations.model.circuit import CircuitError
    from formulations.model.netlist import NetlistError

    return (UsageError, NetlistError, CircuitError, ValueError, FileNotFoundError, KeyError)


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (``--help`` still shows the usage)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="hmdv", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"studies.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"studies.commands.{name}":
                continue
            raise
        module.register(sub)
    return parser




def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except _user_errors() as exc:
        message = exc.args[0] if exc.args else type(exc).__name__
        print(f"hmdv {args.command}: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"hmdv {args.command}: interrupted; finished work is kept", file=sys.stderr)
        return 130


def emit(args, payload, text: str):
    """Print ``payload`` as JSON with ``--json``, else the human-readable ``text``."""
    if getattr(args, "json", False):
        print(json.dumps(payload, indent=2, default=_jsonable))
    else:
        print(text)


def _jsonable(x):
    import numpy as np

    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


if __name__ == "__main__":
    sys.exit(main())
