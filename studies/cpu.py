"""CPU seconds of this process and its children: a section's cost that the machine's load does not inflate.

Wall time on a shared machine grows with the other jobs; the CPU seconds a section used (here and
in the local Dask workers, which are child processes) do not, so the study records both.
"""
from __future__ import annotations

import os


def cpu_seconds() -> float:
    """CPU seconds (user + system) used so far by this process, its live descendants and its reaped children.

    A child that ended (a local cluster closed inside a section) counts once it is reaped, through
    :func:`os.times`; the live ones (the workers of a shared cluster) through :mod:`psutil`.

    >>> a = cpu_seconds(); _ = sum(i * i for i in range(10 ** 5)); cpu_seconds() >= a
    True
    """
    import psutil   # a dependency of distributed; imported here so that `import studies` stays light

    t = os.times()
    total = t.user + t.system + t.children_user + t.children_system
    for child in psutil.Process().children(recursive=True):
        try:
            c = child.cpu_times()
        except (psutil.NoSuchProcess, psutil.AccessDenied, psutil.ZombieProcess):
            continue
        total += c.user + c.system + getattr(c, "children_user", 0.0) + getattr(c, "children_system", 0.0)
    return total


__all__ = ["cpu_seconds"]
