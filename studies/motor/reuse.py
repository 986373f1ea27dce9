"""What the motor study takes from the main study's earlier sections instead of solving it again.

At the grid point that is the study's own operating point (the paper's motor, by default), Z0* and
the best of the nine come from the Table 2 section, and the atlas and bound checkpoints of the atlas
and bound sections are offered to :func:`studies.motor.run.run_motor` (``reuse``), which reads the
networks and starts solved there with its own settings. Nothing is assumed: a record is reused only
at its own operating point and with its own key (network, starts, seed, iteration limit).
"""
from __future__ import annotations

import math
from pathlib import Path

from formulations.operating_point import OperatingPoint

from .records import Candidate, GridPoint

#: the study's folders of the sections the motor study can read, by candidate kind
ATLAS_DIRS = {"atlas-paper": "atlas", "atlas-wide": "atlas_wide"}


def _rank(row: dict):
    if row.get("feasible") and row.get("J") is not None:
        return (0, row["J"], row["network"])
    v = row.get("violation")
    return (1, math.inf if v is None else v, row["network"])


def table2_candidates(table2: dict, point: OperatingPoint) -> dict:
    """``{"Z0*": Candidate, "nine": Candidate}`` from the Table 2 section's JSON at ``point`` (its own)."""
    box, k = point.box, point.motor_constant
    z = table2["z0_star"]
    values = {"c": z["damping_Ns_per_m"]}
    out = {"Z0*": Candidate("Z0*", "Z0*", None, "damper range", bool(z["feasible"]),
                            z["J"] if z["feasible"] else None, None, values, box.at_bounds(values), k,
                            "mechanical damper: not connected to the motor, the same at every grid point "
                            "(the Table 2 section's)")}
    rows = [r for r in table2["rows"] if r["network"] != "Z0*" and r.get("values")]
    if rows:
        r = min(rows, key=_rank)
        feasible = bool(r["feasible"] and r["J"] is not None)
        out["nine"] = Candidate("nine", r["network"], r.get("netlist"), box.name, feasible, r["J"] if feasible else None,
                                r.get("violation"), dict(r["values"]), box.at_bounds(r["values"]), k,
                                f"the Table 2 section's best run ({r.get('solver')})" +
                                ("" if feasible else "; no feasible design found: least-violating one shown"))
    return out


def study_reuse(results: dict, out, point: OperatingPoint) -> tuple[dict, dict]:
    """``(known, reuse)`` for :func:`~studies.motor.run.run_motor` from the study's ``results`` and folder ``out``.

    ``known`` holds the Table 2 candidates at the grid point of ``point``'s motor when ``point``
    is on the paper's box (Table 2's box); ``reuse`` the atlas and bound folders that exist.
    """
    out = Path(out)
    g = GridPoint(point.motor_constant, *point.coil)
    known = {}
    t2 = results.get("table2")
    if t2 and t2.get("rows") and g.point(point, "paper").key() == point.key():
        known[g.slug] = table2_candidates(t2, point)
    reuse = {kind: [out / d] for kind, d in ATLAS_DIRS.items() if (out / d / "atlas.jsonl").exists()}
    bounds = sorted((out / "bound").glob("*ms")) if (out / "bound").is_dir() else []
    if bounds:
        reuse["bound"] = bounds
    return known, reuse


__all__ = ["ATLAS_DIRS", "study_reuse", "table2_candidates"]
