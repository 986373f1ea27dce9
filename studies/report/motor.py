"""The report's motor section: the table and the reading of :mod:`studies.motor`, from the run's JSON."""
from __future__ import annotations

from studies.motor.output import markdown


def motor_section(section: dict | None) -> str:
    """``## A real motor`` from the study's ``motor`` checkpoint (the JSON of :func:`studies.motor.run_motor`).

    Every number and verdict comes from :func:`studies.motor.output.markdown`, i.e. from the run's rows.
    """
    if not section or "rows" not in section:
        return ""
    body = markdown(section).splitlines()
    # the study report's sections are level 2: the study's own title becomes one, its sub-headings level 3
    out = ["## A real motor: motor constant and coil (not in the paper)" if i == 0 else
           ("#" + line if line.startswith("## ") else line) for i, line in enumerate(body)]
    files = section.get("files") or {}
    if files.get("png"):
        out += ["", f"![J against the motor constant, one panel per coil resistance]({files['png']})"]
    return "\n".join(out)


__all__ = ["motor_section"]
