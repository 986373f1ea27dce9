"""The exceptions :mod:`formulations` raises on purpose.

Everything a caller can cause by bad input derives from :class:`InputError`; the
``hmdv`` tool turns exactly these into one-line messages with exit status 2. Any other
exception is a bug and keeps its traceback.

Examples
--------
>>> from formulations.model.netlist import Netlist
>>> try:
...     Netlist.parse("a-a:R")
... except InputError as exc:
...     print(type(exc).__name__)
NetlistError
"""
from __future__ import annotations


class HmdvError(Exception):
    """Base class of the project's own exceptions."""


class InputError(HmdvError, ValueError):
    """A value, name or text given by the caller that cannot describe what was asked for."""


class NotStable(HmdvError, ArithmeticError):
    """The closed loop is unstable or marginally stable: it has no finite RMS."""


__all__ = ["HmdvError", "InputError", "NotStable"]
