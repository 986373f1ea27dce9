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
    """Base class of the project's own exceptions.

    Examples
    --------
    >>> issubclass(InputError, HmdvError) and issubclass(NotStable, HmdvError)
    True
    """


class InputError(HmdvError, ValueError):
    """A value, name or text given by the caller that cannot describe what was asked for.

    Also a ``ValueError``, so that code catching that keeps working.

    Examples
    --------
    >>> from formulations.operating_point import OperatingPoint
    >>> OperatingPoint.at(box="huge")
    Traceback (most recent call last):
    ...
    formulations.errors.InputError: unknown box 'huge'; known: paper, wide (or explicit bounds)
    """


class NotStable(HmdvError, ArithmeticError):
    """The closed loop is unstable or marginally stable: it has no finite RMS.

    Examples
    --------
    An inductor alone across the motor adds a spring and no damping path for its current:

    >>> from formulations.evaluation import evaluate_at
    >>> try:
    ...     evaluate_at("a-b:L1", {"L1": 1.0})
    ... except NotStable:
    ...     print("not stable")
    not stable
    """


__all__ = ["HmdvError", "InputError", "NotStable"]
