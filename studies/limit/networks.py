"""The networks whose fronts go beside the limit fronts: the best atlas networks of each number of
reactive elements (paper box and wide box) and the paper's nine, and their fronts on the limit's
BA grid, checkpointed one front per line of ``networks.jsonl``."""
from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

from formulations.model.netlist import Netlist
from formulations.operating_point import ElementBox, OperatingPoint
from formulations.paper.presets import PRESETS
from formulations.problems.pareto import pareto_problem

from ..bound import compare as cmp
from ..pareto.network import network_front
from ..pareto.results import Front
from ..pareto.run import preset_hints
from ..store import JsonlStore
from . import data

#: the boxes the network fronts are computed in (the limit fronts have none)
BOXES = ("paper", "wide")


@dataclass(frozen=True)
class Network:
    """A network fronted beside the limit: its name, netlist, number of reactive elements K (the
    degree of the limit front it is held against), element box, and the Table 2 optimum it came
    with (SI values, J), if any; ``source`` says where it came from."""

    name: str
    netlist: str
    reactive: int
    box: str
    values: dict | None
    J: float | None
    source: str

    @property
    def label(self) -> str:
        return f"{self.name} [{self.box}]"

    def to_dict(self) -> dict:
        return {"name": self.name, "netlist": self.netlist, "degree": self.reactive, "box": self.box,
                "values": self.values, "J": self.J, "source": self.source}


def reactive_count(netlist: str) -> int:
    """Inductors and capacitors of a netlist.

    >>> reactive_count("a-c:C1 a-d:R c-b:L1 d-b:C2 c-d:L2")
    4
    """
    return sum(e.kind in "LC" for e in Netlist.parse(netlist).elements)


def from_atlas(atlas: dict, max_degree: int, per_degree: int) -> list[Network]:
    """The ``per_degree`` best feasible networks of each K = 1..max_degree of one atlas result."""
    box = cmp.atlas_box(atlas)
    ranked = sorted(cmp.feasible(atlas), key=lambda m: m["J"])
    out = []
    for k in range(1, max_degree + 1):
        best = [m for m in ranked if cmp.reactive(m) == k][:per_degree]
        out += [Network(m["name"], m["netlist"], k, box, dict(m["values"]), float(m["J"]), "atlas") for m in best]
    return out


def best_networks(atlas=None, max_degree: int = 4, per_degree: int = 1, point: OperatingPoint | None = None,
                  nine: bool = True) -> tuple[list[Network], list[str]]:
    """The networks to front and notes on what was not used.

    From ``atlas`` (``atlas.json`` dicts, e.g. the paper and wide boxes) those at this operating
    point; without one, the shipped :mod:`.data` (the atlas at 20 m/s, ideal motor) if the operating
    point is that one. ``nine`` adds the paper's presets (K = 4, paper box) when ``max_degree >= 4``.
    """
    point = point if point is not None else OperatingPoint.at()
    nets, notes = [], []
    if atlas:
        for a in atlas:
            if cmp.comparable(a, point):
                nets += from_atlas(a, max_degree, per_degree)
            else:
                notes.append(f"atlas of box {cmp.atlas_box(a)} is not at this operating point: not used")
    elif data.OPERATING_POINT is not None and cmp.comparable({"operating_point": data.OPERATING_POINT}, point):
        for box, rows in data.BEST.items():
            ranked = sorted(rows, key=lambda r: r["J"])
            for k in range(1, max_degree + 1):
                nets += [Network(r["name"], r["netlist"], k, box, dict(r["values"]), r["J"], "shipped")
                         for r in ranked if r["K"] == k][:per_degree]
    else:
        notes.append("no atlas given and the shipped best networks belong to another operating point: "
                     "no atlas networks fronted")
    if nine and max_degree >= 4:
        nets += [Network(name, text, reactive_count(text), "paper", None, None, "paper") for name, text in
                 PRESETS.items()]
    return nets, notes


@dataclass(frozen=True)
class NetworkFront:
    """One network's front on the limit's grid (a line of ``networks.jsonl``)."""

    network: Network
    point: OperatingPoint
    grid_digest: str
    settings: dict
    front: Front

    def key(self) -> tuple:
        return front_key(self.network, self.point, self.grid_digest, self.settings)

    def to_dict(self) -> dict:
        return {"network": self.network.to_dict(), "point": self.point.to_dict(), "grid_digest": self.grid_digest,
                "settings": dict(self.settings), "front": self.front.to_dict()}

    @classmethod
    def from_dict(cls, d: dict) -> "NetworkFront":
        n = d["network"]
        net = Network(n["name"], n["netlist"], int(n["degree"]), n["box"], n["values"], n["J"], n["source"])
        return cls(net, OperatingPoint.from_dict(d["point"]), d["grid_digest"], dict(d["settings"]),
                   Front.from_dict(d["front"]))


def front_key(net: Network, point: OperatingPoint, grid_digest: str, settings: dict) -> tuple:
    return (net.name, net.netlist, net.box, point.key(), grid_digest, tuple(sorted(settings.items())))


class NetworkStore(JsonlStore):
    """The network fronts of a run, keyed by network, box, operating point, grid and settings."""

    kind = NetworkFront


def grid_digest(grid) -> str:
    """A fingerprint of a BA grid (exact bits).

    >>> grid_digest([1.0, 2.0]) == grid_digest(np.array([1.0, 2.0]))
    True
    """
    return hashlib.sha1(np.ascontiguousarray(grid, dtype=float).tobytes()).hexdigest()[:12]


def network_fronts(nets, grid, point: OperatingPoint, client, store: NetworkStore, settings: dict,
                   progress=None) -> dict:
    """``{label: NetworkFront}``: each network's epsilon-constraint front on ``grid`` (computed, or read
    back from ``store``), anchors hinted by its Table 2 optimum and the box centre."""
    out, g = {}, grid_digest(grid)
    for net in nets:
        p = point.replace(box=ElementBox.named(net.box))
        key = front_key(net, p, g, settings)
        if key not in store:
            pp = pareto_problem(net.netlist, p)
            pp = type(pp)(pp.table2, net.name)
            hints = preset_hints(pp, net.name)
            if net.values:
                hints.append(np.log10([net.values[k] for k in pp.names]))
            f = network_front(pp, len(grid), client, settings["n_starts"], settings["anchor_starts"],
                              settings["budget"], settings["seed"], hints=hints, grid=grid, progress=progress)
            store.add(NetworkFront(net, p, g, settings, f))
        out[net.label] = store.get(key)
    return out


__all__ = ["BOXES", "Network", "NetworkFront", "NetworkStore", "best_networks", "from_atlas", "grid_digest",
           "network_fronts", "reactive_count"]
