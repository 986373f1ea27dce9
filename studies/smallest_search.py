"""The search beyond Atlas II for the smallest circuit of a bound optimum: the networks of 7 and 8 elements.

``python -m studies.smallest_search BOUND_JSON --degree N [--reactive K] [--seeds S] [--sizes 7,8] [--count] [--json]
--out DIR``
takes every transformerless network of ``--sizes`` elements with exactly K reactive elements (default K = N; the
rest resistors)
whose elements all carry current: the canonical trees of series, parallel and Wheatstone-bridge nodes
(:mod:`formulations.atlas.enumerate` raised to eight elements; their numbers from
:mod:`formulations.atlas.count`) and the networks no tree holds (:mod:`.smallest_graphs`: the wheel W4, W4 with
one element more, K3,3, the prism and K5 minus an edge). It prunes, each rule sound (no network it drops can
realise the target at any values):

* ``reducible``: two elements of one kind in series or in parallel are one element of that kind, so the network's
  functions are those of a network of one element fewer, with one resistor fewer (a smaller size of the same
  search: ``--sizes K+1,..,8`` closes it) or one reactive element fewer (at K = N degree below N: none; at K > N
  the search of K - 1 at the smaller size);
* the graph rules of :mod:`.smallest_prune` (``one kind``, ``degree``, ``ends``, ``inner``: the target's poles
  and zeros off the real axis, its degree, its order at s = 0 and infinity and its nonzero coefficients against
  the powers of s the network's spanning trees give);

and fits every network left with the synthesis matcher's fit (:class:`Fitter`: that of
:func:`formulations.synthesis.match.match`, the effort of the five-element set and a second round of :data:`RETRY`)
to the scaled optimum. With K > N a match needs a common factor of the network's numerator and denominator to
cancel at the fitted values; the rules stay sound there (:mod:`.smallest_prune`) and the fit, on Y(jw) alone,
sees no difference. One JSON line per fitted network goes to ``DIR/search_n<N>_<size>.jsonl``
(``search_n<N>_k<K>_<size>.jsonl`` for K > N, ``.._s<S>.jsonl`` with ``--seeds S``: the fit's seeds 0 .. S - 1 until
one matches, seed 0 skipped where the one-seed log has it unmatched; a run that is stopped resumes there); progress on
stderr. ``--count`` counts and prunes without fitting.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter
from pathlib import Path

import mpmath
import numpy as np
from tqdm import tqdm

from formulations.atlas.count import irreducible_network_counts, network_counts
from formulations.atlas.enumerate import _all
from formulations.atlas.names import name, netlist_text
from formulations.atlas.tree import irreducible
from formulations.synthesis.check import target
from formulations.model.netlist import Netlist
from formulations.synthesis.match import _extent, _fit, _target_values, fit_frequencies

from .smallest_graphs import beyond_trees, wheel_networks
from .smallest_prune import RULES, target_structure, verdict

#: the matcher's effort per network (starts, iterations) and its second round
EFFORT = (8, 80)
RETRY = (32, 200)
SIZES = (7, 8)


def _splits(degree: int, size: int, mixed: bool = True) -> list[tuple[int, int, int]]:
    """The (R, L, C) counts of ``size`` elements with ``degree`` reactive ones (both kinds if ``mixed``)."""
    low = 1 if mixed else 0
    return [(size - degree, l, degree - l) for l in range(low, degree + 1 - low)] if 0 <= size - degree else []


def search_set(n_reactive: int, sizes=SIZES, mixed: bool = True) -> list[tuple[str, str]]:
    """``[(name, netlist)]``: the irreducible networks of ``sizes`` elements with ``n_reactive`` reactive elements
    (with inductors and capacitors both if ``mixed``), trees first, then those no tree holds."""
    out = []
    for size in sizes:
        for counts in _splits(n_reactive, size, mixed):
            out += [(name(t), netlist_text(t)) for t in _all(counts) if irreducible(t)]
            out += beyond_trees(counts, irreducible_only=True)
    return out


def enumerated(n_reactive: int, size: int) -> dict:
    """``{"networks", "irreducible", "trees", "beyond trees"}``: every network of ``size`` elements with
    ``n_reactive`` reactive ones (any mix of L and C), its irreducible ones, and how many of them are trees."""
    tot, irr = network_counts(size), irreducible_network_counts(size)
    splits = _splits(n_reactive, size, mixed=False)
    beyond = sum(len(beyond_trees(c)) for c in splits)
    beyond_irr = sum(len(beyond_trees(c, irreducible_only=True)) for c in splits)
    trees = sum(tot.get(c, 0) for c in splits)
    trees_irr = sum(irr.get(c, 0) for c in splits)
    return {"networks": trees + beyond, "irreducible": trees_irr + beyond_irr, "trees": trees,
            "beyond trees": beyond}


class Fitter:
    """The synthesis matcher's fit of one network to a scaled target ``f``: its frequencies, starts and accurate
    polish (:func:`formulations.synthesis.match.match`), :data:`EFFORT` then :data:`RETRY`, seeded per network.

    The matcher's numerical screen of the orders at s = 0 and infinity (Y at 1e-6j .. 1e6j) is left out: the graph
    rules decide them exactly, and the screen reads a zero near 0 as one at 0 (the degree-5 optimum's at
    6e-7 rad/s).

    The fit compares Y(jw) only, so a network of K > n reactive elements whose function cancels to the target's at
    its values is a zero of the residual like any other. Its acceptance stays a match of the whole function: a
    degree-K function equal to the degree-n target at the fit's frequencies (15 for the degree-2 optimum) makes
    N t_den - D t_num, of degree at most K + n, vanish there and at their conjugates, hence everywhere while
    K + n < 2 x 15. Only a pole and a zero too close for the tolerance
    (:data:`formulations.synthesis.match.MATCH_RTOL`) could pass without cancelling, as where the fit reaches the
    function as the limit of a smaller network, one element driven open or short (the test's cancelling network:
    one RL branch opened): a match at K > n is to be checked exactly.
    """

    def __init__(self, f):
        lo, hi, self.scales = _extent(f)
        self.omega = fit_frequencies(f.degree, lo, hi)
        self.yt = _target_values(f, self.omega)

    def __call__(self, netlist: str, seed: int = 0) -> tuple[dict, float] | None:
        """``(scaled values, largest relative error)`` of a match, or None."""
        net, rng = Netlist.parse(netlist), np.random.default_rng(seed)
        for starts, iterations in (EFFORT, RETRY):
            found = _fit(net, self.omega, self.yt, rng, starts, iterations, self.scales)
            if found is not None:
                return found
        return None


def _structure(bound_path: str, degree: int):
    bound = json.loads(Path(bound_path).read_text())
    d = next(x for x in bound["degrees"] if x["n"] == degree)
    t = target(d["admittance"]["num"], d["admittance"]["den"])
    with mpmath.workdps(60):
        f = t.scaled()
    return t, f, target_structure(f)


def _single_kind_irreducible(n_reactive: int, size: int) -> int:
    irr = irreducible_network_counts(size)
    return sum(irr.get(c, 0) + len(beyond_trees(c, irreducible_only=True))
               for c in _splits(n_reactive, size, mixed=False) if 0 in c[1:])


def plan(structure: dict, degree: int, sizes=SIZES, reactive: int | None = None) -> tuple[dict, list]:
    """``(counts by size, [(name, netlist)] to fit)``: the pruning of :func:`search_set` of ``reactive`` reactive
    elements (default ``degree``) by :data:`RULES`.

    With a target off the real axis the single-kind networks are counted (``one kind``) but not listed."""
    k = degree if reactive is None else reactive
    counts, todo = {}, []
    for size in sizes:
        c = enumerated(k, size)
        row = {"networks": c["networks"], "reducible": c["networks"] - c["irreducible"]}
        rules: Counter = Counter()
        if structure["complex"]:
            rules["one kind"] = _single_kind_irreducible(k, size)
        for nm, text in search_set(k, (size,), mixed=structure["complex"]):
            why = verdict(text, structure)
            rules[why] += 1
            if why is None:
                todo.append((nm, text))
        row.update({r: rules[r] for r in RULES})
        row["to fit"] = rules[None]
        assert row["reducible"] + sum(rules.values()) == row["networks"], row  # every network is accounted for
        counts[str(size)] = row
    return counts, todo


def _names(log: Path, matched: bool | None = None) -> set:
    """The networks in ``log`` (those with ``matched`` as given, unless None)."""
    rows = [json.loads(x) for x in log.read_text().splitlines()] if log.exists() else []
    return {r["name"] for r in rows if matched is None or r["matched"] == matched}


def _fit_all(t, f, todo: list, log: Path, count_only: bool, progress: bool, label: str, seeds: int = 1,
             first: Path | None = None) -> list[dict]:
    """Fit the networks of ``todo`` not yet in ``log`` (unless ``count_only``), with seeds 0 .. ``seeds`` - 1 until
    one matches (seed 0 skipped where the seed-0 log ``first`` has the network unmatched); the log's rows of
    ``todo``."""
    if not count_only and todo:
        log.parent.mkdir(parents=True, exist_ok=True)
        done = _names(log)
        missed = _names(first, matched=False) if first is not None else set()
        left = [c for c in todo if c[0] not in done]
        fit = Fitter(f)
        with log.open("a") as fh:
            for nm, text in tqdm(left, desc=f"search {label}", unit="network", disable=not progress,
                                 total=len(todo), initial=len(todo) - len(left)):
                c0 = time.process_time()
                found = None
                for seed in range(1 if nm in missed else 0, seeds):
                    found = fit(text, seed)
                    if found is not None:
                        break
                row = {"name": nm, "netlist": text, "n_elements": len(text.split()), "matched": found is not None,
                       "seeds": seeds if found is None else seed + 1,
                       "values": None if found is None else {k: float(t.to_si(k[0], v)) for k, v in found[0].items()},
                       "max_rel_error": None if found is None else float(found[1]),
                       "cpu_s": round(time.process_time() - c0, 3)}
                fh.write(json.dumps(row) + "\n")
                fh.flush()
    wanted = {nm for nm, _ in todo}
    rows = [json.loads(x) for x in log.read_text().splitlines()] if log.exists() else []
    return [r for r in rows if r["name"] in wanted]


def log_name(degree: int, reactive: int, size, seeds: int = 1) -> str:
    """The per-network log of one size (K = N and one seed keep the name of the runs before ``--reactive``)."""
    stem = f"search_n{degree}_{size}" if reactive == degree else f"search_n{degree}_k{reactive}_{size}"
    return f"{stem}.jsonl" if seeds == 1 else f"{stem}_s{seeds}.jsonl"


def run(bound_path: str, degree: int, out_dir: str, sizes=SIZES, count_only: bool = False,
        progress: bool = True, reactive: int | None = None, seeds: int = 1) -> dict:
    """Count, prune and (unless ``count_only``) fit the networks of ``reactive`` reactive elements (default
    ``degree``, at least ``degree``), each with up to ``seeds`` seeds of the fit; the summary of everything fitted
    so far in ``out_dir``."""
    k = degree if reactive is None else reactive
    if k < degree:
        raise ValueError(f"--reactive {k} is below the degree {degree}: such a network has a function of lower degree")
    if seeds < 1:
        raise ValueError(f"--seeds {seeds}: at least one")
    t0 = time.process_time()
    t, f, structure = _structure(bound_path, degree)
    counts, todo = plan(structure, degree, sizes, k)
    prune_cpu = time.process_time() - t0
    rows: list = []
    for size, row in counts.items():
        mine = _fit_all(t, f, [c for c in todo if len(c[1].split()) == int(size)],
                        Path(out_dir) / log_name(degree, k, size, seeds), count_only, progress, f"n={degree}, k={k}, {size}",
                        seeds, Path(out_dir) / log_name(degree, k, size) if seeds > 1 else None)
        rows += mine
        row.update({"fitted": len(mine), "matched": sum(r["matched"] for r in mine),
                    "complete": len(mine) == row["to fit"], "fit_cpu_s": round(sum(r.get("cpu_s", 0) for r in mine), 1)})
    return {"degree": degree, "reactive": k, "seeds": seeds, "bound": bound_path, "target": {"num": sorted(structure["num"]),
            "den": sorted(structure["den"]), "complex": structure["complex"]},
            "by_size": counts, "matched": [r for r in rows if r["matched"]],
            "prune_cpu_s": round(prune_cpu, 1), "cpu_s_this_run": round(time.process_time() - t0, 1)}


def table(result: dict) -> str:
    """The summary as a plain-text table, one line per size."""
    cols = ["networks", "reducible", *RULES, "to fit", "fitted", "matched"]
    k = result.get("reactive", result["degree"])
    lines = [f"degree {result['degree']}, {k} reactive: " + " | ".join(["size", *cols, "complete"])]
    for size, row in result["by_size"].items():
        lines.append(" | ".join([size, *(str(row.get(c, "-")) for c in cols), str(row.get("complete", "-"))]))
    for m in result["matched"]:
        lines.append(f"matched: {m['name']}  {m['values']}")
    return "\n".join(lines)


def _sizes(text: str) -> tuple[int, ...]:
    try:
        out = tuple(sorted({int(x) for x in text.split(",")}))
    except ValueError:
        raise argparse.ArgumentTypeError(f"sizes must be integers like 7,8, got {text!r}") from None
    if not out or not all(1 <= x <= 8 for x in out):
        raise argparse.ArgumentTypeError(f"sizes must be from 1 to 8, got {text!r}")
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("bound", help="a bound.json of `hmdv bound --out DIR`")
    p.add_argument("--degree", type=int, default=2, help="the optimum's degree (default 2)")
    p.add_argument("--reactive", type=int, default=None, metavar="K",
                   help="reactive elements per network, at least the degree (default: the degree)")
    p.add_argument("--seeds", type=int, default=1, metavar="S",
                   help="seeds 0..S-1 of the fit per network until one matches (default 1; S > 1 logs to *_sS.jsonl "
                        "and skips seed 0 where the one-seed log has the network unmatched)")
    p.add_argument("--sizes", type=_sizes, default=SIZES, help="element counts, comma-separated (default 7,8)")
    p.add_argument("--out", default="results/smallest_search", help="directory of the per-network log")
    p.add_argument("--count", action="store_true", help="count and prune only, fit nothing")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    a = p.parse_args(argv)
    if a.reactive is not None and a.reactive < a.degree:
        print(f"smallest_search: --reactive {a.reactive} is below --degree {a.degree} (a network of fewer reactive "
              "elements has a function of lower degree)", file=sys.stderr)
        return 2
    try:
        result = run(a.bound, a.degree, a.out, a.sizes, a.count, reactive=a.reactive, seeds=a.seeds)
    except (OSError, ValueError, KeyError, StopIteration) as exc:
        print(f"smallest_search: {a.bound}: {type(exc).__name__}: {str(exc) or 'no optimum of that degree'}", file=sys.stderr)
        return 2
    print(json.dumps(result, indent=1) if a.json else table(result))
    return 0


__all__ = ["EFFORT", "RETRY", "SIZES", "enumerated", "log_name", "plan", "run", "search_set", "wheel_networks"]

if __name__ == "__main__":
    raise SystemExit(main())
