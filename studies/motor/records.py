"""The grid of the motor study and its typed results: one row per (motor constant, coil).

Element values are SI inside; :func:`practical` turns them into the units one buys parts in
(mH, mF, ohm) beside the mechanical element each one is through the motor (an inductor L is a
spring k_t k_e / L in N/m, a capacitor C an inerter k_t k_e C in kg, a resistor R a damper
k_t k_e / R in N s/m).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from formulations.model.mechanical import mechanical_element
from formulations.operating_point import OperatingPoint

#: k_t k_e of the grid, N/A * V s/m (0.9801 is Table 1's 0.99 * 0.99)
MOTOR_CONSTANTS = (0.9801, 10.0, 100.0, 1000.0)
#: coil resistances R_m of the grid, ohm (with L_m = 0)
COIL_RESISTANCES_OHM = (0.0, 0.1, 1.0)
#: the one case with a coil inductance: (k_t k_e, R_m ohm, L_m H). A linear motor with
#: k_t = k_e ~ 32 (k_t k_e = 1000) has a coil of the order of 1 ohm and 10 mH (an electrical
#: time constant L_m / R_m = 10 ms, corner 16 Hz, right at the wheel-hop mode); it is also the only
#: grid constant at which R_m = 1 ohm still leaves the damping k_t k_e / R_m = 1000 N s/m that Z0* needs
INDUCTANCE_CASE = (1000.0, 1.0, 0.01)
#: --quick: a smaller grid (the ends of the constants, the ideal and the 1-ohm coil, the L_m case)
QUICK_CONSTANTS = (0.9801, 1000.0)
QUICK_RESISTANCES_OHM = (0.0, 1.0)
#: the study report's quick grid: the paper's motor (its row comes from the study's atlas, bound and
#: Table 2 sections), a motor a thousand times stronger, and that motor with its real coil
STUDY_POINTS = ((0.9801, 0.0, 0.0), (1000.0, 0.0, 0.0), INDUCTANCE_CASE)
#: the four candidates of every grid point, in the table's order (``bound`` is optional)
CANDIDATES = ("Z0*", "nine", "atlas-paper", "atlas-wide", "bound")
LABELS = {"Z0*": "Z0* (retuned damper)", "nine": "best of the paper's nine",
          "atlas-paper": "best atlas K<=3, paper box", "atlas-wide": "best atlas K<=3, wide box",
          "bound": "PR bound, degree 3"}


@dataclass(frozen=True)
class GridPoint:
    """One motor: k_t k_e and the coil (R_m ohm, L_m H).

    >>> GridPoint(100.0, 0.1, 0.0).slug
    'k100_R0.1_L0'
    """

    motor_constant: float
    coil_resistance_ohm: float = 0.0
    coil_inductance_H: float = 0.0

    @property
    def slug(self) -> str:
        return f"k{self.motor_constant:g}_R{self.coil_resistance_ohm:g}_L{self.coil_inductance_H:g}"

    def point(self, base: OperatingPoint, box: str = "paper") -> OperatingPoint:
        """``base`` with this motor and ``box``."""
        return base.replace(motor_constant=self.motor_constant,
                            coil=(self.coil_resistance_ohm, self.coil_inductance_H), box=box)

    @property
    def max_damping_Ns_per_m(self) -> float:
        """k_t k_e / R_m: the most damping any network can add behind the coil (inf for R_m = 0)."""
        return self.motor_constant / self.coil_resistance_ohm if self.coil_resistance_ohm else float("inf")

    def to_dict(self) -> dict:
        return {"motor_constant": self.motor_constant, "coil_resistance_ohm": self.coil_resistance_ohm,
                "coil_inductance_H": self.coil_inductance_H, "max_damping_Ns_per_m": self.max_damping_Ns_per_m}


def grid(name: str = "full") -> tuple[GridPoint, ...]:
    """The grid points: ``"full"`` every (constant, R_m) with L_m = 0, then :data:`INDUCTANCE_CASE`;
    ``"quick"`` the same over :data:`QUICK_CONSTANTS` and :data:`QUICK_RESISTANCES_OHM`; ``"study"``
    :data:`STUDY_POINTS`.

    >>> len(grid()), len(grid("quick")), len(grid("study"))
    (13, 5, 3)
    """
    if name == "study":
        return tuple(GridPoint(*p) for p in STUDY_POINTS)
    if name not in ("full", "quick"):
        raise ValueError(f"unknown motor grid {name!r}; known: full, quick, study")
    ks, rs = (QUICK_CONSTANTS, QUICK_RESISTANCES_OHM) if name == "quick" else (MOTOR_CONSTANTS, COIL_RESISTANCES_OHM)
    return tuple(GridPoint(k, r, 0.0) for r in rs for k in ks) + (GridPoint(*INDUCTANCE_CASE),)


def practical(name: str, value_si: float, motor_constant: float) -> dict:
    """An element value in parts units and as the mechanical element it is through the motor.

    >>> practical("C1", 0.8, 0.9801)["mechanical"]
    '0.7841 kg'
    >>> practical("c", 1500.0, 0.9801)["electrical"]
    '-'
    """
    kind = name[0]
    if kind == "c":                                   # the mechanical damper Z0*
        return {"electrical": "-", "mechanical": f"{value_si:.4g} N s/m"}
    m = mechanical_element(name, value_si, motor_constant)
    electrical = {"L": f"{value_si * 1e3:.4g} mH", "C": f"{value_si * 1e3:.4g} mF", "R": f"{value_si:.4g} ohm"}[kind]
    return {"electrical": electrical, "mechanical": f"{m['value']:.4g} {m['unit']}"}


@dataclass(frozen=True)
class Candidate:
    """One of the four designs at a grid point.

    ``J`` is None unless feasible (then ``violation`` tells how far the best design misses);
    ``at_bounds`` ({element: "lower" | "upper"}, :meth:`ElementBox.at_bounds`) decides
    :attr:`buildable`: a feasible design none of whose elements ends on the box.
    """

    kind: str
    network: str | None
    netlist: str | None
    box: str
    feasible: bool
    J: float | None
    violation: float | None
    values: dict
    at_bounds: dict
    motor_constant: float
    note: str = ""
    reduces_to: str | None = None

    @property
    def buildable(self) -> bool:
        return self.feasible and not self.at_bounds

    def practical(self) -> dict:
        return {n: practical(n, v, self.motor_constant) for n, v in self.values.items()}

    def to_dict(self) -> dict:
        return {"kind": self.kind, "network": self.network, "netlist": self.netlist, "box": self.box,
                "feasible": self.feasible, "J": self.J, "violation": self.violation, "values": dict(self.values),
                "at_bounds": dict(self.at_bounds), "motor_constant": self.motor_constant, "note": self.note,
                "reduces_to": self.reduces_to, "buildable": self.buildable, "practical": self.practical()}

    @classmethod
    def from_dict(cls, d: dict) -> "Candidate":
        return cls(d["kind"], d["network"], d["netlist"], d["box"], d["feasible"], d["J"], d["violation"],
                   dict(d["values"]), dict(d["at_bounds"]), d["motor_constant"], d.get("note", ""), d.get("reduces_to"))


@dataclass(frozen=True)
class MotorRow:
    """Every candidate at one grid point, and what produced them (a line of ``motor.jsonl``)."""

    grid_point: GridPoint
    point: OperatingPoint
    candidates: tuple[Candidate, ...]
    settings: dict = field(default_factory=dict)
    wall_s: float = 0.0

    def key(self) -> tuple:
        return (self.grid_point.slug, self.point.key(), json_key(self.settings))

    def get(self, kind: str) -> Candidate | None:
        return next((c for c in self.candidates if c.kind == kind), None)

    def to_dict(self) -> dict:
        return {"grid_point": self.grid_point.to_dict(), "operating_point": self.point.to_dict(),
                "candidates": [c.to_dict() for c in self.candidates], "settings": dict(self.settings),
                "wall_s": self.wall_s}

    @classmethod
    def from_dict(cls, d: dict) -> "MotorRow":
        g = d["grid_point"]
        return cls(GridPoint(g["motor_constant"], g["coil_resistance_ohm"], g["coil_inductance_H"]),
                   OperatingPoint.from_dict(d["operating_point"]),
                   tuple(Candidate.from_dict(c) for c in d["candidates"]), dict(d["settings"]), d.get("wall_s", 0.0))


def json_key(d: dict) -> str:
    import json
    return json.dumps(d, sort_keys=True)


__all__ = ["CANDIDATES", "COIL_RESISTANCES_OHM", "Candidate", "GridPoint", "INDUCTANCE_CASE", "LABELS",
           "MOTOR_CONSTANTS", "MotorRow", "STUDY_POINTS", "grid", "practical"]
