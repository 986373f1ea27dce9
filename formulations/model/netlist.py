"""Two-terminal R, L, C networks written as one line of text.

A netlist is a space-separated list of ``node-node:NAME`` edges, e.g.
``"a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2"``. The first letter of NAME gives the element
kind (R, L or C); names must be unique. The terminals are always ``a`` and ``b``;
any other node name is internal. Values are in SI units (ohm, henry, farad).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from formulations.errors import InputError

KINDS = ("R", "L", "C")
_EDGE = re.compile(r"^([A-Za-z_]\w*)-([A-Za-z_]\w*):([RLC]\w*)$")


class NetlistError(InputError):
    """A netlist or an element value that cannot describe a passive network.

    Examples
    --------
    >>> Netlist.parse("a-b:R").check_values({})
    Traceback (most recent call last):
    ...
    formulations.model.netlist.NetlistError: missing value for element R
    """


@dataclass(frozen=True)
class Element:
    name: str
    node_p: str
    node_n: str

    @property
    def kind(self) -> str:
        return self.name[0]


@dataclass(frozen=True)
class Netlist:
    """A parsed two-terminal network between terminals ``a`` and ``b``.

    Parameters
    ----------
    elements : tuple of Element
        The edges; build it with :meth:`parse` from a text such as ``"a-c:C1 c-b:R"`` (edges
        ``node-node:NAME``, NAME starting with L, C or R).

    Examples
    --------
    >>> net = Netlist.parse("a-b:R")
    >>> float(net.admittance({"R": 4.0}, 1j)[0].real)
    0.25
    """

    elements: tuple[Element, ...]

    @classmethod
    def parse(cls, text: str) -> "Netlist":
        if not isinstance(text, str) or not text.strip():
            raise NetlistError("empty netlist")
        elements, seen = [], set()
        for token in text.split():
            match = _EDGE.match(token)
            if not match:
                raise NetlistError(f"malformed netlist edge {token!r}; expected node-node:NAME with NAME "
                                   "starting with R, L or C")
            p, n, name = match.groups()
            if p == n:
                raise NetlistError(f"edge {token!r} connects node {p!r} to itself")
            if name in seen:
                raise NetlistError(f"element name {name!r} used twice")
            seen.add(name)
            elements.append(Element(name, p, n))
        net = cls(tuple(elements))
        net._check_terminals()
        return net

    def _check_terminals(self):
        nodes = self.nodes
        for terminal in ("a", "b"):
            if terminal not in nodes:
                raise NetlistError(f"terminal {terminal!r} does not appear in the netlist")
        if not self._connected("a", "b"):
            raise NetlistError("terminals 'a' and 'b' are not connected")

    def _connected(self, start: str, goal: str) -> bool:
        adjacency: dict[str, set[str]] = {}
        for e in self.elements:
            adjacency.setdefault(e.node_p, set()).add(e.node_n)
            adjacency.setdefault(e.node_n, set()).add(e.node_p)
        stack, seen = [start], {start}
        while stack:
            node = stack.pop()
            for nxt in adjacency.get(node, ()):
                if nxt not in seen:
                    seen.add(nxt)
                    stack.append(nxt)
        return goal in seen

    @cached_property
    def nodes(self) -> tuple[str, ...]:
        ordered: dict[str, None] = {}
        for e in self.elements:
            ordered.setdefault(e.node_p)
            ordered.setdefault(e.node_n)
        return tuple(ordered)

    @property
    def internal_nodes(self) -> tuple[str, ...]:
        return tuple(n for n in self.nodes if n not in ("a", "b"))

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(e.name for e in self.elements)

    def text(self) -> str:
        return " ".join(f"{e.node_p}-{e.node_n}:{e.name}" for e in self.elements)

    def check_values(self, values: dict[str, float]) -> dict[str, float]:
        """Return the values as floats, or raise :class:`NetlistError` naming the bad one."""
        out = {}
        for name in self.names:
            if name not in values:
                raise NetlistError(f"missing value for element {name}")
            try:
                v = float(values[name])
            except (TypeError, ValueError):
                raise NetlistError(f"value of {name} is not a number: {values[name]!r}") from None
            if not math.isfinite(v) or v <= 0:
                raise NetlistError(f"value of {name} must be positive and finite, got {values[name]!r}")
            out[name] = v
        extra = set(values) - set(self.names)
        if extra:
            raise NetlistError(f"unknown element(s) {', '.join(sorted(extra))}; the network has {', '.join(self.names)}")
        return out

    def admittance(self, values: dict[str, float], s) -> np.ndarray:
        """Driving-point admittance Y(s) = I/V between ``a`` and ``b`` by nodal analysis.

        ``s`` may be a scalar or an array of complex frequencies.
        """
        values = self.check_values(values)
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        n = 1 + len(self.internal_nodes)
        # frequency axis last, so that stamp() can index [i, j] as for any matrix
        ymat = self.stamp(np.zeros((n, n, s.size), dtype=complex),
                          lambda e: _element_admittance(e.kind, values[e.name], s))
        ymat = np.moveaxis(ymat, -1, 0)
        if n == 1:
            return ymat[:, 0, 0]
        yaa, yai, yii = ymat[:, 0, 0], ymat[:, 0:1, 1:], ymat[:, 1:, 1:]
        return yaa - (yai @ np.linalg.solve(yii, np.swapaxes(yai, 1, 2)))[:, 0, 0]

    def stamp(self, matrix, admittance_of):
        """Add every element's admittance to the nodal matrix over nodes ``["a", *internal_nodes]``.

        ``b`` is the reference node. ``matrix`` is anything indexable as ``matrix[i, j]`` (numpy,
        sympy, mpmath); ``admittance_of(element)`` gives the element's admittance in its type.
        """
        index = {node: i for i, node in enumerate(["a", *self.internal_nodes])}
        for e in self.elements:
            y = admittance_of(e)
            for p, q in ((e.node_p, e.node_n), (e.node_n, e.node_p)):
                if p in index:
                    matrix[index[p], index[p]] += y
                    if q in index:
                        matrix[index[p], index[q]] -= y
        return matrix

    def symbolic_admittance(self):
        """Y(s) as a sympy expression ``(numerator, denominator, s, symbols)``.

        Numerator and denominator are polynomials in ``s`` whose coefficients are
        polynomials in the element symbols, with common factors cancelled.
        """
        import sympy as sp

        s = sp.Symbol("s")
        symbols = {name: sp.Symbol(name, positive=True) for name in self.names}
        unknown = ["a", *self.internal_nodes]
        law = {"R": lambda x: 1 / x, "L": lambda x: 1 / (s * x), "C": lambda x: s * x}
        ymat = self.stamp(sp.zeros(len(unknown), len(unknown)), lambda e: law[e.kind](symbols[e.name]))
        if len(unknown) == 1:
            expr = ymat[0, 0]
        else:
            yii = ymat[1:, 1:]
            expr = ymat[0, 0] - (ymat[0:1, 1:] * yii.adjugate() * ymat[1:, 0:1])[0, 0] / yii.det()
        num, den = sp.fraction(sp.cancel(sp.together(expr)))
        return sp.expand(num), sp.expand(den), s, symbols


def _element_admittance(kind: str, value: float, s: np.ndarray) -> np.ndarray:
    if kind == "R":
        return np.full_like(s, 1.0 / value)
    if kind == "L":
        return 1.0 / (s * value)
    return s * value
