"""Constants and small helpers shared by the report's sections."""
from __future__ import annotations

#: a model value within this relative distance of the paper's "reproduces" it
REPRODUCES_RTOL = 0.05
OUTPUTS = ("BA", "SWS", "DTL")


def pct(model, printed) -> float:
    return 100 * (model / printed - 1)


def paper_ba_ratios(pv) -> dict:
    """Model BA at the paper's Table 2 values over the paper's Table 3 BA, per network (stable ones)."""
    return {n: r["BA"] / pv["table3"][n]["BA"] for n, r in pv["rms"].items() if r is not None}


def figures(files) -> list[str]:
    png = (files or {}).get("png")
    paths = png if isinstance(png, list) else [png] if png else []
    return [f"![{p.rsplit('/', 1)[-1]}]({p})" for p in paths]


def budget_line(section) -> str:
    """The sentence under a section's heading: which budget produced it and the command of the full one.

    From the ``budget`` record a study section's checkpoint keeps (:meth:`studies.budget.Budget.record`).

    >>> budget_line({"budget": {"name": "quick", "text": "2 starts", "same_in_both": False,
    ...              "full_text": "16 starts", "full_command": "hmdv study --full", "alone": ""}})
    '*Budget: quick (the default): 2 starts. Full budget (`hmdv study --full`): 16 starts.*'
    """
    b = (section or {}).get("budget") if isinstance(section, dict) else None
    if not b:
        return ""
    alone = f"; alone: `{b['alone']}`" if b.get("alone") else ""
    if b.get("same_in_both"):
        return f"*Budget: the same computation in the quick and the full budget (`{b['full_command']}`){alone}.*"
    text = f": {b['text']}" if b.get("text") else ""
    if b["name"] == "full":
        return f"*Budget: full (`{b['full_command']}`){text}{alone}.*"
    full = f": {b['full_text']}" if b.get("full_text") else ""
    return f"*Budget: quick (the default){text}. Full budget (`{b['full_command']}`{alone}){full}.*"


def with_budget(text: str, section) -> str:
    """``text`` (a rendered section, its heading first) with :func:`budget_line` under the heading."""
    line = budget_line(section)
    if not text or not line:
        return text
    head, _, rest = text.partition("\n")
    return f"{head}\n\n{line}\n{rest}" if rest else f"{head}\n\n{line}"
