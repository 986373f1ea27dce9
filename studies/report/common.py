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
