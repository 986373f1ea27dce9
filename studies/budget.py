"""A study section's two budgets: what ``make study`` runs (quick) and what ``hmdv study --full`` runs.

Every section of :mod:`studies.study` has one :class:`Budget`. The section reads its settings
(:meth:`Budget.settings`); its checkpoint keeps :meth:`Budget.record`, and the report prints that
record under the section's heading (:func:`studies.report.common.budget_line`): which budget
produced the section, what the full one runs and the command that gives it.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

#: the command of the full budget of every section
FULL_COMMAND = "hmdv study --full"
BUDGET_NAMES = ("quick", "full")


@dataclass(frozen=True)
class Budget:
    """The settings of one section at the quick and the full budget, and how to say them.

    Parameters
    ----------
    quick, full : dict
        The keyword settings the section reads at each budget (JSON-able).
    describe : callable, optional
        ``settings -> str``, a short phrase ("2 Sobol starts per network"); ``None`` for a section
        that computes the same thing at both budgets.
    alone : str
        The stand-alone command that runs the same study at its own full size, if there is one.

    Examples
    --------
    >>> b = Budget({"starts": 2}, {"starts": 16}, lambda s: f"{s['starts']} starts")
    >>> b.settings("full"), b.record("quick")["text"]
    ({'starts': 16}, '2 starts')
    >>> Budget().record("quick")["same_in_both"]
    True
    """

    quick: dict = field(default_factory=dict)
    full: dict = field(default_factory=dict)
    describe: Callable[[dict], str] | None = None
    alone: str = ""

    def settings(self, budget: str) -> dict:
        """A copy of the settings of ``budget`` (``"quick"`` or ``"full"``)."""
        if budget not in BUDGET_NAMES:
            raise ValueError(f"budget must be one of {BUDGET_NAMES}, got {budget!r}")
        return dict(self.full if budget == "full" else self.quick)

    def text(self, budget: str) -> str:
        """The phrase of ``budget``'s settings ("" for a section with no settings)."""
        return self.describe(self.settings(budget)) if self.describe is not None else ""

    def record(self, budget: str) -> dict:
        """What a checkpoint keeps and the report says: the budget, its settings, the full one and its command."""
        return {"name": budget, "settings": self.settings(budget), "text": self.text(budget),
                "same_in_both": self.quick == self.full, "full_text": self.text("full"),
                "full_command": FULL_COMMAND, "alone": self.alone}


__all__ = ["BUDGET_NAMES", "Budget", "FULL_COMMAND"]
