"""What one bound search is: a McMillan degree, a branch (pole at infinity or not), passive or active."""
from __future__ import annotations

from dataclasses import dataclass

from formulations.errors import InputError

#: "proper": n finite states, no pole at infinity; "improper": n-1 finite states plus b*s (b >= 0)
BRANCHES = ("proper", "improper")
#: Frequency scale w0 (rad/s) of the scaled admittance Yhat(p) = Y(w0 p) / Y0: the quarter car's
#: modes (body ~6 rad/s, wheel ~70 rad/s) sit at scaled frequencies 0.6 .. 7.
FREQUENCY_SCALE_RAD_S = 10.0


@dataclass(frozen=True)
class BoundSpec:
    """One search space: admittances of McMillan degree at most ``degree``.

    Parameters
    ----------
    degree : int
        McMillan degree bound n >= 0.
    branch : {"proper", "improper"}
        ``"proper"``: n finite states, no pole at infinity; ``"improper"``: n - 1 finite states
        plus ``b*s`` with b >= 0 (a capacitor across the terminals); needs n >= 1.
    active : bool
        Drop positive-realness: any stable admittance (the price of passivity).

    Raises
    ------
    formulations.InputError
        A negative or non-integer degree, an unknown branch, or the improper branch at degree 0.

    Examples
    --------
    >>> BoundSpec(3, "improper").n_states
    2
    >>> BoundSpec(2, active=True).to_dict()
    {'degree': 2, 'branch': 'proper', 'active': True, 'n_states': 2}
    """

    degree: int
    branch: str = "proper"
    active: bool = False

    def __post_init__(self):
        if isinstance(self.degree, bool) or not isinstance(self.degree, int) or self.degree < 0:
            raise InputError(f"the degree must be an integer >= 0, got {self.degree!r}")
        if self.branch not in BRANCHES:
            raise InputError(f"unknown branch {self.branch!r}; known: {', '.join(BRANCHES)}")
        if self.branch == "improper" and self.degree < 1:
            raise InputError("the improper branch (a pole at infinity, b*s) needs degree >= 1")
        object.__setattr__(self, "active", bool(self.active))

    @property
    def improper(self) -> bool:
        return self.branch == "improper"

    @property
    def n_states(self) -> int:
        """Finite states of the realisation: the degree, less one for the pole at infinity."""
        return self.degree - 1 if self.improper else self.degree

    def to_dict(self) -> dict:
        return {"degree": self.degree, "branch": self.branch, "active": self.active, "n_states": self.n_states}

    @classmethod
    def from_dict(cls, d: dict) -> "BoundSpec":
        return cls(int(d["degree"]), d.get("branch", "proper"), bool(d.get("active", False)))


def branches(degree: int) -> tuple[str, ...]:
    """The branches of a degree: ``"proper"`` only at degree 0 (no pole at infinity without a degree), both above.

    Examples
    --------
    >>> branches(0), branches(2)
    (('proper',), ('proper', 'improper'))
    """
    return ("proper",) if degree == 0 else BRANCHES


__all__ = ["BRANCHES", "FREQUENCY_SCALE_RAD_S", "BoundSpec", "branches"]
