"""The bench's figures: data and performance profiles at each tolerance, and the runtime ECDF."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..files import save_figure
from . import measures as ms


def _plt():
    import matplotlib  # heavy: only the figures need it

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _panels(plt, n):
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.6), sharey=True)
    return fig, np.atleast_1d(axes)


#: line styles after the ten colours are used once each, so that every solver of a bench has its own line
LINESTYLES = ("-", "--", ":", "-.")


def line_styles(names) -> dict:
    """``{solver: {"color", "linestyle"}}``: the same line for a solver in every panel and figure.

    Examples
    --------
    >>> styles = line_styles([f"s{i}" for i in range(12)])
    >>> styles["s0"], styles["s10"]
    ({'color': 'C0', 'linestyle': '-'}, {'color': 'C0', 'linestyle': '--'})
    """
    return {s: {"color": f"C{i % 10}", "linestyle": LINESTYLES[(i // 10) % len(LINESTYLES)]}
            for i, s in enumerate(dict.fromkeys(names))}


def write_figures(records, refs, out_dir, title: str = "") -> dict:
    """``data_profile.png``, ``performance_profile.png`` and ``ecdf.png`` in ``out_dir``; their paths."""
    plt = _plt()
    style = line_styles(r.solver for r in records)
    out_dir = Path(out_dir)
    out = {}
    kappa, tau = np.logspace(0, 4, 200), np.logspace(0, 3, 200)
    for name, fn, xs, xlabel in (
            ("data_profile", ms.data_profile, kappa, "simplex gradients, evaluations / (n + 1)"),
            ("performance_profile", ms.performance_profile, tau, "performance ratio tau")):
        fig, axes = _panels(plt, len(ms.TOLERANCES))
        for ax, tol in zip(axes, ms.TOLERANCES):
            for s, ys in fn(records, refs, tol, xs).items():
                ax.step(xs, ys, where="post", label=s, **style.get(s, {}))
            ax.set_xscale("log")
            ax.set_xlabel(xlabel)
            ax.set_title(f"tolerance {tol:g}")
        axes[0].set_ylabel("fraction of (problem, seed) solved")
        axes[-1].legend(fontsize=7, loc="lower right")
        fig.suptitle(f"{'Moré-Wild data' if name == 'data_profile' else 'Dolan-Moré performance'} profiles {title}")
        fig.tight_layout()
        out[name] = str(out_dir / f"{name}.png")
        save_figure(fig, out[name], dpi=110)
        plt.close(fig)
    b = np.logspace(0, 4, 200)
    fig, ax = plt.subplots(figsize=(6, 4))
    for s, ys in ms.ecdf(records, refs, b).items():
        ax.step(b, ys, where="post", label=s, **style.get(s, {}))
    ax.set_xscale("log")
    ax.set_xlabel("evaluations / dimension")
    ax.set_ylabel("fraction of (problem, target, seed) reached")
    ax.set_title(f"Runtime ECDF, targets J* (1 + 1e-1 .. 1e-6) {title}")
    ax.legend(fontsize=7)
    fig.tight_layout()
    out["ecdf"] = str(out_dir / "ecdf.png")
    save_figure(fig, out["ecdf"], dpi=110)
    plt.close(fig)
    return out


__all__ = ["LINESTYLES", "line_styles", "write_figures"]
